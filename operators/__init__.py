# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Blender operators, classes only: thin wrappers from context to the Blender adapters and back."""

import bpy

from . import color, convert, inspect, modifier, problems, update

CLASSES = convert.CLASSES + problems.CLASSES + inspect.CLASSES + color.CLASSES + modifier.CLASSES + update.CLASSES


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
