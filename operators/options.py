"""The options every conversion takes, defined once: the operators' redo panel and the
sidebar's settings (:mod:`..ui.properties`) share these definitions and names."""

from bpy.props import BoolProperty, EnumProperty, FloatProperty

from ..core import CENTER_OF_MASS, DEFAULT_W, METHODS, TANGENT_PLANES

METHOD_TEXT = {  # core method -> (label, tooltip)
    TANGENT_PLANES: ("Tangent Planes",
                     "Dual vertices near the tangent planes of the face's vertices (Galdames & Jaillet): "
                     "keeps the shape"),
    CENTER_OF_MASS: ("Center of Mass",
                     "Dual vertices at the faces' centers of mass, like Blender's Dual Mesh node: shrinks the shape"),
}
METHOD_ITEMS = [(method.upper(), *METHOD_TEXT[method]) for method in METHODS]  # Blender enums in capitals
CORE_METHOD = {method.upper(): method for method in METHODS}


class ConversionOptions:
    """Annotations of the conversion options (a mixin for operators and property groups)."""

    method: EnumProperty(name="Method", items=METHOD_ITEMS, default=TANGENT_PLANES.upper())
    w: FloatProperty(
        name="Smoothness w", default=DEFAULT_W, min=0.0, soft_max=1.0, precision=4,
        description="Eq. (15) of the paper: how far the face center estimate follows the normals. "
                    "1/6 is exact to second order on a sphere")
    keep_original: BoolProperty(name="Keep Original", default=True,
                                description="Add the result as a new object instead of replacing the source")
    use_evaluated: BoolProperty(name="Apply Modifiers", default=True,
                                description="Convert the evaluated mesh, with modifiers applied")


CONVERSION_OPTION_NAMES = tuple(ConversionOptions.__annotations__)


def draw_convert_options(layout, owner):
    """The conversion options of an operator or of the panel's settings (same names)."""
    layout.use_property_split = True
    layout.prop(owner, "method")
    row = layout.row()
    row.enabled = owner.method == TANGENT_PLANES.upper()
    row.prop(owner, "w")
    layout.prop(owner, "keep_original")
    layout.prop(owner, "use_evaluated")


class ActiveMeshInObjectMode:
    """Operator mixin: runs on the active mesh object, in Object Mode."""

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH" and context.mode == "OBJECT"
