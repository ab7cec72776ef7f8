# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""The shared test meshes are what their docstrings say (every layer's tests build on them),
and the paper's Table 1 numbers are the published ones."""

import numpy as np
import pytest

from simplex_dual.core import mesh_statistics
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components
from simplex_dual.core.paper import TABLE_1, paper_gains
from simplex_dual.core.topology import face_offsets_of_triangles


def stats(V, F):
    return mesh_statistics(len(V), F.ravel(), face_offsets_of_triangles(len(F)))


@pytest.mark.parametrize("level", [0, 1, 2])
def test_icosphere_is_a_unit_sphere_of_20_4_to_the_level_counter_clockwise_triangles(level):
    V, F = icosphere(level)
    assert F.shape == (20 * 4 ** level, 3) and len(V) == 10 * 4 ** level + 2
    np.testing.assert_allclose(np.linalg.norm(V, axis=1), 1.0, rtol=1e-15)
    normals = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    assert ((normals * V[F].mean(axis=1)).sum(axis=1) > 0).all()          # outward: counter-clockwise
    edge = np.linalg.norm(V[F[:, 0]] - V[F[:, 1]], axis=1)
    assert edge.max() / edge.min() < 1.35                                 # midpoint subdivision, projected
    assert stats(V, F)["genus"] == 0 and stats(V, F)["kind"] == "triangulation"


def test_torus_grid_radii_and_tube():
    V, F = torus_grid(12, 7, R=1.0, r=0.35)
    assert V.shape == (84, 3) and F.shape == (168, 3)
    ring = np.hypot(V[:, 0], V[:, 1]) - 1.0
    np.testing.assert_allclose(np.hypot(ring, V[:, 2]), 0.35, rtol=1e-12)
    assert stats(V, F)["genus"] == 1
    V2, F2 = torus_grid(12, 7, closed_v=False)
    assert V2.shape == (96, 3) and F2.shape == (168, 3) and stats(V2, F2)["boundary_loops"] == 2
    np.testing.assert_allclose(V2[:12 * 8:8], V2[7:12 * 8:8], atol=1e-12)        # the tube's two rims meet
    normals = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    center = np.stack([V[F].mean(axis=1)[:, 0], V[F].mean(axis=1)[:, 1], 0 * F[:, 0]], 1)
    center *= 1.0 / np.linalg.norm(center, axis=1, keepdims=True)          # the tube's core circle
    assert ((normals * (V[F].mean(axis=1) - center)).sum(axis=1) > 0).all()


def test_two_components_are_an_icosphere_and_a_torus_beside_it():
    V, F = two_components()
    V1, F1 = icosphere(2)
    V2, F2 = torus_grid(16, 8)
    np.testing.assert_array_equal(V[:len(V1)], V1)
    np.testing.assert_allclose(V[len(V1):], V2 + [3.0, 0.0, 0.0], rtol=1e-15)
    np.testing.assert_array_equal(F, np.concatenate([F1, F2 + len(V1)]))


def test_open_cap_cuts_above_z():
    V, F = open_cap(level=2, z_cut=0.3)
    assert (V[F][:, :, 2].max(axis=1) < 0.3).all() and np.unique(F).size == len(V)
    assert stats(V, F)["boundary_loops"] == 1


def test_paper_gains_are_table_1s():
    assert paper_gains("horse.ply") == {"max": 15.74, "mean": 62.50, "rms": 48.08}
    assert paper_gains("bun_zipper.ply") == {"max": 16.85, "mean": 56.36, "rms": 50.62}
    assert set(TABLE_1) == {"bun_zipper.ply", "horse.ply", "block.ply"}
