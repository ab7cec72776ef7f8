"""The scene's Simplex Dual settings: the conversion options (shared with the operators,
defined once in :mod:`..operators.options`) and what the sidebar shows between redraws."""

import bpy
from bpy.props import FloatProperty, IntProperty, PointerProperty, StringProperty

from ..operators.options import ConversionOptions


class SimplexDualSettings(ConversionOptions, bpy.types.PropertyGroup):
    """Options the panel passes to the operators, and the last round-trip and color results."""

    reference: PointerProperty(name="Reference", type=bpy.types.Object, poll=lambda self, obj: obj.type == "MESH",
                               description="Mesh to measure distances to; empty: the round trip's result")
    legend_object: StringProperty()
    legend_field: StringProperty()
    legend_min: FloatProperty(precision=6)
    legend_max: FloatProperty(precision=6)
    check_object: StringProperty(name="Checked Object")
    check_max: FloatProperty(name="Max", precision=4, subtype="PERCENTAGE")
    check_mean: FloatProperty(name="Mean", precision=4, subtype="PERCENTAGE")
    check_rms: FloatProperty(name="RMS", precision=4, subtype="PERCENTAGE")
    check_samples: IntProperty(name="Samples")


CLASSES = (SimplexDualSettings,)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.simplex_dual = PointerProperty(type=SimplexDualSettings)


def unregister():
    del bpy.types.Scene.simplex_dual
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
