# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""core.repair pinned exactly: every note's whole sentence (singular, plural, the first five
and "…"), the new element order of a split, attributes keeping their domain and type, the
majority rule on a tie, and a clean mesh coming back untouched, EDGE attributes included."""

import numpy as np

from simplex_dual.core.attributes import Attribute, PolygonMesh
from simplex_dual.core.generators import mobius_band
from simplex_dual.core.repair import repair

POINTS = np.random.default_rng(0).random((12, 3))


def mesh_of(points, faces, attributes=None, edges=None):
    cv = np.array([v for f in faces for v in f], dtype=np.int64)
    offsets = np.concatenate([[0], np.cumsum([len(f) for f in faces])]).astype(np.int64)
    return PolygonMesh(np.asarray(points, dtype=np.float64), cv, offsets, edges, attributes or {})


def test_notes_name_the_first_five_and_say_when_there_are_more():
    six = [[0, 0, 1], [1, 2, 2], [3, 3, 3], [0, 1], [4, 5, 4], [6, 6, 7], [0, 1, 2], [0, 2, 3]]
    assert repair(mesh_of(POINTS, six))[1] == [
        "removed 6 degenerate faces (fewer than 3 corners or a vertex used twice: faces 0, 1, 2, 3, 4, …)",
        "dropped 8 loose vertices (in no face: vertices 4, 5, 6, 7, 8, …)"]
    five = [[0, 0, 1], [1, 2, 2], [3, 3, 3], [0, 1], [4, 5, 4], [0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5],
            [0, 5, 6], [0, 6, 7], [0, 7, 8], [0, 8, 9], [0, 9, 10], [0, 10, 11]]
    assert repair(mesh_of(POINTS, five))[1] == [
        "removed 5 degenerate faces (fewer than 3 corners or a vertex used twice: faces 0, 1, 2, 3, 4)"]
    one = [[0, 1, 2], [0, 2, 3], [3, 3, 1]]
    assert repair(mesh_of(POINTS[:4], one))[1] == [
        "removed 1 degenerate face (fewer than 3 corners or a vertex used twice: face 2)"]
    copies = [[0, 1, 2], [2, 1, 0], [1, 2, 0], [0, 2, 1], [2, 0, 1], [0, 1, 2], [1, 0, 2], [0, 2, 3]]
    assert repair(mesh_of(POINTS[:4], copies))[1] == [
        "removed 6 duplicate faces (faces 1 repeats 0, 2 repeats 0, 3 repeats 0, 4 repeats 0, 5 repeats 0, …)"]
    assert repair(mesh_of(POINTS[:4], copies[:2] + copies[-1:]))[1] == ["removed 1 duplicate face (face 1 repeats 0)"]
    assert repair(mesh_of(POINTS[:5], [[0, 1, 2], [0, 2, 3]]))[1] == [
        "dropped 1 loose vertex (in no face: vertex 4)"]


def test_a_tie_keeps_the_orientation_of_face_zero():
    """Faces 0 and 2 agree, 1 and 3 disagree with them: two against two."""
    repaired, notes = repair(mesh_of(POINTS[:6], [[0, 1, 2], [2, 3, 1], [3, 4, 2], [2, 5, 4]]))
    assert notes == ["reversed 2 faces to orient 1 component consistently (faces 1, 3)"]
    assert repaired.corner_verts.tolist() == [0, 1, 2, 2, 1, 3, 3, 4, 2, 2, 4, 5]   # first corners kept


def test_non_orientable_components_are_left_in_the_singular_and_plural():
    V, F = mobius_band(8, 2)
    one = mesh_of(V, F.tolist())
    repaired, notes = repair(one)
    assert notes == ["left 1 non-orientable component as it is (faces 0, 1, 2, 3, 4, …)"]
    assert repaired.corner_verts is one.corner_verts
    two = mesh_of(np.concatenate([V, V + 5]), np.concatenate([F, F + len(V)]).tolist())
    assert repair(two)[1] == ["left 2 non-orientable components as they are (faces 0, 1, 2, 3, 4, …)"]


def test_splitting_orders_the_copies_and_attributes_keep_domain_and_type():
    """Edge (0, 1) has three faces; vertex 0 is also a bowtie: every face is its own fan at 0,
    faces 0, 2 and 3 at 1; vertex 7 is loose."""
    faces = [[0, 1, 2], [0, 3, 4], [1, 0, 5], [0, 1, 6]]
    edges = np.array([[0, 1], [1, 2], [2, 0], [0, 3], [3, 4], [4, 0], [0, 5], [5, 1], [1, 6], [6, 0]])
    attributes = {"w": Attribute("POINT", "FLOAT", np.arange(8, dtype=np.float32)),
                  "g": Attribute("FACE", "INT", np.arange(4, dtype=np.int32)),
                  "k": Attribute("CORNER", "INT8", np.arange(12, dtype=np.int8)),
                  "e1": Attribute("EDGE", "INT", np.arange(10, dtype=np.int32)),
                  "e2": Attribute("EDGE", "FLOAT", np.zeros(10, np.float32))}
    points = np.random.default_rng(1).random((8, 3))
    repaired, notes = repair(mesh_of(points, faces, attributes, edges))
    assert notes == ["split 2 non-manifold vertices into 7, one per fan of faces (vertices 0, 1)",
                     "opened 1 edge shared by more than two faces into boundaries",
                     "dropped 1 loose vertex (in no face: vertex 7)",
                     "dropped the EDGE attributes e1, e2 (the edges change)"]
    # copies after the originals, by vertex, then by the fan's first corner; the loose vertex 7 gone
    assert repaired.corner_verts.tolist() == [0, 1, 2, 7, 3, 4, 10, 8, 5, 9, 11, 6]
    np.testing.assert_array_equal(repaired.points, points[[0, 1, 2, 3, 4, 5, 6, 0, 0, 0, 1, 1]])
    assert repaired.edges is None
    got = {name: (a.domain, a.data_type, a.values.tolist()) for name, a in repaired.attributes.items()}
    assert got == {"w": ("POINT", "FLOAT", [0, 1, 2, 3, 4, 5, 6, 0, 0, 0, 1, 1]),
                   "g": ("FACE", "INT", [0, 1, 2, 3]), "k": ("CORNER", "INT8", list(range(12)))}


def test_removed_and_reversed_faces_take_their_attributes_with_them():
    faces = [[0, 1, 2], [0, 0, 3], [2, 3, 1], [1, 2, 0]]            # face 1 degenerate, 3 repeats 0, 2 reversed
    attributes = {"g": Attribute("FACE", "INT8", np.int8([10, 11, 12, 13])),
                  "k": Attribute("CORNER", "INT", np.arange(12, dtype=np.int32)),
                  "w": Attribute("POINT", "FLOAT", np.float32([0, 1, 2, 3]))}
    repaired, notes = repair(mesh_of(POINTS[:4], faces, attributes))
    assert notes == ["removed 1 degenerate face (fewer than 3 corners or a vertex used twice: face 1)",
                     "removed 1 duplicate face (face 3 repeats 0)",
                     "reversed 1 face to orient 1 component consistently (face 2)"]
    assert repaired.corner_verts.tolist() == [0, 1, 2, 2, 1, 3]
    got = {name: (a.domain, a.data_type, a.values.tolist()) for name, a in repaired.attributes.items()}
    assert got == {"g": ("FACE", "INT8", [10, 12]), "k": ("CORNER", "INT", [0, 1, 2, 6, 8, 7]),
                   "w": ("POINT", "FLOAT", [0, 1, 2, 3])}


def test_a_clean_mesh_comes_back_with_its_edges_and_edge_attributes():
    edges = np.array([[0, 1], [1, 2], [2, 0], [2, 3], [3, 0]])
    attributes = {"e": Attribute("EDGE", "INT", np.arange(5, dtype=np.int32)),
                  "w": Attribute("POINT", "FLOAT", np.float32([0, 1, 2, 3]))}
    mesh = mesh_of(POINTS[:4], [[0, 1, 2], [0, 2, 3]], attributes, edges)
    repaired, notes = repair(mesh)
    assert notes == []
    assert repaired.edges is mesh.edges and repaired.points is mesh.points
    assert repaired.attributes == mesh.attributes and repaired.attributes is not mesh.attributes


def test_more_notes_and_orders():
    five = [[0, 1, 2], [2, 1, 0], [1, 2, 0], [0, 2, 1], [2, 0, 1], [0, 1, 2], [0, 2, 3]]
    assert repair(mesh_of(POINTS[:4], five))[1] == [
        "removed 5 duplicate faces (faces 1 repeats 0, 2 repeats 0, 3 repeats 0, 4 repeats 0, 5 repeats 0)"]
    assert repair(mesh_of(POINTS[:5], [[0, 1, 2], [0, 3, 4]]))[1] == [
        "split 1 non-manifold vertex into 2, one per fan of faces (vertex 0)"]
    corners = {"k": Attribute("CORNER", "INT", np.arange(10, dtype=np.int32))}
    repaired, notes = repair(mesh_of(POINTS[:6], [[0, 1, 2], [1, 2, 3, 4], [0, 2, 5]], corners))   # a quad at corner 3
    assert notes == ["reversed 1 face to orient 1 component consistently (face 1)"]
    assert repaired.corner_verts.tolist() == [0, 1, 2, 1, 4, 3, 2, 0, 2, 5]
    assert repaired.attributes["k"].values.tolist() == [0, 1, 2, 3, 6, 5, 4, 7, 8, 9]
    repaired, notes = repair(mesh_of(POINTS[:8], [[0, 1, 2], [1, 2, 3], [4, 5, 6], [5, 6, 7]]))
    assert notes == ["reversed 2 faces to orient 2 components consistently (faces 1, 3)"]
    assert repaired.corner_verts.tolist() == [0, 1, 2, 1, 3, 2, 4, 5, 6, 5, 7, 6]
    repaired, notes = repair(mesh_of(POINTS[:3], [[0, 0, 1], [1, 2, 2]]))          # nothing left
    assert notes == ["removed 2 degenerate faces (fewer than 3 corners or a vertex used twice: faces 0, 1)",
                     "dropped 3 loose vertices (in no face: vertices 0, 1, 2)"]
    assert repaired.points.shape == (0, 3) and repaired.face_offsets.tolist() == [0]
