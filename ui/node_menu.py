# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Geometry Nodes ▸ Add ▸ Simplex Dual: the two node groups, and when they are made.

When the groups are made (the choice, and why):
* **On use only.** The Add-menu entries and ``object.simplex_dual_add_modifier`` call
  :func:`..blender.node_groups.ensure_group`, which reuses our group (found by its custom
  property, so a rename is followed) or builds it. A file that never uses them gets none, so
  saving such a file does not store two unused groups in it, and registering again (or
  enabling the extension twice) creates nothing: no duplicates.
* **Saved with their users.** A group in use (a modifier, a group node) has users and is
  saved with the .blend; on reload it is found again by its property, not rebuilt.
* **Kept in step with the core.** A ``load_post`` handler (persistent, so it survives file
  loads) and a one-shot timer at registration rebuild, in place, the groups that a file has
  but that another version of this extension built (their stamp differs): modifiers and
  group nodes keep pointing at the same data-block.
"""

import bpy
from bpy.app.handlers import persistent

from ..blender import node_groups
from ..operators.modifier import NODE_OT_simplex_dual_add_group

# The Geometry Nodes add menu: its own class in 4.2 and 5.0; NODE_MT_add (all editors) elsewhere.
ADD_MENUS = ("NODE_MT_geometry_node_add_all", "NODE_MT_add")


class NODE_MT_simplex_dual_add(bpy.types.Menu):
    """Simplex Dual's node groups (live triangulation <-> simplex mesh conversions)"""

    bl_idname = "NODE_MT_simplex_dual_add"
    bl_label = "Simplex Dual"

    def draw(self, context):
        layout = self.layout
        layout.operator_context = "INVOKE_REGION_WIN"
        for name, icon in zip(node_groups.GROUP_NAMES, ("MESH_ICOSPHERE", "MESH_DATA")):
            layout.operator(NODE_OT_simplex_dual_add_group.bl_idname, text=name, icon=icon).group = name


def draw_add_menu_entry(self, context):
    space = context.space_data
    if getattr(space, "tree_type", None) != "GeometryNodeTree":
        return
    self.layout.separator()
    self.layout.menu(NODE_MT_simplex_dual_add.bl_idname, icon="MOD_NODES")


def add_menu():
    for name in ADD_MENUS:
        menu = getattr(bpy.types, name, None)
        if menu is not None:
            return menu
    return None


@persistent
def refresh_after_load(*_args):
    """Rebuild the groups of a just-loaded file that another version built (creates none)."""
    node_groups.refresh_node_groups()


def refresh_when_ready():
    """One-shot timer: registration may run while ``bpy.data`` is not yet accessible."""
    try:
        node_groups.refresh_node_groups()
    except AttributeError:  # still restricted: try once more shortly
        return 0.5
    return None


CLASSES = (NODE_MT_simplex_dual_add,)


def register():
    """Safe to call twice: nothing is registered or appended a second time."""
    for cls in CLASSES:
        if not cls.is_registered:
            bpy.utils.register_class(cls)
    menu = add_menu()
    if menu is not None and draw_add_menu_entry not in getattr(menu.draw, "_draw_funcs", ()):
        menu.append(draw_add_menu_entry)
    if refresh_after_load not in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.append(refresh_after_load)
    if not bpy.app.timers.is_registered(refresh_when_ready):
        bpy.app.timers.register(refresh_when_ready, first_interval=0.0)


def unregister():
    if bpy.app.timers.is_registered(refresh_when_ready):
        bpy.app.timers.unregister(refresh_when_ready)
    if refresh_after_load in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(refresh_after_load)
    menu = add_menu()
    if menu is not None:
        menu.remove(draw_add_menu_entry)
    for cls in reversed(CLASSES):
        if cls.is_registered:
            bpy.utils.unregister_class(cls)
