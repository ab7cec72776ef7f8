# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The local nearest-point search of round trips against brute force (no Blender)."""

import numpy as np
import pytest

from simplex_dual.core import face_offsets_of_triangles, measurement, round_trip
from simplex_dual.core.generators import icosphere, open_cap, torus_grid
from simplex_dual.core.nearest import CorrespondingSurface, point_triangle_distances


def brute_force_query(points_b, triangles):
    """Exact distances to a triangle surface: every sample against every triangle."""
    a, b, c = (np.ascontiguousarray(points_b[triangles[:, k]].T) for k in range(3))

    def distances(points):
        out = np.empty(len(points))
        for start in range(0, len(points), 64):  # 64 samples x every triangle at a time
            p = points[start:start + 64]
            pairs = np.repeat(p.T, len(triangles), axis=1)
            d = point_triangle_distances(pairs, *(np.tile(x, len(p)) for x in (a, b, c)))
            out[start:start + len(p)] = d.reshape(len(p), -1).min(axis=1)
        return out

    return distances


def reference_distance(p, a, b, c, k=300):
    """Distance to a triangle by dense barycentric sampling plus its corners: an upper bound within ~|e|/k."""
    u, v = np.meshgrid(np.linspace(0, 1, k), np.linspace(0, 1, k))
    keep = u + v <= 1
    q = a + np.outer(u[keep], b - a) + np.outer(v[keep], c - a)
    return np.sqrt(((q - p) ** 2).sum(axis=1)).min()


def test_point_triangle_distance_matches_dense_sampling_inside_on_edges_and_at_corners():
    rng = np.random.default_rng(3)
    a, b, c = rng.normal(size=(3, 3, 60))
    p = rng.normal(size=(3, 60)) * 2
    d = point_triangle_distances(p, a, b, c)
    reference = np.array([reference_distance(p[:, i], a[:, i], b[:, i], c[:, i]) for i in range(60)])
    assert (d <= reference + 1e-12).all()                      # never more than a point on the triangle
    assert np.allclose(d, reference, atol=0.02 * np.abs(reference).max() / 30)


def test_point_triangle_distance_on_degenerate_triangles_is_the_segment_distance():
    a, b, c = np.zeros((3, 1)), np.array([[2.0], [0], [0]]), np.array([[1.0], [0], [0]])  # collinear
    for p, expected in (([1.0, 1.0, 0.0], 1.0), ([3.0, 0.0, 0.0], 1.0), ([-1.0, 0, 1.0], 2 ** 0.5)):
        assert point_triangle_distances(np.array(p)[:, None], a, b, c)[0] == pytest.approx(expected)


@pytest.mark.parametrize("mesh", [icosphere(2), open_cap(3), torus_grid(14, 8)], ids=["sphere", "open", "torus"])
@pytest.mark.parametrize("sampling", ["metro", "area"])
def test_local_search_with_exact_fallback_agrees_with_brute_force(mesh, sampling):
    """Coarse meshes under center of mass (the hardest case: large moves next to the triangles'
    size): the max is exact (the tail goes to the exact query), mean and RMS within 1e-3."""
    V, F = mesh
    topology, original, back = round_trip(V, F, "center_of_mass")
    faces = (topology.triangles.ravel(), face_offsets_of_triangles(topology.n_triangles))
    A, B = (original, *faces), (back, *faces)
    exact = brute_force_query(back, topology.triangles)
    local = measurement.surface_distance(A, B, exact, n_samples=3000, sampling=sampling)
    brute = measurement.surface_distance(A, B, exact, n_samples=3000, sampling=sampling, local=False)
    assert local["max"] == pytest.approx(brute["max"], rel=1e-12)
    for key in ("mean", "rms"):
        assert brute[key] <= local[key] <= brute[key] * (1 + 1e-3), key
    assert local["samples"] == brute["samples"]
    np.testing.assert_allclose(local["vertex_distances"], brute["vertex_distances"], rtol=1e-3, atol=1e-12)


def test_without_fallback_the_local_search_is_an_upper_bound():
    V, F = icosphere(2)
    topology, original, back = round_trip(V, F)
    surface = CorrespondingSurface(back, topology.triangles, original)
    sites = measurement.metro_sample_sites(original, topology.triangles, 4000)
    local = surface.on_triangles(sites.face_points, sites.triangle_of_sample)
    exact = brute_force_query(back, topology.triangles)(sites.face_points)
    assert (local >= exact - 1e-15).all()                         # never below the true distance
    assert np.mean(np.isclose(local, exact, rtol=1e-9, atol=1e-15)) > 0.99


def test_a_vertex_moved_across_its_triangles_goes_to_the_exact_query():
    """A vertex moved by more than its triangles' size: the local search cannot vouch, the exact query answers."""
    V, F = icosphere(2)
    moved = V.copy()
    moved[0] += 0.6 * (moved[1] - moved[0]) + np.array([0.0, 0.0, 0.05])
    calls = []
    exact = brute_force_query(moved, F)
    surface = CorrespondingSurface(moved, F, V, lambda p: calls.append(len(p)) or exact(p))
    sites = measurement.metro_sample_sites(V, F, 5000)
    d = np.concatenate([surface.at_vertices(sites.vertex_points, sites.vertices), surface.on_edges(sites),
                        surface.on_triangles(sites.face_points, sites.triangle_of_sample)])
    assert sum(calls) > 0
    truth = exact(sites.points)
    assert (d >= truth - 1e-15).all() and d.max() == pytest.approx(truth.max(), rel=1e-12)
    assert np.mean(np.isclose(d, truth, rtol=1e-9, atol=1e-15)) > 0.99


def test_edge_samples_made_a_block_at_a_time_equal_all_at_once():
    V, F = torus_grid(10, 6)
    sites = measurement.metro_sample_sites(V, F, 2000)
    every = sites.edge_points()
    parts = np.concatenate([sites.edge_points(slice(i, i + 37)) for i in range(0, sites.n_edge_samples, 37)])
    np.testing.assert_array_equal(every, parts)
    u, v = sites.edges[sites.edge_of_sample].T       # every edge sample lies strictly inside its edge
    t = np.einsum("ij,ij->i", every - V[u], V[v] - V[u]) / np.einsum("ij,ij->i", V[v] - V[u], V[v] - V[u])
    assert (t > 0).all() and (t < 1).all()
    np.testing.assert_allclose(np.cross(every - V[u], V[v] - V[u]), 0, atol=1e-12)


# ----------------------------------------------------------------- the parts, each on its own
from simplex_dual.core.nearest import (  # noqa: E402
    TriangleNeighbourhoods,
    nearest_among,
    projected_distances,
    shortest_altitudes,
    triangle_table,
)


def test_projection_says_inside_exactly_where_the_nearest_point_is_inside():
    rng = np.random.default_rng(5)
    a, b, c = rng.normal(size=(3, 3, 400))
    normal = np.cross(b - a, c - a, axis=0)
    normal /= np.linalg.norm(normal, axis=0)
    u, v = rng.uniform(-0.3, 1.0, size=(2, 400))           # barycentric: some inside, some outside
    height = rng.normal(size=400)
    p = a + u * (b - a) + v * (c - a) + height * normal
    truly_inside = (u >= 0) & (v >= 0) & (u + v <= 1)
    rows = triangle_table(np.concatenate([a.T, b.T, c.T]), np.arange(1200).reshape(3, 400).T)
    d, inside = projected_distances(p, rows, with_edges=True)
    np.testing.assert_array_equal(inside, truly_inside)
    np.testing.assert_allclose(d[inside], np.abs(height[inside]), rtol=1e-9)
    np.testing.assert_allclose(d, point_triangle_distances(p, a, b, c), rtol=1e-9, atol=1e-12)
    d_fast, _ = projected_distances(p, rows, with_edges=False)
    assert np.isinf(d_fast[~inside]).all() and np.array_equal(d_fast[inside], d[inside])


def test_a_degenerate_triangle_is_never_inside():
    points = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]])
    rows = triangle_table(points, np.array([[0, 1, 2]]))
    d, inside = projected_distances(np.array([[1.0], [0.5], [0.0]]), rows, with_edges=True)
    assert not inside[0] and d[0] == pytest.approx(0.5)


def test_nearest_among_takes_the_nearest_candidate_and_its_inside_flag():
    V, F = icosphere(1)
    table = triangle_table(V, F)
    sample = (V[F[7]].mean(axis=0) * 1.01)[None]           # just above triangle 7's center
    d, inside = nearest_among(sample, np.array([[3, 7, 11]]), table)
    a, b, c = (V[F[7, k]][:, None] for k in range(3))
    assert d[0] == pytest.approx(point_triangle_distances(sample.T, a, b, c)[0]) and inside[0]


@pytest.mark.parametrize("mesh", [icosphere(2), open_cap(3), torus_grid(10, 6)], ids=["sphere", "open", "torus"])
def test_neighbourhoods_are_the_triangles_across_edges_and_around_vertices(mesh):
    V, F = mesh
    near = TriangleNeighbourhoods.of(F, len(V))
    np.testing.assert_array_equal(near.neighbours[:, 0], np.arange(len(F)))
    for t in range(0, len(F), 7):
        for k in range(3):
            other = near.neighbours[t, 1 + k]
            edge = {F[t, k], F[t, (k + 1) % 3]}
            assert other == t or (edge <= set(F[other]) and other != t)   # across edge k, or itself on a border
    for v in range(0, len(V), 5):
        ring = near.ring[near.ring_offsets[v]:near.ring_offsets[v + 1]]
        np.testing.assert_array_equal(np.sort(ring), np.flatnonzero((F == v).any(axis=1)))
    edges = np.array([[F[t, 0], F[t, 1]] for t in range(0, len(F), 9)])
    sides = near.edge_sides(edges)
    for (u, w), pair in zip(edges, sides):
        assert all({u, w} <= set(F[s]) for s in pair)


def test_shortest_altitude_is_twice_the_area_over_the_longest_edge():
    points = np.array([[0.0, 0, 0], [4, 0, 0], [0, 3, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]])
    altitudes = shortest_altitudes(points, np.array([[0, 1, 2], [3, 4, 5]]))
    assert altitudes[0] == pytest.approx(2 * 6 / 5) and altitudes[1] == 0.0


def test_a_small_uniform_move_is_vouched_for_everywhere_and_exact():
    """B = A scaled by 1 + 1e-6: every sample's nearest point is inside its own triangle, nothing
    goes to the exact query, and the distances are the move itself."""
    V, F = icosphere(3)
    moved = V * (1 + 1e-6)
    calls, done = [], []
    surface = CorrespondingSurface(moved, F, V, lambda p: calls.append(len(p)) or np.zeros(len(p)),
                                   progress=lambda k, n: done.append((k, n)))
    sites = measurement.metro_sample_sites(V, F, 20 * len(F))
    d_faces = surface.on_triangles(sites.face_points, sites.triangle_of_sample)
    d_edges = surface.on_edges(sites)
    d_vertices = surface.at_vertices(sites.vertex_points, sites.vertices)
    assert calls == [] and surface.exact_queries == 0
    # Each vertex moved by 1e-6 along the normal: the tilted triangles around it come a little nearer.
    assert (d_vertices <= 1e-6 * (1 + 1e-9)).all() and (d_vertices > 0.99e-6).all()
    assert (d_faces < 1e-6 * (1 + 1e-6)).all() and (d_edges < 1e-6 * (1 + 1e-6)).all() and d_faces.min() > 0
    assert done and done[-1][0] == done[-1][1] and all(k <= n for k, n in done)


def test_a_turned_triangle_is_never_vouched_for():
    """A vertex flipped through its neighbours turns its triangles by more than MAX_TURN: their samples
    go to the exact query even where the local distance looks small."""
    V, F = icosphere(2)
    moved = V.copy()
    moved[0] *= 0.5                                          # the vertex pushed halfway to the center
    calls = []
    surface = CorrespondingSurface(moved, F, V, lambda p: calls.append(len(p)) or np.zeros(len(p)))
    ring = np.flatnonzero((F == 0).any(axis=1))
    assert (surface.altitude[ring] == 0).all() and (surface.altitude[np.setdiff1d(np.arange(len(F)), ring)] > 0).all()
    surface.on_triangles(V[F[ring]].mean(axis=1), ring)
    assert sum(calls) == ring.size
