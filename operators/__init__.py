"""Blender operators: thin wrappers from context to arrays, core, and back to meshes."""

import bpy

from . import colour, convert, inspect, problems

CLASSES = convert.CLASSES + problems.CLASSES + inspect.CLASSES + colour.CLASSES


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    inspect.register()


def unregister():
    inspect.unregister()
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
    problems.forget_all()
