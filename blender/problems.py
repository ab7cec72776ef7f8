"""The elements a refused conversion named, remembered per object, and their selection in Edit Mode."""

import bmesh
import numpy as np

_last = {}  # object name -> (domain, indices)


def remember_problem(obj, error):
    """Keep ``error.indices`` for ``obj`` so that the panel can offer to select them."""
    if error.indices.size:
        _last[obj.name] = (error.domain, error.indices, str(error))
    else:
        _last.pop(obj.name, None)


def remember_indices(obj, domain, indices, message):
    if len(indices):
        _last[obj.name] = (domain, np.asarray(indices), message)


def problem_of(obj):
    return _last.get(obj.name) if obj is not None else None


def forget_all():
    _last.clear()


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
