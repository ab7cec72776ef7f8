"""Color a mesh by a per-vertex quantity, show it, and overlay original and result (paper Figs. 8-9)."""

import bpy
from bpy.props import EnumProperty

from ..blender.coloring import FIELDS, KIND, LABEL, attribute_name, field_values, write_colors
from ..core import MeshError, finite_range, symmetric_range
from .options import CORE_METHOD, ActiveMeshInObjectMode


class OBJECT_OT_simplex_dual_color_by(ActiveMeshInObjectMode, bpy.types.Operator):
    """Color the active mesh by a per-vertex quantity (a color attribute, with its range in the panel)"""

    bl_idname = "object.simplex_dual_color_by"
    bl_label = "Color By"
    bl_options = {"REGISTER", "UNDO"}

    field: EnumProperty(name="Quantity", items=[item[:3] for item in FIELDS], default="DISTANCE")

    def execute(self, context):
        obj = context.active_object
        settings = context.scene.simplex_dual
        reference = settings.reference if settings.reference is not obj else None
        try:
            values = field_values(obj, self.field, reference, CORE_METHOD[settings.method], settings.w)
        except MeshError as error:
            self.report({"ERROR"}, f"{obj.name}: {error}.")
            return {"CANCELLED"}
        kind = KIND[self.field]
        lo, hi = symmetric_range(values) if kind == "diverging" else finite_range(values)
        if self.field == "DISTANCE":
            lo = 0.0
        write_colors(obj.data, attribute_name(self.field), values, lo, hi, kind)
        settings.legend_object, settings.legend_field = obj.name, LABEL[self.field]
        settings.legend_min, settings.legend_max = lo, hi
        self.report({"INFO"}, f"{obj.name}: {LABEL[self.field]} from {lo:.6g} to {hi:.6g}")
        return {"FINISHED"}


def view3d_shadings(context):
    screen = context.screen or (context.window.screen if context.window else None)
    if screen is None:
        return []
    return [space.shading for area in screen.areas if area.type == "VIEW_3D"
            for space in area.spaces if space.type == "VIEW_3D"]


class VIEW3D_OT_simplex_dual_show_colors(bpy.types.Operator):
    """Show color attributes in the 3D Views (Solid shading, Attribute color)"""

    bl_idname = "view3d.simplex_dual_show_colors"
    bl_label = "Show Colors"

    def execute(self, context):
        for shading in view3d_shadings(context):
            shading.type = "SOLID"
            shading.color_type = "VERTEX"  # shown as "Attribute" in the UI
        return {"FINISHED"}


class OBJECT_OT_simplex_dual_overlay(bpy.types.Operator):
    """Put the active result on top of its source: source dark, result light and in wireframe"""

    bl_idname = "object.simplex_dual_overlay"
    bl_label = "Overlay Original"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.get("simplex_dual_source") in bpy.data.objects

    def execute(self, context):
        result = context.active_object
        source = bpy.data.objects[result["simplex_dual_source"]]
        result.matrix_world = source.matrix_world.copy()
        source.color = (0.15, 0.2, 0.35, 1.0)
        result.color = (0.95, 0.75, 0.45, 1.0)
        result.show_wire = True
        for shading in view3d_shadings(context):
            shading.type = "SOLID"
            shading.color_type = "OBJECT"
        self.report({"INFO"}, f"{result.name} over {source.name}")
        return {"FINISHED"}


CLASSES = (OBJECT_OT_simplex_dual_color_by, VIEW3D_OT_simplex_dual_show_colors, OBJECT_OT_simplex_dual_overlay)
