"""The interface: the sidebar panel, menu entries and the scene settings they share with the operators."""

from . import menus, panel, properties


def register():
    properties.register()
    panel.register()
    menus.register()


def unregister():
    menus.unregister()
    panel.unregister()
    properties.unregister()
