"""Object-mode operators: triangulation <-> simplex mesh on every selected mesh object."""

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty

from ..core import DEFAULT_W, MeshError
from .conversion import CONVERTERS, TO_SIMPLEX, TO_TRIANGLES
from .mesh_data import object_mesh
from .problems import remember_problem

METHOD_ITEMS = [
    ("TANGENT_PLANES", "Tangent Planes",
     "Dual vertices near the tangent planes of the face's vertices (Galdames & Jaillet): keeps the shape"),
    ("CENTER_OF_MASS", "Center of Mass",
     "Dual vertices at the faces' centers of mass, like Blender's Dual Mesh node: shrinks the shape"),
]
CORE_METHOD = {"TANGENT_PLANES": "tangent_planes", "CENTER_OF_MASS": "center_of_mass"}
RESULT_SUFFIX = {TO_SIMPLEX: "Simplex", TO_TRIANGLES: "Triangles"}


class ConvertOptions:
    """Properties and the shared execute of both conversion operators."""

    bl_options = {"REGISTER", "UNDO"}
    direction = None

    method: EnumProperty(name="Method", items=METHOD_ITEMS, default="TANGENT_PLANES")
    w: FloatProperty(
        name="Smoothness w", default=DEFAULT_W, min=0.0, soft_max=1.0, precision=4,
        description="Eq. (15) of the paper: how far the face center estimate follows the normals. "
                    "1/6 is exact to second order on a sphere")
    keep_original: BoolProperty(name="Keep Original", default=True,
                                description="Add the result as a new object instead of replacing the source")
    use_evaluated: BoolProperty(name="Apply Modifiers", default=True,
                                description="Convert the evaluated mesh, with modifiers applied")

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
                    results.append((source, convert(mesh, name, CORE_METHOD[self.method], self.w)))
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
        return {"FINISHED"}


def draw_convert_options(layout, owner):
    """The four conversion options of an operator or of the panel's settings (same names)."""
    layout.use_property_split = True
    layout.prop(owner, "method")
    row = layout.row()
    row.enabled = owner.method == "TANGENT_PLANES"
    row.prop(owner, "w")
    layout.prop(owner, "keep_original")
    layout.prop(owner, "use_evaluated")


class ActiveMeshInObjectMode:
    """Operator mixin: runs on the active mesh object, in Object Mode."""

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH" and context.mode == "OBJECT"


def place_result(context, source, mesh, options, direction):
    """Link the new mesh as an object beside ``source``; select it and make it active."""
    result = bpy.data.objects.new(mesh.name, mesh)
    result.matrix_world = source.matrix_world.copy()
    for collection in source.users_collection:
        collection.objects.link(result)
    for material in source.data.materials:
        mesh.materials.append(material)
    result["simplex_dual_source"] = source.name
    result["simplex_dual_direction"] = direction
    result["simplex_dual_method"] = CORE_METHOD[options["method"]]
    result["simplex_dual_w"] = float(options["w"])
    if not options["keep_original"]:
        old_name = source.name
        bpy.data.objects.remove(source)
        result.name = old_name
    result.select_set(True)
    context.view_layer.objects.active = result
    return result


class OBJECT_OT_to_simplex_mesh(ConvertOptions, bpy.types.Operator):
    """Convert the selected triangle meshes into their dual simplex meshes"""

    bl_idname = "object.to_simplex_mesh"
    bl_label = "To Simplex Mesh"
    direction = TO_SIMPLEX


class OBJECT_OT_to_triangulation(ConvertOptions, bpy.types.Operator):
    """Convert the selected simplex meshes into their dual triangulations"""

    bl_idname = "object.to_triangulation"
    bl_label = "To Triangulation"
    direction = TO_TRIANGLES


CLASSES = (OBJECT_OT_to_simplex_mesh, OBJECT_OT_to_triangulation)
