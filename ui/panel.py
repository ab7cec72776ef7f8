# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""View3D ▸ Sidebar ▸ Simplex: what the active mesh is, and three sub-panels: Conversion,
Inspection (statistics, round-trip check) and Colors.

Drawing only looks up statistics (:func:`..blender.statistics.statistics_of` computes them
on the first draw after a change of the mesh, then answers from its cache); the handlers
registered here keep the caches honest across edits and file loads.
"""

import bpy

from ..blender import problems, statistics
from ..blender.attributes import attribute_summary
from ..blender.coloring import FIELDS
from ..blender.problems import problem_of
from ..blender.source_link import source_of
from ..blender.statistics import statistics_of
from ..operators.options import CONVERSION_OPTION_NAMES, draw_convert_options
from ..operators.update import live_source

KIND_LABEL = {"triangulation": "Triangulation", "simplex": "Simplex Mesh", "other": "Neither"}
HANDLERS = (  # (bpy.app.handlers list name, persistent handler)
    ("depsgraph_update_post", statistics.note_changes),
    ("load_post", statistics.forget_on_load),
    ("load_post", problems.forget_on_load),
)


def active_mesh(context):
    obj = context.active_object
    return obj if obj is not None and obj.type == "MESH" else None


class SimplexDualPanel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Simplex"


class VIEW3D_PT_simplex_dual(SimplexDualPanel, bpy.types.Panel):
    bl_label = "Simplex Dual"

    def draw(self, context):
        layout = self.layout
        obj = active_mesh(context)
        if obj is None:
            layout.label(text="Select a Mesh Object", icon="INFO")
        elif context.mode != "OBJECT":
            layout.label(text=f"{obj.name}: Switch to Object Mode to Inspect", icon="INFO")
        else:
            stats = statistics_of(obj)
            layout.label(text=f"{obj.name}: {KIND_LABEL[stats['kind']]}", icon="MESH_DATA")
            for line in wrap(stats["why"], 48):
                layout.label(text=line)


class SimplexDualSubPanel(SimplexDualPanel):
    bl_parent_id = "VIEW3D_PT_simplex_dual"

    @classmethod
    def poll(cls, context):
        return active_mesh(context) is not None


class VIEW3D_PT_simplex_dual_conversion(SimplexDualSubPanel, bpy.types.Panel):
    bl_label = "Conversion"

    def draw(self, context):
        layout, obj = self.layout, context.active_object
        settings = context.scene.simplex_dual
        draw_convert_options(layout.column(), settings)
        row = layout.row(align=True)
        for idname in ("object.to_simplex_mesh", "object.to_triangulation"):
            op = row.operator(idname)
            for name in CONVERSION_OPTION_NAMES:
                setattr(op, name, getattr(settings, name))
        row = layout.row(align=True)  # the same conversions, live: a Geometry Nodes modifier
        for direction, text in (("TO_SIMPLEX", "Live Simplex"), ("TO_TRIANGLES", "Live Triangles")):
            op = row.operator("object.simplex_dual_add_modifier", text=text, icon="MODIFIER")
            op.direction, op.method, op.w = direction, settings.method, settings.w
        if live_source(obj) is not None:  # a result of To Simplex Mesh or To Triangulation, its source alive
            row = layout.row(align=True)
            row.operator("object.simplex_dual_update", icon="FILE_REFRESH")
            row.prop(obj.simplex_dual, "auto_update", toggle=True)
        if problem_of(obj):
            row = layout.row(align=True)
            row.operator("mesh.simplex_dual_select_problems", icon="RESTRICT_SELECT_OFF")
            row.operator("object.simplex_dual_make_convertible", icon="TOOL_SETTINGS")


class VIEW3D_PT_simplex_dual_inspection(SimplexDualSubPanel, bpy.types.Panel):
    bl_label = "Inspection"

    def draw(self, context):
        layout, obj = self.layout, context.active_object
        settings = context.scene.simplex_dual
        if context.mode == "OBJECT":
            draw_statistics(layout, statistics_of(obj))
            draw_attributes(layout, obj)
        layout.operator("object.simplex_dual_round_trip", icon="FILE_REFRESH")
        if settings.check_target == obj:
            col = layout.column(align=True)
            col.label(text="Distance to Original (% of Bounding Box Diagonal)")
            col.label(text=f"Max {settings.check_max:.3g}   Mean {settings.check_mean:.3g}   "
                           f"RMS {settings.check_rms:.3g}")


class VIEW3D_PT_simplex_dual_colors(SimplexDualSubPanel, bpy.types.Panel):
    bl_label = "Colors"

    def draw(self, context):
        layout, obj = self.layout, context.active_object
        settings = context.scene.simplex_dual
        layout.label(text="Color By")
        grid = layout.grid_flow(columns=2, even_columns=True, align=True)
        for key, label, _, _ in FIELDS:
            grid.operator("object.simplex_dual_color_by", text=label).field = key
        layout.prop(settings, "reference")
        if settings.legend_target == obj:
            layout.label(text=f"{settings.legend_field}: {settings.legend_min:.4g} … {settings.legend_max:.4g}",
                         icon="COLOR")
        row = layout.row(align=True)
        row.operator("view3d.simplex_dual_show_colors", icon="SHADING_SOLID")
        overlay = source_of(obj) is not None and obj.simplex_dual.overlay
        row.operator("object.simplex_dual_overlay", icon="OVERLAY", depress=overlay)


STATISTICS_ROWS = (("Vertices", "vertices"), ("Edges", "edges"), ("Faces", "faces"),
                   ("Components", "components"), ("Boundary Loops", "boundary_loops"),
                   ("Genus", "genus"), ("Euler Characteristic", "euler"),
                   ("Non-Manifold Edges", "non_manifold_edges"),
                   ("Non-Manifold Vertices", "non_manifold_vertices"),
                   ("Loose Vertices", "loose_vertices"))


def draw_attributes(layout, obj):
    """What the mesh carries across a conversion: UV maps, colors, vertex groups, shape keys, attributes."""
    carried = attribute_summary(obj.data, obj)
    if not carried:
        return
    box = layout.box()
    box.label(text=f"Carried Across ({len(carried)})", icon="GROUP_VERTEX")
    grid = box.grid_flow(columns=2, even_columns=False, align=True)
    for name, domain, data_type, kind in carried:
        grid.label(text=name)
        grid.label(text=f"{kind.title()}, {domain.title()} {data_type.replace('_', ' ').title()}")


def draw_statistics(layout, stats):
    grid = layout.grid_flow(columns=2, even_columns=True, align=True)
    for label, key in STATISTICS_ROWS:
        grid.label(text=label)
        grid.label(text="–" if stats[key] is None else str(stats[key]))
    if stats["problem_edges"].size or stats["problem_vertices"].size:
        row = layout.row(align=True)
        row.operator("object.simplex_dual_select_non_manifold", icon="RESTRICT_SELECT_OFF")
        row.operator("object.simplex_dual_make_convertible", icon="TOOL_SETTINGS")


def wrap(text, width):
    words, lines, line = text.split(), [], ""
    for word in words:
        if len(line) + len(word) + 1 > width and line:
            lines.append(line)
            line = word
        else:
            line = f"{line} {word}".strip()
    return lines + ([line] if line else [])


CLASSES = (VIEW3D_PT_simplex_dual, VIEW3D_PT_simplex_dual_conversion, VIEW3D_PT_simplex_dual_inspection,
           VIEW3D_PT_simplex_dual_colors)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    for name, handler in HANDLERS:
        handlers = getattr(bpy.app.handlers, name)
        if handler not in handlers:
            handlers.append(handler)


def unregister():
    for name, handler in HANDLERS:
        handlers = getattr(bpy.app.handlers, name)
        if handler in handlers:
            handlers.remove(handler)
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
    statistics.forget_all()
    problems.forget_all()
