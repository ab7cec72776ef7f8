"""Nearest-point queries on a polygon surface, from ``mathutils.bvhtree`` (C++)."""

import numpy as np
from mathutils.bvhtree import BVHTree

from ..core import measurement


def polygon_tree(points, corner_verts, face_offsets):
    """A BVH of the polygons (points (n, 3), corner_verts (k,), face_offsets (f+1,))."""
    polygons = np.split(corner_verts, face_offsets[1:-1])
    return BVHTree.FromPolygons(points.tolist(), [p.tolist() for p in polygons])


def distance_query(surface):
    """Callable (s, 3) points -> (s,) distances to ``surface`` (points, corner_verts, face_offsets).

    mathutils has no batched query, so this is a per-point loop (about 10 us a point);
    it is evaluation only, never part of a conversion.
    """
    find = polygon_tree(*surface).find_nearest

    def distances(points):
        return np.fromiter((find(p)[3] for p in points.tolist()), dtype=np.float64, count=len(points))

    return distances


def vertex_distances(points, surface):
    """(n,) distance of each of (n, 3) points to ``surface`` (points, corner_verts, face_offsets)."""
    return distance_query(surface)(points)


def surface_distance(A, B, **options):
    """:func:`core.measurement.surface_distance` from A to B with B's BVH as the nearest-point query."""
    return measurement.surface_distance(A, B, distance_query(B), **options)
