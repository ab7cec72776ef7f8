# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The interface: the sidebar panel, menu entries and the scene settings they share with the operators."""

from . import live, menus, node_menu, panel, properties


def register():
    properties.register()
    panel.register()
    menus.register()
    node_menu.register()
    live.register()


def unregister():
    live.unregister()
    node_menu.unregister()
    menus.unregister()
    panel.unregister()
    properties.unregister()
