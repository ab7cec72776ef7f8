# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The refined inverse (core/refine.py): exact Jacobian, monotone residual, exact recovery."""

import numpy as np
import pytest

from simplex_dual.core import (
    CENTER_OF_MASS,
    TANGENT_PLANES,
    DualTopology,
    SimplexPointsJacobian,
    cycle_errors,
    refine_simplex,
    refine_triangulation,
    round_trip,
    simplex_points,
    to_simplex,
    to_triangles,
    triangulation_points,
)
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components
from simplex_dual.core.refine import free_vertices, residual_rows

METHODS = (TANGENT_PLANES, CENTER_OF_MASS)


def bumpy(V, F, amount=0.01, seed=1):
    """A mesh with noise on it: no symmetry left to hide a wrong derivative."""
    return V + amount * np.random.default_rng(seed).standard_normal(V.shape), F


MESHES = {
    "sphere": bumpy(*icosphere(2)),
    "cap": bumpy(*open_cap(3)),          # open: boundary helpers, fixed boundary vertices
    "torus": bumpy(*torus_grid(12, 8)),
    "two": two_components(),
}


def topology_of(V, F):
    top = DualTopology.from_triangles(F, len(V))
    return V[top.source_vertex], top


def assert_never_increases(history):
    history = np.asarray(history)
    assert np.isfinite(history).all()
    assert (np.diff(history) <= 0).all(), history


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", ["sphere", "cap", "torus"])
def test_jacobian_matches_central_differences(name, method):
    V, top = topology_of(*MESHES[name])
    free = free_vertices(top)
    J = SimplexPointsJacobian(V, top, method, free=free)
    v = np.random.default_rng(2).standard_normal(V.shape) * free[:, None]
    h = 1e-6
    numeric = (simplex_points(V + h * v, top, method) - simplex_points(V - h * v, top, method)) / (2 * h)
    rows = residual_rows(top)
    np.testing.assert_allclose(J.apply(v)[rows], numeric[rows], atol=1e-7 * np.abs(numeric[rows]).max())


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", ["sphere", "cap", "two"])
def test_transpose_is_the_adjoint(name, method):
    V, top = topology_of(*MESHES[name])
    J = SimplexPointsJacobian(V, top, method, free=free_vertices(top))
    rng = np.random.default_rng(3)
    v = rng.standard_normal(V.shape)
    u = np.zeros((top.n_simplex_vertices, 3))
    u[residual_rows(top)] = rng.standard_normal((residual_rows(top).size, 3))
    lhs, rhs = np.sum(J.apply(v) * u), np.sum(v * J.transpose(u))
    assert abs(lhs - rhs) <= 1e-12 * abs(lhs)
    assert not J.transpose(u)[top.boundary_vertices].any()     # fixed vertices have no column


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", list(MESHES))
def test_recovers_the_triangulation_whose_dual_it_is(name, method):
    V, top = topology_of(*MESHES[name])
    P = simplex_points(V, top, method)
    one_pass = triangulation_points(P, top, method)
    refined, history = refine_triangulation(P, top, iterations=12, method=method)
    assert np.abs(one_pass - V).max() > 1e-4                   # the paper's pass is not exact here
    assert np.abs(refined - V).max() < 1e-9                    # Gauss-Newton is (quadratically)
    assert_never_increases(history)
    assert history[-1] < 1e-10 * history[0]


def test_sphere_round_trip_is_exact_after_a_few_iterations():
    V, F = icosphere(3)
    _, V, back = round_trip(V, F)
    _, _, refined = round_trip(V, F, refine=3)
    radial = lambda X: np.abs(np.linalg.norm(X, axis=1) - 1).max()  # noqa: E731
    assert radial(back) > 1e-4
    assert np.abs(refined - V).max() < 1e-10 and radial(refined) < 1e-10


def test_edited_simplex_mesh_gets_the_least_squares_triangulation():
    """No triangulation has this dual: the result is a stationary point of |F(V) - P|^2."""
    V, top = topology_of(*MESHES["sphere"])
    P = simplex_points(V, top) + 0.003 * np.random.default_rng(4).standard_normal((top.n_simplex_vertices, 3))
    rows = residual_rows(top)
    start = triangulation_points(P, top)
    refined, history = refine_triangulation(P, top, iterations=15, inner=40)
    assert_never_increases(history)
    assert history[-1] > 1e-4                                  # inconsistent: no zero residual

    def gradient(X):
        r = np.zeros_like(P)
        r[rows] = P[rows] - simplex_points(X, top)[rows]
        return SimplexPointsJacobian(X, top, free=free_vertices(top)).transpose(r)

    assert np.linalg.norm(gradient(refined)) < 1e-6 * np.linalg.norm(gradient(start))
    moved = refined + 1e-4 * np.random.default_rng(5).standard_normal(refined.shape)
    moved_residual = np.sqrt(np.mean(np.sum((P[rows] - simplex_points(moved, top)[rows]) ** 2, axis=1)))
    assert moved_residual > history[-1]                        # a minimum, not just a slow spot


def test_boundary_vertices_stay_exact_on_open_meshes():
    V, top = topology_of(*MESHES["cap"])
    P = simplex_points(V, top)
    P[top.triangle_vertex] += 0.002                            # an edit inside; corners untouched
    refined, history = refine_triangulation(P, top, iterations=4)
    assert top.boundary_vertices.size > 0
    np.testing.assert_array_equal(refined[top.boundary_vertices], P[top.corner_vertex])
    assert_never_increases(history)


def test_residual_never_increases_on_a_badly_edited_mesh_and_stays_finite():
    """Noise the size of an edge: steps are halved or refused, never accepted uphill."""
    V, top = topology_of(*MESHES["torus"])
    P = simplex_points(V, top) + 0.2 * np.random.default_rng(6).standard_normal((top.n_simplex_vertices, 3))
    refined, history = refine_triangulation(P, top, iterations=10)
    assert np.isfinite(refined).all()
    assert_never_increases(history)
    assert history[-1] < history[0]


def test_tolerance_stops_early():
    V, top = topology_of(*MESHES["sphere"])
    P = simplex_points(V, top)
    _, history = refine_triangulation(P, top, iterations=50, tolerance=1e-6)
    diagonal = np.linalg.norm(np.ptp(P[residual_rows(top)], axis=0))
    assert history[-1] <= 1e-6 * diagonal < history[-2]
    assert len(history) < 10


def test_zero_iterations_is_the_paper_pass():
    V, top = topology_of(*MESHES["cap"])
    P = simplex_points(V, top)
    refined, history = refine_triangulation(P, top, iterations=0)
    np.testing.assert_array_equal(refined, triangulation_points(P, top))
    assert len(history) == 1


def test_conversions_with_refine_zero_are_bit_identical():
    V, F = MESHES["cap"]
    sm = to_simplex(V, F)
    assert np.array_equal(to_simplex(V, F, refine=0).points, sm.points)
    tm = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face)
    same = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face, refine=0)
    assert np.array_equal(tm.vertices, same.vertices)
    _, _, back = round_trip(V, F)
    _, _, back0 = round_trip(V, F, refine=0)
    assert np.array_equal(back, back0)


@pytest.mark.parametrize("name", ["sphere", "cap", "torus"])
def test_to_triangles_with_refine_keeps_the_triangles_and_recovers_the_vertices(name):
    V, F = MESHES[name]
    sm = to_simplex(V, F)
    tm = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face, refine=8)
    np.testing.assert_array_equal(tm.triangles, F)
    assert np.abs(tm.vertices - V).max() < 1e-8


def test_to_simplex_with_refine_makes_the_paper_inverse_return_the_vertices():
    V, F = torus_grid(12, 8)
    plain = to_simplex(V, F)
    refined = to_simplex(V, F, refine=25)
    back = lambda sm: to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face).vertices  # noqa
    assert np.abs(back(plain) - V).max() > 1e-4
    assert np.abs(back(refined) - V).max() < 1e-8


CLEAN = {"sphere": icosphere(2), "cap": open_cap(3), "two": two_components()}


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", list(CLEAN))
def test_refine_simplex_residual_never_increases_and_falls(name, method):
    V, top = topology_of(*CLEAN[name])
    P, history = refine_simplex(V, top, iterations=15, method=method)
    assert_never_increases(history)
    assert history[-1] < 0.02 * history[0]
    residual = V - triangulation_points(P, top, method)
    assert np.isclose(np.sqrt(np.mean(np.sum(residual ** 2, axis=1))), history[-1])
    np.testing.assert_array_equal(P[top.corner_vertex], V[top.boundary_vertices])


def test_refine_simplex_recovers_an_exact_preimage():
    """V = G(F(U)) for a known U: the round trip's own output has an exact simplex mesh."""
    U, top = topology_of(*icosphere(2))
    V = triangulation_points(simplex_points(U, top), top)
    P, history = refine_simplex(V, top, iterations=30)
    assert_never_increases(history)
    assert history[-1] < 1e-9 * history[0]
    np.testing.assert_allclose(triangulation_points(P, top), V, atol=1e-10)


def test_refine_simplex_on_a_noisy_mesh_still_never_increases():
    """Known limit: where G is far from smooth (noise ~3 % of an edge) Anderson stalls, but safely."""
    V, top = topology_of(*MESHES["sphere"])
    P, history = refine_simplex(V, top, iterations=15)
    assert_never_increases(history)
    assert np.isfinite(P).all() and history[-1] < 0.2 * history[0]


def test_loose_vertices_either_way():
    V, F = MESHES["sphere"]
    V_loose = np.concatenate([V, [[5.0, 5.0, 5.0]]])           # a loose triangulation vertex
    sm = to_simplex(V_loose, F, refine=3)
    assert sm.dropped_vertices == 1 and np.isfinite(sm.points).all()
    points = np.concatenate([sm.points, [[9.0, 9.0, 9.0]]])    # a loose simplex vertex
    tm = to_triangles(points, sm.corner_verts, sm.face_offsets, refine=3)
    assert np.isfinite(tm.vertices).all() and tm.vertices.shape == V.shape


def test_refined_cycles_drift_less():
    V, F = MESHES["sphere"]
    plain = cycle_errors(V, F, 10)[-1]["triangulation_error"]
    refined = cycle_errors(V, F, 10, refine=2)[-1]["triangulation_error"]
    assert refined < 0.02 * plain
