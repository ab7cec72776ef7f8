# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""The index attributes of both results, read back and checked both ways (docs/architecture.md,
"The attribute contract"), from the operators and from the batch command's files.

Simplex mesh: ``point_dual_index`` (POINT, simplex vertex -> its triangle, -1 on helpers),
``face_dual_index`` (FACE, simplex face -> its triangulation vertex), ``simplex_lead_face``
(POINT, the face a triangle starts with), ``simplex_role``. Triangulation: ``face_dual_index``
(FACE, triangle -> its simplex vertex), ``point_dual_index`` (POINT, vertex -> its simplex face).
"Both ways": every index is checked against the connectivity (a simplex vertex lies in the
faces of exactly its triangle's vertices; a triangle's corners are exactly the faces around
its simplex vertex, starting at the lead face) and the geometry (each element sits by its
dual), so a dropped, shifted or swapped attribute fails. The source has a loose vertex (so
face j is not vertex j) and rotated triangles (so lead faces are not the smallest).
"""

import numpy as np
import pytest
from helpers import run_cli

from simplex_dual.core.generators import open_cap, write_ply

bpy = pytest.importorskip("bpy")

from scene_helpers import mesh_object, select_only  # noqa: E402  (after bpy is known to import)

INDEX_ATTRIBUTES = {"simplex": {"point_dual_index": "POINT", "face_dual_index": "FACE", "simplex_lead_face": "POINT",
                                "simplex_role": "POINT"},
                    "triangulation": {"point_dual_index": "POINT", "face_dual_index": "FACE"}}


def source_mesh():
    """An open cap (boundary helpers), triangles rotated to start at their largest corner, and one
    loose vertex placed first so that every later vertex's index shifts by one in the dual."""
    V, F = open_cap(level=2, z_cut=0.3)
    F = np.take_along_axis(F, (np.arange(3) + F.argmax(axis=1)[:, None]) % 3, axis=1)
    return np.concatenate([[[5.0, 5.0, 5.0]], V]), F + 1


def read_back(mesh):
    """(points (n, 3), faces [corner ids], {name: (values, domain)}) of a bpy mesh, via foreach_get."""
    points = np.empty(3 * len(mesh.vertices), dtype=np.float32)
    mesh.vertices.foreach_get("co", points)
    corners = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", corners)
    starts = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", starts)
    faces = np.split(corners, starts[1:])
    attributes = {}
    for attribute in mesh.attributes:
        if attribute.data_type == "INT":
            values = np.empty(len(attribute.data), dtype=np.int32)
            attribute.data.foreach_get("value", values)
            attributes[attribute.name] = (values, attribute.domain)
    return points.reshape(-1, 3).astype(np.float64), faces, attributes


def check_attributes_present(kind, attributes):
    for name, domain in INDEX_ATTRIBUTES[kind].items():
        assert name in attributes, f"the {kind} result has no {name} attribute"
        assert attributes[name][1] == domain, (name, attributes[name][1])


def check_simplex(V, F, points, faces, attributes):
    """The simplex result of (V, F), both ways.

    Loose source vertices are either left out or kept as loose points (role 3, after the
    helpers) whose ``point_dual_index`` is the loose vertex they stand for; both are accepted.
    """
    check_attributes_present("simplex", attributes)
    T, S = len(F), len(points)
    point_dual = attributes["point_dual_index"][0]
    face_dual = attributes["face_dual_index"][0]
    lead = attributes["simplex_lead_face"][0]
    role = attributes["simplex_role"][0]
    used = np.unique(F)
    loose_sources = np.setdiff1d(np.arange(len(V)), used)
    assert len(faces) == used.size and len(point_dual) == S and len(face_dual) == len(faces)
    # simplex vertex -> triangle: the first T are triangles 0..T-1; helpers -1 (roles 1, 2)
    np.testing.assert_array_equal(point_dual[:T], np.arange(T))
    assert (role[:T] == 0).all() and set(role[T:]) <= {1, 2, 3} and {1, 2} <= set(role[T:])
    helpers, loose = np.flatnonzero((role == 1) | (role == 2)), np.flatnonzero(role == 3)
    assert (point_dual[helpers] == -1).all()
    assert loose.size in (0, loose_sources.size) and (loose.size == 0 or loose.min() > helpers.max())
    np.testing.assert_array_equal(point_dual[loose], loose_sources[:loose.size])
    np.testing.assert_allclose(points[loose], V[point_dual[loose]], atol=1e-6)
    # simplex face -> triangulation vertex: the used source vertices in order (never a loose one)
    np.testing.assert_array_equal(face_dual, used)
    # both ways: a simplex vertex lies in the faces of exactly its triangle's vertices ...
    faces_of = [set() for _ in range(S)]
    for j, face in enumerate(faces):
        for i in face:
            faces_of[i].add(int(face_dual[j]))
    for i in range(T):
        assert faces_of[i] == set(F[point_dual[i]].tolist()), i
    assert not any(faces_of[i] for i in loose)
    # ... and its lead face is its triangle's first corner; helpers and loose points lead nowhere
    np.testing.assert_array_equal(face_dual[lead[:T]], F[point_dual[:T], 0])
    assert (lead[T:] == -1).all()
    # geometry: each triangle's dual point within two radii of its centroid (tangent_planes' bound)
    centroid = V[F].mean(axis=1)
    radius = np.linalg.norm(V[F] - centroid[:, None], axis=2).max(axis=1)
    assert (np.linalg.norm(points[:T] - centroid[point_dual[:T]], axis=1) <= 2 * radius * (1 + 1e-5)).all()


def check_triangulation(V, F, simplex, triangulation):
    """The triangulation result of the simplex result, both ways, against the simplex mesh's attributes.

    Its vertices may come in face order or back in the source's order (a loose vertex kept):
    what is checked is what each index says, through the simplex mesh's own attributes."""
    sm_points, sm_faces, sm_attributes = simplex
    points, triangles, attributes = triangulation
    check_attributes_present("triangulation", attributes)
    sm_point_dual = sm_attributes["point_dual_index"][0]
    sm_face_dual = sm_attributes["face_dual_index"][0]
    lead = sm_attributes["simplex_lead_face"][0]
    sm_role = sm_attributes["simplex_role"][0]
    triangles = np.array(triangles)
    face_dual = attributes["face_dual_index"][0]
    point_dual = attributes["point_dual_index"][0]
    assert triangles.shape == F.shape and len(face_dual) == len(F) and len(point_dual) == len(points)
    in_faces = np.unique(triangles)
    loose = np.setdiff1d(np.arange(len(points)), in_faces)
    assert in_faces.size == len(sm_faces) and loose.size == (sm_role == 3).sum()
    # triangle -> simplex vertex, and back: the simplex vertex's own triangle index is this triangle
    np.testing.assert_array_equal(sm_point_dual[face_dual], np.arange(len(F)))
    # vertex -> simplex face (one each), and back: that face's source vertex; so the triangles are F's
    assert sorted(point_dual[in_faces].tolist()) == list(range(len(sm_faces)))
    np.testing.assert_array_equal(sm_face_dual[point_dual[triangles]], F)
    # a loose vertex -> the loose simplex point it came from, at its position
    assert (sm_role[point_dual[loose]] == 3).all()
    np.testing.assert_allclose(points[loose], sm_points[point_dual[loose]], atol=1e-6)
    # both ways: a triangle's corners are the faces around its simplex vertex, from its lead face on
    faces_around = [set() for _ in range(len(sm_points))]
    for j, face in enumerate(sm_faces):
        for i in face:
            faces_around[i].add(j)
    for t, triangle in enumerate(triangles):
        assert set(point_dual[triangle].tolist()) == faces_around[face_dual[t]], t
        assert point_dual[triangle[0]] == lead[face_dual[t]], t
    # geometry: each vertex by the source vertex it stands for (center of mass shrinks 11 % of an edge
    # here, tangent planes 2 %; a neighbour is a whole edge away)
    edge = np.linalg.norm(V[F[:, 0]] - V[F[:, 1]], axis=1).mean()
    source = sm_face_dual[point_dual[in_faces]]
    assert np.linalg.norm(points[in_faces] - V[source], axis=1).max() < 0.3 * edge


@pytest.mark.parametrize("method", ["TANGENT_PLANES", "CENTER_OF_MASS"])
def test_operator_results_carry_their_index_attributes_both_ways(scene, method):
    V, F = source_mesh()
    select_only(mesh_object("Source", V, F))
    assert bpy.ops.object.to_simplex_mesh(method=method) == {"FINISHED"}
    simplex = read_back(bpy.context.active_object.data)
    check_simplex(V, F, *simplex)
    assert bpy.ops.object.to_triangulation(method=method) == {"FINISHED"}
    check_triangulation(V, F, simplex, read_back(bpy.context.active_object.data))


def read_file(path):
    from simplex_dual.blender.file_io import imported_mesh

    with imported_mesh(str(path)) as mesh:
        return read_back(mesh)


@pytest.mark.parametrize("ext", [".ply", ".blend"])
def test_batch_files_carry_their_index_attributes_both_ways(tmp_path, ext):
    V, F = source_mesh()
    write_ply(tmp_path / "source.ply", V, F)
    out = run_cli("to-simplex", tmp_path / "source.ply", "-o", tmp_path / f"simplex{ext}")
    assert out.returncode == 0, out.stderr
    simplex = read_file(tmp_path / f"simplex{ext}")
    check_simplex(V, F, *simplex)
    out = run_cli("to-triangles", tmp_path / f"simplex{ext}", "-o", tmp_path / f"triangles{ext}")
    assert out.returncode == 0, out.stderr
    check_triangulation(V, F, simplex, read_file(tmp_path / f"triangles{ext}"))
