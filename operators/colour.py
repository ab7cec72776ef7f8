"""Colour a mesh by a per-vertex quantity, show it, and overlay original and result (paper Figs. 8-9)."""

import bpy
import numpy as np
from bpy.props import EnumProperty

from ..core import (DualTopology, MeshError, colormap, finite_range, metric_deviation, simplex_geometry,
                    symmetric_range)
from .convert import CORE_METHOD, ActiveMeshInObjectMode
from .evaluation import round_trip_of_arrays, vertex_distances
from .mesh_data import mesh_points, mesh_polygons

FIELDS = [
    ("SIMPLEX_ANGLE", "Simplex Angle", "Simplex angle (radians) of every vertex of a simplex mesh", "diverging"),
    ("MEAN_CURVATURE", "Mean Curvature", "|sin(simplex angle)| / circle radius, on a simplex mesh", "sequential"),
    ("METRIC_DEVIATION", "Metric Deviation", "Distance of the metric parameters from (1/3, 1/3, 1/3)", "sequential"),
    ("DISTANCE", "Distance", "Distance of every vertex to the reference object, or to the round trip's "
                             "result when no reference is chosen", "sequential"),
]
KIND = {key: kind for key, _, _, kind in FIELDS}
LABEL = {key: label for key, label, _, _ in FIELDS}


def attribute_name(field):
    return f"Simplex {LABEL[field]}"


def simplex_values(points, corner_verts, offsets, field):
    topology = DualTopology.from_simplex(corner_verts, offsets, len(points))
    geometry = simplex_geometry(points, topology.neighbours)
    if field == "SIMPLEX_ANGLE":
        return geometry.angle
    if field == "MEAN_CURVATURE":
        return geometry.mean_curvature
    return metric_deviation(geometry)


def field_values(obj, field, reference, method, w):
    """(n,) values of ``field`` at the vertices of ``obj`` (NaN where undefined), and a unit label."""
    points, (corner_verts, offsets) = mesh_points(obj.data), mesh_polygons(obj.data)
    if field != "DISTANCE":
        try:
            return simplex_values(points, corner_verts, offsets, field)
        except MeshError as error:
            raise MeshError(error.kind, f"colouring by {LABEL[field].lower()} needs a simplex mesh ({error})",
                            error.indices, error.domain) from None
    if reference is not None:
        other = (mesh_points(reference.data), *mesh_polygons(reference.data))
        # The reference's vertices in this object's frame.
        to_local = obj.matrix_world.inverted() @ reference.matrix_world
        rotation, translation = np.array(to_local.to_3x3()), np.array(to_local.translation)
        other = (other[0] @ rotation.T + translation, other[1], other[2])
    else:
        _, back = round_trip_of_arrays(points, corner_verts, offsets, method, w)
        other = back
    return vertex_distances(points, other)


def write_colours(mesh, name, values, lo, hi, kind):
    """Store ``colormap(values)`` as point colour attribute ``name`` and make it the active one."""
    old = mesh.color_attributes.get(name)
    if old is not None:
        mesh.color_attributes.remove(old)
    attribute = mesh.color_attributes.new(name, "FLOAT_COLOR", "POINT")
    attribute.data.foreach_set("color", colormap(values, lo, hi, kind).astype(np.float32).ravel())
    mesh.color_attributes.active_color = attribute
    return attribute


class OBJECT_OT_simplex_dual_color_by(ActiveMeshInObjectMode, bpy.types.Operator):
    """Colour the active mesh by a per-vertex quantity (a colour attribute, with its range in the panel)"""

    bl_idname = "object.simplex_dual_color_by"
    bl_label = "Colour By"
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
        write_colours(obj.data, attribute_name(self.field), values, lo, hi, kind)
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
    """Show colour attributes in the 3D Views (Solid shading, Attribute colour)"""

    bl_idname = "view3d.simplex_dual_show_colors"
    bl_label = "Show Colours"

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
