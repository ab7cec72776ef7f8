# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""core.repair: explicit repair of degenerate, duplicate, misoriented, non-manifold and loose elements."""

import numpy as np
import pytest

from simplex_dual.core import MeshError, mesh_statistics, to_simplex
from simplex_dual.core.attributes import Attribute, PolygonMesh
from simplex_dual.core.generators import icosphere, torus_grid
from simplex_dual.core.repair import repair
from simplex_dual.core.topology import half_edges


def polygon_mesh(points, faces, attributes=None):
    cv = np.array([i for f in faces for i in f], dtype=np.int64)
    offsets = np.concatenate([[0], np.cumsum([len(f) for f in faces])]).astype(np.int64)
    return PolygonMesh(np.asarray(points, dtype=np.float64), cv, offsets, None, attributes or {})


def faces_of(mesh):
    return [mesh.corner_verts[a:b].tolist() for a, b in zip(mesh.face_offsets[:-1], mesh.face_offsets[1:])]


def same_cycle(a, b):
    """Whether polygon b is polygon a, possibly starting at another corner (same orientation)."""
    k = a.index(b[0]) if b[0] in a else -1
    return k >= 0 and a[k:] + a[:k] == b


def bowtie_grid(n=12):
    """A height-field scan (n x n grid, triangulated) with two holes that leave bowtie vertices.

    Removing the two triangles of one grid square on each side of a vertex's diagonal leaves
    two fans touching at that vertex only.
    """
    u, v = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n), indexing="ij")
    z = 0.15 * np.sin(3 * u) * np.cos(2 * v)
    V = np.stack([u, v, z], -1).reshape(-1, 3)
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    cells = (n - 1) ** 2
    removed = []
    for i, j in ((3, 3), (7, 6)):  # around vertex (i+1, j+1): drop squares (i+1, j) and (i, j+1)
        for square in ((i + 1) * (n - 1) + j, i * (n - 1) + j + 1):
            removed += [square, square + cells]
    keep = np.setdiff1d(np.arange(len(F)), removed)
    return V, F[keep], [idx[4, 4], idx[8, 7]]


def test_bowtie_vertices_are_split_one_copy_per_fan_and_attributes_follow():
    V, F, bowties = bowtie_grid()
    n = len(V)
    mesh = polygon_mesh(V, F, {"height": Attribute("POINT", "FLOAT", V[:, 2].astype(np.float32)),
                               "id": Attribute("FACE", "INT", np.arange(len(F), dtype=np.int32))})
    with pytest.raises(MeshError) as info:
        to_simplex(V, F)
    assert info.value.kind == "non_manifold_vertices" and sorted(info.value.indices.tolist()) == sorted(bowties)
    repaired, notes = repair(mesh)
    assert notes == [f"split 2 non-manifold vertices into 4, one per fan of faces (vertices {min(bowties)}, "
                     f"{max(bowties)})"]
    assert len(repaired.points) == n + 2
    np.testing.assert_array_equal(repaired.points[:n], V)               # originals stay where they were
    np.testing.assert_array_equal(repaired.points[n:], V[sorted(bowties)])  # copies after, by vertex
    np.testing.assert_array_equal(repaired.attributes["height"].values[n:], V[sorted(bowties), 2].astype(np.float32))
    np.testing.assert_array_equal(repaired.attributes["id"].values, np.arange(len(F)))
    copy_of = np.concatenate([np.arange(n), sorted(bowties)])
    np.testing.assert_array_equal(copy_of[repaired.corner_verts], F.ravel())  # same faces, same corners
    sm = to_simplex(repaired.points, repaired.corner_verts.reshape(-1, 3))      # convertible now
    assert sm.points.shape[0] >= len(F)


def test_degenerate_and_duplicate_faces_are_removed_first_occurrence_kept():
    V, F = icosphere(1)
    faces = F.tolist() + [F[3][::-1].tolist(), [0, 0, 1], [5, 6], F[7][[1, 2, 0]].tolist()]
    uv = np.arange(2 * sum(len(f) for f in faces), dtype=np.float32).reshape(-1, 2)
    mesh = polygon_mesh(V, faces, {"uv": Attribute("CORNER", "FLOAT2", uv),
                                   "id": Attribute("FACE", "INT", np.arange(len(faces), dtype=np.int32))})
    repaired, notes = repair(mesh)
    assert notes == ["removed 2 degenerate faces (fewer than 3 corners or a vertex used twice: faces 81, 82)",
                     "removed 2 duplicate faces (faces 80 repeats 3, 83 repeats 7)"]
    assert faces_of(repaired) == F.tolist()
    np.testing.assert_array_equal(repaired.attributes["id"].values, np.arange(len(F)))
    np.testing.assert_array_equal(repaired.attributes["uv"].values, uv[:F.size])


def test_orientation_made_consistent_keeping_the_majority_and_first_corners():
    V, F = icosphere(2)
    rng = np.random.default_rng(5)
    flipped = rng.choice(len(F), 40, replace=False)
    faces = F.tolist()
    for f in flipped:
        faces[f] = faces[f][::-1]
    uv = np.arange(2 * F.size, dtype=np.float32).reshape(-1, 2)
    repaired, notes = repair(polygon_mesh(V, faces, {"uv": Attribute("CORNER", "FLOAT2", uv)}))
    assert len(notes) == 1 and notes[0].startswith("reversed 40 faces to orient 1 component consistently")
    result = faces_of(repaired)
    assert all(same_cycle(list(F[i]), result[i]) for i in range(len(F)))  # the majority's orientation
    assert all(result[f][0] == faces[f][0] for f in flipped)              # first corner kept
    half_edges(repaired.corner_verts, repaired.face_offsets, len(V))       # consistent: no refusal
    f = int(flipped[0])                                                   # corner values follow the corners
    expected = uv[3 * f:3 * f + 3][[0, 2, 1]]
    np.testing.assert_array_equal(repaired.attributes["uv"].values[3 * f:3 * f + 3], expected)


def test_minority_is_reversed_even_when_it_holds_face_zero():
    V, F = icosphere(1)
    faces = [list(f[::-1]) for f in F]
    faces[0] = list(F[0])
    repaired, notes = repair(polygon_mesh(V, faces))
    assert notes == ["reversed 1 face to orient 1 component consistently (face 0)"]
    assert same_cycle(list(F[0][::-1]), faces_of(repaired)[0])


def test_non_orientable_component_is_left_as_it_is():
    """A Moebius strip cannot be oriented: it is reported and left alone, and still refused later."""
    n = 12
    t = np.arange(n) * 2 * np.pi / n
    inner = np.stack([np.cos(t) * (1 - 0.2 * np.cos(t / 2)), np.sin(t) * (1 - 0.2 * np.cos(t / 2)),
                      -0.2 * np.sin(t / 2)], 1)
    outer = np.stack([np.cos(t) * (1 + 0.2 * np.cos(t / 2)), np.sin(t) * (1 + 0.2 * np.cos(t / 2)),
                      0.2 * np.sin(t / 2)], 1)
    V = np.concatenate([inner, outer])
    faces = []
    for i in range(n):
        j = (i + 1) % n
        a, b = i, n + i
        c, d = (j, n + j) if j else (n, 0)          # the half twist: inner and outer swap at the seam
        faces += [[a, b, d], [a, d, c]]
    repaired, notes = repair(polygon_mesh(V, faces))
    assert any(note.startswith("left 1 non-orientable component as it is") for note in notes)
    assert faces_of(repaired) == faces
    assert mesh_statistics(len(V), repaired.corner_verts, repaired.face_offsets)["kind"] == "other"


def test_edge_of_three_faces_is_opened_into_boundaries():
    """Three sheets on one edge (a book): every vertex of the spine is split, the mesh converts."""
    V = [[0, 0, 0], [0, 0, 1], [1, 0, 0.5], [-1, 0, 0.5], [0, 1, 0.5]]
    faces = [[0, 1, 2], [1, 0, 3], [0, 1, 4]]
    with pytest.raises(MeshError):
        to_simplex(np.array(V, float), np.array(faces))
    repaired, notes = repair(polygon_mesh(V, faces))
    assert "opened 1 edge shared by more than two faces into boundaries" in notes
    assert len(repaired.points) == 9
    to_simplex(repaired.points, repaired.corner_verts.reshape(-1, 3))


def test_loose_vertices_are_dropped_and_point_attributes_follow():
    V, F = icosphere(1)
    V2 = np.concatenate([[[5.0, 5, 5]], V, [[6.0, 6, 6]]])
    faces = (F + 1).tolist()
    label = np.arange(len(V2), dtype=np.int32)
    repaired, notes = repair(polygon_mesh(V2, faces, {"label": Attribute("POINT", "INT", label)}))
    assert notes == [f"dropped 2 loose vertices (in no face: vertices 0, {len(V2) - 1})"]
    np.testing.assert_array_equal(repaired.points, V)
    np.testing.assert_array_equal(repaired.corner_verts.reshape(-1, 3), F)
    np.testing.assert_array_equal(repaired.attributes["label"].values, label[1:-1])


def test_a_clean_mesh_comes_back_unchanged_without_notes():
    V, F = torus_grid(10, 6)
    mesh = polygon_mesh(V, F.tolist())
    repaired, notes = repair(mesh)
    assert notes == []
    np.testing.assert_array_equal(repaired.corner_verts, mesh.corner_verts)
    np.testing.assert_array_equal(repaired.points, mesh.points)


def test_everything_at_once_gives_a_convertible_mesh():
    V, F, _ = bowtie_grid(16)
    faces = F.tolist()
    faces[10] = faces[10][::-1]
    faces += [faces[20][:], [1, 1, 2]]
    V = np.concatenate([V, [[9.0, 9, 9]]])
    repaired, notes = repair(polygon_mesh(V, faces))
    assert [note.split(" ")[0] for note in notes] == ["removed", "removed", "reversed", "split", "dropped"]
    stats = mesh_statistics(len(repaired.points), repaired.corner_verts, repaired.face_offsets)
    assert stats["kind"] == "triangulation" and stats["loose_vertices"] == 0
    to_simplex(repaired.points, repaired.corner_verts.reshape(-1, 3))
