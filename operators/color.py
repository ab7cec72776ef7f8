# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Color a mesh by a per-vertex quantity, show it, and overlay original and result (paper Figs. 8-9)."""

import bpy
from bpy.props import EnumProperty
from mathutils import Matrix

from ..blender.coloring import (
    FIELDS,
    KIND,
    LABEL,
    attribute_name,
    distance_target,
    distance_work,
    field_values,
    write_colors,
)
from ..blender.mesh_data import mesh_points, mesh_polygons
from ..blender.source_link import source_of
from ..core import MeshError, finite_range, symmetric_range
from .options import CORE_METHOD, ActiveMeshInObjectMode, JobOperator, refuse


class OBJECT_OT_simplex_dual_color_by(ActiveMeshInObjectMode, JobOperator, bpy.types.Operator):
    """Color the active mesh by a per-vertex quantity (a color attribute; the panel shows its range)"""

    bl_idname = "object.simplex_dual_color_by"
    bl_label = "Color By"
    bl_options = {"REGISTER", "UNDO"}

    field: EnumProperty(name="Quantity", items=[item[:3] for item in FIELDS], default="DISTANCE")

    @classmethod
    def description(cls, context, properties):
        return next(tooltip for key, _, tooltip, _ in FIELDS if key == properties.field)

    def prepare(self, context):
        obj = context.active_object
        settings = context.scene.simplex_dual
        reference = settings.reference if settings.reference is not obj else None
        method = CORE_METHOD[settings.method]
        self.subject, self.colored = obj.name, obj
        if self.field != "DISTANCE":  # numpy throughout, well under a second: computed here
            try:
                values = field_values(obj, self.field)
            except MeshError as error:
                self.report({"ERROR"}, f"{obj.name}: {error}.")
                return None
            return lambda report: values
        points, (corner_verts, offsets) = mesh_points(obj.data), mesh_polygons(obj.data)
        return distance_work(points, corner_verts, offsets, distance_target(obj, reference), method, settings.w)

    def finish(self, context, values):
        obj, settings = self.colored, context.scene.simplex_dual
        kind = KIND[self.field]
        lo, hi = symmetric_range(values) if kind == "diverging" else finite_range(values)
        if self.field == "DISTANCE":
            lo = 0.0
        write_colors(obj.data, attribute_name(self.field), values, lo, hi, kind)
        settings.legend_target, settings.legend_object = obj, obj.name
        settings.legend_field = LABEL[self.field]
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
        shadings = view3d_shadings(context)
        if not shadings:
            self.report({"WARNING"}, "No 3D Viewport is open to show the colors in")
            return {"CANCELLED"}
        for shading in shadings:
            shading.type = "SOLID"
            shading.color_type = "VERTEX"  # shown as "Attribute" in the UI
        return {"FINISHED"}


SOURCE_COLOR = (0.15, 0.2, 0.35, 1.0)  # dark blue: the original, seen through the result's wireframe
RESULT_COLOR = (0.95, 0.75, 0.45, 1.0)


class OBJECT_OT_simplex_dual_overlay(bpy.types.Operator):
    """Show the active result on top of its source (source dark, result light with wireframe), or end that"""

    bl_idname = "object.simplex_dual_overlay"
    bl_label = "Overlay Original"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None or obj.type != "MESH":
            return refuse(cls, "Select a mesh made by To Simplex Mesh or To Triangulation")
        if source_of(obj) is None:
            if obj.get("simplex_dual_source") is None:
                return refuse(cls, f"{obj.name} was not made by To Simplex Mesh or To Triangulation")
            return refuse(cls, f"The source of {obj.name} no longer exists")
        return True

    def execute(self, context):
        result = context.active_object
        source, link = source_of(result), result.simplex_dual
        shadings = view3d_shadings(context)
        if link.overlay:
            result.matrix_world = Matrix([link.saved_matrix[4 * row:4 * row + 4] for row in range(4)])
            result.color, result.show_wire, source.color = link.saved_color, link.saved_show_wire, link.saved_source_color
            for shading in shadings:
                shading.type, shading.color_type = link.saved_shading_type, link.saved_color_type
            link.overlay = False
            self.report({"INFO"}, f"{result.name} no longer overlays {source.name}")
            return {"FINISHED"}
        link.saved_matrix = [value for row in result.matrix_world for value in row]
        link.saved_color, link.saved_show_wire, link.saved_source_color = result.color, result.show_wire, source.color
        if shadings:
            link.saved_shading_type, link.saved_color_type = shadings[0].type, shadings[0].color_type
        result.matrix_world = source.matrix_world.copy()
        source.color, result.color, result.show_wire = SOURCE_COLOR, RESULT_COLOR, True
        for shading in shadings:
            shading.type, shading.color_type = "SOLID", "OBJECT"
        link.overlay = True
        self.report({"INFO"}, f"{result.name} overlays {source.name}")
        return {"FINISHED"}


CLASSES = (OBJECT_OT_simplex_dual_color_by, VIEW3D_OT_simplex_dual_show_colors, OBJECT_OT_simplex_dual_overlay)
