"""Select, in Edit Mode, the elements that stopped the last conversion."""

import bpy

from ..blender.problems import problem_of, select_elements
from .options import refuse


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


CLASSES = (MESH_OT_simplex_dual_select_problems,)
