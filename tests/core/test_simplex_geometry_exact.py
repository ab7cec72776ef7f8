# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""Simplex geometry (eqs. 2-5) against a vertex-by-vertex computation, and the block helpers.

Each simplex vertex's quantities are recomputed here from their definitions in
core/simplex_geometry.py's docstring (circle through the neighbours, projection on their
plane, barycentric metric), on an open mesh, so that helper rows (NaN) and triangle rows mix.
"""

import warnings

import numpy as np
import pytest

from simplex_dual.core import rebuild_points, simplex_geometry, to_simplex
from simplex_dual.core.generators import open_cap
from simplex_dual.core.geometry import CHUNK, chunks, triangle_cross
from simplex_dual.core.simplex_geometry import height_from_angle, metric_deviation
from simplex_dual.core.tangent_planes import tangent_plane_points
from simplex_dual.core.topology import twins_from_corner_edges


def reference(p, a, b, c):
    n = np.cross(b - a, c - a)
    N = n / np.linalg.norm(n)
    ab, ac = b - a, c - a
    C = a + np.linalg.solve(np.array([ab, ac, n]), [0.5 * ab @ ab, 0.5 * ac @ ac, 0.0])
    r = np.linalg.norm(C - a)
    H = (p - a) @ N
    h = p - H * N
    metric = np.linalg.lstsq(np.array([a, b, c]).T, h, rcond=None)[0]   # h = e1 a + e2 b + e3 c
    d = np.linalg.norm(C - h)
    return dict(angle=np.arctan2(2 * r * H, r * r - d * d - H * H), metric=metric, radius=r, normal=N, center=C,
                height=H, distance=d)


@pytest.fixture(scope="module")
def cap():
    V, F = open_cap(level=1, z_cut=0.5)
    V = V + np.random.default_rng(4).normal(0, 0.03, V.shape)
    sm = to_simplex(V, F)
    P = sm.points.copy()
    P[: len(F)] += np.random.default_rng(5).normal(0, 0.05, (len(F), 3))   # off the neighbours' circle
    return P, sm.topology.neighbours, len(F)


def test_every_quantity_of_every_vertex(cap):
    P, neighbours, T = cap
    g = simplex_geometry(P, neighbours)
    has = neighbours[:, 0] >= 0
    assert has[:T].all() and not has.all()                     # helpers without neighbours are in the mix
    for i in np.flatnonzero(has):
        expected = reference(P[i], *P[neighbours[i]])
        for key, value in expected.items():
            np.testing.assert_allclose(getattr(g, key)[i], value, rtol=1e-9, atol=1e-12, err_msg=f"{key} {i}")
    for key in ("angle", "radius", "height", "distance"):
        assert np.isnan(getattr(g, key)[~has]).all(), key
    for key in ("metric", "normal", "center"):
        assert getattr(g, key).shape == (len(P), 3) and np.isnan(getattr(g, key)[~has]).all(), key
    np.testing.assert_allclose(g.metric[has].sum(axis=1), 1.0, rtol=1e-12)
    assert (np.abs(g.height[has]) > 1e-3).mean() > 0.9          # the points are off their planes
    np.testing.assert_allclose(rebuild_points(P, neighbours, g)[has], P[has], atol=1e-10)
    assert np.isnan(rebuild_points(P, neighbours, g)[~has]).all()


def test_height_from_angle_inverts_the_angle_on_both_sides_of_a_right_angle():
    rng = np.random.default_rng(6)
    r = rng.uniform(0.5, 2.0, 2000)
    d = r * rng.uniform(0.0, 0.95, 2000)
    H = rng.uniform(-3.0, 3.0, 2000) * r
    rho = np.arctan2(2 * r * H, r * r - d * d - H * H)
    assert (np.abs(rho) > np.pi / 2).sum() > 100 and (np.abs(rho) < np.pi / 2).sum() > 100
    np.testing.assert_allclose(height_from_angle(r, d, rho), H, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(height_from_angle(np.ones(2), np.zeros(2), np.array([0.0, np.pi / 2])), [0.0, 1.0],
                               atol=1e-15)


def test_metric_deviation_is_the_distance_from_the_centered_metric(cap):
    P, neighbours, _ = cap
    g = simplex_geometry(P, neighbours)
    expected = np.sqrt(((g.metric - 1.0 / 3.0) ** 2).sum(axis=1))
    np.testing.assert_allclose(metric_deviation(g), expected, rtol=1e-12, equal_nan=True)
    assert metric_deviation(g).shape == (len(P),)


def test_chunks_cover_the_range_in_blocks_of_chunk():
    assert list(chunks(0)) == []
    assert list(chunks(5)) == [slice(0, 5)]
    assert list(chunks(2 * CHUNK + 7)) == [slice(0, CHUNK), slice(CHUNK, 2 * CHUNK), slice(2 * CHUNK, 2 * CHUNK + 7)]


def test_solving_in_blocks_equals_solving_each_face_alone():
    """More faces than one block: the blocks must line up with their faces."""
    rng = np.random.default_rng(7)
    f, L = 2 * CHUNK + 100, 3
    positions = rng.normal(size=(3, L * f))
    normals = rng.normal(size=(3, L * f))
    normals /= np.linalg.norm(normals, axis=0)
    corners = rng.permutation(L * f).reshape(L, f)
    weights = rng.uniform(0.1, 1.0, L * f)
    together = tangent_plane_points(positions, normals, weights, corners)
    picked = np.r_[0:5, CHUNK - 3:CHUNK + 3, 2 * CHUNK - 2:2 * CHUNK + 2, f - 4:f]
    alone = tangent_plane_points(positions, normals, weights, corners[:, picked])
    np.testing.assert_allclose(together[:, picked], alone, rtol=1e-12, atol=1e-12)


def test_height_from_angle_keeps_its_precision_near_flat_and_warns_nowhere():
    r, d = np.full(3, 1.3), np.full(3, 0.4)
    H = np.array([1e-9, -1e-9, 2e-7])
    rho = np.arctan2(2 * r * H, r * r - d * d - H * H)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_allclose(height_from_angle(r, d, rho), H, rtol=1e-7)
        assert np.isfinite(height_from_angle(np.ones(2), np.zeros(2), np.array([0.0, -0.0]))).all()
        height_from_angle(np.ones(2), np.full(2, 0.5), np.array([np.pi, -np.pi]))   # sin 0, cos -1: no warning


def test_degenerate_neighbours_give_nan_and_a_zero_normal_without_warnings():
    """Collinear or coincident neighbours have no circle: NaN center, radius, angle; zero normal."""
    points = np.array([[0.0, 1.0, 0.5], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.3, 0.2, 0.1]])
    neighbours = np.array([[1, 2, 3], [-1, -1, -1], [-1, -1, -1], [-1, -1, -1], [1, 1, 1]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        g = simplex_geometry(points, neighbours)
    for i in (0, 4):
        assert (g.normal[i] == 0).all()
        assert np.isnan(g.center[i]).all() and np.isnan(g.radius[i]) and np.isnan(g.angle[i])


def test_rows_without_neighbours_may_come_first():
    """simplex_geometry must write each row's values to that row, whatever the order of the helpers."""
    V, F = open_cap(level=1, z_cut=0.5)
    sm = to_simplex(V, F)
    neighbours = sm.topology.neighbours
    order = np.concatenate([np.flatnonzero(neighbours[:, 0] < 0), np.flatnonzero(neighbours[:, 0] >= 0)])
    new_of_old = np.argsort(order)
    moved = np.where(neighbours[order] >= 0, new_of_old[neighbours[order]], -1)
    g, h = simplex_geometry(sm.points, neighbours), simplex_geometry(sm.points[order], moved)
    for key in ("angle", "radius", "height", "distance", "metric", "normal", "center"):
        np.testing.assert_allclose(getattr(h, key), getattr(g, key)[order], rtol=1e-12, atol=1e-15, equal_nan=True)


def test_triangle_cross_products():
    rng = np.random.default_rng(8)
    V, F = rng.normal(size=(6, 3)), np.array([[0, 1, 2], [3, 5, 4], [2, 4, 0]])
    expected = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    np.testing.assert_allclose(triangle_cross(np.ascontiguousarray(V.T), F).T, expected, rtol=1e-12)


def test_corner_edges_leave_non_manifold_edges_unpaired_when_allowed():
    """Without require_manifold an edge of three corners pairs none of them; the others pair."""
    src = np.array([0, 1, 2, 1, 0, 3, 0, 1, 4])
    dst = np.array([1, 2, 0, 0, 3, 1, 1, 4, 0])
    corner_edge = np.array([0, 1, 2, 0, 3, 4, 0, 5, 6])
    twin = twins_from_corner_edges(src, dst, corner_edge, require_manifold=False)
    np.testing.assert_array_equal(twin, np.full(9, -1))
    src2, dst2 = np.array([0, 1, 2, 1, 0, 3]), np.array([1, 2, 0, 0, 3, 1])
    np.testing.assert_array_equal(twins_from_corner_edges(src2, dst2, np.array([0, 1, 2, 0, 3, 4])),
                                  [3, -1, -1, 0, -1, -1])
