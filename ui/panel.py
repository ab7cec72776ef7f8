"""View3D ▸ Sidebar ▸ Simplex: what the active mesh is, conversions, round-trip check."""

import bpy

from ..blender import problems, statistics
from ..blender.coloring import FIELDS
from ..blender.problems import problem_of
from ..blender.statistics import forget_changed, statistics_of
from ..operators.options import CONVERSION_OPTION_NAMES, draw_convert_options

KIND_LABEL = {"triangulation": "Triangulation", "simplex": "Simplex Mesh", "other": "Neither"}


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
            layout.label(text="Switch to Object Mode to analyze", icon="INFO")
        else:
            draw_statistics(layout, obj, statistics_of(obj))
        box = layout.box()
        box.label(text="Convert")
        draw_convert_options(box.column(), settings)
        row = box.row(align=True)
        for idname in ("object.to_simplex_mesh", "object.to_triangulation"):
            op = row.operator(idname)
            for name in CONVERSION_OPTION_NAMES:
                setattr(op, name, getattr(settings, name))
        if problem_of(obj):
            box.operator("mesh.simplex_dual_select_problems", icon="RESTRICT_SELECT_OFF")
        draw_coloring(layout, obj, settings)
        box = layout.box()
        box.operator("object.simplex_dual_round_trip", icon="FILE_REFRESH")
        if settings.check_object == obj.name:
            col = box.column(align=True)
            col.label(text="Distance to original (% of bbox diagonal)")
            col.label(text=f"max {settings.check_max:.4f}   mean {settings.check_mean:.4f}   "
                           f"RMS {settings.check_rms:.4f}")


def draw_coloring(layout, obj, settings):
    box = layout.box()
    box.label(text="Color by")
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


CLASSES = (VIEW3D_PT_simplex_dual,)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.app.handlers.depsgraph_update_post.append(forget_changed)


def unregister():
    if forget_changed in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.remove(forget_changed)
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
    statistics.forget_all()
    problems.forget_all()
