# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Non-destructive conversions: add a Simplex Dual node group as a Geometry Nodes modifier, or
as a node in the open node tree (the Add menu's entries)."""

import bpy
from bpy.props import BoolProperty, EnumProperty

from ..blender import node_groups
from ..blender.conversion import TO_SIMPLEX, TO_TRIANGLES
from .options import MethodOptions

DIRECTION_ITEMS = [
    (TO_SIMPLEX.upper(), "To Simplex Mesh", "Simplex Dual: triangle mesh to simplex mesh, live"),
    (TO_TRIANGLES.upper(), "To Triangulation", "Simplex Dual to Triangles: simplex mesh to triangle mesh, live"),
]
GROUP_OF_DIRECTION = {TO_SIMPLEX.upper(): node_groups.SIMPLEX_GROUP, TO_TRIANGLES.upper(): node_groups.TRIANGLES_GROUP}


class OBJECT_OT_simplex_dual_add_modifier(MethodOptions, bpy.types.Operator):
    """Add a live Simplex Dual conversion to the selected meshes: a Geometry Nodes modifier that
    follows edits, armatures and shape keys"""

    bl_idname = "object.simplex_dual_add_modifier"
    bl_label = "Add Simplex Dual Modifier"
    bl_options = {"REGISTER", "UNDO"}

    direction: EnumProperty(name="Direction", items=DIRECTION_ITEMS, default=TO_SIMPLEX.upper())
    keep_boundaries: BoolProperty(name="Keep Boundaries", default=True,
                                  description="Open borders stay where they are (boundary helper vertices)")

    @classmethod
    def poll(cls, context):
        if context.mode != "OBJECT":
            cls.poll_message_set("Switch to Object Mode to add a modifier")
            return False
        if not any(obj.type == "MESH" for obj in context.selected_objects):
            cls.poll_message_set("Select a mesh object")
            return False
        return True

    def execute(self, context):
        group = node_groups.ensure_group(GROUP_OF_DIRECTION[self.direction])
        targets = [obj for obj in context.selected_objects if obj.type == "MESH"]
        for obj in targets:
            modifier = obj.modifiers.new(group.name, "NODES")
            modifier.node_group = group
            node_groups.set_modifier_inputs(modifier, method=self.method, w=self.w,
                                            keep_boundaries=self.keep_boundaries)
            obj.modifiers.active = modifier
        self.report({"INFO"}, f"Added {group.name} to {len(targets)} object(s)")
        return {"FINISHED"}


class NODE_OT_simplex_dual_add_group(bpy.types.Operator):
    """Add a Simplex Dual node group to the open Geometry Nodes tree"""

    bl_idname = "node.simplex_dual_add_group"
    bl_label = "Add Simplex Dual Group"
    bl_options = {"REGISTER", "UNDO"}

    group: EnumProperty(name="Group", items=[(name, name, "") for name in node_groups.GROUP_NAMES])

    @classmethod
    def poll(cls, context):
        space = context.space_data
        if space is None or space.type != "NODE_EDITOR" or space.tree_type != "GeometryNodeTree":
            cls.poll_message_set("Open a Geometry Nodes editor")
            return False
        if space.edit_tree is None:
            cls.poll_message_set("Open or create a node tree first")
            return False
        return True

    def execute(self, context):
        group = node_groups.ensure_group(self.group)
        tree = context.space_data.edit_tree
        if group == tree:
            self.report({"ERROR"}, "A node group cannot contain itself.")
            return {"CANCELLED"}
        for node in tree.nodes:
            node.select = False
        node = tree.nodes.new("GeometryNodeGroup")
        node.node_tree = group
        node.location = context.space_data.cursor_location
        node.select = True
        tree.nodes.active = node
        return {"FINISHED"}

    def invoke(self, context, event):
        result = self.execute(context)
        if result == {"FINISHED"} and context.area is not None:
            bpy.ops.node.translate_attach_remove_on_cancel("INVOKE_DEFAULT")  # place it with the mouse
        return result


CLASSES = (OBJECT_OT_simplex_dual_add_modifier, NODE_OT_simplex_dual_add_group)
