# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Object ▸ Convert menu entries."""

import bpy


def draw_convert_entries(self, context):
    layout = self.layout
    layout.separator()
    layout.operator("object.to_simplex_mesh", icon="MESH_ICOSPHERE")
    layout.operator("object.to_triangulation", icon="MESH_DATA")


def register():
    bpy.types.VIEW3D_MT_object_convert.append(draw_convert_entries)


def unregister():
    bpy.types.VIEW3D_MT_object_convert.remove(draw_convert_entries)
