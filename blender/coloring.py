# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Per-vertex quantities of Blender meshes as color attributes (the paper's Figures 8-9)."""

import numpy as np

from ..core import DualTopology, MeshError, colormap, metric_deviation, round_trip_of_arrays, simplex_geometry
from .mesh_data import mesh_points, mesh_polygons
from .nearest import vertex_distances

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


def field_values(obj, field, reference, method, w):
    """(n,) values of ``field`` at the vertices of ``obj`` (NaN where undefined), and a unit label."""
    points, (corner_verts, offsets) = mesh_points(obj.data), mesh_polygons(obj.data)
    if field != "DISTANCE":
        try:
            return simplex_values(points, corner_verts, offsets, field)
        except MeshError as error:
            raise MeshError(error.kind, f"coloring by {LABEL[field].lower()} needs a simplex mesh ({error})",
                            error.indices, error.domain) from None
    if reference is not None:
        other = (mesh_points(reference.data), *mesh_polygons(reference.data))
        # The reference's vertices in this object's frame.
        to_local = obj.matrix_world.inverted() @ reference.matrix_world
        rotation, translation = np.array(to_local.to_3x3()), np.array(to_local.translation)
        other = (other[0] @ rotation.T + translation, other[1], other[2])
    else:
        _, other = round_trip_of_arrays(points, corner_verts, offsets, method, w)
    return vertex_distances(points, other)


def write_colors(mesh, name, values, lo, hi, kind):
    """Store ``colormap(values)`` as point color attribute ``name`` and make it the active one."""
    old = mesh.color_attributes.get(name)
    if old is not None:
        mesh.color_attributes.remove(old)
    attribute = mesh.color_attributes.new(name, "FLOAT_COLOR", "POINT")
    attribute.data.foreach_set("color", colormap(values, lo, hi, kind).astype(np.float32).ravel())
    mesh.color_attributes.active_color = attribute
    return attribute
