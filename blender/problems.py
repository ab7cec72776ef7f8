# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The elements a refused conversion named, remembered per object, and their selection in Edit Mode.

Keyed by ``Object.session_uid`` (a rename keeps them, another object of the same
name never sees them) and valid while the object keeps the same mesh datablock with
the same element counts: the indices name elements of that mesh. Not the change
counter of :mod:`.statistics`: entering and leaving Edit Mode (which Select Problems
itself does) rewrites the geometry without renumbering it. :func:`forget_all` runs on
file load (``load_post``) so that nothing outlives File > New or File > Open.
"""

import bmesh
import bpy
import numpy as np

_last = {}  # Object.session_uid -> (topology key, domain, indices, message)


def topology_key(obj):
    """The mesh datablock of ``obj`` and its element counts: what the remembered indices refer to."""
    mesh = obj.data
    return mesh.session_uid, len(mesh.vertices), len(mesh.edges), len(mesh.polygons)


def remember_problem(obj, error):
    """Keep ``error.indices`` for ``obj`` so that the panel can offer to select them."""
    if error.indices.size:
        _last[obj.session_uid] = (topology_key(obj), error.domain, error.indices, str(error))
    else:
        forget_problem(obj)


def remember_indices(obj, domain, indices, message):
    if len(indices):
        _last[obj.session_uid] = (topology_key(obj), domain, np.asarray(indices), message)


def problem_of(obj):
    """(domain, indices, message) of the problem remembered for ``obj``, or None (also when its mesh changed)."""
    if obj is None or obj.type != "MESH":
        return None
    remembered = _last.get(obj.session_uid)
    if remembered is None:
        return None
    if remembered[0] != topology_key(obj):
        del _last[obj.session_uid]
        return None
    return remembered[1:]


def forget_problem(obj):
    """Drop what was remembered for ``obj`` (after it converted successfully)."""
    _last.pop(obj.session_uid, None)


def forget_all():
    _last.clear()


@bpy.app.handlers.persistent
def forget_on_load(*_args):
    """``load_post`` handler: a new file starts with nothing remembered."""
    forget_all()


def select_elements(mesh, domain, indices):
    """Select ``indices`` of ``domain`` (vertex pairs for edges) in an edit mesh; returns the count.

    Only the offending elements are visited (a handful), never the whole mesh.
    """
    bm = bmesh.from_edit_mesh(mesh)
    bm.verts.ensure_lookup_table()
    bm.faces.ensure_lookup_table()
    if domain == "EDGE":
        chosen = [bm.edges.get((bm.verts[int(a)], bm.verts[int(b)])) for a, b in np.asarray(indices).reshape(-1, 2)]
    elif domain == "FACE":
        chosen = [bm.faces[int(i)] for i in indices if 0 <= i < len(bm.faces)]
    else:
        chosen = [bm.verts[int(i)] for i in indices if 0 <= i < len(bm.verts)]
    chosen = [element for element in chosen if element is not None]
    for element in chosen:
        element.select_set(True)
    bm.select_flush_mode()
    bmesh.update_edit_mesh(mesh)
    return len(chosen)
