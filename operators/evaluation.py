"""Distances between meshes (Metro-style, nearest points from mathutils.bvhtree) and cycles."""

import time

import numpy as np
from mathutils.bvhtree import BVHTree

from ..core import (AREA, CENTER_OF_MASS, DEFAULT_W, METRO, SAMPLINGS, DualTopology, TANGENT_PLANES,
                    bounding_box_diagonal, distance_summary, metro_samples, sample_surface, simplex_points,
                    triangulation_points)
from ..core.surface_distance import METRO_SAMPLES_PER_FACE, fan_triangles, point_to_point_error


def nearest_distances(tree, points):
    """(s,) distance from each of (s, 3) points to the BVH surface.

    mathutils has no batched query, so this is the one per-point loop; it is evaluation
    only (about 10 us a point), never part of a conversion.
    """
    find = tree.find_nearest
    return np.fromiter((find(p)[3] for p in points.tolist()), dtype=np.float64, count=len(points))


def polygon_tree(points, corner_verts, face_offsets):
    polygons = np.split(corner_verts, face_offsets[1:-1])
    return BVHTree.FromPolygons(points.tolist(), [p.tolist() for p in polygons])


def vertex_distances(points, surface):
    """(n,) distance of each of (n, 3) points to ``surface`` (points, corner_verts, face_offsets)."""
    return nearest_distances(polygon_tree(*surface), points)


def surface_distance(A, B, n_samples=None, seed=0, sampling=METRO):
    """Distance from surface A to surface B, each (points, corner_verts, face_offsets).

    ``sampling``: ``METRO`` (the Metro tool's samples, default budget 10 per face of the
    larger mesh) or ``AREA`` (area-uniform; default max(10 per face of A, 100 000)), see
    :mod:`core.surface_distance`. Returns the summary of :func:`core.distance_summary`
    (ratios of the bounding-box diagonal of A's face vertices) plus ``vertex_distances``
    (n_A,), each A vertex's distance to B. Loose vertices of A are not sampled.
    """
    VA, cvA, offA = A
    tree = polygon_tree(*B)
    triangles = fan_triangles(cvA, offA)
    vertex_d = nearest_distances(tree, VA)
    used = np.zeros(len(VA), dtype=bool)
    used[cvA] = True  # loose vertices are not on surface A
    diagonal = bounding_box_diagonal(VA[used])
    if sampling == METRO:
        budget = n_samples or METRO_SAMPLES_PER_FACE * max(len(triangles), int(np.sum(np.diff(B[2]) - 2)))
        samples, n_vertices = metro_samples(VA, triangles, budget, seed)
        # Metro's first samples are A's vertices, whose distances are already known.
        distances = np.concatenate([vertex_d[used], nearest_distances(tree, samples[n_vertices:])])
        summary = distance_summary(distances, diagonal)
    elif sampling == AREA:
        samples, _ = sample_surface(VA, triangles, n_samples, seed)
        summary = distance_summary(nearest_distances(tree, samples), diagonal, extremes=vertex_d[used])
    else:
        raise ValueError(f"unknown sampling {sampling!r}; expected one of {', '.join(SAMPLINGS)}")
    summary["sampling"] = sampling
    summary["vertex_distances"] = vertex_d
    return summary


def round_trip(V, F, method=TANGENT_PLANES, w=DEFAULT_W, topology=None):
    """One cycle TM -> SM -> TM; returns (topology, V_back (N, 3)) with loose vertices dropped."""
    topology = topology or DualTopology.from_triangles(F, V.shape[0])
    V = V[topology.source_vertex]
    return topology, V, triangulation_points(simplex_points(V, topology, method, w), topology, method, w)


def cycle_errors(V, F, cycles, method=TANGENT_PLANES, w=DEFAULT_W, progress=None):
    """The paper's chain TM1 -> SM1 -> TM2 -> …: per-cycle point-to-point mean errors.

    Returns a list of {"cycle", "triangulation_error", "simplex_error"}: e_t compares
    TM(k+1) with TM1, e_s compares SM(k) with SM1, as fractions of their bounding-box
    diagonals. ``progress(k, n)`` is called after each cycle.
    """
    topology = DualTopology.from_triangles(F, V.shape[0])
    tm1 = V[topology.source_vertex]
    tm = tm1
    sm1 = None
    rows = []
    for k in range(1, cycles + 1):
        sm = simplex_points(tm, topology, method, w)
        sm1 = sm if sm1 is None else sm1
        tm = triangulation_points(sm, topology, method, w)
        rows.append({"cycle": k,
                     "triangulation_error": point_to_point_error(tm, tm1, bounding_box_diagonal(tm1)),
                     "simplex_error": point_to_point_error(sm, sm1, bounding_box_diagonal(sm1))})
        if progress:
            progress(k, cycles)
    return rows


class Progress:
    """Progress of a cycle run through ``say(line)``: 'label: cycle k/N, elapsed, rate', every ``interval`` s."""

    def __init__(self, say, label, interval=0.5):
        self.say, self.label, self.interval = say, label, interval
        self.start = self.last = time.perf_counter()

    def __call__(self, k, n):
        now = time.perf_counter()
        if now - self.last < self.interval and k != n:
            return
        self.last = now
        elapsed = now - self.start
        self.say(f"{self.label}: cycle {k}/{n}, {elapsed:.1f} s elapsed, {k / max(elapsed, 1e-9):.1f} cycles/s")


METHODS = {"tangent-planes": TANGENT_PLANES, "center-of-mass": CENTER_OF_MASS}


def round_trip_of_arrays(points, corner_verts, face_offsets, method=TANGENT_PLANES, w=DEFAULT_W):
    """Convert a triangulation or a simplex mesh to its dual and back.

    Returns (original, back), each (points, corner_verts, face_offsets) with the same
    connectivity (loose vertices dropped), ready for :func:`surface_distance`.
    """
    sizes = np.diff(face_offsets)
    if (sizes == 3).all():
        topology, V, back = round_trip(points, corner_verts.reshape(-1, 3), method, w)
        faces = (topology.triangles.ravel(), face_offsets_of(topology.triangles))
        return (V, *faces), (back, *faces)
    topology = DualTopology.from_simplex(corner_verts, face_offsets, points.shape[0])
    V = triangulation_points(points, topology, method, w)
    back = simplex_points(V, topology, method, w)
    return (points, corner_verts, face_offsets), (back, corner_verts, face_offsets)


def face_offsets_of(triangles):
    return np.arange(0, triangles.size + 1, 3)
