"""Sidebar panel and menu entries."""

from . import menus, panel


def register():
    panel.register()
    menus.register()


def unregister():
    menus.unregister()
    panel.unregister()
