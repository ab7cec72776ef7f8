# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""core/refine.py's pieces pinned exactly: the 3x3 helpers, CGLS, the line search, the stops."""

import warnings
from types import SimpleNamespace

import numpy as np
import pytest

from simplex_dual.core import TANGENT_PLANES, DualTopology, MeshError, refine, simplex_points, triangulation_points
from simplex_dual.core.generators import icosphere
from simplex_dual.core.refine import (
    MAX_HALVINGS,
    SimplexPointsJacobian,
    accept_step,
    cgls,
    diagonal,
    free_vertices,
    inverse3,
    matmul3,
    matvec3,
    outer,
    refine_simplex,
    refine_triangulation,
    residual_rows,
    rmatvec3,
    rms,
    scatter,
)
from simplex_dual.core.tangent_planes import DEFAULT_W


def bumpy(V, F, amount=0.01, seed=1):
    return V + amount * np.random.default_rng(seed).standard_normal(V.shape), F


def topology_of(V, F):
    top = DualTopology.from_triangles(F, len(V))
    return V[top.source_vertex], top


def stacked(matrices):
    """(3, 3, f) from f matrices (f, 3, 3)."""
    return np.ascontiguousarray(np.moveaxis(np.asarray(matrices, dtype=float), 0, -1))


def test_small_matrix_helpers_match_numpy():
    rng = np.random.default_rng(0)
    A = rng.standard_normal((4, 3, 3))
    S = A @ A.transpose(0, 2, 1) + np.eye(3)          # symmetric positive definite
    B = rng.standard_normal((4, 3, 3))
    x = rng.standard_normal((4, 3))
    np.testing.assert_allclose(np.moveaxis(inverse3(stacked(S)), -1, 0), np.linalg.inv(S), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(matvec3(stacked(A), x.T).T, np.einsum("fij,fj->fi", A, x), rtol=1e-14)
    np.testing.assert_allclose(rmatvec3(stacked(A), x.T).T, np.einsum("fji,fj->fi", A, x), rtol=1e-14)
    np.testing.assert_allclose(np.moveaxis(matmul3(stacked(A), stacked(B)), -1, 0), A @ B, rtol=1e-14)
    np.testing.assert_array_equal(np.moveaxis(outer(x.T, x[::-1].T), -1, 0), np.einsum("fi,fj->fij", x, x[::-1]))


# --- the line search, CGLS and the small helpers, on problems solved by hand -----------------

def halving_trials(accept_below, current=1.0):
    """accept_step over V = 0, d = 1: the residual is 0 where t <= accept_below, else 2 (or NaN at t = 1)."""
    tried = []

    def evaluate(X):
        t = float(X[0])
        tried.append(t)
        square = 0.0 if t <= accept_below else (np.nan if t == 1.0 else 2.0)
        return np.array([square]), square

    return accept_step(np.zeros(1), np.ones(1), evaluate, current), tried


def test_accept_step_halves_up_to_max_halvings_times():
    assert MAX_HALVINGS == 8
    step, tried = halving_trials(2.0 ** -8)
    assert tried == [2.0 ** -k for k in range(9)] and step[0].tolist() == [2.0 ** -8] and step[2] == 0.0
    step, tried = halving_trials(2.0 ** -9)
    assert step is None and tried == [2.0 ** -k for k in range(9)]
    step, tried = halving_trials(0.25)
    assert step[0].tolist() == [0.25] and tried == [1.0, 0.5, 0.25]


def test_accept_step_wants_strictly_lower_and_finite():
    def evaluate(X):
        square = 1.0 if X[0] > 0.75 else 0.5                  # t = 1 ties the current value: refused
        return np.array([square]), square

    assert accept_step(np.zeros(1), np.ones(1), evaluate, 1.0)[0].tolist() == [0.5]
    seen = []
    assert accept_step(np.zeros(1), np.array([np.inf]), lambda X: seen.append(X) or (X, 0.0), 1.0) is None
    assert seen == []                                         # non-finite candidates are never evaluated


def test_cgls_solves_small_problems_exactly():
    J = np.array([[2.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    r = np.array([4.0, 3.0, 5.0])                             # least squares: d = (2, 3), residual 5 left
    d = cgls(lambda x: J @ x, lambda u: J.T @ u, r, 10)
    np.testing.assert_allclose(d, [2.0, 3.0], rtol=1e-14)
    s = J.T @ r                                               # one iteration: the steepest-descent step
    np.testing.assert_allclose(cgls(lambda x: J @ x, lambda u: J.T @ u, r, 1), (s @ s) / np.sum((J @ s) ** 2) * s,
                               rtol=1e-14)
    one = cgls(lambda x: 2.0 * x, lambda u: 2.0 * u, np.array([4.0]), 5)   # converges exactly in one step
    assert one.tolist() == [2.0]
    assert cgls(lambda x: J @ x, lambda u: J.T @ u, np.array([0.0, 0.0, 5.0]), 5).tolist() == [0.0, 0.0]
    stopped = cgls(lambda x: x * np.nan, lambda u: u, np.array([1.0, 2.0]), 5)   # a non-finite product
    assert stopped.tolist() == [0.0, 0.0]


def test_rms_diagonal_scatter():
    assert rms(np.array([[3.0, 4.0, 0.0], [0.0, 0.0, 0.0]])) == np.sqrt(12.5) and rms(np.zeros((0, 3))) == 0.0
    assert diagonal(np.array([[0.0, 5.0, 0.0], [1.0, 3.0, 3.0], [-1.0, 3.0, 1.0]])) == np.sqrt(4 + 4 + 9)
    assert diagonal(np.zeros((0, 3))) == 0.0
    np.testing.assert_array_equal(scatter(np.array([[1.0, 2.0, 4.0]]), np.array([0, 2, 0]), 4), [[5.0, 0.0, 2.0, 0.0]])


# --- refine_simplex's steps on a one-point model: G(F(U)) = g(U) ------------------------------

def model_run(monkeypatch, g, V, iterations, **options):
    """refine_simplex with F = identity and G = g on one point (all three coordinates V):
    (the U of every evaluation, history)."""
    tried = []

    def forward(U, topology, method, w):
        tried.append(float(U[0, 0]))
        return U.copy()

    monkeypatch.setattr(refine, "simplex_points", forward)
    monkeypatch.setattr(refine, "triangulation_points", lambda P, topology, method, w, sharpen: g(P))
    _, history = refine_simplex(np.full((1, 3), V), SimpleNamespace(n_vertices=1), iterations=iterations, **options)
    return tried, history


def test_refine_simplex_halves_the_plain_step_from_one_half(monkeypatch):
    """R(U) = cU from U = V = 1: a step t leaves the residual (1 - c)(1 - tc); it helps only below t = 2/c."""
    tried, history = model_run(monkeypatch, lambda P: 600.0 * P, 1.0, 1)
    r0 = 1.0 - 600.0
    assert tried == [1.0, 1.0 + r0] + [1.0 + 2.0 ** -k * r0 for k in range(1, 10)]   # 1, then 1/2 ... 1/512
    np.testing.assert_allclose(history, np.sqrt(3) * np.abs([r0, r0 * (1 - 600 / 512)]), rtol=1e-12)
    given, given_history = model_run(monkeypatch, lambda P: 600.0 * P, 1.0, 1, P0=np.ones((1, 3)))
    assert given == tried[1:] and given_history == history    # P0 = F(V): the same run, one evaluation less
    tried, history = model_run(monkeypatch, lambda P: 1500.0 * P, 1.0, 1)            # 1/1024 would be needed
    assert len(tried) == 11 and len(history) == 1


@pytest.mark.parametrize("c, accepted_t", [(2.0, 0.5), (4.0, 0.25)])
def test_refine_simplex_refuses_a_step_that_only_ties(monkeypatch, c, accepted_t):
    tried, history = model_run(monkeypatch, lambda P: c * P, 1.0, 1)
    assert tried[-1] == 1.0 + accepted_t * (1.0 - c) and history[-1] == 0.0


def test_refine_simplex_after_a_failed_accelerated_step_takes_the_full_plain_step(monkeypatch):
    g = lambda P: 3.0 * np.tanh(P)  # noqa: E731
    V = 2.5
    tried, history = model_run(monkeypatch, g, V, 2)
    U0, r0 = V, V - g(V)
    U1 = U0 + r0                                              # step 1: the plain step, accepted
    r1 = V - g(U1)
    gamma = r1 / (r1 - r0)                                    # Anderson type II on one (repeated) unknown
    accelerated = U1 + r1 - ((U1 - U0) + (r1 - r0)) * gamma
    assert abs(V - g(accelerated)) > abs(r1)                  # ... which this model refuses
    np.testing.assert_allclose(tried, [U0, U1, accelerated, U1 + r1], rtol=1e-12)
    assert len(history) == 3


def test_refine_simplex_with_p0_is_the_same_run():
    V, top = topology_of(*bumpy(*icosphere(1)))
    for options in ({}, {"w": 0.3, "sharpen": 0.4}):
        P0 = simplex_points(V, top, w=options.get("w", DEFAULT_W))
        plain, history = refine_simplex(V, top, iterations=3, **options)
        given, given_history = refine_simplex(V, top, P0=P0, iterations=3, **options)
        np.testing.assert_array_equal(given, plain)
        assert given_history == history
    kept, _ = refine_simplex(V, top, P0=simplex_points(V, top).astype(np.float32), iterations=0)
    assert kept.dtype == np.float64


def test_refine_simplex_uses_its_options_and_emits_no_warning():
    V, top = topology_of(*bumpy(*icosphere(1)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        P, history = refine_simplex(V, top, iterations=4, w=0.3, sharpen=0.4)
    residual = V - triangulation_points(P, top, TANGENT_PLANES, 0.3, 0.4)
    assert np.sqrt(np.mean(np.sum(residual ** 2, axis=1))) == pytest.approx(history[-1], rel=1e-12)
    assert history[-1] < 0.2 * history[0]


def test_tolerances_stop_at_the_first_residual_at_or_below_them():
    V, top = topology_of(*bumpy(*icosphere(1)))
    V = 10.0 * V                                              # a diagonal far from 1: tolerance is relative
    P = simplex_points(V, top)
    rows = residual_rows(top)
    for run, scale in ((lambda tol: refine_triangulation(P, top, iterations=6, tolerance=tol)[1], diagonal(P[rows])),
                       (lambda tol: refine_simplex(V, top, iterations=6, tolerance=tol)[1], diagonal(V))):
        free = run(None)
        tolerance = free[1] / scale
        while tolerance * scale > free[1]:                    # the goal exactly the first step's residual
            tolerance = np.nextafter(tolerance, 0)
        while tolerance * scale < free[1]:
            tolerance = np.nextafter(tolerance, 1)
        assert tolerance * scale == free[1]
        assert run(tolerance) == free[:2]


# --- options reach every pass; refusals name what is wrong ----------------------------------

def test_refine_triangulation_uses_its_options():
    V, top = topology_of(*bumpy(*icosphere(1)))
    P = simplex_points(V, top, w=0.3)
    start, history = refine_triangulation(P, top, iterations=0, sharpen=0.4, w=0.3)
    np.testing.assert_array_equal(start, triangulation_points(P, top, TANGENT_PLANES, 0.3, 0.4))
    refined, history = refine_triangulation(P, top, iterations=12, w=0.3, sharpen=0.4)
    assert np.abs(refined - V).max() < 1e-9 and history[-1] < 1e-10 * history[0]
    J = SimplexPointsJacobian(V, top, w=0.3)
    v = np.random.default_rng(2).standard_normal(V.shape)
    h = 1e-6
    numeric = (simplex_points(V + h * v, top, w=0.3) - simplex_points(V - h * v, top, w=0.3)) / (2 * h)
    np.testing.assert_allclose(J.apply(v), numeric, atol=1e-7 * np.abs(numeric).max())
    everything = SimplexPointsJacobian(V, top, w=0.3, free=np.ones(len(V), dtype=bool))
    np.testing.assert_array_equal(J.apply(v), everything.apply(v))        # free defaults to every vertex
    assert free_vertices(top).dtype == bool and free_vertices(top).all()


def test_refusals_name_the_points():
    V, top = topology_of(*icosphere(1))
    P = simplex_points(V, top)
    for call, message in ((lambda: refine_triangulation(P[:-1], top), f"expected ({len(P)}, 3) simplex coordinates"),
                          (lambda: refine_triangulation(P, top, V0=V[:, :2]), f"expected ({len(V)}, 3) vertices"),
                          (lambda: refine_simplex(V[:-1], top), f"expected ({len(V)}, 3) vertices")):
        with pytest.raises(MeshError) as info:
            call()
        assert info.value.kind == "bad_points" and str(info.value).startswith(message)


def flat_grid(n=5):
    """(V, F): an n x n grid of points in the plane z = 0, two triangles per cell."""
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    V = np.stack([i.ravel(), j.ravel(), np.zeros(n * n)], axis=1).astype(float)
    k = (i[:-1, :-1] * n + j[:-1, :-1]).ravel()
    F = np.concatenate([np.stack([k, k + n, k + n + 1], axis=1), np.stack([k, k + n + 1, k + 1], axis=1)])
    return V, F


def test_jacobian_matches_central_differences_where_vertex_normals_are_short():
    """A sheared grid has two corners of 27 degrees: their angle-weighted normal sums (eq. 21)
    are shorter than 1 before normalisation."""
    V, F = flat_grid()
    V[:, 0] += 2 * V[:, 1]
    V, top = topology_of(*bumpy(V, F, 0.05))
    free = free_vertices(top)
    J = SimplexPointsJacobian(V, top, free=free)
    v = np.random.default_rng(4).standard_normal(V.shape) * free[:, None]
    h = 1e-6
    numeric = (simplex_points(V + h * v, top) - simplex_points(V - h * v, top)) / (2 * h)
    rows = residual_rows(top)
    np.testing.assert_allclose(J.apply(v)[rows], numeric[rows], atol=1e-7 * np.abs(numeric[rows]).max())


def test_jacobian_is_finite_where_faces_are_flat_or_triangles_degenerate():
    """Flat faces make eq. 19 0/0 and a zero-area triangle has no normal: the Jacobian stays finite, silently."""
    V, top = topology_of(*flat_grid())
    squashed, _ = bumpy(V, None, 0.05)
    inner = np.flatnonzero(free_vertices(top))
    a, b, c = top.triangles[np.flatnonzero(np.isin(top.triangles, inner).all(axis=1))[0]]
    squashed[c] = squashed[a]                                 # triangle (a, b, c): no area, an edge of length 0
    v = np.random.default_rng(3).standard_normal(V.shape)
    for X in (V, squashed):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            J = SimplexPointsJacobian(X, top, free=free_vertices(top))
            assert np.isfinite(J.apply(v)).all() and np.isfinite(J.transpose(J.apply(v))).all()
