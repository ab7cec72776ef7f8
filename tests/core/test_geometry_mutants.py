# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Exact tests aimed at mutation survivors of core/dual_geometry.py and core/topology.py:
refusals' kinds and sentences, dtypes kept or widened, degenerate neighbour triangles, and the
triangles-only shortcut of corner_step on polygons whose counts could fool it."""

import numpy as np
import pytest

from simplex_dual.core import DualTopology
from simplex_dual.core.dual_geometry import (
    check_method,
    check_points,
    face_groups,
    neighbour_means,
    simplex_normals_and_radii,
    triangle_sums,
)
from simplex_dual.core.errors import MeshError
from simplex_dual.core.generators import icosphere, open_cap
from simplex_dual.core.geometry import local_frame
from simplex_dual.core.topology import corner_step, half_edges, sorted_edges, twins_from_corner_edges, vertex_rings


def test_unknown_method_is_refused_with_the_choices():
    with pytest.raises(MeshError) as info:
        check_method("nearest", 0.5)
    assert info.value.kind == "bad_method"
    assert str(info.value).startswith(
        "unknown method 'nearest'; expected one of tangent_planes, center_of_mass")


@pytest.mark.parametrize("w", [np.inf, -1.0, np.nan])
def test_bad_w_is_refused_even_when_it_is_positive_infinity(w):
    # inf >= 0 holds: only the finiteness test refuses it
    with pytest.raises(MeshError) as info:
        check_method("tangent_planes", w)
    assert info.value.kind == "bad_w"
    assert str(info.value).startswith(f"w must be a finite number >= 0, got {w!r}")


def test_check_points_widens_float32_unless_asked_and_never_copies_float64():
    P32 = np.zeros((4, 3), np.float32)
    assert check_points(P32, 4, "vertex").dtype == np.float64
    assert check_points(P32, 4, "vertex", keep_float32=True) is P32
    P64 = np.arange(12.0).reshape(4, 3)
    assert check_points(P64, 4, "vertex") is P64


@pytest.mark.parametrize("mesh", [icosphere(1), open_cap(2)], ids=["closed", "open"])
def test_normals_and_radii_keep_float32(mesh):
    V, F = mesh
    topology = DualTopology.from_triangles(F)
    # any points will do: only the dtypes are asked for
    rng = np.random.default_rng(0)
    Pt = rng.standard_normal((3, topology.n_simplex_vertices)).astype(np.float32)
    normals, radii = simplex_normals_and_radii(Pt, topology)
    assert normals.dtype == np.float32 and radii.dtype == np.float32
    assert radii.shape == (topology.n_simplex_vertices,)


def test_open_normals_and_radii_row_by_row_and_zero_at_corners():
    V, F = open_cap(2)
    topology = DualTopology.from_triangles(F)
    Pt = np.random.default_rng(2).standard_normal((3, topology.n_simplex_vertices))
    normals, radii = simplex_normals_and_radii(Pt, topology)
    corners = np.asarray(topology.corner_vertex)
    assert corners.size and np.array_equal(normals[:, corners], np.zeros((3, corners.size)))
    assert np.array_equal(radii[corners], np.zeros(corners.size))
    rows = np.setdiff1d(np.arange(topology.n_simplex_vertices), corners)
    a, b, c = (Pt[:, np.asarray(topology.neighbours)[rows, k]] for k in range(3))
    face_cross = np.cross(b - a, c - a, axis=0)
    double_area = np.linalg.norm(face_cross, axis=0)
    ab, bc, ca = (np.linalg.norm(d, axis=0) for d in (b - a, c - b, a - c))
    expected_radii = np.minimum(ab * bc * ca / (2 * double_area), np.maximum(np.maximum(ab, bc), ca))
    assert np.allclose(normals[:, rows], face_cross / double_area, rtol=1e-12, atol=0)
    assert np.allclose(radii[rows], expected_radii, rtol=1e-12, atol=0)


def test_triangle_sums_and_neighbour_means_keep_float32():
    V, F = open_cap(2)
    topology = DualTopology.from_triangles(F)
    values = np.ascontiguousarray(V.T, dtype=np.float32)
    sums = triangle_sums(values, topology)
    assert sums.dtype == np.float32 and sums.shape == (3, topology.n_simplex_vertices)
    interior = np.asarray(topology.interior_vertices)
    for faces, corners in face_groups(topology, interior):
        assert neighbour_means(values, sums, faces, corners).dtype == np.float32


@pytest.mark.filterwarnings("error")
def test_degenerate_neighbour_triangles_give_zero_normal_and_capped_radius():
    V, F = icosphere(1)
    topology = DualTopology.from_triangles(F)
    neighbours = np.asarray(topology.neighbours)
    rng = np.random.default_rng(1)
    Pt = rng.standard_normal((3, topology.n_simplex_vertices))
    a, b, c = neighbours[0]
    Pt[:, a], Pt[:, b], Pt[:, c] = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0)   # collinear
    used = set(neighbours[0]) | {0}
    row = next(r for r in range(1, len(neighbours))
               if not used & set(neighbours[r]) and r not in used)
    Pt[:, neighbours[row]] = np.array([[5.0], [5.0], [5.0]])     # three coincident points
    normals, radii = simplex_normals_and_radii(Pt, topology)
    assert np.array_equal(normals[:, 0], [0.0, 0.0, 0.0]) and radii[0] == 2.0   # capped: longest edge
    assert np.array_equal(normals[:, row], [0.0, 0.0, 0.0]) and radii[row] == 0.0
    assert np.isfinite(normals).all() and np.isfinite(radii).all()


@pytest.mark.parametrize("dtype", [np.int32, np.int64])
def test_corner_step_is_not_fooled_by_a_hexagon_and_a_triangle(dtype):
    # 2 faces, 9 corners, and the first face holds 6 = 3 x 2 corners: only the last offset
    # (9 corners) tells that these are not all triangles
    offsets = np.array([0, 6, 9], dtype)
    corners = np.arange(9)
    assert np.array_equal(corner_step(corners, offsets), [1, 2, 3, 4, 5, 0, 7, 8, 6])
    assert np.array_equal(corner_step(corners, offsets, step=-1), [5, 0, 1, 2, 3, 4, 8, 6, 7])


def reference_edges(F, n):
    """(edges, edge_of_corner) of triangles F (m, 3) by np.unique, for comparison."""
    src, dst = F.ravel(), np.roll(F, -1, axis=1).ravel()
    pairs = np.stack([np.minimum(src, dst), np.maximum(src, dst)], axis=1).astype(np.int64)
    edges, edge_of_corner = np.unique(pairs, axis=0, return_inverse=True)
    return edges, edge_of_corner.ravel()


@pytest.mark.parametrize("dtype", [np.int32, np.int64])
def test_sorted_edges_of_int32_indices_pack_int64_keys(dtype):
    # 2,562 vertices and 15,360 corners: (lo * n + hi) << 14 needs 37 bits, past int32
    V, F = icosphere(4)
    F = F.astype(dtype)
    offsets = np.arange(0, F.size + 1, 3, dtype=dtype)
    edges, edge_of_corner = sorted_edges(F.ravel(), offsets, len(V))
    expected_edges, expected_of_corner = reference_edges(F, len(V))
    assert edges.dtype == np.int64 and edge_of_corner.dtype == np.int64
    assert np.array_equal(edges, expected_edges)   # every edge once, in a closed mesh shared by 2 corners
    assert np.array_equal(edge_of_corner, expected_of_corner)


@pytest.mark.parametrize("n", [2**30 + 1, 2**31 - 1, 2**31 + 5])
def test_sorted_edges_with_keys_too_wide_to_pack(n):
    # n^2 needs 61, 62 and 63 bits and 3 bits number the 6 corners: 64 bits and more, so the keys
    # are argsorted, not packed (a packed key would overflow int64 and sort wrong); lo * n + hi
    # itself stays below 2**63 up to n = 3.03e9
    F = np.array([[n - 3, n - 2, n - 1], [0, 1, 2]], np.int64)
    edges, edge_of_corner = sorted_edges(F.ravel(), np.array([0, 3, 6]), n)
    expected_edges, expected_of_corner = reference_edges(F, n)
    assert np.array_equal(edges, expected_edges)
    assert np.array_equal(edge_of_corner, expected_of_corner)


def test_twins_of_no_corners_is_empty():
    none = np.zeros(0, np.int64)
    twin = twins_from_corner_edges(none, none, none)
    assert twin.dtype == np.int64 and twin.shape == (0,)


def test_two_fans_at_one_vertex_are_refused():
    corner_verts, offsets = np.array([0, 1, 2, 0, 3, 4]), np.array([0, 3, 6])
    he = half_edges(corner_verts, offsets, 5)
    with pytest.raises(MeshError) as info:
        vertex_rings(corner_verts, he, 5)
    assert info.value.kind == "non_manifold_vertices" and info.value.domain == "VERT"
    assert str(info.value) == "vertices where separate fans of faces meet (1: 0)"
    assert np.array_equal(info.value.indices, [0])


def test_an_edge_of_three_faces_is_named_by_its_integer_vertices():
    corner_verts, offsets = np.array([0, 1, 2, 1, 0, 3, 0, 1, 4]), np.array([0, 3, 6, 9])
    with pytest.raises(MeshError) as info:
        half_edges(corner_verts, offsets, 5)
    assert info.value.kind == "non_manifold_edges" and info.value.domain == "EDGE"
    assert str(info.value) == "edges shared by more than two faces (1: (0, 1))"
    assert info.value.indices.dtype.kind == "i" and np.array_equal(info.value.indices, [[0, 1]])


@pytest.mark.filterwarnings("error")
def test_local_frame_of_one_point_keeps_scale_one_and_a_float32_origin():
    points = np.array([[3.0, -2.0, 0.5]], np.float32)
    origin, scale, local = local_frame(points)
    assert scale == 1.0 and origin.dtype == np.float32
    assert np.array_equal(origin, points[0]) and np.array_equal(local, np.zeros((3, 1), np.float32))


@pytest.mark.parametrize(("extent", "scale"), [(1e-37, 2.0**120), (1e37, 2.0**-120)])
def test_local_frame_scale_is_clamped_to_two_to_the_120(extent, scale):
    # beyond 2**-120 (7.5e-37) or 2**120 (1.3e36) across the scale stops at 2**+-120
    points = np.array([[0.0, 0.0, 0.0], [extent, 0.0, 0.0]], np.float32)
    assert local_frame(points)[1] == scale
