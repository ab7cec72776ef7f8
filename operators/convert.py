# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The conversions, triangulation <-> simplex mesh, of every selected mesh object.

From Edit Mode they convert every mesh being edited, as it is now (the edit mesh is flushed
first, ``Object.update_from_editmode``), and leave the user editing the source, the result
added beside it and selected: what Blender's own Edit Mode tool that makes new objects does
(Mesh ▸ Separate: checked, the new object is selected in Object Mode, the source still in
Edit Mode), so that editing can go on and Update from Source (or Auto Update, on leaving
Edit Mode) brings the result in step. Blender's Object ▸
Convert itself is not available in Edit Mode. Replace Original (Keep Original off) has to
remove the source, so it leaves Edit Mode and makes the result active in Object Mode.
"""

import bpy

from ..blender.conversion import CONVERTERS, OPERATOR_OPTIONS, TO_SIMPLEX, TO_TRIANGLES
from ..blender.mesh_data import object_mesh, remove_mesh
from ..blender.problems import remember_problem
from ..blender.source_link import link_source
from ..core import MeshError
from .options import CORE_METHOD, ConversionOptions, draw_convert_options, refuse

RESULT_SUFFIX = {TO_SIMPLEX: "Simplex", TO_TRIANGLES: "Triangles"}


class ConvertOperator(ConversionOptions):
    """The shared execute of both conversion operators (their options: :class:`ConversionOptions`)."""

    bl_options = {"REGISTER", "UNDO"}
    direction = None

    @classmethod
    def poll(cls, context):
        if context.mode not in ("OBJECT", "EDIT_MESH"):
            return refuse(cls, "Switch to Object Mode or mesh Edit Mode first")
        if not conversion_sources(context):
            return refuse(cls, "Select the mesh objects to convert")
        return True

    def draw(self, context):
        draw_convert_options(self.layout, self)

    def execute(self, context):
        sources = conversion_sources(context)
        in_edit_mode = context.mode == "EDIT_MESH"
        if in_edit_mode and not self.keep_original:  # the source is removed: nothing is left to edit
            bpy.ops.object.mode_set(mode="OBJECT")
            in_edit_mode = False
        depsgraph = context.evaluated_depsgraph_get() if self.use_evaluated else None  # evaluating costs
        convert = CONVERTERS[self.direction]
        # Blender's own float32 positions: computed in float32, within 1e-6 of the diagonal of the
        # float64 result beyond its float32 rounding (blender/conversion.py PRECISIONS); the batch
        # command keeps float64.
        # Update from Source (operators/update.py) must convert with the same OPERATOR_OPTIONS.
        results = []
        try:
            for source in sources:
                mesh, release = current_mesh(source, depsgraph, self.use_evaluated)
                try:
                    name = f"{source.name} {RESULT_SUFFIX[self.direction]}"
                    results.append((source, convert(mesh, name, CORE_METHOD[self.method], self.w, self.refine,
                                                           **OPERATOR_OPTIONS)))
                except MeshError as error:
                    remember_problem(source, error)
                    hint = " Use Simplex ▸ Select Problems to see them." if error.indices.size else ""
                    self.report({"ERROR"}, f"{source.name}: {error}.{hint}")
                    raise
                finally:
                    release()
        except MeshError:
            for _, conversion in results:
                bpy.data.meshes.remove(conversion.mesh)
            return {"CANCELLED"}
        active = context.view_layer.objects.active
        if not in_edit_mode:  # in Edit Mode the sources stay selected: they are being edited
            for obj in context.selected_objects:
                obj.select_set(False)
        for source, conversion in results:
            place_result(context, source, conversion.mesh, self.as_keywords(), self.direction)
        if in_edit_mode:
            context.view_layer.objects.active = active
        notes = [f"{s.name}: {', '.join(c.notes)}" for s, c in results if c.notes]
        self.report({"INFO"}, f"Converted {len(results)} object(s)" + (f" ({'; '.join(notes)})" if notes else ""))
        warnings = [f"{s.name}: {'; '.join(c.warnings)}" for s, c in results if c.warnings]
        if warnings:  # what could not be kept (custom split normals, shape keys under modifiers, …)
            self.report({"WARNING"}, ". ".join(warnings) + ".")
        return {"FINISHED"}


def place_result(context, source, mesh, options, direction):
    """Link the new mesh as an object beside ``source``; select it and make it active."""
    result = bpy.data.objects.new(mesh.name, mesh)
    result.matrix_world = source.matrix_world.copy()
    for collection in source.users_collection:
        collection.objects.link(result)
    for material in source.data.materials:
        mesh.materials.append(material)
    link_source(result, source, {"direction": direction, "method": CORE_METHOD[options["method"]],
                                 "w": float(options["w"]), "refine": int(options["refine"]),
                                 "use_evaluated": bool(options["use_evaluated"])})
    if not options["keep_original"]:
        old_name = source.name
        bpy.data.objects.remove(source)
        result.name = old_name
    result.select_set(True)
    context.view_layer.objects.active = result
    return result


def current_mesh(obj, depsgraph, evaluated):
    """:func:`..blender.mesh_data.object_mesh` of ``obj`` as it is now, also in Edit Mode: (mesh, release).

    In Edit Mode the mesh data is stale, and its attribute API reads the edit mesh (which has
    no ``position`` attribute): the edit mesh is flushed (``update_from_editmode``) and a
    temporary copy of the mesh data is read, removed by ``release``. The evaluated mesh
    (modifiers applied) is a mesh of its own already.
    """
    if obj.mode == "EDIT":
        obj.update_from_editmode()
    mesh, release = object_mesh(obj, depsgraph, evaluated)
    if obj.mode != "EDIT" or mesh != obj.data:
        return mesh, release
    copy = obj.data.copy()
    return copy, lambda: remove_mesh(copy)


def conversion_sources(context):
    """The mesh objects a conversion works on: the selected ones, or in Edit Mode those being edited."""
    if context.mode == "EDIT_MESH":
        return [o for o in context.objects_in_mode if o.type == "MESH"]
    return [o for o in context.selected_objects if o.type == "MESH"]


class OBJECT_OT_to_simplex_mesh(ConvertOperator, bpy.types.Operator):
    """Convert the selected triangle meshes into their dual simplex meshes"""

    bl_idname = "object.to_simplex_mesh"
    bl_label = "To Simplex Mesh"
    direction = TO_SIMPLEX


class OBJECT_OT_to_triangulation(ConvertOperator, bpy.types.Operator):
    """Convert the selected simplex meshes into their dual triangulations"""

    bl_idname = "object.to_triangulation"
    bl_label = "To Triangulation"
    direction = TO_TRIANGLES


CLASSES = (OBJECT_OT_to_simplex_mesh, OBJECT_OT_to_triangulation)
