# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""Exact checks aimed at the mutants of core/dual_topology.py and core/dual.py that survived the
07:27 run (docs/mutation.md): index dtypes, the helpers' lead value, refusals' whole sentences and
domains, corner edges reaching the half-edge pass, and the refinement options reaching refine.*.
"""

import numpy as np
import pytest

from simplex_dual.core.dual import CENTER_OF_MASS, to_simplex, to_triangles
from simplex_dual.core.dual_topology import DualTopology
from simplex_dual.core.errors import MeshError
from simplex_dual.core.generators import icosphere, open_cap
from simplex_dual.core.refine import refine_simplex, refine_triangulation

ONE_TRIANGLE = np.array([[0, 1, 2]])
ONE_TRIANGLE_POINTS = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])


def small_cap():
    return open_cap(level=1, z_cut=0.5)


def test_closed_corner_position_is_int8():
    V, F = icosphere(1)
    topology = DualTopology.from_triangles(F)
    assert topology.corner_position.dtype == np.int8
    assert topology.corner_position.tolist() == (topology.corner_position % 3).tolist()


def test_open_neighbours_are_int32_points():
    V, F = small_cap()
    topology = DualTopology.from_triangles(F)
    assert topology.boundary_vertices.size > 0
    assert topology.neighbours.dtype == np.int32
    assert topology.face_corner_verts.dtype == np.int32


def test_lead_of_helpers_is_minus_one_int64():
    V, F = small_cap()
    sm = to_simplex(V, F)
    topology = sm.topology
    assert sm.lead_face.dtype == np.int64
    helpers = np.setdiff1d(np.arange(topology.n_simplex_vertices), topology.triangle_vertex)
    assert helpers.size > 0
    assert (sm.lead_face[helpers] == -1).all()
    assert (sm.lead_face[topology.triangle_vertex] == topology.lead_face).all()


def test_empty_simplex_mesh_is_refused_on_the_face_domain():
    with pytest.raises(MeshError) as caught:
        DualTopology.from_simplex(np.zeros(0, dtype=np.int64), np.zeros(1, dtype=np.int64), 3)
    assert (caught.value.kind, caught.value.domain, str(caught.value)) == (
        "empty", "FACE", "the simplex mesh has no faces")


def test_simplex_mesh_without_triangle_points():
    # two faces sharing the edge m1-m2, each with one corner: a valid boundary, no point in 3 faces
    cv = np.array([0, 1, 2, 2, 1, 3])
    with pytest.raises(MeshError) as caught:
        DualTopology.from_simplex(cv, np.array([0, 3, 6]), 4)
    assert (caught.value.kind, caught.value.domain, str(caught.value)) == (
        "empty", "VERT", "the simplex mesh has no vertex with 3 faces")


def test_face_with_two_boundary_corners_is_refused():
    # two separate triangles' simplex meshes with the faces of vertices 0 and 3 merged into one
    # polygon (the dual of a bowtie vertex): boundaries alternate, but that face has 2 corners
    F = np.array([[0, 1, 2], [3, 4, 5]])
    topology = DualTopology.from_triangles(F)
    cv, offsets = topology.face_corner_verts.astype(np.int64), topology.face_offsets
    faces = [cv[offsets[j]:offsets[j + 1]].tolist() for j in range(6)]
    merged = [faces[0] + faces[3]] + [faces[j] for j in (1, 2, 4, 5)]
    flat = np.array([v for face in merged for v in face])
    merged_offsets = np.concatenate([[0], np.cumsum([len(face) for face in merged])])
    with pytest.raises(MeshError) as caught:
        DualTopology.from_simplex(flat, merged_offsets, topology.n_simplex_vertices)
    assert (caught.value.kind, caught.value.domain) == ("bad_boundary", "FACE")
    assert caught.value.indices.tolist() == [0]
    assert str(caught.value).startswith("faces with more than one boundary corner")


def test_zero_dimensional_vertices_are_refused():
    with pytest.raises(MeshError) as caught:
        to_simplex(np.float64(1.0), ONE_TRIANGLE)
    assert caught.value.kind == "bad_points"


def test_flat_vertices_message_names_the_count():
    with pytest.raises(MeshError) as caught:
        to_simplex(ONE_TRIANGLE_POINTS.ravel(), ONE_TRIANGLE)
    assert str(caught.value) == "expected (3, 3) vertices coordinates, got (9,)"


def test_corner_edge_reaches_from_triangles():
    V, F = icosphere(1)
    with pytest.raises(MeshError) as caught:
        to_simplex(V, F, corner_edge=np.full(F.size, -1))
    assert caught.value.kind == "malformed"


def test_corner_edge_reaches_the_general_simplex_pass():
    V, F = small_cap()
    sm = to_simplex(V, F)
    with pytest.raises(MeshError) as caught:
        to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face,
                     corner_edge=np.full(sm.corner_verts.size, -1))
    assert caught.value.kind == "malformed"


def test_to_simplex_passes_every_refine_option():
    V, F = small_cap()
    for options in ({"method": CENTER_OF_MASS}, {"w": 0.3}, {"tolerance": 1e-3}, {}):
        unrefined = to_simplex(V, F, **options)
        refined = to_simplex(V, F, refine=2, **options)
        expected = refine_simplex(V, unrefined.topology, P0=unrefined.points, iterations=2, **options)[0]
        np.testing.assert_array_equal(refined.points, expected)
        assert not np.array_equal(refined.points, unrefined.points)


def test_to_simplex_tolerance_stops_refinement():
    V, F = small_cap()
    assert np.array_equal(to_simplex(V, F, refine=3, tolerance=1e9).points, to_simplex(V, F).points)


def test_to_triangles_passes_every_refine_option():
    V, F = small_cap()
    sm = to_simplex(V, F)
    P = sm.points + 0.01 * np.sin(np.arange(sm.points.size)).reshape(-1, 3)
    args = (P, sm.corner_verts, sm.face_offsets, sm.lead_face)
    for options in ({"method": CENTER_OF_MASS}, {"w": 0.3}, {"sharpen": 0.5}, {"tolerance": 1e-3}, {}):
        unrefined = to_triangles(*args, **options)
        refined = to_triangles(*args, refine=2, **options)
        expected = refine_triangulation(P, unrefined.topology, V0=unrefined.vertices, iterations=2, **options)[0]
        np.testing.assert_array_equal(refined.vertices, expected)
        assert not np.array_equal(refined.vertices, unrefined.vertices)
    assert np.array_equal(to_triangles(*args, refine=3, tolerance=1e9).vertices, to_triangles(*args).vertices)
