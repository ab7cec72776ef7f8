# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Make Convertible: an explicit, undoable repair of a mesh the conversion refuses."""

import numpy as np
import pytest

from simplex_dual.core.generators import icosphere, mobius_band

bpy = pytest.importorskip("bpy")
from scene_helpers import mesh_object, positions, select_only  # noqa: E402  (after bpy is known to import)


def bowtie_spheres():
    """Two icospheres touching at one shared vertex (non-manifold there), plus a duplicated face."""
    V, F = icosphere(1)
    top = int(np.argmax(V[:, 2]))
    second = V.copy()
    second[:, 2] = 2 * V[top, 2] - V[:, 2]          # mirrored about the top vertex's height
    offset = len(V)
    F2 = np.where(F == top, top, F + offset)[:, ::-1]  # mirrored, so reversed to stay outward
    return np.concatenate([V, second]), np.concatenate([F, F2, F[:1]])


def test_make_convertible_repairs_a_refused_mesh_so_it_converts(scene):
    V, F = bowtie_spheres()
    obj = mesh_object("Bowtie", V, F)
    select_only(obj)
    with pytest.raises(RuntimeError, match="shared by more than two faces"):   # refused as it is
        bpy.ops.object.to_simplex_mesh()
    assert bpy.ops.object.simplex_dual_make_convertible() == {"FINISHED"}
    repaired = obj.data
    assert len(repaired.polygons) == len(F) - 1                       # the duplicate face removed
    # The mirrored sphere's own top vertex is loose (dropped); the shared one is split in two.
    assert len(repaired.vertices) == len(V) - 1 + 1
    assert bpy.ops.object.to_simplex_mesh() == {"FINISHED"}
    assert bpy.ops.object.simplex_dual_make_convertible.poll()        # the result is active now
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.object.simplex_dual_make_convertible() == {"CANCELLED"}   # nothing left to repair


def test_make_convertible_keeps_vertex_groups_shape_keys_colors_and_properties(scene):
    """The repair follows the vertices: the split vertex's copy gets its weights and key positions."""
    V, F = bowtie_spheres()
    shared = int(np.argmax(V[: len(V) // 2, 2]))
    obj = mesh_object("Rigged", V, F)
    mesh = obj.data
    weights = np.linspace(0.05, 1.0, len(V))
    group = obj.vertex_groups.new(name="Spine")
    for index, weight in enumerate(weights):   # a test's own set-up; the code under test reads in bulk
        group.add([index], float(weight), "REPLACE")
    obj.shape_key_add(name="Basis", from_mix=False)
    smile = obj.shape_key_add(name="Smile", from_mix=False)
    moved = V + np.array([0.0, 0.0, 0.25]) * np.arange(len(V))[:, None] / len(V)
    smile.data.foreach_set("co", moved.astype(np.float32).ravel())
    smile.value = 0.4
    colors = mesh.attributes.new("paint", "BYTE_COLOR", "POINT")
    rgba = (np.arange(4 * len(V)) % 251).astype(np.float32) / 255
    colors.data.foreach_set("color_srgb", rgba)
    mesh["studio_note"] = "keep me"
    select_only(obj)
    assert bpy.ops.object.simplex_dual_make_convertible() == {"FINISHED"}
    repaired = obj.data
    assert repaired is not mesh
    # Vertices: the input's used ones in order (the mirrored top is loose, dropped), then the shared one's copy.
    mirrored_top = len(V) // 2 + shared
    source = np.concatenate([np.delete(np.arange(len(V)), mirrored_top), [shared]])
    assert len(repaired.vertices) == source.size
    assert np.allclose(positions(repaired), V[source], atol=1e-6)
    assert [g.name for g in obj.vertex_groups] == ["Spine"]
    got = np.array([obj.vertex_groups["Spine"].weight(k) for k in range(source.size)])
    assert np.allclose(got, weights[source], atol=1e-6)
    keys = repaired.shape_keys.key_blocks
    assert [k.name for k in keys] == ["Basis", "Smile"] and keys["Smile"].value == pytest.approx(0.4)
    co = np.empty(3 * source.size, np.float32)
    keys["Smile"].data.foreach_get("co", co)
    assert np.allclose(co.reshape(-1, 3), moved[source], atol=1e-6)
    paint = repaired.attributes["paint"]
    assert (paint.domain, paint.data_type) == ("POINT", "BYTE_COLOR")
    got_rgba = np.empty(4 * source.size, np.float32)
    paint.data.foreach_get("color_srgb", got_rgba)
    assert np.array_equal(np.rint(got_rgba * 255).reshape(-1, 4), np.rint(rgba * 255).reshape(-1, 4)[source])
    assert repaired["studio_note"] == "keep me"


def test_make_convertible_refuses_a_non_orientable_mesh_and_changes_nothing(scene):
    V, F = mobius_band()
    obj = mesh_object("Band", V, F)
    mesh = obj.data
    select_only(obj)
    with pytest.raises(RuntimeError, match="cannot be made convertible: its surface is not orientable"):
        bpy.ops.object.simplex_dual_make_convertible()
    assert obj.data is mesh and len(mesh.polygons) == len(F)
