# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Per-vertex quantities of Blender meshes as color attributes (the paper's Figures 8-9)."""

import numpy as np

from ..core import DualTopology, MeshError, colormap, metric_deviation, round_trip_of_arrays, simplex_geometry
from .mesh_data import mesh_points, mesh_polygons, set_point_colors
from .nearest import distance_query

FIELDS = [
    ("SIMPLEX_ANGLE", "Simplex Angle", "Simplex angle (radians) of every vertex of a simplex mesh", "diverging"),
    ("MEAN_CURVATURE", "Mean Curvature", "|sin(simplex angle)| / circle radius, on a simplex mesh", "sequential"),
    ("METRIC_DEVIATION", "Metric Deviation", "Distance of the metric parameters from (1/3, 1/3, 1/3)", "sequential"),
    ("DISTANCE", "Distance", "Distance of every vertex to the reference object, or to the round trip's "
                             "result when no reference is chosen", "sequential"),
]
KIND = {key: kind for key, _, _, kind in FIELDS}
LABEL = {key: label for key, label, _, _ in FIELDS}


def attribute_name(field):
    return f"Simplex {LABEL[field]}"


def simplex_values(points, corner_verts, offsets, field):
    topology = DualTopology.from_simplex(corner_verts, offsets, len(points))
    geometry = simplex_geometry(points, topology.neighbours)
    if field == "SIMPLEX_ANGLE":
        return geometry.angle
    if field == "MEAN_CURVATURE":
        return geometry.mean_curvature
    return metric_deviation(geometry)


def field_values(obj, field):
    """(n,) values of simplex quantity ``field`` at the vertices of ``obj`` (NaN where undefined).

    The Distance field is measured on arrays, off Blender's thread: :func:`distance_work`.
    """
    points, (corner_verts, offsets) = mesh_points(obj.data), mesh_polygons(obj.data)
    try:
        return simplex_values(points, corner_verts, offsets, field)
    except MeshError as error:
        raise MeshError(error.kind, f"coloring by {LABEL[field].lower()} needs a simplex mesh ({error})",
                        error.indices, error.domain) from None


QUERY_CHUNK = 4096  # points per BVH query between progress reports: 20-40 ms (5-10 us a point), so Esc answers soon


def distance_target(obj, reference):
    """What the Distance colors of ``obj`` measure to, read from Blender (main thread):
    ``reference`` as (points in ``obj``'s frame, corner_verts, face_offsets), or None for
    the round trip of ``obj`` itself."""
    if reference is None:
        return None
    points, corner_verts, offsets = mesh_points(reference.data), *mesh_polygons(reference.data)
    to_local = obj.matrix_world.inverted() @ reference.matrix_world
    rotation, translation = np.array(to_local.to_3x3()), np.array(to_local.translation)
    return points @ rotation.T + translation, corner_verts, offsets


def chunked_query(query, report, fraction, text):
    """``query`` ((s, 3) points -> (s,) nearest-point distances) asked QUERY_CHUNK points at a
    time, with ``report(fraction(done, total), text)`` after each chunk (which may cancel)."""

    def distances(points):
        out = np.empty(len(points))
        for start in range(0, len(points), QUERY_CHUNK):
            stop = min(start + QUERY_CHUNK, len(points))
            out[start:stop] = query(points[start:stop])
            report(fraction(stop, len(points)), f"{text}, {stop:,} of {len(points):,}")
        return out

    return distances


def distance_work(points, corner_verts, face_offsets, target, method, w):
    """The Distance colors as ``work(report)`` on arrays only, so it can run off Blender's thread:
    the (n,) distance of each of (n, 3) ``points`` to ``target`` (see :func:`distance_target`),
    or to the round trip of the mesh when ``target`` is None; ``report(fraction, text)`` is told
    the progress (and may cancel by raising)."""

    def work(report):
        surface = target
        if surface is None:
            report(0.0, "Converting to the dual mesh and back")
            surface = round_trip_of_arrays(points, corner_verts, face_offsets, method, w)[1]
        report(0.1, "Building the search tree")
        query = chunked_query(distance_query(surface), report, lambda done, total: 0.1 + 0.9 * done / total,
                              "Measuring vertex distances")
        return query(points)

    return work


def write_colors(mesh, name, values, lo, hi, kind):
    """Store ``colormap(values)`` as point color attribute ``name`` and make it the active one."""
    return set_point_colors(mesh, name, colormap(values, lo, hi, kind))
