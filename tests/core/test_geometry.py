# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Simplex geometry (eqs. 2-5), mesh statistics and the distance helpers, without Blender."""

import numpy as np
import pytest

from simplex_dual.core import (
    DualTopology,
    bounding_box_diagonal,
    distance_summary,
    face_offsets_of_triangles,
    mesh_statistics,
    metro_samples,
    rebuild_points,
    sample_surface,
    simplex_geometry,
    to_simplex,
)
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components
from simplex_dual.core.measurement import fan_triangles
from simplex_dual.core.simplex_geometry import height_from_angle


@pytest.mark.parametrize("mesh", [icosphere(3), torus_grid(20, 9), open_cap()], ids=["sphere", "torus", "cap"])
def test_rebuilding_every_vertex_from_its_simplex_parameters(mesh):
    V, F = mesh
    V = V + 0.03 * np.random.default_rng(0).standard_normal(V.shape)
    sm = to_simplex(V, F)
    geometry = simplex_geometry(sm.points, sm.topology.neighbours)
    rebuilt = rebuild_points(sm.points, sm.topology.neighbours, geometry)
    has = sm.topology.neighbours[:, 0] >= 0
    scale = bounding_box_diagonal(sm.points)
    assert np.abs(rebuilt[has] - sm.points[has]).max() <= 1e-9 * scale
    np.testing.assert_allclose(geometry.metric[has].sum(axis=1), 1.0)
    assert np.isnan(geometry.angle[~has]).all()       # boundary corners have 2 neighbours


def test_simplex_angle_is_continuous_across_flat_and_has_the_height_sign():
    neighbours = np.array([[1, 2, 3]] + [[-1] * 3] * 3)
    triangle = np.array([[1.0, 0, 0], [-0.5, 0.8, 0], [-0.5, -0.8, 0]])
    for height in (1e-9, -1e-9, 0.3, -0.3):
        points = np.concatenate([[[0.05, 0.02, height]], triangle])
        g = simplex_geometry(points, neighbours)
        assert np.sign(g.angle[0]) == np.sign(height)
        assert abs(g.angle[0]) < np.pi / 2
        assert height_from_angle(g.radius[:1], g.distance[:1], g.angle[:1])[0] == pytest.approx(height, abs=1e-15)


def test_mean_curvature_estimate_on_a_sphere():
    V, F = icosphere(4)
    sm = to_simplex(V, F)
    curvature = simplex_geometry(sm.points, sm.topology.neighbours).mean_curvature
    assert np.median(curvature) == pytest.approx(1.0, rel=0.05)


@pytest.mark.parametrize("mesh, expected", [
    (icosphere(2), dict(components=1, boundary_loops=0, genus=0, euler=2)),
    (torus_grid(12, 7), dict(components=1, boundary_loops=0, genus=1, euler=0)),
    (torus_grid(12, 7, closed_v=False), dict(components=1, boundary_loops=2, genus=0, euler=0)),
    (open_cap(), dict(components=1, boundary_loops=1, genus=0, euler=1)),
    (two_components(), dict(components=2, boundary_loops=0, genus=1, euler=2)),
], ids=["sphere", "torus", "tube", "cap", "two"])
def test_statistics_of_triangulations_and_their_duals(mesh, expected):
    V, F = mesh
    stats = mesh_statistics(len(V), F.ravel(), face_offsets_of_triangles(len(F)))
    assert stats["kind"] == "triangulation"
    assert {k: stats[k] for k in expected} == expected
    sm = to_simplex(V, F)
    dual = mesh_statistics(len(sm.points), sm.corner_verts, sm.face_offsets)
    assert dual["kind"] == "simplex"
    assert {k: dual[k] for k in expected} == expected


def test_statistics_describe_bad_meshes_instead_of_refusing():
    V = np.zeros((6, 3))
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4], [2, 3, 4]])
    stats = mesh_statistics(len(V), F.ravel(), face_offsets_of_triangles(len(F)))
    assert stats["kind"] == "other" and stats["non_manifold_edges"] == 1 and stats["loose_vertices"] == 1
    np.testing.assert_array_equal(stats["problem_edges"], [[0, 1]])
    quads = mesh_statistics(4, np.arange(4), np.array([0, 4]))
    assert quads["kind"] == "other" and "not a simplex mesh" in quads["why"]


def test_surface_samples_are_area_uniform_and_the_summary_is_a_ratio():
    V, F = icosphere(3)
    points, triangle = sample_surface(V, F, 50_000, seed=1)
    assert len(points) == pytest.approx(50_000, rel=0.02)
    assert np.abs(np.linalg.norm(points, axis=1) - 1).max() < 0.02
    assert (np.bincount(triangle, minlength=len(F)) > 0).all()
    summary = distance_summary(np.array([0.0, 2.0]), 2.0, extremes=np.array([4.0]))
    assert (summary["min"], summary["max"], summary["mean"], summary["rms"]) == (0.0, 2.0, 0.5, np.sqrt(2) / 2)
    assert summary["samples"] == 3


def test_metro_samples_follow_the_metro_budget_vertices_then_edges_then_faces():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)    # unit square, area 1
    F = np.array([[0, 1, 2], [0, 2, 3]])
    points, n_vertices = metro_samples(V, F, 4 + 400, seed=1)
    assert n_vertices == 4
    np.testing.assert_array_equal(points[:4], V)
    # 400 left: sqrt(400) = 20 per unit length on 4 sides and the diagonal (108 in all); the faces
    # get 400 - 108 - 4 (Metro subtracts its vertex samples twice).
    assert len(points) == 4 + 108 + 288
    bottom = points[(points[:, 1] == 0) & (points[:, 0] > 0) & (points[:, 0] < 1), 0]
    np.testing.assert_allclose(np.sort(bottom), np.arange(1, 21) / 21)
    on_faces = points[4 + 108:]
    assert (on_faces >= 0).all() and (on_faces <= 1).all() and (on_faces[:, 2] == 0).all()
    few, n = metro_samples(V, F, 3, seed=1)               # budget below the vertex count: vertices only
    assert n == len(few) == 4


def test_fan_triangles_cover_polygons():
    cv = np.array([0, 1, 2, 3, 4, 5, 6, 7, 8])
    np.testing.assert_array_equal(fan_triangles(cv, np.array([0, 3, 9])),
                                  [[0, 1, 2], [3, 4, 5], [3, 5, 6], [3, 6, 7], [3, 7, 8]])


def test_topology_of_open_cap_has_alternating_boundary():
    V, F = open_cap()
    topology = DualTopology.from_triangles(F)
    assert len(topology.boundary_edges) == len(topology.boundary_vertices)
    np.testing.assert_array_equal(np.sort(np.unique(topology.boundary_edges)), topology.boundary_vertices)


def test_vertex_normals_and_incident_areas_match_a_direct_computation():
    from simplex_dual.core.geometry import vertex_normals

    V, F = torus_grid(9, 5, r=0.5)
    V = V * [1.0, 1.7, 0.6] + 0.05 * np.random.default_rng(3).standard_normal(V.shape)  # uneven triangles
    normals, area = vertex_normals(np.ascontiguousarray(V.T), F, len(V))
    expected_area, expected_normal = np.zeros(len(V)), np.zeros((len(V), 3))
    for tri in F:
        p = V[tri]
        cross = np.cross(p[1] - p[0], p[2] - p[0])
        for k in range(3):
            a, b = p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]
            angle = np.arccos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1))
            expected_normal[tri[k]] += angle * cross / np.linalg.norm(cross)
            expected_area[tri[k]] += 0.5 * np.linalg.norm(cross)
    np.testing.assert_allclose(area, expected_area, rtol=1e-12)
    np.testing.assert_allclose(normals.T, expected_normal / np.linalg.norm(expected_normal, axis=1)[:, None],
                               atol=1e-12)
