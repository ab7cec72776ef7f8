# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The core conversions, without Blender."""

import numpy as np
import pytest

from simplex_dual.core import (
    CENTER_OF_MASS,
    DualTopology,
    MeshError,
    face_offsets_of_triangles,
    simplex_points,
    to_simplex,
    to_triangles,
    triangulation_points,
)
from simplex_dual.core.dual import face_groups, neighbour_means, triangle_sums
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components


def round_trip(V, F, **options):
    sm = to_simplex(V, F, **options)
    tm = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face, **options)
    return sm, tm


def radial_error(points):
    return np.abs(np.linalg.norm(points, axis=1) - 1.0).mean()


def test_unit_sphere_accuracy_matches_the_brief():
    V, F = icosphere(3)
    assert len(F) == 1280
    sm, tm = round_trip(V, F)
    assert radial_error(sm.points) < 2e-4
    assert radial_error(tm.vertices) < 4e-4
    sm_c, tm_c = round_trip(V, F, method=CENTER_OF_MASS)
    assert 3e-3 < radial_error(sm_c.points) < 5e-3      # the baseline shrinks, as in the paper
    assert radial_error(tm_c.vertices) > 10 * radial_error(tm.vertices)


@pytest.mark.parametrize("mesh", [icosphere(2), torus_grid(12, 7), open_cap(), torus_grid(10, 6, closed_v=False),
                                  two_components()], ids=["sphere", "torus", "cap", "tube", "two"])
@pytest.mark.parametrize("method", ["tangent_planes", "center_of_mass"])
def test_round_trip_returns_exactly_the_input_triangles(mesh, method):
    V, F = mesh
    sm, tm = round_trip(V, F, method=method)
    np.testing.assert_array_equal(tm.triangles, F)
    np.testing.assert_array_equal(tm.source_vertex, np.arange(len(F)))
    assert sm.dropped_vertices == 0 and tm.vertices.shape == V.shape
    assert np.isfinite(sm.points).all() and np.isfinite(tm.vertices).all()


def test_simplex_vertex_i_is_dual_of_triangle_i_and_face_j_of_vertex_j():
    V, F = open_cap()
    sm = to_simplex(V, F)
    topology = sm.topology
    for j in (0, 5, len(V) - 1):
        face = sm.corner_verts[sm.face_offsets[j]:sm.face_offsets[j + 1]]
        triangles = face[face < len(F)]
        assert all(j in F[t] for t in triangles)
        assert set(triangles) == set(np.flatnonzero((F == j).any(axis=1)))
    assert len(sm.points) == len(F) + len(topology.boundary_edges) + len(topology.boundary_vertices)


def test_open_mesh_borders_survive_round_trips_exactly():
    V, F = open_cap()
    _, tm = round_trip(V, F)
    border = DualTopology.from_triangles(F).boundary_vertices
    assert border.size > 0
    np.testing.assert_allclose(tm.vertices[border], V[border], atol=1e-12)


def test_loose_vertices_are_dropped_and_counted():
    V, F = icosphere(1)
    V = np.concatenate([[[9.0, 9, 9]], V, [[7.0, 7, 7]]])
    F = F + 1
    sm, tm = round_trip(V, F)
    assert sm.dropped_vertices == 2
    np.testing.assert_array_equal(sm.source_vertex, np.arange(1, len(V) - 1))
    np.testing.assert_array_equal(tm.triangles, F - 1)


def test_without_lead_face_each_triangle_starts_at_its_smallest_face():
    V, F = icosphere(2)
    sm = to_simplex(V, F)
    tm = to_triangles(sm.points, sm.corner_verts, sm.face_offsets)
    np.testing.assert_array_equal(tm.triangles[:, 0], F.min(axis=1))
    rolled = [np.roll(t, -int(np.argmin(t))) for t in F]
    np.testing.assert_array_equal(tm.triangles, rolled)


@pytest.mark.parametrize("mesh", [icosphere(2), open_cap(), two_components()], ids=["sphere", "cap", "two"])
def test_both_constructors_describe_the_same_dual_pair(mesh):
    V, F = mesh
    a = DualTopology.from_triangles(F)
    sm = to_simplex(V, F)
    b = DualTopology.from_simplex(sm.corner_verts, sm.face_offsets, len(sm.points), sm.lead_face)
    for field in ("triangles", "face_corner_verts", "face_offsets", "triangle_vertex", "neighbours",
                  "boundary_edges", "midpoint_vertex", "boundary_vertices", "corner_vertex"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field), err_msg=field)


@pytest.mark.parametrize("mesh", [icosphere(2), open_cap(), two_components()], ids=["sphere", "cap", "two"])
def test_neighbour_means_from_triangle_sums_equal_the_umbrella_over_edges(mesh):
    V, F = mesh
    topology = DualTopology.from_triangles(F)
    values = np.random.default_rng(3).standard_normal((3, len(V)))
    edges = np.unique(np.sort(F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1), axis=0)
    degree = np.bincount(edges.ravel(), minlength=len(V))
    umbrella = np.stack([(np.bincount(edges[:, 0], x[edges[:, 1]], len(V)) +
                          np.bincount(edges[:, 1], x[edges[:, 0]], len(V))) / degree for x in values])
    sums = triangle_sums(values, topology)
    for faces, corners in face_groups(topology, topology.interior_vertices):
        np.testing.assert_allclose(neighbour_means(values, sums, faces, corners), umbrella[:, faces], atol=1e-12)


def test_euler_relation_eq_1_on_closed_meshes():
    for (V, F), genus in ((icosphere(2), 0), (torus_grid(12, 7), 1)):
        sm = to_simplex(V, F)
        assert len(V) - len(sm.points) / 2 == 2 * (1 - genus)


def test_results_are_oriented_outward():
    V, F = icosphere(2)
    sm, tm = round_trip(V, F)
    t = tm.vertices[tm.triangles]
    assert (np.einsum("ij,ij->i", np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), t.mean(axis=1)) > 0).all()
    for j in range(len(sm.face_offsets) - 1):
        face = sm.points[sm.corner_verts[sm.face_offsets[j]:sm.face_offsets[j + 1]]]
        normal = sum(np.cross(face[k], face[(k + 1) % len(face)]) for k in range(len(face)))
        assert normal @ face.mean(axis=0) > 0


# --- refusals ------------------------------------------------------------------------------

def refused(kind, call):
    with pytest.raises(MeshError) as info:
        call()
    assert info.value.kind == kind, str(info.value)
    return info.value


def test_refuses_non_manifold_edges_with_their_vertex_pairs():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0, -1, 0]], float)
    error = refused("non_manifold_edges", lambda: to_simplex(V, np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])))
    assert error.domain == "EDGE"
    np.testing.assert_array_equal(error.indices, [[0, 1]])


def test_refuses_inconsistent_orientation():
    V, F = icosphere(1)
    F = F.copy()
    F[7] = F[7, ::-1]
    error = refused("inconsistent_orientation", lambda: to_simplex(V, F))
    assert error.domain == "EDGE" and len(error.indices) == 3


def test_refuses_non_manifold_vertices():
    V, F = icosphere(1)
    V2 = np.concatenate([V, V + [2.0, 0, 0]])
    F2 = np.concatenate([F, F + len(V)])
    F2[F2 == len(V)] = 0  # glue the two spheres at one vertex
    error = refused("non_manifold_vertices", lambda: to_simplex(V2, F2))
    np.testing.assert_array_equal(error.indices, [0])


def test_refuses_bad_triangle_input():
    V, F = icosphere(1)
    refused("not_triangles", lambda: to_simplex(V, np.zeros((0, 3), int)))
    refused("not_triangles", lambda: to_simplex(V, np.zeros((4, 4), int)))
    refused("degenerate_faces", lambda: to_simplex(V, np.concatenate([F, [[0, 0, 1]]])))
    refused("bad_indices", lambda: to_simplex(V[:5], F))
    bad = V.copy()
    bad[3] = np.nan
    np.testing.assert_array_equal(refused("non_finite", lambda: to_simplex(bad, F)).indices, [3])
    refused("bad_method", lambda: to_simplex(V, F, method="magic"))


def test_refuses_a_triangulation_given_as_simplex_mesh():
    V, F = icosphere(1)
    error = refused("not_3_connected", lambda: to_triangles(V, F.ravel(), face_offsets_of_triangles(len(F))))
    assert error.domain == "VERT" and len(error.indices) == len(V)


def test_refuses_a_simplex_mesh_with_a_vertex_of_four_neighbours():
    V, F = icosphere(1)
    sm = to_simplex(V, F)
    # Merge two adjacent simplex vertices: the result has a vertex with 4 neighbours.
    a, b = sm.topology.neighbours[0, 0], 0
    cv = sm.corner_verts.copy()
    cv[cv == a] = b
    with pytest.raises(MeshError):
        to_triangles(sm.points, cv, sm.face_offsets)


# --- robustness ----------------------------------------------------------------------------

def face_radius(points, topology):
    """Per triangulation vertex: the max distance of its simplex face's vertices to their centroid."""
    sizes = np.diff(topology.face_offsets)
    radius = np.zeros(len(sizes))
    for j, (s, e) in enumerate(zip(topology.face_offsets[:-1], topology.face_offsets[1:])):
        face = points[topology.face_corner_verts[s:e]]
        radius[j] = np.linalg.norm(face - face.mean(axis=0), axis=1).max()
    return radius


def test_flat_and_degenerate_meshes_give_finite_points_near_their_faces():
    V, F = torus_grid(8, 6, closed_v=False)
    V[:, 2] = 0.0                                       # flat: eq. (14) alone is singular
    V[5] = V[6]                                         # coincident vertices
    V[9] = 0.5 * (V[8] + V[10])                          # zero-area triangles where they meet
    sm, tm = round_trip(V, F)
    assert np.isfinite(sm.points).all() and np.isfinite(tm.vertices).all()
    centroids = V[F].mean(axis=1)
    size = np.linalg.norm(V[F] - centroids[:, None], axis=2).max(axis=1)
    assert (np.linalg.norm(sm.points[:len(F)] - centroids, axis=1) <= 2.0 * size + 1e-12).all()


def test_geometry_can_be_recomputed_on_a_fixed_topology():
    V, F = torus_grid(12, 7)
    topology = DualTopology.from_triangles(F)
    P = simplex_points(V, topology)
    np.testing.assert_allclose(P, to_simplex(V, F).points)
    V2 = triangulation_points(P, topology)
    assert np.abs(V2 - V).max() < 0.05


def test_w_zero_and_sharpen_zero_are_the_plain_paper_method():
    V, F = icosphere(2)
    sm, tm = round_trip(V, F, w=0.0)
    assert np.isfinite(tm.vertices).all()
    paper = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face, sharpen=0.0)
    assert radial_error(paper.vertices) < radial_error(round_trip(V, F, method=CENTER_OF_MASS)[1].vertices)
