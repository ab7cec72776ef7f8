# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The float32 path (Blender's positions, the operators): within 1e-6 of the diagonal of float64.

The core computes in the precision of the positions it is given (core/geometry.py
``working_dtype``). Each comparison starts from the same float32 positions, widened exactly
for the float64 reference, so only the arithmetic differs. Meshes: icosphere, torus, open
cap, noisy icospheres (thin and folded faces), and a torus far from the world origin.
"""

import numpy as np
import pytest

from simplex_dual.core import DualTopology, to_simplex, to_triangles
from simplex_dual.core.dual_geometry import (
    face_centroids,
    face_groups,
    neighbour_means,
    simplex_normals_and_radii,
    triangle_sums,
)
from simplex_dual.core.generators import icosphere, open_cap, torus_grid
from simplex_dual.core.geometry import gather, global_frame, local_frame, vertex_normals
from simplex_dual.core.simplex_geometry import simplex_attribute_values
from simplex_dual.core.tangent_planes import (
    KAPPA_MAX,
    KAPPA_MIN,
    normalized_weights,
    solve_faces,
    tangent_plane_points,
)

TOLERANCE = 1e-6   # of the bounding-box diagonal (issue 13)
METHODS = ("tangent_planes", "center_of_mass")


def noisy_icosphere(level, noise, seed):
    V, F = icosphere(level)
    return V + noise * np.random.default_rng(seed).standard_normal(V.shape), F


MESHES = {
    "icosphere": icosphere(4),
    "torus": torus_grid(40, 17),
    "open_cap": open_cap(4),
    # seed 1 at 0.02 has the face whose float32 kappa (eq. 19) erred by 6e-3 with the plain
    # centroid (the point by 1.07e-6 of the diagonal): see solve_faces
    "noisy": noisy_icosphere(5, 0.02, 1),
    "very_noisy": noisy_icosphere(4, 0.04, 1),
}


def diagonal(points):
    points = np.asarray(points, dtype=np.float64)
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def float32_and_float64(V):
    V32 = np.asarray(V, dtype=np.float32)
    return V32, V32.astype(np.float64)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", MESHES)
def test_float32_conversions_agree_with_float64_within_1e6_of_the_diagonal(name, method):
    V32, V64 = float32_and_float64(MESHES[name][0])
    F = MESHES[name][1]
    exact, fast = to_simplex(V64, F, method), to_simplex(V32, F, method)
    assert (exact.points.dtype, fast.points.dtype) == (np.float64, np.float32)
    assert np.array_equal(fast.corner_verts, exact.corner_verts) and np.array_equal(fast.lead_face, exact.lead_face)
    scale = diagonal(V64)
    assert np.abs(fast.points - exact.points).max() <= TOLERANCE * scale
    P32, P64 = float32_and_float64(exact.points)              # the simplex mesh as Blender stores it
    back = to_triangles(P64, exact.corner_verts, exact.face_offsets, exact.lead_face, method)
    fast_back = to_triangles(P32, exact.corner_verts, exact.face_offsets, exact.lead_face, method)
    assert fast_back.vertices.dtype == np.float32
    assert np.array_equal(fast_back.triangles, back.triangles)
    assert np.abs(fast_back.vertices - back.vertices).max() <= TOLERANCE * scale


def test_a_mesh_far_from_the_origin_errs_by_its_own_size_not_by_its_coordinates():
    """Computed around the mesh's center (local_frame): the deviation is the float32 rounding
    of the stored coordinates (what Blender does to the float64 result too) plus 1e-6 of the
    diagonal, though the coordinates are 100 diagonals large."""
    V, F = torus_grid(40, 17)
    V32, V64 = float32_and_float64(V + np.array([300.0, -120.0, 55.0]))
    scale = diagonal(V64)
    exact, fast = to_simplex(V64, F), to_simplex(V32, F)
    stored = exact.points.astype(np.float32)                  # the float64 result as Blender keeps it
    ulp = np.spacing(np.abs(stored)).astype(np.float64)
    assert (np.abs(fast.points.astype(np.float64) - stored) <= TOLERANCE * scale + ulp).all()
    P32, P64 = float32_and_float64(exact.points)
    back = to_triangles(P64, exact.corner_verts, exact.face_offsets, exact.lead_face).vertices.astype(np.float32)
    fast_back = to_triangles(P32, exact.corner_verts, exact.face_offsets, exact.lead_face).vertices
    ulp = np.spacing(np.abs(back)).astype(np.float64)
    assert (np.abs(fast_back.astype(np.float64) - back) <= TOLERANCE * scale + ulp).all()


def test_the_ill_conditioned_face_is_solved_from_corner_offsets():
    """The noisy face where eq. 19's kappa cancels (its sagittas sum to 1/70 of their sizes):
    solve_faces in float32 from the corners' offsets to the first corner (exact float32
    differences) agrees with float64 within 1e-7 of the diagonal; from the plain centroid
    its kappa erred by 6e-3 and its point by 1.07e-6 of the diagonal."""
    V, F = MESHES["noisy"]
    sm = to_simplex(V.astype(np.float32).astype(np.float64), F)
    P32 = sm.points.astype(np.float32)                         # the simplex mesh as Blender stores it
    topology = DualTopology.from_simplex(sm.corner_verts, sm.face_offsets, P32.shape[0], sm.lead_face)
    origin, scale, local32 = local_frame(P32)
    local64 = (P32.astype(np.float64) - origin).T * scale     # the same points, exactly
    normals, radii = simplex_normals_and_radii(local32, topology)
    face = 4621                                               # the worst vertex of the comparison above
    corners = topology.face_corner_verts[topology.face_offsets[face]:topology.face_offsets[face + 1]][:, None]
    alpha = normalized_weights(np.take(radii ** 2, corners))
    fast = solve_faces(np.take(local32, corners, axis=1), np.take(normals, corners, axis=1), alpha, 1 / 6,
                       (KAPPA_MIN, KAPPA_MAX))
    exact = solve_faces(np.take(local64, corners, axis=1), np.take(normals, corners, axis=1).astype(np.float64),
                        alpha.astype(np.float64), 1 / 6, (KAPPA_MIN, KAPPA_MAX))
    assert fast.dtype == np.float32
    assert np.abs(fast - exact).max() <= 1e-7 * diagonal(P32) * scale


def test_boundaries_stay_exact_copies_in_float32():
    V, F = open_cap(4)
    V32 = V.astype(np.float32)
    sm = to_simplex(V32, F)
    topology = sm.topology
    assert topology.corner_vertex.size
    assert np.array_equal(sm.points[topology.corner_vertex], V32[topology.boundary_vertices])
    tm = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face)
    assert np.array_equal(tm.vertices[tm.topology.boundary_vertices], V32[topology.boundary_vertices])


def test_refinement_computes_in_float64_from_float32_vertices():
    """core.refine's exact Jacobian is float64: asked to refine, float32 input is widened first."""
    V32, V64 = float32_and_float64(icosphere(3)[0])
    F = icosphere(3)[1]
    refined = to_simplex(V32, F, refine=1)
    assert refined.points.dtype == np.float64
    assert np.array_equal(refined.points, to_simplex(V64, F, refine=1).points)
    P32, P64 = float32_and_float64(refined.points)
    back = to_triangles(P32, refined.corner_verts, refined.face_offsets, refined.lead_face, refine=1)
    assert back.vertices.dtype == np.float64
    assert np.array_equal(back.vertices, to_triangles(P64, refined.corner_verts, refined.face_offsets,
                                                      refined.lead_face, refine=1).vertices)


def test_float32_points_are_not_modified_and_float64_stays_float64():
    V32, V64 = float32_and_float64(torus_grid(20, 9)[0])
    F = torus_grid(20, 9)[1]
    before = V32.copy()
    sm = to_simplex(V32, F)
    assert np.array_equal(V32, before)
    P = sm.points                                             # a transposed view: local_frame must copy it
    kept = P.copy()
    to_triangles(P, sm.corner_verts, sm.face_offsets, sm.lead_face)
    assert np.array_equal(P, kept)
    assert to_simplex(V64, F).points.dtype == np.float64
    assert to_simplex(V64.tolist(), F).points.dtype == np.float64


def test_float32_normals_and_areas_agree_with_float64():
    V32, V64 = float32_and_float64(MESHES["very_noisy"][0])
    F = MESHES["very_noisy"][1]
    normals, area = vertex_normals(np.ascontiguousarray(V64.T), F, V64.shape[0])
    normals32, area32 = vertex_normals(np.ascontiguousarray(V32.T), F, V32.shape[0])
    assert (normals32.dtype, area32.dtype) == (np.float32, np.float32)
    assert np.abs(normals32 - normals).max() < 1e-5
    np.testing.assert_allclose(area32, area, rtol=1e-5)


def test_local_frame_is_centered_scaled_by_a_power_of_two_and_undone_exactly():
    points = np.array([[100.0, -3.0, 7.0], [101.0, -1.0, 9.0], [100.5, -2.0, 8.0]], dtype=np.float32)
    origin, scale, local = local_frame(points)
    np.testing.assert_array_equal(origin, np.array([100.5, -2.0, 8.0], dtype=np.float32))
    assert scale == 0.5                                       # the largest extent, 2, to [1, 2)
    assert local.shape == (3, 3) and local.flags.c_contiguous and local.dtype == np.float32
    assert 1.0 <= np.ptp(local, axis=1).max() < 2.0
    np.testing.assert_array_equal(global_frame(local.copy(), origin, scale).T, points)


@pytest.mark.parametrize("size", [1e-12, 1e12])
def test_tiny_and_huge_meshes_keep_their_float32_precision(size):
    """Without the power-of-two scaling squared areas underflowed (a mesh 1e-12 across erred by
    4e-3 of its diagonal) or overflowed (1e12 across: NaN)."""
    V, F = torus_grid(30, 11)
    V32, V64 = float32_and_float64(V * size)
    scale = diagonal(V64)
    exact, fast = to_simplex(V64, F), to_simplex(V32, F)
    assert np.isfinite(fast.points).all()
    assert np.abs(fast.points - exact.points).max() <= TOLERANCE * scale
    P32, P64 = float32_and_float64(exact.points)
    back = to_triangles(P64, exact.corner_verts, exact.face_offsets, exact.lead_face).vertices
    fast_back = to_triangles(P32, exact.corner_verts, exact.face_offsets, exact.lead_face).vertices
    assert np.abs(fast_back - back).max() <= TOLERANCE * scale


@pytest.mark.parametrize("name", ["icosphere", "noisy", "open_cap"])
def test_simplex_attributes_of_float32_points_are_the_float64_values_of_the_same_points(name):
    """Gathered in float32, computed in float64 block by block: bit-identical (float32 Gram matrices
    cancel at thin neighbour triangles, the angle by up to 1.6e-2 rad on the noisy icosphere)."""
    V, F = MESHES[name]
    sm = to_simplex(V.astype(np.float32), F)
    P32, P64 = float32_and_float64(sm.points)
    for fast, exact in zip(simplex_attribute_values(P32, sm.topology.neighbours),
                           simplex_attribute_values(P64, sm.topology.neighbours)):
        assert np.array_equal(fast, exact)


@pytest.mark.parametrize("mesh", [icosphere(3), open_cap(3)], ids=["closed", "open"])
def test_degenerate_triangles_stay_finite_and_close_in_float32(mesh):
    """Zero-area (two vertices on one point) and flat (collinear) triangles: no NaN, no division by
    zero, no overflow (underflow of tiny products to 0 is harmless and numpy's default)."""
    V, F = mesh[0].copy(), mesh[1]
    V[F[5, 1]] = V[F[5, 0]]
    V[F[9, 2]] = 0.5 * (V[F[9, 0]] + V[F[9, 1]])
    V32, V64 = float32_and_float64(V)
    scale = diagonal(V64)
    with np.errstate(divide="raise", over="raise", invalid="raise"):
        for method in METHODS:
            exact, fast = to_simplex(V64, F, method), to_simplex(V32, F, method)
            assert np.abs(fast.points - exact.points).max() <= TOLERANCE * scale
            P32, P64 = float32_and_float64(exact.points)
            back = to_triangles(P64, exact.corner_verts, exact.face_offsets, exact.lead_face, method).vertices
            fast_back = to_triangles(P32, exact.corner_verts, exact.face_offsets, exact.lead_face, method).vertices
            assert np.abs(fast_back - back).max() <= TOLERANCE * scale


def test_corner_positions_kept_for_the_solve_give_the_gathered_results():
    """triangulation_points keeps the float32 corner positions it gathered for the centroids and
    hands them to the solve: the same centroids as face_centroids, the same points as gathering."""
    V, F = MESHES["noisy"]
    sm = to_simplex(V, F)
    topology = DualTopology.from_simplex(sm.corner_verts, sm.face_offsets, len(sm.points), sm.lead_face)
    Pt = local_frame(sm.points.astype(np.float32))[2]
    groups = face_groups(topology, np.arange(topology.n_vertices))
    centroid = face_centroids(Pt, topology, groups)
    normals, radii = simplex_normals_and_radii(Pt, topology)
    sums = triangle_sums(centroid, topology)
    for faces, corners in groups:
        kept = gather(Pt, corners)
        np.testing.assert_array_equal(kept.mean(axis=1), centroid[:, faces])
        means = neighbour_means(centroid, sums, faces, corners)
        gathered = tangent_plane_points(Pt, normals, radii ** 2, corners, neighbour_means=means)
        given = tangent_plane_points(Pt, normals, radii ** 2, corners, neighbour_means=means, corner_positions=kept)
        assert given.dtype == np.float32
        np.testing.assert_array_equal(given, gathered)
