"""View3D ▸ Sidebar ▸ Simplex: what the active mesh is, conversions, round-trip check."""

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, PointerProperty, StringProperty

from ..core import DEFAULT_W
from ..operators.colour import FIELDS
from ..operators.convert import METHOD_ITEMS, draw_convert_options
from ..operators.inspect import CHECK_PROPERTIES, statistics_of
from ..operators.problems import problem_of

KIND_LABEL = {"triangulation": "Triangulation", "simplex": "Simplex Mesh", "other": "Neither"}


class SimplexDualSettings(bpy.types.PropertyGroup):
    """Options the panel passes to the operators, and the last round-trip result."""

    method: EnumProperty(name="Method", items=METHOD_ITEMS, default="TANGENT_PLANES")
    w: FloatProperty(name="Smoothness w", default=DEFAULT_W, min=0.0, soft_max=1.0, precision=4)
    keep_original: BoolProperty(name="Keep Original", default=True)
    use_evaluated: BoolProperty(name="Apply Modifiers", default=True)
    reference: PointerProperty(name="Reference", type=bpy.types.Object, poll=lambda self, obj: obj.type == "MESH",
                               description="Mesh to measure distances to; empty: the round trip's result")
    legend_object: StringProperty()
    legend_field: StringProperty()
    legend_min: FloatProperty(precision=6)
    legend_max: FloatProperty(precision=6)
    __annotations__.update(CHECK_PROPERTIES)


class VIEW3D_PT_simplex_dual(bpy.types.Panel):
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Simplex"
    bl_label = "Simplex Dual"

    def draw(self, context):
        layout = self.layout
        obj = context.active_object
        settings = context.scene.simplex_dual
        if obj is None or obj.type != "MESH":
            layout.label(text="Select a mesh object", icon="INFO")
            return
        if context.mode != "OBJECT":
            layout.label(text="Switch to Object Mode to analyse", icon="INFO")
        else:
            draw_statistics(layout, obj, statistics_of(obj))
        box = layout.box()
        box.label(text="Convert")
        draw_convert_options(box.column(), settings)
        row = box.row(align=True)
        for idname in ("object.to_simplex_mesh", "object.to_triangulation"):
            op = row.operator(idname)
            op.method, op.w = settings.method, settings.w
            op.keep_original, op.use_evaluated = settings.keep_original, settings.use_evaluated
        if problem_of(obj):
            box.operator("mesh.simplex_dual_select_problems", icon="RESTRICT_SELECT_OFF")
        draw_colouring(layout, obj, settings)
        box = layout.box()
        box.operator("object.simplex_dual_round_trip", icon="FILE_REFRESH")
        if settings.check_object == obj.name:
            col = box.column(align=True)
            col.label(text="Distance to original (% of bbox diagonal)")
            col.label(text=f"max {settings.check_max:.4f}   mean {settings.check_mean:.4f}   "
                           f"RMS {settings.check_rms:.4f}")


def draw_colouring(layout, obj, settings):
    box = layout.box()
    box.label(text="Colour by")
    grid = box.grid_flow(columns=2, even_columns=True, align=True)
    for key, label, _, _ in FIELDS:
        grid.operator("object.simplex_dual_color_by", text=label).field = key
    box.prop(settings, "reference")
    if settings.legend_object == obj.name:
        box.label(text=f"{settings.legend_field}: {settings.legend_min:.4g} … {settings.legend_max:.4g}",
                  icon="COLOR")
    row = box.row(align=True)
    row.operator("view3d.simplex_dual_show_colors", icon="SHADING_SOLID")
    row.operator("object.simplex_dual_overlay", icon="OVERLAY")


def draw_statistics(layout, obj, stats):
    box = layout.box()
    kind = KIND_LABEL[stats["kind"]]
    box.label(text=f"{obj.name}: {kind}", icon="MESH_DATA")
    if stats["why"]:
        for line in wrap(stats["why"], 48):
            box.label(text=line)
    grid = box.grid_flow(columns=2, even_columns=True, align=True)
    genus = "–" if stats["genus"] is None else str(stats["genus"])
    euler = "–" if stats["euler"] is None else str(stats["euler"])
    for label, value in (("Vertices", stats["vertices"]), ("Edges", stats["edges"]), ("Faces", stats["faces"]),
                         ("Components", stats["components"]), ("Boundary loops", stats["boundary_loops"]),
                         ("Genus", genus), ("Euler", euler),
                         ("Non-manifold edges", stats["non_manifold_edges"]),
                         ("Non-manifold vertices", stats["non_manifold_vertices"]),
                         ("Loose vertices", stats["loose_vertices"])):
        grid.label(text=label)
        grid.label(text=str(value))
    if stats["problem_edges"].size or stats["problem_vertices"].size:
        box.operator("object.simplex_dual_select_non_manifold", icon="RESTRICT_SELECT_OFF")


def wrap(text, width):
    words, lines, line = text.split(), [], ""
    for word in words:
        if len(line) + len(word) + 1 > width and line:
            lines.append(line)
            line = word
        else:
            line = f"{line} {word}".strip()
    return lines + ([line] if line else [])


CLASSES = (SimplexDualSettings, VIEW3D_PT_simplex_dual)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.simplex_dual = bpy.props.PointerProperty(type=SimplexDualSettings)


def unregister():
    del bpy.types.Scene.simplex_dual
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
