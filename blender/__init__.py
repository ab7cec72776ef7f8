# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The Blender adapters: bpy meshes, files, renders and nearest-point queries <-> core arrays.

Registers nothing and imports nothing at package level, so each module pulls in
only what it needs (``bpy``, ``bmesh``, ``mathutils``).
"""
