# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Make Convertible: an explicit, undoable repair of a mesh the conversion refuses."""

import numpy as np
import pytest

from simplex_dual.core.generators import icosphere

bpy = pytest.importorskip("bpy")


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
    mesh = bpy.data.meshes.new("Bowtie")
    mesh.from_pydata(V.tolist(), [], F.tolist())
    obj = bpy.data.objects.new("Bowtie", mesh)
    scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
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
