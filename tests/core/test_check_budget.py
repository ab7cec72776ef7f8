# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""The Round Trip Check's reduced budget (core/measurement.py ``measured``) against the full measurement.

The check measures every vertex sample, every sample of the edges and triangles that could
hold the max, and one in every k of Metro's other samples, each weighing k. These tests hold
it to what it promises: the samples kept are the full measurement's own, at the same places;
the weights add up to the full sample counts; the max is the full max even where it lies off
the vertices; mean and RMS estimate the full ones; a budget above the full count changes
nothing at all.
"""

import numpy as np
import pytest

from simplex_dual.core import (
    MeshError,
    distance_summary,
    face_offsets_of_triangles,
    round_trip_of_arrays,
    surface_distance,
)
from simplex_dual.core.generators import icosphere, torus_grid
from simplex_dual.core.measurement import CHECK_SAMPLES, kept_samples, metro_sample_sites, one_in_every

KEYS = ("max", "mean", "rms")


def surfaces(V, W, F):
    faces = (F.ravel(), face_offsets_of_triangles(len(F)))
    return (V, *faces), (W, *faces)


def bulged_sphere(seed=0, moved=5, tangential=0.05):
    """An icosphere (level 3) against a copy grown by 0.2 % with ``moved`` vertices pushed along the
    surface: the vertices' largest distance is well below the max, which lies on edges or faces."""
    V, F = icosphere(3)
    rng = np.random.default_rng(seed)
    W = V * 1.002
    which = rng.choice(len(V), moved, replace=False)
    push = rng.standard_normal((moved, 3))
    push -= np.sum(push * V[which], axis=1)[:, None] * V[which]            # along the sphere
    W[which] += tangential * push
    return V, W, F


def test_one_in_every_run_and_the_kept_samples_and_their_weights():
    rng = np.random.default_rng(3)
    picked = one_in_every(23, 5, rng)
    assert picked.size == 5 and np.array_equal(picked // 5, np.arange(5)) and picked[-1] < 23
    assert one_in_every(0, 5, rng).size == 0
    counts, whole = np.array([4, 0, 7, 3, 6]), np.array([False, False, True, False, False])
    index, weight = kept_samples(counts, whole, 3, rng)
    assert set(range(4, 11)) <= set(index.tolist())                        # every sample of element 2
    others = np.setdiff1d(index, np.arange(4, 11))
    assert others.size == 5                                                # ceil(13 / 3) of the 13 others
    assert np.all(np.diff(index) > 0)
    np.testing.assert_array_equal(weight[np.isin(index, np.arange(4, 11))], 1.0)
    assert weight.sum() == pytest.approx(counts.sum(), rel=1e-12)          # each stands for its share


def test_the_kept_samples_are_the_full_measurements_own_at_the_same_places():
    V, F = torus_grid(16, 10)
    budget = 10 * len(F)
    full = metro_sample_sites(V, F, budget, seed=4)
    whole_around = np.zeros(len(V), dtype=bool)
    whole_around[[0, 37]] = True
    part = metro_sample_sites(V, F, budget, seed=4, measured=300, whole_around=whole_around)
    assert part.subsampled and not full.subsampled and full.weights(len(V)) is None
    np.testing.assert_array_equal(part.vertices, full.vertices)
    np.testing.assert_array_equal(part.edge_points(), full.edge_points()[part.edge_sample])
    np.testing.assert_array_equal(part.edge_of_sample, full.edge_of_sample[part.edge_sample])
    np.testing.assert_array_equal(part.face_points, full.face_points[part.face_sample])
    np.testing.assert_array_equal(part.triangle_of_sample, full.triangle_of_sample[part.face_sample])
    # Blocks of edge samples are the same samples as all at once.
    np.testing.assert_array_equal(np.concatenate([part.edge_points(slice(0, 7)), part.edge_points(slice(7, None))]),
                                  part.edge_points())
    assert part.n_edge_samples + part.face_points.shape[0] < 0.5 * (full.n_edge_samples + full.face_points.shape[0])
    assert part.edge_weight.sum() == pytest.approx(full.n_edge_samples, rel=1e-12)
    assert part.face_weight.sum() == pytest.approx(full.face_points.shape[0], rel=1e-12)
    # Every sample of an edge or triangle touching a flagged vertex is there, weighing 1.
    touching = np.flatnonzero(whole_around[full.edges[full.edge_of_sample]].any(axis=1))
    assert np.isin(touching, part.edge_sample).all()
    np.testing.assert_array_equal(part.edge_weight[np.isin(part.edge_sample, touching)], 1.0)
    touching = np.flatnonzero(whole_around[F[full.triangle_of_sample]].any(axis=1))
    assert touching.size and np.isin(touching, part.face_sample).all()


def test_weighted_summary_is_the_weighted_mean_and_rms():
    s = distance_summary([1.0, 2.0, 4.0], 2.0, weights=[1.0, 3.0, 0.5])
    assert s["mean"] == pytest.approx((0.5 + 3.0 + 1.0) / 4.5, rel=1e-15)
    assert s["rms"] == pytest.approx(np.sqrt((0.25 + 3.0 + 2.0) / 4.5), rel=1e-15)
    assert s["max"] == 2.0 and s["samples"] == 3


@pytest.mark.parametrize("seed", [0, 3])
def test_the_max_off_the_vertices_is_the_full_max(seed):
    A, B = surfaces(*bulged_sphere(seed))
    full = surface_distance(A, B)
    check = surface_distance(A, B, measured=500)
    vertex_max = np.nanmax(full["vertex_distances"]) / full["diagonal"]
    assert full["max"] > 1.5 * vertex_max                                 # the max is not at a vertex
    assert check["max"] == full["max"]
    assert check["samples"] < 0.2 * full["samples"]                        # and few samples found it
    assert check["represented"] == full["samples"]
    for key in ("mean", "rms"):
        assert check[key] == pytest.approx(full[key], rel=0.02), key
    np.testing.assert_array_equal(check["vertex_distances"], full["vertex_distances"])


@pytest.mark.parametrize("method", ["tangent_planes", "center_of_mass"])
def test_a_round_trip_check_agrees_with_the_full_measurement(method):
    V, F = torus_grid(48, 24)
    V = V * (1 + 0.05 * np.sin(5 * np.arctan2(V[:, 1], V[:, 0])))[:, None]  # relief: the round trip moves it
    A, B = round_trip_of_arrays(V, F.ravel(), face_offsets_of_triangles(len(F)), method)
    full = surface_distance(A, B)
    check = surface_distance(A, B, measured=2000)
    assert check["samples"] < 0.5 * full["samples"]
    assert check["max"] == full["max"]
    for key in ("mean", "rms"):
        assert check[key] == pytest.approx(full[key], rel=0.02), key


def test_a_budget_above_the_full_count_measures_everything_as_before():
    A, B = surfaces(*bulged_sphere(1))
    full = surface_distance(A, B)
    same = surface_distance(A, B, measured=10 * full["samples"])
    assert "represented" not in same
    for key in ("min", *KEYS, "samples"):
        assert same[key] == full[key], key
    assert CHECK_SAMPLES > full["samples"]     # the check measures a mesh this small in full


def test_the_area_sampling_and_unrelated_surfaces_ignore_the_whole_elements():
    A, B = surfaces(*bulged_sphere(2))
    area = surface_distance(A, B, sampling="area", n_samples=3000)
    reduced = surface_distance(A, B, sampling="area", n_samples=3000, measured=100)
    for key in ("min", *KEYS, "samples"):
        assert reduced[key] == area[key], key
    # Without the shared faces (local=False) no displacement bounds the samples: the reduced
    # set is one in every k, all of them sent to the query.
    asked = []
    general = surface_distance(A, B, lambda p: asked.append(len(p)) or np.full(len(p), 1e-3), local=False,
                               measured=500)
    assert general["max"] == pytest.approx(1e-3 / general["diagonal"], rel=1e-12)
    assert sum(asked) == general["samples"] < 0.2 * general["represented"]


def test_a_surface_without_faces_is_refused_with_the_budget_as_without():
    empty = (np.zeros((3, 3)), np.zeros(0, dtype=np.int64), np.zeros(1, dtype=np.int64))
    for options in ({}, {"measured": 10}):
        with pytest.raises(MeshError) as info:
            surface_distance(empty, empty, **options)
        assert info.value.kind == "zero_size"
