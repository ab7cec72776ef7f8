# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Nearest-point queries on a polygon surface, from ``mathutils.bvhtree`` (C++)."""

import numpy as np
from mathutils.bvhtree import BVHTree

from ..core import measurement
from ..core.measurement import fan_triangles


def polygon_tree(points, corner_verts, face_offsets):
    """A BVH of the polygons (points (n, 3), corner_verts (k,), face_offsets (f+1,)).

    mathutils takes nested lists: polygons of one size go over as one (f_L, L) array's
    ``tolist`` (the triangle fans of :func:`core.measurement.fan_triangles`), not one
    list per face.
    """
    return BVHTree.FromPolygons(points.tolist(), fan_triangles(corner_verts, face_offsets).tolist())


def distance_query(surface):
    """Callable (s, 3) points -> (s,) distances to ``surface`` (points, corner_verts, face_offsets).

    The BVH is built on the first call (a round trip's measure may never need it).
    mathutils has no batched query, so this is a per-point loop (about 10 us a point);
    it is evaluation only, never part of a conversion.
    """
    tree = []

    def distances(points):
        if not tree:
            tree.append(polygon_tree(*surface))
        find = tree[0].find_nearest
        return np.fromiter((find(p)[3] for p in points.tolist()), dtype=np.float64, count=len(points))

    return distances


def vertex_distances(points, surface):
    """(n,) distance of each of (n, 3) points to ``surface`` (points, corner_verts, face_offsets)."""
    return distance_query(surface)(points)


def surface_distance(A, B, **options):
    """:func:`core.measurement.surface_distance` from A to B with B's BVH as the exact query
    (when B shares A's faces, only for the samples the local search cannot vouch for)."""
    return measurement.surface_distance(A, B, distance_query(B), **options)
