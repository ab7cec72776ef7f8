"""Object-mode operators: triangulation <-> simplex mesh on every selected mesh object."""

import bpy

from ..blender.conversion import CONVERTERS, TO_SIMPLEX, TO_TRIANGLES
from ..blender.mesh_data import object_mesh
from ..blender.problems import remember_problem
from ..blender.source_link import link_source
from ..core import MeshError
from .options import CORE_METHOD, ConversionOptions, draw_convert_options

RESULT_SUFFIX = {TO_SIMPLEX: "Simplex", TO_TRIANGLES: "Triangles"}


class ConvertOperator(ConversionOptions):
    """The shared execute of both conversion operators (their options: :class:`ConversionOptions`)."""

    bl_options = {"REGISTER", "UNDO"}
    direction = None

    @classmethod
    def poll(cls, context):
        return context.mode == "OBJECT" and any(o.type == "MESH" for o in context.selected_objects)

    def draw(self, context):
        draw_convert_options(self.layout, self)

    def execute(self, context):
        sources = [o for o in context.selected_objects if o.type == "MESH"]
        depsgraph = context.evaluated_depsgraph_get() if self.use_evaluated else None  # evaluating costs
        convert = CONVERTERS[self.direction]
        results = []
        try:
            for source in sources:
                mesh, release = object_mesh(source, depsgraph, self.use_evaluated)
                try:
                    name = f"{source.name} {RESULT_SUFFIX[self.direction]}"
                    results.append((source, convert(mesh, name, CORE_METHOD[self.method], self.w, self.refine)))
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
        for obj in context.selected_objects:
            obj.select_set(False)
        for source, conversion in results:
            place_result(context, source, conversion.mesh, self.as_keywords(), self.direction)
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
    settings = {"direction": direction, "method": CORE_METHOD[options["method"]], "w": float(options["w"])}
    if hasattr(result, "simplex_dual"):  # the pointer property the interface registers
        link_source(result, source, settings)
    else:
        result["simplex_dual_source"] = source.name
        for key, value in settings.items():
            result[f"simplex_dual_{key}"] = value
    if not options["keep_original"]:
        old_name = source.name
        bpy.data.objects.remove(source)
        result.name = old_name
    result.select_set(True)
    context.view_layer.objects.active = result
    return result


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
