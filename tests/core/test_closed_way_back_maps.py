# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The closed way back's lean passes (issue 13) against their plain definitions.

The corner edges' ends are gathered as whole int32 rows, the corner-edge check decides
{start, end} = {vertex, next vertex} by one comparison and a sum, the dual corner edges are the
corner edges at the triangle corners shifted by one, and face_groups copies a run of
consecutive faces as one block: each must give exactly what the plain formula gives.
"""

import dataclasses

import numpy as np
import pytest

from simplex_dual.core import DualTopology, to_simplex, to_triangles
from simplex_dual.core import dual_attributes as da
from simplex_dual.core.attributes import PolygonMesh
from simplex_dual.core.dual_geometry import face_groups
from simplex_dual.core.generators import icosphere, torus_grid
from simplex_dual.core.topology import corner_cycles, face_offsets_of_triangles


def simplex_mesh(V, F):
    """A closed simplex mesh (PolygonMesh with its edges) and its corner edges, as Blender holds them."""
    forward = da.convert(PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F))), da.TO_SIMPLEX)
    return forward.mesh, np.asarray(forward.corner_edge)


@pytest.mark.parametrize("layout", ["int32", "int64", "int32 columns swapped (a strided view)"])
def test_corner_edge_ends_are_the_rows_of_the_corners_edges(layout):
    """A plausible bug: the int64 view of int32 rows reading the two ends the wrong way round."""
    rng = np.random.default_rng(3)
    edges = rng.integers(0, 1000, size=(50, 2))
    edges = {"int32": edges.astype(np.int32), "int64": edges,
             "int32 columns swapped (a strided view)": edges.astype(np.int32)[:, ::-1]}[layout]
    corner_edge = rng.integers(0, 50, size=200).astype(np.int32)
    ends = da.corner_edge_ends(edges, corner_edge)
    assert ends.dtype == edges.dtype and ends.shape == (200, 2)
    np.testing.assert_array_equal(ends, edges[corner_edge])


def refused_faces(mesh, edges, corner_edge):
    with pytest.raises(da.MeshError, match="faces whose corner edges disagree") as info:
        da.check_corner_edges(mesh.corner_verts, mesh.face_offsets, edges, corner_edge)
    assert info.value.domain == "FACE"
    return info.value.indices.tolist()


@pytest.mark.parametrize("index_type", [np.int32, np.int64])
def test_the_corner_edge_check_refuses_exactly_the_faces_of_wrong_corners(index_type):
    """Each way a corner's edge can be wrong: the right start and a wrong end, the next vertex as
    start and a wrong end, neither end; a reversed edge is the same edge (accepted)."""
    mesh, corner_edge = simplex_mesh(*icosphere(1))
    cv, offsets = mesh.corner_verts.astype(index_type), mesh.face_offsets.astype(index_type)
    edges = np.array(mesh.edges, dtype=index_type)
    following = cv[corner_cycles(offsets)[1]]
    da.check_corner_edges(cv, offsets, edges, corner_edge)                        # as made: accepted
    reversed_edges = edges[:, ::-1].copy()
    da.check_corner_edges(cv, offsets, reversed_edges, corner_edge)              # every edge reversed
    face_of_corner = np.repeat(np.arange(len(offsets) - 1), np.diff(offsets))
    for corner, (start, end) in {5: ("vertex", "other"), 17: ("next", "other"), 40: ("other", "other"),
                                 63: ("vertex", "vertex")}.items():
        wrong = edges.copy()
        ends = {"vertex": cv[corner], "next": following[corner], "other": cv[corner] + 1000}
        wrong[corner_edge[corner]] = [ends[start], ends[end] + (start == end == "vertex")]
        # the two corners of that edge are refused, nothing else
        both = np.flatnonzero(corner_edge == corner_edge[corner])
        assert refused_faces(mesh, wrong, corner_edge) == sorted(set(face_of_corner[both].tolist()))


def test_an_int64_end_off_by_2_to_the_32_is_refused():
    """{start, end} = {vertex, next} is decided by start and the sums; summed in int32, an int64 end
    2**32 away from the next vertex would wrap onto it and pass."""
    mesh, corner_edge = simplex_mesh(*icosphere(1))
    cv = mesh.corner_verts.astype(np.int32)
    offsets = mesh.face_offsets.astype(np.int32)
    edges = np.array(mesh.edges, dtype=np.int64)
    corner = 8
    following = cv[corner_cycles(offsets)[1]]
    edges[corner_edge[corner]] = [cv[corner], following[corner] + 2 ** 32]
    with pytest.raises(da.MeshError, match="faces whose corner edges disagree"):
        da.check_corner_edges(cv, offsets, edges, corner_edge)


@pytest.mark.parametrize("name", ["icosphere", "torus"])
def test_the_closed_dual_corner_edges_are_the_edges_entering_the_corners(name):
    """Triangulation corner (i, k) gets the simplex edge entering its simplex corner (in face
    triangles[i, k]): derived from the triangle corners shifted by one (the topology's table)
    or gathered through the previous corners (no table): both are that edge (a plausible bug:
    the shift the wrong way round, giving the edge leaving the corner instead)."""
    V, F = {"icosphere": icosphere(2), "torus": torus_grid(10, 6)}[name]
    mesh, corner_edge = simplex_mesh(V, F)
    back = da.convert(mesh, da.TO_TRIANGLES, corner_edge=corner_edge)
    elements, topology = back.elements, back.elements.topology
    assert topology.triangle_corners is not None          # the closed maps with the topology's table
    previous_corner = corner_cycles(mesh.face_offsets)[2]
    np.testing.assert_array_equal(elements.corner_edge, corner_edge[previous_corner[elements.corner_source]])
    fields = {f.name: getattr(topology, f.name) for f in dataclasses.fields(topology)}
    fields["triangle_corners"] = None
    without = da.closed_triangle_elements(type(topology)(**fields), np.asarray(mesh.edges), corner_edge,
                                          np.empty(0, np.int64), check=True)
    for field in ("corner_source", "corner_edge", "edges"):
        np.testing.assert_array_equal(getattr(without, field), getattr(elements, field), err_msg=field)


def test_a_run_of_consecutive_faces_gives_the_row_by_row_table():
    """An icosphere's simplex mesh has its 12 pentagons first: its hexagons are one run, copied as
    a block; the same faces given out of run (every other one, a subset with a gap, or spanning
    as many ids as a run but with a repeat) take the gathers: every table is each member's
    corners in order."""
    mesh, _ = simplex_mesh(*icosphere(2))
    topology = DualTopology.from_simplex(mesh.corner_verts, mesh.face_offsets, len(mesh.points))
    offsets, cv = topology.face_offsets, topology.face_corner_verts
    N = topology.n_vertices
    for faces in (np.arange(N), np.arange(12, N), np.arange(0, N, 2), np.r_[3:40, 50:N], np.r_[12, 14, 14, 15]):
        groups = face_groups(topology, faces)
        assert sum(members.size for members, _ in groups) == faces.size
        for members, corners in groups:
            assert corners.dtype == np.intp and corners.flags.c_contiguous
            expected = np.array([cv[offsets[f]:offsets[f + 1]] for f in members]).T
            np.testing.assert_array_equal(corners, expected)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_faces_in_runs_and_scattered_give_the_same_points_bit_for_bit(dtype):
    """An icosphere's simplex mesh (12 pentagons, then the hexagons: two runs of faces, solved
    into slices) and the same mesh with its faces shuffled (the groups gathered and scattered),
    each triangle keeping its lead face: every vertex comes out bit for bit the same (a plausible
    bug: a run's results written one face off, or the neighbour means read at the wrong faces)."""
    V, F = icosphere(3)
    sm = to_simplex(V.astype(dtype), F)
    offsets, cv = np.asarray(sm.face_offsets), np.asarray(sm.corner_verts)
    N = len(offsets) - 1
    new_index = np.random.default_rng(7).permutation(N)          # face j becomes face new_index[j]
    old_order = np.argsort(new_index)
    sizes = np.diff(offsets)[old_order]
    shuffled = np.concatenate([cv[offsets[j]:offsets[j + 1]] for j in old_order])
    shuffled_offsets = np.concatenate([[0], np.cumsum(sizes)])
    lead = np.where(sm.lead_face >= 0, new_index[sm.lead_face], -1)
    plain = to_triangles(sm.points, cv, offsets, sm.lead_face)
    moved = to_triangles(sm.points, shuffled, shuffled_offsets, lead)
    assert plain.vertices.dtype == moved.vertices.dtype == dtype
    np.testing.assert_array_equal(moved.triangles, new_index[plain.triangles])
    assert np.array_equal(moved.vertices[new_index], plain.vertices)
