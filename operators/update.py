# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The live link: recompute a conversion result from its source's current mesh.

A result remembers its source by pointer (:mod:`..blender.source_link`) and the settings it
was made with (custom properties ``simplex_dual_direction``, ``_method``, ``_w``, ``_refine``,
``_use_evaluated``). :func:`update_result` converts the source again with those settings and
swaps the new mesh into the result in place, so the result is exactly what a fresh conversion
of the source would give, while the object keeps its name, transform, modifiers, materials and
the link itself. Auto Update (:mod:`..ui.live`) calls the same function from a timer.
"""

import bpy

from ..blender.conversion import CONVERTERS, OPERATOR_OPTIONS, TO_SIMPLEX
from ..blender.mesh_data import remove_mesh
from ..blender.problems import remember_problem
from ..blender.source_link import is_linked, source_of
from ..core import DEFAULT_W, TANGENT_PLANES, MeshError
from .convert import current_mesh
from .options import refuse


def stored_settings(result):
    """The settings ``result`` was converted with: (direction, core method, w, refine, use_evaluated).

    Results made before Refine and Apply Modifiers were recorded read as refine 0 and
    modifiers applied, the defaults of the conversions then.
    """
    return (result.get("simplex_dual_direction", TO_SIMPLEX),
            result.get("simplex_dual_method", TANGENT_PLANES),
            float(result.get("simplex_dual_w", DEFAULT_W)),
            int(result.get("simplex_dual_refine", 0)),
            bool(result.get("simplex_dual_use_evaluated", True)))


def live_source(result):
    """The source ``result`` can be updated from, or None (not a linked result, or its source is gone)."""
    if result is None or result.type != "MESH" or not hasattr(result, "simplex_dual") or not is_linked(result):
        return None
    source = source_of(result)
    return source if source is not None and source.type == "MESH" else None


def update_result(result, depsgraph=None):
    """Convert ``result``'s source again with the stored settings and put the mesh into ``result``.

    ``depsgraph``: the evaluated depsgraph to read the source with its modifiers applied from
    (:func:`..blender.mesh_data.object_mesh`), when the result was made so; None: the context's.
    A source in Edit Mode is read from its edit mesh (flushed first). Returns the
    :class:`..blender.conversion.Conversion` (its ``mesh`` is now ``result.data``); raises
    :class:`MeshError` (and remembers the offending elements on the source) when the source
    no longer converts, leaving ``result`` as it was.
    """
    source = live_source(result)
    direction, method, w, refine, use_evaluated = stored_settings(result)
    if depsgraph is None and use_evaluated:
        depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh, release = current_mesh(source, depsgraph, use_evaluated)
    try:
        conversion = CONVERTERS[direction](mesh, result.data.name, method, w, refine, **OPERATOR_OPTIONS)
    except MeshError as error:
        remember_problem(source, error)
        raise
    finally:
        release()
    replace_mesh(result, conversion.mesh)
    return conversion


def replace_mesh(obj, mesh):
    """Give ``obj`` the new ``mesh``, with the old mesh's material slots and name; the old mesh
    is removed when nothing else uses it (the object, its transform and modifiers stay)."""
    old = obj.data
    for material in old.materials:
        mesh.materials.append(material)
    obj.data = mesh
    if old.users == 0:
        name = old.name
        remove_mesh(old)  # and its shape keys
        mesh.name = name


class OBJECT_OT_simplex_dual_update(bpy.types.Operator):
    """Convert the source of the selected conversion results again, with the settings they were made with,
    and replace their meshes (undoable)"""

    bl_idname = "object.simplex_dual_update"
    bl_label = "Update from Source"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None:
            return refuse(cls, "No active object: click a conversion result first")
        if live_source(obj) is None:
            if obj.type == "MESH" and hasattr(obj, "simplex_dual") and is_linked(obj):
                return refuse(cls, f"The source of {obj.name} no longer exists")
            return refuse(cls, f"{obj.name} was not made by To Simplex Mesh or To Triangulation")
        if obj.mode == "EDIT":
            return refuse(cls, f"Switch to Object Mode first: {obj.name} is being edited")
        return True

    def execute(self, context):
        results = [o for o in {context.active_object, *context.selected_objects}
                   if live_source(o) is not None and o.mode != "EDIT"]
        depsgraph = context.evaluated_depsgraph_get()
        updated, failed = [], []
        for result in sorted(results, key=lambda o: o.name):
            try:
                update_result(result, depsgraph)
                updated.append(result.name)
            except MeshError as error:
                failed.append(f"{live_source(result).name}: {error}")
        if failed:
            self.report({"ERROR"}, "Could not update from " + "; ".join(failed) + ".")
        if not updated:
            return {"CANCELLED"}
        self.report({"INFO"}, f"Updated {', '.join(updated)}")
        return {"FINISHED"}


CLASSES = (OBJECT_OT_simplex_dual_update,)
