# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""Every refusal of the core's topology, exactly: kind, domain, offending indices and the sentence.

The messages are what a user reads (the batch command prints them, the operator reports them,
Select Problems selects the indices), so each is pinned as a whole: a refusal that names the
wrong elements, the wrong domain or a garbled sentence fails here. Each input is built to
trip one check only, next to a valid input at the edge of the same check (index 0 and n - 1,
faces of exactly 3 corners), which must pass.
"""

import numpy as np
import pytest

from simplex_dual.core import DualTopology, MeshError, mesh_statistics, to_simplex, to_triangles
from simplex_dual.core.errors import refuse_edges, refuse_if
from simplex_dual.core.generators import icosphere, open_cap
from simplex_dual.core.topology import (
    check_polygons,
    face_offsets_of_triangles,
    half_edges,
    twins_from_corner_edges,
    vertex_rings,
)


def triangles(F):
    F = np.asarray(F)
    return F.ravel(), face_offsets_of_triangles(len(F))


def rings(F, n):
    corner_verts, offsets = triangles(F)
    return vertex_rings(corner_verts, half_edges(corner_verts, offsets, n), n)


def two_tetrahedra_sharing_a_vertex():
    """Closed fans that meet at vertex 0: every edge has two faces, vertex 0 has two rings."""
    return [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3], [0, 5, 4], [0, 4, 6], [0, 6, 5], [4, 5, 6]]


def simplex_without_boundary_corners():
    """An open cap's simplex mesh with its boundary corners taken out: midpoints meet midpoints."""
    sm = to_simplex(*open_cap(level=1, z_cut=0.5))
    corners = sm.topology.corner_vertex
    faces = [f[~np.isin(f, corners)] for f in np.split(sm.corner_verts, sm.face_offsets[1:-1])]
    return np.concatenate(faces), np.concatenate([[0], np.cumsum([len(f) for f in faces])]), len(sm.points)


ICOSAHEDRON = icosphere(0)
SIMPLEX = to_simplex(*ICOSAHEDRON)
CASES = {
    "offsets empty": (lambda: check_polygons([0, 1, 2], [], 3),
                      ("malformed", "FACE", [], "face offsets do not cover the corner array")),
    "offsets not from 0": (lambda: check_polygons([0, 1, 2], [1, 3], 3),
                           ("malformed", "FACE", [], "face offsets do not cover the corner array")),
    "offsets short of the corners": (lambda: check_polygons([0, 1, 2, 3], [0, 3], 4),
                                     ("malformed", "FACE", [], "face offsets do not cover the corner array")),
    "a face of 2 corners": (lambda: check_polygons([0, 1, 2, 2, 3, 3, 4, 5], [0, 3, 5, 8], 6),
                            ("degenerate_faces", "FACE", [1], "faces with fewer than 3 corners (1: 1)")),
    "indices -1 and n": (lambda: check_polygons([0, 1, 2, 0, -1, 2, 3, 4, 6, 1, 2, 5], [0, 3, 6, 9, 12], 6),
                         ("bad_indices", "FACE", [1, 2], "faces with vertex indices out of range (2: 1, 2)")),
    "index n at a face's first corner": (lambda: check_polygons([0, 1, 2, 6, 3, 4], [0, 3, 6], 6),
                                         ("bad_indices", "FACE", [1], "faces with vertex indices out of range (1: 1)")),
    "a vertex twice, mixed sizes": (
        lambda: check_polygons([0, 1, 2, 1, 2, 3, 2, 4, 5, 4, 0, 1, 2, 3], [0, 3, 7, 10, 14], 6),
        ("degenerate_faces", "FACE", [1, 2], "faces that use the same vertex twice (2: 1, 2)")),
    "a vertex twice, triangles only": (
        lambda: check_polygons([0, 1, 2, 3, 3, 1], [0, 3, 6], 4),
        ("degenerate_faces", "FACE", [1], "faces that use the same vertex twice (1: 1)")),
    "an edge of three faces": (lambda: half_edges(*triangles([[0, 1, 2], [1, 0, 3], [0, 1, 4]]), 5),
                               ("non_manifold_edges", "EDGE", [[0, 1]],
                                "edges shared by more than two faces (1: (0, 1))")),
    "two faces one way": (lambda: half_edges(*triangles([[0, 1, 2], [0, 1, 3]]), 4),
                          ("inconsistent_orientation", "EDGE", [[0, 1]],
                           "edges whose two faces disagree on orientation (1: (0, 1))")),
    "open fans at a vertex": (lambda: rings([[0, 1, 2], [0, 3, 4]], 5),
                              ("non_manifold_vertices", "VERT", [0],
                               "vertices where separate fans of faces meet (1: 0)")),
    "closed fans at a vertex": (lambda: rings(two_tetrahedra_sharing_a_vertex(), 7),
                                ("non_manifold_vertices", "VERT", [0],
                                 "vertices where separate fans of faces meet (1: 0)")),
    "corner edges: too few": (
        lambda: twins_from_corner_edges(np.array([0, 1, 2]), np.array([1, 2, 0]), np.array([0, 1])),
        ("malformed", "EDGE", [], "expected 3 non-negative corner edge indices")),
    "corner edges: negative": (
        lambda: twins_from_corner_edges(np.array([0, 1, 2]), np.array([1, 2, 0]), np.array([0, -1, 2])),
        ("malformed", "EDGE", [], "expected 3 non-negative corner edge indices")),
    "corner edges: not the corners' edge": (
        lambda: twins_from_corner_edges(np.array([0, 1, 2, 0, 2, 3]), np.array([1, 2, 0, 2, 3, 0]),
                                        np.array([0, 1, 2, 2, 0, 3])),
        ("malformed", "EDGE", [], "corner edges disagree with the corners' vertices")),
    "corner edges: same direction": (
        lambda: twins_from_corner_edges(np.array([0, 1, 2, 0, 1, 3]), np.array([1, 2, 0, 1, 3, 0]),
                                        np.array([0, 1, 2, 0, 4, 5])),
        ("inconsistent_orientation", "EDGE", [[0, 1]], "edges whose two faces disagree on orientation (1: (0, 1))")),
    "corner edges: three faces": (
        lambda: twins_from_corner_edges(np.array([0, 1, 2, 1, 0, 3, 0, 1, 4]), np.array([1, 2, 0, 0, 3, 1, 1, 4, 0]),
                                        np.array([0, 1, 2, 0, 3, 4, 0, 5, 6])),
        ("non_manifold_edges", "EDGE", [[0, 1]], "edges shared by more than two faces (1: (0, 1))")),
    "triangles of 4 corners": (lambda: DualTopology.from_triangles(np.zeros((2, 4), int)),
                               ("not_triangles", "FACE", [], "expected a non-empty (m, 3) integer triangle array")),
    "no triangles": (lambda: DualTopology.from_triangles(np.zeros((0, 3), int)),
                     ("not_triangles", "FACE", [], "expected a non-empty (m, 3) integer triangle array")),
    "float triangles": (lambda: DualTopology.from_triangles(np.zeros((2, 3))),
                        ("not_triangles", "FACE", [], "expected a non-empty (m, 3) integer triangle array")),
    "a triangulation read as a simplex mesh": (
        lambda: DualTopology.from_simplex(*triangles(ICOSAHEDRON[1]), len(ICOSAHEDRON[0])),
        ("not_3_connected", "VERT", list(range(12)), "vertices without exactly 3 neighbours (simplex meshes need 3, "
         "boundary corners 2) (12: 0, 1, 2, 3, 4, …)")),
    "one lone face": (lambda: DualTopology.from_simplex([0, 1, 2], [0, 3], 3),
                      ("bad_boundary", "VERT", [0, 1, 2],
                       "boundary vertices that do not alternate corner and midpoint (3: 0, 1, 2)")),
    "a boundary without corners": (
        lambda: DualTopology.from_simplex(*simplex_without_boundary_corners()),
        ("bad_boundary", "VERT", list(range(44, 56)),
         "boundary vertices that do not alternate corner and midpoint (12: 44, 45, 46, 47, 48, …)")),
    "too few vertices for the triangles": (lambda: to_simplex(ICOSAHEDRON[0][:-2], ICOSAHEDRON[1]),
                                           ("bad_indices", "FACE", [0, 3, 4, 6, 7, 8, 16, 17],
                                            "faces with vertex indices out of range (8: 0, 3, 4, 6, 7, …)")),
    "a vertex at NaN": (lambda: to_simplex(np.where(np.arange(12)[:, None] == 3, np.nan, ICOSAHEDRON[0]),
                                           ICOSAHEDRON[1]),
                        ("non_finite", "VERT", [3], "vertices with NaN or infinite coordinates (1: 3)")),
    "simplex points of 2 coordinates": (lambda: to_triangles(SIMPLEX.points[:, :2], SIMPLEX.corner_verts,
                                                             SIMPLEX.face_offsets),
                                        ("bad_points", "VERT", [], "expected (20, 3) points coordinates, got (20, 2)")),
    "simplex points flat": (lambda: to_triangles(SIMPLEX.points.ravel(), SIMPLEX.corner_verts, SIMPLEX.face_offsets),
                            ("bad_points", "VERT", [], "expected (n, 3) points, got shape (60,)")),
    "a simplex point at infinity": (lambda: to_triangles(np.where(np.arange(20)[:, None] == 5, np.inf, SIMPLEX.points),
                                                         SIMPLEX.corner_verts, SIMPLEX.face_offsets),
                                    ("non_finite", "VERT", [5], "points with NaN or infinite coordinates (1: 5)")),
    "more than five named": (lambda: refuse_if(np.arange(8) > 1, "k", "things"),
                             ("k", "VERT", [2, 3, 4, 5, 6, 7], "things (6: 2, 3, 4, 5, 6, …)")),
    "exactly five named, by index": (lambda: refuse_if(np.array([3, 1, 4, 1, 5]), "k", "things", "EDGE"),
                                     ("k", "EDGE", [3, 1, 4, 1, 5], "things (5: 3, 1, 4, 1, 5)")),
    "float indices": (lambda: refuse_if(np.array([2.0, 7.0]), "k", "things", "FACE"),
                      ("k", "FACE", [2, 7], "things (2: 2, 7)")),
    "edge pairs": (lambda: refuse_edges([[0, 1], [2, 3]], "k", "pairs"),
                   ("k", "EDGE", [[0, 1], [2, 3]], "pairs (2: (0, 1), (2, 3))")),
    "six edge pairs": (lambda: refuse_edges(np.arange(12.0).reshape(6, 2), "k", "pairs"),
                       ("k", "EDGE", np.arange(12).reshape(6, 2).tolist(),
                        "pairs (6: (0, 1), (2, 3), (4, 5), (6, 7), (8, 9), …)")),
}


@pytest.mark.parametrize("name", list(CASES))
def test_refusal_names_kind_domain_elements_and_says_so(name):
    make, (kind, domain, indices, message) = CASES[name]
    with pytest.raises(MeshError) as info:
        make()
    error = info.value
    assert (error.kind, error.domain, str(error)) == (kind, domain, message)
    assert error.indices.dtype == np.int64
    np.testing.assert_array_equal(error.indices, np.asarray(indices, dtype=np.int64).reshape(error.indices.shape))
    assert error.indices.size == np.asarray(indices).size
    assert isinstance(error, ValueError) and error.args == (message,)


def test_nothing_flagged_raises_nothing():
    refuse_if(np.zeros(4, dtype=bool), "k", "things")
    refuse_if(np.zeros(0, dtype=np.int64), "k", "things")
    refuse_edges(np.zeros((0, 2)), "k", "pairs")


def test_valid_edges_of_each_check_pass():
    """Index 0 and n - 1 are in range; 3 corners are enough; a quad and a triangle mix."""
    corner_verts, offsets = check_polygons([0, 1, 5, 5, 1, 2, 3], [0, 3, 7], 6)
    assert corner_verts.dtype == offsets.dtype == np.int64
    np.testing.assert_array_equal(corner_verts, [0, 1, 5, 5, 1, 2, 3])
    np.testing.assert_array_equal(offsets, [0, 3, 7])
    corner_verts, offsets = check_polygons(np.array([[0, 1, 2]], dtype=np.int32), np.array([0, 3], np.int32), 3)
    assert corner_verts.dtype == offsets.dtype == np.int64 and corner_verts.shape == (3,)


def test_mesh_error_defaults():
    error = MeshError("kind", "a sentence")
    assert (error.kind, error.domain, str(error)) == ("kind", "VERT", "a sentence")
    assert error.indices.dtype == np.int64 and error.indices.shape == (0,)


def test_a_simplex_mesh_without_faces_is_refused_as_empty():
    with pytest.raises(MeshError) as info:
        DualTopology.from_simplex(np.zeros(0, np.int64), [0], 4)
    assert (info.value.kind, str(info.value)) == ("empty", "the simplex mesh has no faces")


def test_statistics_of_a_mesh_without_faces():
    assert mesh_statistics(3, np.zeros(0, np.int64), np.zeros(1, np.int64))["faces"] == 0


def test_a_loose_simplex_point_may_be_anything_and_is_counted():
    """Only the points some face uses are checked: a loose one at NaN is left out and counted."""
    points = np.concatenate([SIMPLEX.points, [[np.nan, np.nan, np.nan]]])
    tm = to_triangles(points, SIMPLEX.corner_verts, SIMPLEX.face_offsets, np.append(SIMPLEX.lead_face, -1))
    assert tm.dropped_vertices == 1 and tm.topology.n_simplex_vertices == 21 and np.isfinite(tm.vertices).all()
    np.testing.assert_array_equal(tm.triangles, ICOSAHEDRON[1])
    np.testing.assert_array_equal(tm.source_vertex, np.arange(20))
