# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The extension's properties: the scene's settings (the conversion options, shared with the
operators and defined once in :mod:`..operators.options`, and what the sidebar shows
between redraws), and each object's link to the object it was converted from
(read and written through :mod:`..blender.source_link`)."""

import bpy
from bpy.props import BoolProperty, FloatProperty, FloatVectorProperty, IntProperty, PointerProperty, StringProperty

from ..operators.options import ConversionOptions


def auto_update_changed(link):
    """Turning Auto Update on brings the result in step at once (the source may have changed since)."""
    from .live import schedule

    if link.auto_update and isinstance(link.id_data, bpy.types.Object):
        schedule(link.id_data)


def is_mesh(_self, obj):
    return obj.type == "MESH"


class SimplexDualSettings(ConversionOptions, bpy.types.PropertyGroup):
    """Options the panel passes to the operators, and the last round-trip and color results."""

    reference: PointerProperty(name="Reference", type=bpy.types.Object, poll=is_mesh,
                               description="Mesh to measure distances to; when empty, the mesh "
                                           "converted to its dual and back")
    legend_target: PointerProperty(name="Colored Object", type=bpy.types.Object,
                                   description="The object the color legend belongs to")
    legend_object: StringProperty(name="Colored Object Name")
    legend_field: StringProperty(name="Colored Quantity")
    legend_min: FloatProperty(name="Lowest Value", precision=6)
    legend_max: FloatProperty(name="Highest Value", precision=6)
    check_target: PointerProperty(name="Checked Object", type=bpy.types.Object,
                                  description="The object of the last round-trip check")
    check_object: StringProperty(name="Checked Object Name")
    check_max: FloatProperty(name="Max", precision=4, subtype="PERCENTAGE")
    check_mean: FloatProperty(name="Mean", precision=4, subtype="PERCENTAGE")
    check_rms: FloatProperty(name="RMS", precision=4, subtype="PERCENTAGE")
    check_samples: IntProperty(name="Samples Measured",
                               description="Samples the last round-trip check measured (above about 30,000 "
                                           "triangles a part of Metro's, standing for the rest)")


class SimplexDualObject(bpy.types.PropertyGroup):
    """An object's link to its source (a conversion result) and the state Overlay Original restores."""

    source: PointerProperty(name="Source", type=bpy.types.Object,
                            description="The object this mesh was converted from")
    linked: BoolProperty(name="Linked", description="The source was recorded as a pointer (it may be deleted since)")
    auto_update: BoolProperty(name="Auto Update", default=False, update=lambda self, context: auto_update_changed(self),
                              description="Convert the source again whenever its geometry changes (after a short "
                                          "pause, and once it leaves Edit Mode), keeping this result in step. "
                                          "Off by default")
    overlay: BoolProperty(name="Overlay", description="This object is shown on top of its source")
    saved_matrix: FloatVectorProperty(name="Saved Transform", size=16)
    saved_color: FloatVectorProperty(name="Saved Color", size=4, subtype="COLOR", min=0.0, max=1.0,
                                     default=(1.0, 1.0, 1.0, 1.0))
    saved_source_color: FloatVectorProperty(name="Saved Source Color", size=4, subtype="COLOR", min=0.0, max=1.0,
                                            default=(1.0, 1.0, 1.0, 1.0))
    saved_show_wire: BoolProperty(name="Saved Wireframe")
    saved_shading_type: StringProperty(name="Saved Shading", default="SOLID")
    saved_color_type: StringProperty(name="Saved Shading Color", default="MATERIAL")


CLASSES = (SimplexDualSettings, SimplexDualObject)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.simplex_dual = PointerProperty(type=SimplexDualSettings)
    bpy.types.Object.simplex_dual = PointerProperty(type=SimplexDualObject)


def unregister():
    del bpy.types.Object.simplex_dual
    del bpy.types.Scene.simplex_dual
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
