# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Select, in Edit Mode, the elements that stopped the last conversion, or repair the mesh so that it converts."""

import bpy

from ..blender.file_io import repaired_mesh
from ..blender.problems import forget_problem, problem_of, select_elements
from .options import ActiveMeshInObjectMode, refuse


class MESH_OT_simplex_dual_select_problems(bpy.types.Operator):
    """Select, in Edit Mode, the vertices, edges or faces that stopped the last conversion"""

    bl_idname = "mesh.simplex_dual_select_problems"
    bl_label = "Select Problems"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None or obj.type != "MESH":
            return refuse(cls, "Select the mesh object whose conversion failed")
        if problem_of(obj) is None:
            return refuse(cls, f"Nothing to select: no conversion of {obj.name} has failed on particular elements")
        return True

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


class OBJECT_OT_simplex_dual_make_convertible(ActiveMeshInObjectMode, bpy.types.Operator):
    """Repair the active mesh so that it converts: remove degenerate and duplicate faces, orient the faces
    consistently, split vertices where separate fans meet, drop loose vertices; attributes, vertex groups
    and shape keys follow their elements (undoable)"""

    bl_idname = "object.simplex_dual_make_convertible"
    bl_label = "Make Convertible"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        obj = context.active_object
        mesh, notes = repaired_mesh(obj.data, obj.data.name)
        if mesh is None and notes:
            self.report({"ERROR"}, f"{obj.name} cannot be made convertible: its surface is not orientable, so no "
                                   f"orientation of its faces agrees ({'; '.join(notes)})")
            return {"CANCELLED"}
        if mesh is None:
            self.report({"INFO"}, f"{obj.name} has nothing to repair")
            return {"CANCELLED"}
        old = obj.data
        obj.data = mesh
        if old.users == 0:
            bpy.data.meshes.remove(old)
        forget_problem(obj)
        # A repair changes the user's mesh (and its element order): a warning, never a quiet note.
        self.report({"WARNING"}, f"{obj.name}: " + "; ".join(notes))
        return {"FINISHED"}


CLASSES = (MESH_OT_simplex_dual_select_problems, OBJECT_OT_simplex_dual_make_convertible)
