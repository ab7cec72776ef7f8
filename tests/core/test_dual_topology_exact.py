# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""DualTopology's fields, exactly, on the inputs that take its less common paths.

The default vertex count, corner edges that contradict the corners, a simplex mesh whose
vertices come in another order (a boundary midpoint last), loose simplex points, lead faces
that are partly not the vertex's own faces, and a simplex mesh with no triangle at all.
"""

import numpy as np
import pytest

from simplex_dual.core import DualTopology, MeshError, to_simplex, to_triangles
from simplex_dual.core.generators import icosphere, open_cap
from simplex_dual.core.topology import face_offsets_of_triangles, half_edges


def test_triangles_without_a_vertex_count_use_the_largest_index():
    V, F = icosphere(1)
    topology = DualTopology.from_triangles(F)
    assert topology.dropped_vertices == 0 and topology.n_vertices == len(V)
    np.testing.assert_array_equal(topology.source_vertex, np.arange(len(V)))
    assert DualTopology.from_triangles(F, len(V) + 2).dropped_vertices == 2


@pytest.mark.parametrize("direction", ["triangles", "simplex"])
def test_corner_edges_that_contradict_the_corners_are_refused(direction):
    V, F = open_cap(level=1)
    if direction == "triangles":
        corner_verts, offsets, n = F.ravel(), face_offsets_of_triangles(len(F)), len(V)
    else:
        sm = to_simplex(V, F)
        corner_verts, offsets, n = sm.corner_verts, sm.face_offsets, len(sm.points)
    wrong = np.arange(corner_verts.size)        # every corner its own edge: no two corners pair ...
    wrong[[1, 5]] = 0                            # ... except three corners that share no edge
    with pytest.raises(MeshError) as info:
        if direction == "triangles":
            DualTopology.from_triangles(F, n, corner_edge=wrong)
        else:
            DualTopology.from_simplex(corner_verts, offsets, n, corner_edge=wrong)
    assert info.value.kind in ("malformed", "non_manifold_edges")


def test_a_simplex_mesh_without_triangle_vertices_is_refused_as_empty():
    """Two faces [c0, m0, m1] and [c1, m1, m0]: a valid boundary, but no vertex of 3 faces."""
    with pytest.raises(MeshError) as info:
        DualTopology.from_simplex([0, 1, 2, 3, 2, 1], [0, 3, 6], 4)
    error = info.value
    assert (error.kind, error.domain, str(error), error.indices.size) == (
        "empty", "VERT", "the simplex mesh has no vertex with 3 faces", 0)


def relabelled(sm, order):
    """The simplex mesh with point i renamed to position of i in ``order`` (order[new] = old)."""
    new_of_old = np.empty_like(order)
    new_of_old[order] = np.arange(order.size)
    return sm.points[order], new_of_old[sm.corner_verts], sm.face_offsets


def test_a_simplex_mesh_in_another_vertex_order_gives_the_same_triangulation():
    """Midpoints last, then triangle vertices reversed: triangles keep their faces, points move with them."""
    V, F = open_cap(level=1)
    sm = to_simplex(V, F)
    T, topology = len(F), sm.topology
    order = np.concatenate([topology.corner_vertex, np.arange(T)[::-1], topology.midpoint_vertex])
    points, corner_verts, offsets = relabelled(sm, order)
    moved = DualTopology.from_simplex(corner_verts, offsets, len(points))
    new_of_old = np.argsort(order)
    np.testing.assert_array_equal(np.sort(moved.midpoint_vertex), np.sort(new_of_old[topology.midpoint_vertex]))
    np.testing.assert_array_equal(moved.boundary_vertices, topology.boundary_vertices)
    np.testing.assert_array_equal(moved.corner_vertex, new_of_old[topology.corner_vertex])
    lead = np.full(len(points), -1)
    lead[new_of_old[:T]] = sm.lead_face[:T]
    back = to_triangles(points, corner_verts, offsets, lead)
    straight = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face)
    np.testing.assert_allclose(back.vertices, straight.vertices, atol=1e-12)
    # the same triangles, found from the other end of the vertex order
    np.testing.assert_array_equal(back.triangles[np.argsort(back.source_vertex)][::-1], straight.triangles)


def test_loose_simplex_points_are_counted_and_faces_are_vertices():
    V, F = icosphere(1)
    sm = to_simplex(V, F)
    for loose in (0, 3):
        points = np.concatenate([sm.points, np.ones((loose, 3))])
        lead = np.concatenate([sm.lead_face, np.full(loose, -1)])
        topology = DualTopology.from_simplex(sm.corner_verts, sm.face_offsets, len(points), lead)
        assert topology.dropped_vertices == loose
        np.testing.assert_array_equal(topology.source_vertex, np.arange(len(V)))
        assert topology.source_vertex.dtype == np.int64
        np.testing.assert_array_equal(topology.triangles, F)


def test_lead_faces_that_are_not_the_vertex_s_own_are_ignored():
    """Triangle i starts at lead_face[i] when that is one of its faces, else at its smallest face."""
    V, F = icosphere(1)
    rotated = np.roll(F, 1, axis=1)
    sm = to_simplex(V, rotated)
    lead = sm.lead_face.copy()
    lead[::2] = len(V) + 5                         # not a face of anyone
    topology = DualTopology.from_simplex(sm.corner_verts, sm.face_offsets, len(sm.points), lead)
    smallest_first = np.take_along_axis(rotated, (np.arange(3) + rotated.argmin(axis=1)[:, None]) % 3, axis=1)
    np.testing.assert_array_equal(topology.triangles[1::2], rotated[1::2])
    np.testing.assert_array_equal(topology.triangles[::2], smallest_first[::2])
    short = DualTopology.from_simplex(sm.corner_verts, sm.face_offsets, len(sm.points), lead[:-1])
    np.testing.assert_array_equal(short.triangles, smallest_first)   # a lead_face of the wrong size is ignored


def test_half_edges_of_huge_vertex_ids_sort_without_overflow():
    """Keys that do not fit 63 bits with the corner index packed in take the argsort path: ids about
    2**29 pack; at floor(2**29.5) 2 n^2 takes 60 bits, with 4 corner bits one too many (packed, the keys
    of the largest ids would overflow int64); 2**30 - 1 and 2**30 + 5 are further past the limit.
    (At 2**31 vertices the unpacked key (lo n + hi) * 2 itself overflows: 48 GB of corners, not tested.)"""
    F = np.array([[0, 1, 2], [2, 1, 3], [3, 1, 0], [0, 2, 3]])          # a tetrahedron
    small = half_edges(F.ravel(), face_offsets_of_triangles(4), 4)
    for n in (2**29, 759250124, 2**30 - 1, 2**30 + 5):   # 759250124 = floor(2**29.5): 2 n^2 just below 2**60
        big = half_edges((n - 1 - F).ravel(), face_offsets_of_triangles(4), n, with_edges=True)
        np.testing.assert_array_equal(big.twin, small.twin)
        assert (big.edge_face_count == 2).all() and big.edges.shape == (6, 2)
        assert (big.edges[:, 0] < big.edges[:, 1]).all() and big.edges.min() == n - 4


def test_half_edges_without_manifold_check_pair_only_the_good_edges():
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4], [2, 1, 5]])         # edge 0-1 has three faces
    corner_verts, offsets = F.ravel(), face_offsets_of_triangles(4)
    for corner_edge in (None, half_edges(corner_verts, offsets, 6, require_manifold=False,
                                         with_edges=True).edge_of_corner):
        he = half_edges(corner_verts, offsets, 6, require_manifold=False, corner_edge=corner_edge)
        expected = np.full(12, -1)
        expected[[1, 9]] = [9, 1]                                        # 1-2 of face 0 and 2-1 of face 3
        np.testing.assert_array_equal(he.twin, expected)
    with pytest.raises(ValueError, match="^with_edges builds the edges itself; do not pass corner_edge with it$"):
        half_edges(corner_verts, offsets, 6, with_edges=True, corner_edge=np.zeros(12, np.int64))
