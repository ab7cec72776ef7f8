"""Remember the elements a refused conversion named, and select them in Edit Mode."""

import bmesh
import bpy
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


class MESH_OT_simplex_dual_select_problems(bpy.types.Operator):
    """Select, in Edit Mode, the vertices, edges or faces that stopped the last conversion"""

    bl_idname = "mesh.simplex_dual_select_problems"
    bl_label = "Select Problems"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return problem_of(context.active_object) is not None

    def execute(self, context):
        obj = context.active_object
        domain, indices, message = problem_of(obj)
        if context.mode != "EDIT_MESH":
            bpy.ops.object.mode_set(mode="EDIT")
        bpy.ops.mesh.select_mode(type=domain)
        bpy.ops.mesh.select_all(action="DESELECT")
        count = select_elements(obj.data, domain, indices)
        self.report({"INFO"}, f"Selected {count}: {message}")
        return {"FINISHED"}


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


CLASSES = (MESH_OT_simplex_dual_select_problems,)
