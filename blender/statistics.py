# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Mesh statistics of Blender objects, computed once per change of their mesh.

The caches are keyed by ``ID.session_uid`` (stable across renames, unique within a
Blender session) and checked against a per-datablock change counter that the
depsgraph handler :func:`note_changes` advances whenever an object's or a mesh's
geometry is updated. So the sidebar's ``draw`` only looks statistics up: they are
computed on the first draw after a change, never again until the next one. The
depsgraph reports the mesh as updated also when only a modifier changed, so after an
update the topology (all the statistics depend on) is compared with the cached one
first: 5-15 ms at 327,680 triangles instead of 0.8-1.3 s of recomputing.
:func:`forget_all` (also the ``load_post`` handler :func:`forget_on_load`) empties
everything, so that nothing outlives File > New or File > Open.
"""

import bpy
import numpy as np

from ..core import mesh_statistics
from .mesh_data import mesh_polygons

_changes = {}  # session_uid of an Object or a Mesh -> how many geometry updates it has had
_stats = {}  # session_uid of an Object -> (validity key, topology, statistics of its mesh)


def change_count(datablock):
    """How many geometry updates the depsgraph has reported for ``datablock`` (an ID) so far."""
    return _changes.get(datablock.session_uid, 0)


def geometry_key(obj):
    """What the statistics of ``obj`` depend on, cheap to compute (O(1)).

    The mesh datablock, the change counters of object and mesh, and the element counts
    (in case a script changed the mesh without a depsgraph update).
    """
    mesh = obj.data
    return (mesh.session_uid, change_count(obj), change_count(mesh),
            len(mesh.vertices), len(mesh.edges), len(mesh.loops), len(mesh.polygons))


def statistics_of(obj):
    """:func:`core.mesh_statistics` of a mesh object (Object Mode), from the cache when unchanged."""
    key = geometry_key(obj)
    cached = _stats.get(obj.session_uid)
    if cached is not None and cached[0] == key:
        return cached[2]
    topology = (len(obj.data.vertices), *(a.astype(np.int32) for a in mesh_polygons(obj.data)))
    if cached is not None and same_topology(cached[1], topology):
        stats = cached[2]  # an update that changed no connectivity (a modifier, moved vertices)
    else:
        stats = mesh_statistics(*topology)
    _stats[obj.session_uid] = (key, topology, stats)
    return stats


def same_topology(a, b):
    """Whether two (vertex count, corner_verts, face_offsets) are equal."""
    return a[0] == b[0] and np.array_equal(a[1], b[1]) and np.array_equal(a[2], b[2])


def is_cached(obj):
    """True when :func:`statistics_of` would answer ``obj`` without computing."""
    cached = _stats.get(obj.session_uid)
    return cached is not None and cached[0] == geometry_key(obj)


@bpy.app.handlers.persistent
def note_changes(scene, depsgraph):
    """``depsgraph_update_post`` handler: advance the change counter of every updated geometry.

    Persistent, so that it keeps running after a file is loaded (Blender drops the
    other handlers then).
    """
    for update in depsgraph.updates:
        if update.is_updated_geometry and isinstance(update.id, (bpy.types.Object, bpy.types.Mesh)):
            uid = update.id.original.session_uid
            _changes[uid] = _changes.get(uid, 0) + 1


@bpy.app.handlers.persistent
def forget_on_load(*_args):
    """``load_post`` handler: a new file starts with empty caches."""
    forget_all()


def forget_all():
    _changes.clear()
    _stats.clear()
