# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""The measurement made a block at a time, in place and in int32 is the measurement at once.

`compare` at 1.3M triangles (benchmarks/compare_speed.py) measures 12.6M samples; to stay fast
and small the search works in blocks, writes every distance into one array, turns that array
into the ratios and their squares in place, and makes edge samples in coordinate rows. None of
this may change a number: these tests compare each part with the plain computation it replaced,
value for value, and check the progress that now counts every sample.
"""

import numpy as np
import pytest

from simplex_dual.core import distance_summary, face_offsets_of_triangles, measurement, nearest, round_trip, surface_distance
from simplex_dual.core.generators import icosphere, torus_grid
from simplex_dual.core.nearest import CorrespondingSurface, normals_and_altitudes, triangle_table


def round_trip_pair(V, F, method="tangent_planes"):
    topology, original, back = round_trip(V, F, method)
    faces = (topology.triangles.ravel(), face_offsets_of_triangles(topology.n_triangles))
    return (original, *faces), (back, *faces)


def brute_force(surface):
    """Exact distances to a small surface: every point against every triangle."""
    points, corner_verts, _ = surface
    a, b, c = (points[corner_verts.reshape(-1, 3)[:, k]].T for k in range(3))

    def query(p):
        p = np.asarray(p, dtype=np.float64)
        out = np.empty(len(p))
        for i, q in enumerate(p):                   # a test oracle: small meshes only
            out[i] = nearest.point_triangle_distances(np.repeat(q[:, None], a.shape[1], axis=1), a, b, c).min()
        return out

    return query


def test_the_tables_a_block_at_a_time_are_the_tables_at_once(monkeypatch):
    V, F = torus_grid(9, 13)
    V = V * (1 + 0.1 * np.sin(5 * V[:, :1]))
    F = np.concatenate([F, [[0, 0, 1], [2, 2, 2]]])                        # degenerate ones too
    W = V * 1.001
    monkeypatch.setattr(nearest, "TABLE_BLOCK", 1 << 15)                   # this mesh in one block
    whole_table, whole_search = triangle_table(V, F), CorrespondingSurface(W, F, V)
    monkeypatch.setattr(nearest, "TABLE_BLOCK", 7)                         # blocks of 7 triangles, a ragged last
    table = triangle_table(V, F)
    np.testing.assert_array_equal(table, whole_table)
    assert table.shape == (16, len(F))
    normals, altitudes = normals_and_altitudes(V, F)
    np.testing.assert_array_equal(normals, table[9:12])
    assert altitudes[-2:].tolist() == [0.0, 0.0] and (altitudes[:-2] > 0).all()
    assert triangle_table(V.astype(np.float32), F).dtype == np.float32     # the points' precision, as before
    # The search's table and trust, built block by block, are the ones built at once.
    search = CorrespondingSurface(W, F, V)
    np.testing.assert_array_equal(search.table, whole_search.table)
    np.testing.assert_array_equal(search.altitude, whole_search.altitude)


def test_nearest_among_is_the_nearest_single_candidate():
    V, F = icosphere(1)
    table = triangle_table(V, F)
    rng = np.random.default_rng(0)
    points = V[F[:50, 0]] * 1.05 + rng.normal(0, 0.05, (50, 3))
    candidates = rng.integers(0, len(F), (50, 3))
    for with_edges in (True, False):
        d, inside = nearest.nearest_among(points, candidates, table, with_edges)
        single = [nearest.nearest_among(points, candidates[:, [k]], table, with_edges) for k in range(3)]
        each_d, each_inside = np.stack([one[0] for one in single]), np.stack([one[1] for one in single])
        np.testing.assert_array_equal(d, each_d.min(axis=0))
        nearest_one = np.argmin(each_d, axis=0)                     # the first of equal ones, as '<' keeps
        np.testing.assert_array_equal(inside, each_inside[nearest_one, np.arange(50)])
        if not with_edges:                                            # outside: no distance, never inside
            assert (np.isinf(each_d) == ~each_inside).all() and np.isinf(each_d).any()
    empty_d, empty_inside = nearest.nearest_among(points, np.zeros((50, 0), dtype=np.int64), table)
    assert np.isinf(empty_d).all() and not empty_inside.any()


def test_edge_samples_in_rows_are_the_edge_samples_with_int32_indices():
    V, F = torus_grid(8, 11)
    sites = measurement.metro_sample_sites(V, F, 30 * len(F))
    assert sites.edge_of_sample.dtype == np.int32 and sites.triangle_of_sample.dtype == np.int32
    rows = sites.edge_points_transposed(slice(5, 300))
    assert rows.shape == (3, 295) and rows.flags.c_contiguous
    np.testing.assert_array_equal(rows.T, sites.edge_points()[5:300])
    # The points Metro's formula gives, per row: start + step * rank / (count + 1).
    first = np.cumsum(sites.edge_counts) - sites.edge_counts
    edge = sites.edge_of_sample
    rank = np.arange(edge.size) - first[edge] + 1
    u, v = sites.edges[edge].T
    expected = V[u] + (V[v] - V[u]) * (rank / (sites.edge_counts[edge] + 1))[:, None]
    np.testing.assert_array_equal(sites.edge_points(), expected)
    assert measurement.index_dtype(2 ** 31 - 1) == np.int32 and measurement.index_dtype(2 ** 31) == np.int64


def test_the_summary_in_place_is_the_summary_of_a_copy():
    rng = np.random.default_rng(3)
    distances = rng.random(10_001) * 1e-3
    kept = distances.copy()
    plain = distance_summary(distances, 2.5, extremes=[5e-3, 1e-9])
    assert np.array_equal(distances, kept)                               # not overwritten unless asked
    assert plain["max"] == 5e-3 / 2.5 and plain["min"] == 1e-9 / 2.5 and plain["samples"] == 10_003
    ratio = kept / 2.5
    assert plain["mean"] == ratio.mean() and plain["rms"] == np.sqrt(np.mean(ratio * ratio))
    assert distance_summary(distances, 2.5, extremes=[5e-3, 1e-9], overwrite=True) == plain
    assert not np.array_equal(distances, kept)                           # the ratios' squares now
    weights = rng.random(10_001) + 0.5
    weighted = distance_summary(kept, 2.5, weights=weights)
    assert weighted == distance_summary(kept.copy(), 2.5, weights=weights, overwrite=True)
    assert weighted["mean"] == np.dot(weights, ratio) / weights.sum()
    with_nan = distance_summary(np.array([1.0, np.nan]), 1.0)
    assert np.isnan(with_nan["min"]) and np.isnan(with_nan["max"])       # as np.min of them all
    with pytest.raises(ValueError):
        distance_summary(np.zeros(0), 1.0)                               # no samples, as before


def test_area_points_a_block_at_a_time_are_the_points_at_once(monkeypatch):
    V, F = torus_grid(6, 9)
    whole, triangle = measurement.sample_surface(V, F, 5000, seed=4)
    monkeypatch.setattr(measurement, "QUERY_BLOCK", 333)
    blocked, again = measurement.sample_surface(V, F, 5000, seed=4)
    np.testing.assert_array_equal(blocked, whole)
    rng = np.random.default_rng(4)
    rng.random(len(F))
    u, v = rng.random(triangle.size), rng.random(triangle.size)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    a, b, c = (V[F[triangle, k]] for k in range(3))
    np.testing.assert_array_equal(whole, a + u[:, None] * (b - a) + v[:, None] * (c - a))


@pytest.mark.parametrize("local", [None, False])
def test_progress_counts_every_sample_to_the_end(local, monkeypatch):
    # The local search in blocks of nearest.BLOCK (32,768 samples: icosphere(4) has 51,200), the
    # general path in blocks of QUERY_BLOCK.
    monkeypatch.setattr(measurement, "QUERY_BLOCK", 700)
    A, B = round_trip_pair(*icosphere(4 if local is None else 2))
    calls = []
    query = brute_force(B) if local is False else (lambda p: np.zeros(len(p)))
    result = surface_distance(A, B, query, progress=lambda done, total: calls.append((done, total)), local=local)
    dones, totals = zip(*calls)
    assert set(totals) == {result["samples"]} and dones[-1] == result["samples"]
    assert list(dones) == sorted(dones) and len(calls) >= 2 and dones[0] > len(A[0])   # the vertices first


def test_the_general_path_a_block_at_a_time_is_the_path_at_once(monkeypatch):
    A, B = round_trip_pair(*icosphere(2))
    asked = []
    query = brute_force(B)

    def counted(points):
        asked.append(len(points))
        return query(points)

    whole = surface_distance(A, B, counted, local=False)
    assert len(asked) == 2 and sum(asked) == whole["samples"]          # vertices, then the rest at once
    monkeypatch.setattr(measurement, "QUERY_BLOCK", 333)
    asked.clear()
    blocked = surface_distance(A, B, counted, local=False)
    assert len(asked) > 3 and sum(asked) == whole["samples"]
    for key in ("min", "max", "mean", "rms", "samples"):
        assert blocked[key] == whole[key], key
