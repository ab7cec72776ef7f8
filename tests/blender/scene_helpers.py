# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Scene helpers shared by the Blender tests: make a mesh object, select it, read its positions."""

import bpy
import numpy as np


def mesh_object(name, V, faces):
    """A new mesh object ``name`` from (n, 3) vertices and faces (index sequences), linked to the scene."""
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(v) for v in V], [], [tuple(int(i) for i in f) for f in faces])
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def select_only(*objects):
    """Select exactly ``objects``, the first one active."""
    for obj in bpy.context.selected_objects:
        obj.select_set(False)
    for obj in objects:
        obj.select_set(True)
    bpy.context.view_layer.objects.active = objects[0]


def positions(mesh):
    """(n, 3) float32 vertex positions of a bpy mesh."""
    co = np.empty(3 * len(mesh.vertices), np.float32)
    mesh.attributes["position"].data.foreach_get("vector", co)
    return co.reshape(-1, 3)
