# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Blender's own face offsets read and written as a numpy view (blender.mesh_data.blender_face_offsets).

The view replaces RNA's face-by-face ``loop_start``: what it writes must be what RNA reads,
what it reads what RNA writes, and a Blender that holds faces otherwise must fall back.
"""

import numpy as np
import pytest

from simplex_dual.core.generators import icosphere

bpy = pytest.importorskip("bpy")

# faces of 3, 4, 5 and 3 corners: sizes that differ, so a view off by one face or one int shows
MIXED_SIZES = (3, 4, 5, 3)


def rna_offsets(mesh):
    starts, totals = np.empty(len(mesh.polygons), np.int32), np.empty(len(mesh.polygons), np.int32)
    mesh.polygons.foreach_get("loop_start", starts)
    mesh.polygons.foreach_get("loop_total", totals)
    return starts, totals


def mixed_mesh(mesh_data):
    """Four faces of MIXED_SIZES corners over their own vertices, written by ``new_mesh``."""
    offsets = np.concatenate([[0], np.cumsum(MIXED_SIZES)]).astype(np.int32)
    corner_verts = np.arange(offsets[-1], dtype=np.int32)
    points = np.random.default_rng(3).normal(size=(offsets[-1], 3))
    return mesh_data.new_mesh("Mixed", points, corner_verts, offsets), offsets


@pytest.fixture
def known_layout(installed):
    mesh_data = installed.blender.mesh_data
    if not mesh_data.face_offsets_layout_known():
        pytest.fail("this Blender's face offsets are not one int array: the fast path is never taken")
    return mesh_data


def test_written_offsets_are_what_blender_reads(scene, known_layout):
    mesh, offsets = mixed_mesh(known_layout)
    try:
        starts, totals = rna_offsets(mesh)
        np.testing.assert_array_equal(starts, offsets[:-1])
        np.testing.assert_array_equal(totals, MIXED_SIZES)
        assert not mesh.validate()          # nothing to fix: the faces are as written
    finally:
        bpy.data.meshes.remove(mesh)


def test_read_offsets_are_a_copy_of_blenders(scene, known_layout):
    mesh, offsets = mixed_mesh(known_layout)
    try:
        cv, read = known_layout.mesh_polygons(mesh, np.int32)
        np.testing.assert_array_equal(read, offsets)
        read[1] = 99                        # the caller's copy: the mesh keeps its faces
        np.testing.assert_array_equal(rna_offsets(mesh)[0], offsets[:-1])
    finally:
        bpy.data.meshes.remove(mesh)


def test_the_view_is_refused_where_it_does_not_apply(scene, known_layout):
    one_face = bpy.data.meshes.new("One")
    try:
        one_face.vertices.add(3)
        one_face.loops.add(3)
        one_face.polygons.add(1)
        assert known_layout.blender_face_offsets(one_face) is None      # < 2 faces: no stride to check
    finally:
        bpy.data.meshes.remove(one_face)


def test_without_the_layout_rna_gives_the_same_meshes(scene, known_layout, monkeypatch):
    """The fallback (a Blender holding faces otherwise) reads and writes the same faces through RNA."""
    fast_mesh, offsets = mixed_mesh(known_layout)
    monkeypatch.setattr(known_layout, "_FACE_OFFSETS_LAYOUT", [False])
    slow_mesh, _ = mixed_mesh(known_layout)
    try:
        assert known_layout.blender_face_offsets(slow_mesh) is None
        for mesh in (fast_mesh, slow_mesh):
            np.testing.assert_array_equal(known_layout.mesh_polygons(mesh)[1], offsets)
            np.testing.assert_array_equal(rna_offsets(mesh)[1], MIXED_SIZES)
    finally:
        bpy.data.meshes.remove(fast_mesh)
        bpy.data.meshes.remove(slow_mesh)


def test_a_conversion_through_the_view_gives_blenders_derived_faces(scene, known_layout):
    """To Simplex Mesh writes faces of 5 and 6 corners through the view: every face of the result
    is the ring of triangles around one vertex (its size that vertex's valence)."""
    mesh_data = known_layout
    V, F = icosphere(2)
    source = mesh_data.new_mesh("Sphere", V, F.ravel(), np.arange(0, F.size + 1, 3))
    try:
        from simplex_dual.blender.conversion import simplex_from_mesh

        result = simplex_from_mesh(source, "Simplex", "tangent_planes", 0.5, dtype=np.float32).mesh
        try:
            starts, totals = rna_offsets(result)
            np.testing.assert_array_equal(np.sort(totals), np.sort(np.bincount(F.ravel())))
            np.testing.assert_array_equal(starts, np.concatenate([[0], np.cumsum(totals)[:-1]]))
            assert not result.validate()
        finally:
            bpy.data.meshes.remove(result)
    finally:
        bpy.data.meshes.remove(source)


def test_a_probe_refused_by_its_context_answers_no_and_runs_again(scene, installed, monkeypatch):
    """Blender refuses new meshes in some contexts (a panel's draw): the probe then says no for now,
    remembers nothing, and the next call probes again."""
    mesh_data = installed.blender.mesh_data
    monkeypatch.setattr(mesh_data, "_FACE_OFFSETS_LAYOUT", [])

    def refused():
        raise AttributeError("Writing to ID classes in this context is not allowed")

    monkeypatch.setattr(mesh_data, "probe_face_offsets", refused)
    assert mesh_data.face_offsets_layout_known() is False
    assert mesh_data._FACE_OFFSETS_LAYOUT == []
    monkeypatch.undo()
    monkeypatch.setattr(mesh_data, "_FACE_OFFSETS_LAYOUT", [])
    assert mesh_data.face_offsets_layout_known() is True and mesh_data._FACE_OFFSETS_LAYOUT == [True]
