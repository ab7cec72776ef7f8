"""Mesh statistics of Blender objects, cached until their geometry changes."""

import bpy

from ..core import mesh_statistics
from .mesh_data import mesh_polygons

_stats = {}  # object name -> statistics of its mesh, dropped when its geometry changes


def statistics_of(obj):
    """Cached :func:`core.mesh_statistics` of a mesh object in Object Mode."""
    key = (obj.name, obj.data.name, len(obj.data.vertices), len(obj.data.polygons))
    cached = _stats.get(obj.name)
    if cached is None or cached[0] != key:
        stats = mesh_statistics(len(obj.data.vertices), *mesh_polygons(obj.data))
        _stats[obj.name] = cached = (key, stats)
    return cached[1]


def forget_changed(scene, depsgraph):
    for update in depsgraph.updates:
        if update.is_updated_geometry and isinstance(update.id, bpy.types.Object):
            _stats.pop(update.id.original.name, None)


def forget_all():
    _stats.clear()
