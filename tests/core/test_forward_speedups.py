# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""The faster passes of the triangulation -> simplex conversion (issue 13) against the general ones
they shortcut: the twins paired through one intp copy of the corner edges, the ring walk with intp
positions, the repeated-vertex test on the next vertices, the index test without check_polygons,
the uniform plane weights set only where needed, and the simplex metric written by rows.
"""

import numpy as np
import pytest

from simplex_dual.core.dual_topology import DualTopology
from simplex_dual.core.errors import MeshError
from simplex_dual.core.generators import icosphere, open_cap, torus_grid
from simplex_dual.core.simplex_geometry import simplex_attribute_values, simplex_geometry
from simplex_dual.core.tangent_planes import normalized_weights
from simplex_dual.core.topology import (
    check_polygons,
    check_vertex_indices,
    face_offsets_of_triangles,
    half_edges,
    next_in_faces,
    sorted_edges,
    twins_from_corner_edges,
    vertex_rings,
)


def corner_edges(F, n):
    return sorted_edges(F.ravel(), face_offsets_of_triangles(len(F)), n)[1]


@pytest.mark.parametrize("index_type", [np.int32, np.int64])
def test_twins_from_corner_edges_match_the_sorted_pairing(index_type):
    """Open and closed meshes, int32 and int64 corner edges: the twins of the O(k) pairing are those
    of the sort, -1 exactly on the boundary, and int32 when the counts allow."""
    for (V, F), closed in ((icosphere(2), True), (open_cap(2), False), (torus_grid(7, 5, closed_v=False), False)):
        cv = F.ravel().astype(index_type)
        offsets = face_offsets_of_triangles(len(F))
        known = half_edges(cv, offsets, len(V), corner_edge=corner_edges(F, len(V)).astype(index_type)).twin
        assert known.dtype == np.int32
        assert known.tolist() == half_edges(cv, offsets, len(V)).twin.tolist()
        assert (known < 0).any() != closed
        src, dst = cv, next_in_faces(cv, offsets)
        paired = known >= 0
        assert (src[known[paired]] == dst[paired]).all()


def test_twins_refuse_flipped_faces_through_the_general_pass():
    """A flipped triangle with corner edges of its own passes the end test (every edge still has two
    corners) but not the orientation test: the general pass then names its three edges; with the
    old corner edges (now disagreeing with the corners) it is malformed."""
    V, F = icosphere(1)
    offsets = face_offsets_of_triangles(len(F))
    flipped = F.copy()
    flipped[3] = flipped[3, ::-1]
    cv = flipped.ravel()
    following = next_in_faces(cv, offsets)
    with pytest.raises(MeshError) as caught:
        twins_from_corner_edges(cv, following, corner_edges(flipped, len(V)).astype(np.int32))
    assert caught.value.kind == "inconsistent_orientation"
    assert caught.value.indices.tolist() == sorted(sorted(pair) for pair in
                                                   (F[3, [0, 1]].tolist(), F[3, [1, 2]].tolist(), F[3, [2, 0]].tolist()))
    with pytest.raises(MeshError) as caught:
        twins_from_corner_edges(cv, following, corner_edges(F, len(V)))
    assert caught.value.kind == "malformed" and caught.value.domain == "EDGE"


def test_half_edges_given_next_vertices_are_not_modified_and_change_nothing():
    V, F = open_cap(2)
    cv = F.ravel()
    offsets = face_offsets_of_triangles(len(F))
    following = next_in_faces(cv, offsets)
    before = following.copy()
    for corner_edge in (None, corner_edges(F, len(V))):
        given = half_edges(cv, offsets, len(V), corner_edge=corner_edge, next_vertices=following)
        plain = half_edges(cv, offsets, len(V), corner_edge=corner_edge)
        assert given.twin.tolist() == plain.twin.tolist()
        assert following.tolist() == before.tolist()


@pytest.mark.parametrize("index_type", [np.int32, np.int64])
def test_vertex_rings_with_loose_vertices_and_boundaries(index_type):
    """The ring walk (intp positions when every vertex is used, gathered ones otherwise) gives each
    vertex's corners once, counter-clockwise: consecutive corners share the edge between them."""
    V, F = open_cap(2)
    n = len(V) + 3                                   # three loose vertices at the end
    cv = F.ravel().astype(index_type)
    offsets = face_offsets_of_triangles(len(F))
    he = half_edges(cv, offsets, n, corner_edge=corner_edges(F, n).astype(index_type))
    rings = vertex_rings(cv, he, n)
    assert rings.valence[-3:].tolist() == [0, 0, 0]
    assert sorted(rings.ring.tolist()) == list(range(cv.size))
    owner = np.repeat(np.arange(n), rings.valence)
    assert (cv[rings.ring] == owner).all()
    successor = next_in_faces(he.twin, offsets, step=-1)
    for v in range(n):
        ring = rings.ring[rings.offsets[v]:rings.offsets[v + 1]]
        assert (successor[ring[:-1]] == ring[1:]).all()


def test_from_triangles_refuses_repeated_vertices_as_check_polygons_does():
    V, F = icosphere(1)
    F = F.copy()
    F[[2, 7, 30], 1] = F[[2, 7, 30], 2]              # corners 1 and 2 equal
    F[11, 0] = F[11, 2]                              # corners 2 and 0 equal (the wrapping pair)
    for corner_edge in (None, np.zeros(F.size, np.int64)):
        with pytest.raises(MeshError) as caught:
            DualTopology.from_triangles(F, len(V), corner_edge=corner_edge)
        with pytest.raises(MeshError) as general:
            check_polygons(F.ravel(), face_offsets_of_triangles(len(F)), len(V))
        assert caught.value.kind == general.value.kind == "degenerate_faces"
        assert str(caught.value) == str(general.value)
        assert caught.value.indices.tolist() == [2, 7, 11, 30]
        assert caught.value.domain == "FACE"


def test_check_vertex_indices_names_the_faces():
    offsets = np.array([0, 3, 7, 10])
    cv = np.array([0, 1, 2, 0, 2, 9, 1, 0, -1, 2])
    check_vertex_indices(cv[:3], offsets[:2], 3)     # in range: nothing
    with pytest.raises(MeshError) as caught:
        check_vertex_indices(cv, offsets, 9)
    assert caught.value.kind == "bad_indices" and caught.value.indices.tolist() == [1, 2]
    with pytest.raises(MeshError) as caught:
        DualTopology.from_triangles(np.array([[0, 1, 2], [0, 2, 5]]), 4)
    assert caught.value.kind == "bad_indices" and caught.value.indices.tolist() == [1]


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_normalized_weights_uniform_only_where_a_column_sums_to_zero(dtype):
    raw = np.array([[1.0, 0.0, 2.0, np.nan], [3.0, 0.0, 0.0, 1.0], [0.0, 0.0, 2.0, 1.0]], dtype)
    alpha = normalized_weights(raw)
    assert alpha.dtype == dtype
    expected = np.array([[0.25, 1 / 3, 0.5, 1 / 3], [0.75, 1 / 3, 0.0, 1 / 3], [0.0, 1 / 3, 0.5, 1 / 3]], dtype)
    assert np.array_equal(alpha, expected)
    assert raw[0, 0] == 1.0                          # the input is left as it was


def test_simplex_attribute_metric_rows_are_the_float32_rounding_of_the_geometry():
    """The metric written row by row into the (P, 3) float32 output is the float32 rounding of
    simplex_geometry's, rows without neighbours and padding rows 0."""
    V, F = open_cap(2)
    topology = DualTopology.from_triangles(F, len(V))
    rng = np.random.default_rng(3)
    P = rng.normal(size=(topology.n_simplex_vertices, 3))
    angle, metric, radius = simplex_attribute_values(P, topology.neighbours, topology.n_simplex_vertices + 2)
    exact = simplex_geometry(P, topology.neighbours)
    rows = topology.neighbours[:, 0] >= 0
    assert metric.dtype == np.float32 and metric.shape == (topology.n_simplex_vertices + 2, 3)
    np.testing.assert_allclose(metric[:-2][rows], exact.metric[rows].astype(np.float32), rtol=0, atol=2e-6)
    np.testing.assert_allclose(angle[:-2][rows], exact.angle[rows].astype(np.float32), rtol=0, atol=2e-6)
    assert not metric[:-2][~rows].any() and not metric[-2:].any()
    assert np.allclose(metric[:-2][rows].sum(axis=1), 1.0, atol=1e-5)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("corners", [3, 8, 10, 17])
def test_a_lone_face_is_solved_as_in_a_block_of_two(dtype, corners):
    """A solve block of one face (a mesh's only vertex of some valence) gives, bit for bit, what
    the same face gives beside another: numpy sums a one-wide array's axis pairwise from 8 terms
    on, so sums over the corners must not be numpy's own (a plausible bug: the stacked solve)."""
    from simplex_dual.core.tangent_planes import solve_faces

    rng = np.random.default_rng(corners)
    points = (rng.normal(size=(3, corners, 1)) + 3.0).astype(dtype)
    normals = rng.normal(size=(3, corners, 1))
    normals = (normals / np.linalg.norm(normals, axis=0)).astype(dtype)
    alpha = rng.random((corners, 1)).astype(dtype)
    alpha /= alpha.sum(axis=0)
    means = rng.normal(size=(3, 1)).astype(dtype)
    for neighbour_means in (None, means):
        twice = None if neighbour_means is None else np.repeat(neighbour_means, 2, axis=1)
        lone = solve_faces(points, normals, alpha, 1 / 6, (0.5, 2.0), neighbour_means)
        paired = solve_faces(np.repeat(points, 2, axis=2), np.repeat(normals, 2, axis=2), np.repeat(alpha, 2, axis=1),
                             1 / 6, (0.5, 2.0), twice)
        np.testing.assert_array_equal(lone[:, 0], paired[:, 0])


def test_offsets_that_disagree_with_the_corner_edges_are_refused_not_a_traceback():
    """Face offsets moved by a corner under a caller's corner edges: the twins pair corners of
    other vertices, and a ring walk went round a cycle past the ring's end (an IndexError, found in
    review). Every such shift is now a MeshError."""
    from simplex_dual.core import dual_attributes
    from simplex_dual.core.attributes import PolygonMesh

    V, F = icosphere(2)
    cv = F.ravel().astype(np.int64)
    offsets = np.arange(0, cv.size + 1, 3)
    edges, corner_edge = sorted_edges(cv, offsets, len(V))
    dual = dual_attributes.convert(PolygonMesh(V, cv, offsets, edges), dual_attributes.TO_SIMPLEX,
                                   corner_edge=corner_edge)
    mesh = dual.mesh
    for face in (123, 1, 40, 77, len(mesh.face_offsets) - 2):
        for shift in (-1, 1):
            moved = np.array(mesh.face_offsets, copy=True)
            moved[face] += shift
            with pytest.raises(MeshError):
                dual_attributes.convert(PolygonMesh(mesh.points, mesh.corner_verts, moved, mesh.edges),
                                        dual_attributes.TO_TRIANGLES, corner_edge=dual.corner_edge)
