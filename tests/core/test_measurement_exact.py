# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""The measurement protocol (core/measurement.py) against direct computations.

Round trips and the paper's cycles against the conversions called by hand; the summary and the
diagonal against numpy one-liners; the surface distance on a case whose answer is known
exactly: a flat grid and the same grid lifted by a constant height, whose distance is that
height everywhere (with the local search, and with the nearest-point query only).
"""

import numpy as np
import pytest

from simplex_dual.core import (
    CENTER_OF_MASS,
    MeshError,
    bounding_box_diagonal,
    cycle_errors,
    distance_summary,
    round_trip,
    round_trip_of_arrays,
    simplex_points,
    surface_distance,
    to_simplex,
    to_triangles,
    triangulation_points,
)
from simplex_dual.core.generators import icosphere, open_cap
from simplex_dual.core.measurement import point_to_point_error
from simplex_dual.core.topology import face_offsets_of_triangles


def test_bounding_box_diagonal_and_point_to_point_error():
    P = np.array([[0.0, 0.0, 0.0], [1.0, -2.0, 0.5], [3.0, 1.0, 2.0]])
    assert bounding_box_diagonal(P) == pytest.approx(np.sqrt(3.0 ** 2 + 3.0 ** 2 + 2.0 ** 2), rel=1e-15)
    Q = P + [[0.0, 0.0, 1.0], [0.0, 2.0, 0.0], [0.0, 0.0, 0.0]]
    assert point_to_point_error(P, Q, 4.0) == pytest.approx((1.0 + 2.0 + 0.0) / 3 / 4.0, rel=1e-15)


def test_distance_summary_weighs_samples_alike_and_extremes_only_in_min_and_max():
    s = distance_summary([1.0, 2.0, 4.0], 2.0, extremes=[0.5, 6.0])
    assert s == {"min": 0.25, "max": 3.0, "mean": 7.0 / 6.0, "rms": pytest.approx(np.sqrt(21.0 / 3.0) / 2.0),
                 "samples": 5, "diagonal": 2.0}
    assert distance_summary([1e-30, 3e-30], 1e-30)["rms"] == pytest.approx(np.sqrt(5.0))
    for bad in (0.0, np.inf, np.nan):
        with pytest.raises(MeshError) as info:
            distance_summary([1.0], bad)
        assert info.value.kind == "zero_size"


@pytest.mark.parametrize("method", ["tangent_planes", CENTER_OF_MASS])
def test_round_trips_are_the_two_conversions(method):
    V, F = open_cap(level=2)
    V = np.concatenate([V, [[7.0, 7.0, 7.0]]])                     # a loose vertex, dropped
    topology, original, back = round_trip(V, F, method)
    sm = to_simplex(V, F, method=method)
    tm = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face, method=method)
    np.testing.assert_array_equal(original, V[:-1])
    np.testing.assert_allclose(back, tm.vertices, rtol=1e-12, atol=1e-15)
    assert round_trip(V, F, method, topology=topology)[0] is topology
    (A, a_cv, a_off), (B, b_cv, b_off) = round_trip_of_arrays(V[:-1], F.ravel(), face_offsets_of_triangles(len(F)),
                                                              method)
    np.testing.assert_allclose(B, tm.vertices, rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(a_cv, b_cv)
    np.testing.assert_array_equal(a_off, b_off)
    (S, s_cv, _), (S_back, _, _) = round_trip_of_arrays(sm.points, sm.corner_verts, sm.face_offsets, method)
    np.testing.assert_array_equal(S, sm.points)
    expected = simplex_points(triangulation_points(sm.points, sm.topology, method), sm.topology, method)
    np.testing.assert_allclose(S_back, expected, rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(s_cv, sm.corner_verts)


def test_cycle_errors_are_the_chain_of_figure_6():
    V, F = icosphere(2)
    calls = []
    rows = cycle_errors(V, F, 3, progress=lambda k, n: calls.append((k, n)))
    assert calls == [(1, 3), (2, 3), (3, 3)] and [r["cycle"] for r in rows] == [1, 2, 3]
    topology = to_simplex(V, F).topology
    tm, sm1 = V, None
    for row in rows:
        sm = simplex_points(tm, topology)
        sm1 = sm if sm1 is None else sm1
        tm = triangulation_points(sm, topology)
        assert row["triangulation_error"] == pytest.approx(np.linalg.norm(tm - V, axis=1).mean()
                                                           / bounding_box_diagonal(V), rel=1e-12)
        assert row["simplex_error"] == pytest.approx(np.linalg.norm(sm - sm1, axis=1).mean()
                                                     / bounding_box_diagonal(sm1), rel=1e-12, abs=1e-18)
    assert rows[0]["simplex_error"] == 0.0 and rows[2]["triangulation_error"] > rows[0]["triangulation_error"] > 0


def lifted_grid(n=6, height=0.01):
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 2, n), indexing="ij")
    V = np.stack([x, y, 0 * x], -1).reshape(-1, 3)
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    faces = (F.ravel(), face_offsets_of_triangles(len(F)))
    return (V, *faces), (V + [0.0, 0.0, height], *faces), F


@pytest.mark.parametrize("sampling", ["metro", "area"])
@pytest.mark.parametrize("local", [None, False])
def test_surface_distance_of_a_lifted_grid_is_the_lift(sampling, local):
    A, B, F = lifted_grid()
    queried = []

    def distance_to_b(points):
        queried.append(len(points))
        return np.abs(points[:, 2] - 0.01)

    s = surface_distance(A, B, distance_to_b, sampling=sampling, local=local, n_samples=2000)
    diagonal = np.sqrt(1 + 4)
    for key in ("min", "max", "mean", "rms"):
        assert s[key] == pytest.approx(0.01 / diagonal, rel=1e-9), key
    assert s["sampling"] == sampling and s["diagonal"] == pytest.approx(diagonal)
    np.testing.assert_allclose(s["vertex_distances"], 0.01, rtol=1e-9)
    if sampling == "metro":   # the budget, less the vertex samples Metro counts twice
        assert abs(s["samples"] - (2000 - 36)) <= 2, s["samples"]
    else:                     # area samples plus the vertices, which count in min and max
        assert abs(s["samples"] - (2000 + 36)) <= 40, s["samples"]
    if local is False:
        assert sum(queried) >= s["samples"] - 36                # every sample went to the query


def test_surface_distance_needs_a_query_unless_the_faces_are_shared():
    A, B, F = lifted_grid()
    other = (B[0][:-1], F[:-1].ravel(), face_offsets_of_triangles(len(F) - 1))
    with pytest.raises(ValueError, match="nearest-point query"):
        surface_distance(A, other)
    with pytest.raises(ValueError, match="unknown sampling"):
        surface_distance(A, B, sampling="grid")
