# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""mesh_statistics, every key of its answer, on meshes that each take one of its branches.

``simplex_dual inspect`` prints this dict and the sidebar shows it, so each figure (and the
index arrays that Select Problems selects) is pinned exactly, with its type.
"""

import numpy as np
import pytest

from simplex_dual.core import DualTopology, mesh_statistics, to_simplex
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components
from simplex_dual.core.mesh_stats import connected_components
from simplex_dual.core.topology import face_offsets_of_triangles


def triangles(F):
    F = np.asarray(F)
    return F.ravel(), face_offsets_of_triangles(len(F))


def quad_torus(nu=6, nv=4):
    idx = np.arange(nu * nv).reshape(nu, nv)
    a, b = idx, np.roll(idx, -1, 0)
    corner_verts = np.stack([a, b, np.roll(b, -1, 1), np.roll(idx, -1, 1)], -1).reshape(-1)
    return nu * nv, corner_verts, np.arange(0, corner_verts.size + 1, 4)


def flipped_icosahedron():
    F = icosphere(0)[1].copy()
    F[3] = F[3, ::-1]
    return (12, *triangles(F))


CUBE = (8, np.array([0, 1, 2, 3, 4, 7, 6, 5, 0, 4, 5, 1, 1, 5, 6, 2, 2, 6, 7, 3, 3, 7, 4, 0]), np.arange(0, 25, 4))
SIMPLEX_OF_CAP = to_simplex(*open_cap(level=1, z_cut=0.5))
BOTH = two_components()
MANIFOLD = dict(non_manifold_edges=0, non_manifold_vertices=0, inconsistent_edges=0, problem_edges=[],
                problem_vertices=[])
CASES = {
    "malformed offsets": ((4, [0, 1, 2, 3], [0, 3]), dict(
        vertices=4, faces=1, kind="other", why="face offsets do not cover the corner array", edges=0, components=0,
        boundary_loops=0, genus=None, euler=None, non_manifold_edges=0, non_manifold_vertices=0, loose_vertices=0,
        problem_edges=[], problem_vertices=[], dual=None)),
    "icosahedron and a loose vertex": ((13, *triangles(icosphere(0)[1])), dict(
        vertices=13, faces=20, edges=30, components=1, boundary_loops=0, euler=2, genus=0, loose_vertices=1,
        dual=None, kind="triangulation", why="", **MANIFOLD)),
    "open tube": ((30, *triangles(torus_grid(6, 4, closed_v=False)[1])), dict(
        vertices=30, faces=48, edges=78, components=1, boundary_loops=2, euler=0, genus=0, loose_vertices=0,
        dual=None, kind="triangulation", why="", **MANIFOLD)),
    "two triangles": ((4, *triangles([[0, 1, 2], [2, 1, 3]])), dict(
        vertices=4, faces=2, edges=5, components=1, boundary_loops=1, euler=1, genus=0, loose_vertices=0,
        dual=None, kind="triangulation", why="", **MANIFOLD)),
    "sphere and torus": ((len(BOTH[0]), *triangles(BOTH[1])), dict(
        vertices=290, faces=576, edges=864, components=2, boundary_loops=0, euler=2, genus=1, loose_vertices=0,
        dual=None, kind="triangulation", why="", **MANIFOLD)),
    "an edge of three faces": ((5, *triangles([[0, 1, 2], [1, 0, 3], [0, 1, 4]])), dict(
        vertices=5, faces=3, edges=7, components=1, boundary_loops=1, euler=1, genus=None, non_manifold_edges=1,
        non_manifold_vertices=0, inconsistent_edges=0, loose_vertices=0, problem_edges=[[0, 1]], problem_vertices=[],
        dual=None, kind="other", why="not a manifold with consistent orientation")),
    "a flipped triangle": (flipped_icosahedron(), dict(
        vertices=12, faces=20, edges=30, components=1, boundary_loops=0, euler=2, genus=None, non_manifold_edges=0,
        non_manifold_vertices=0, inconsistent_edges=3, loose_vertices=0, problem_edges=[[0, 7], [0, 10], [7, 10]],
        problem_vertices=[], dual=None, kind="other", why="not a manifold with consistent orientation")),
    "two tetrahedra at a vertex": ((7, *triangles([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3], [0, 5, 4], [0, 4, 6],
                                                  [0, 6, 5], [4, 5, 6]])), dict(
        vertices=7, faces=8, edges=12, components=1, boundary_loops=0, euler=3, genus=None, non_manifold_edges=0,
        non_manifold_vertices=1, inconsistent_edges=0, loose_vertices=0, problem_edges=[], problem_vertices=[0],
        dual=None, kind="other", why="not a manifold with consistent orientation")),
    "simplex mesh of a cap": ((len(SIMPLEX_OF_CAP.points), SIMPLEX_OF_CAP.corner_verts, SIMPLEX_OF_CAP.face_offsets),
                              dict(vertices=68, faces=29, edges=96, components=1, boundary_loops=1, euler=1, genus=0,
                                   loose_vertices=0, dual=DualTopology, kind="simplex", why="", **MANIFOLD)),
    "cube of quads": (CUBE, dict(vertices=8, faces=6, edges=12, components=1, boundary_loops=0, euler=2, genus=0,
                                 loose_vertices=0, dual=DualTopology, kind="simplex", why="", **MANIFOLD)),
    "torus of quads": (quad_torus(), dict(
        vertices=24, faces=24, edges=48, components=1, boundary_loops=0, euler=0, genus=1, loose_vertices=0,
        dual=None, kind="other", why="faces are not all triangles; not a simplex mesh: vertices without exactly 3 "
        "neighbours (simplex meshes need 3, boundary corners 2) (24: 0, 1, 2, 3, 4, …)", **MANIFOLD)),
}


@pytest.mark.parametrize("name", list(CASES))
def test_statistics(name):
    (n, corner_verts, offsets), expected = CASES[name]
    stats = mesh_statistics(n, np.asarray(corner_verts), np.asarray(offsets))
    assert set(stats) == set(expected)
    for key, value in expected.items():
        got = stats[key]
        if key in ("problem_edges", "problem_vertices"):
            assert got.dtype == np.int64 and got.shape == np.asarray(value, dtype=np.int64).reshape(
                (-1, 2) if key == "problem_edges" else (-1,)).shape, (key, got)
            np.testing.assert_array_equal(got.reshape(-1), np.asarray(value).reshape(-1))
        elif key == "dual":
            assert (got is None) if value is None else isinstance(got, value), key
        else:
            assert got == value and type(got) is type(value), (key, got, value)
    if expected["dual"] is DualTopology:
        assert stats["dual"].n_vertices == stats["faces"] and stats["dual"].n_simplex_vertices == stats["vertices"]


def test_connected_components_labels_are_dense_and_ordered():
    edges = np.array([[4, 5], [0, 2], [2, 6], [5, 7]])
    labels = connected_components(8, edges)
    assert labels.dtype == np.int64
    np.testing.assert_array_equal(labels, [0, 1, 0, 2, 3, 3, 0, 3])   # 1 and 3 alone; by smallest member
    chain = np.stack([np.arange(63, 0, -1), np.arange(62, -1, -1)], axis=1)  # one long path, worst order
    np.testing.assert_array_equal(connected_components(64, chain), np.zeros(64))
    np.testing.assert_array_equal(connected_components(3, np.zeros((0, 2), np.int64)), [0, 1, 2])
