# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Simplex Dual: triangle meshes to simplex meshes and back, keeping the shape.

Registration only. Submodules are imported in ``register`` so that ``core`` stays
importable (and testable) without Blender.
"""

_cli_handle = None


def register():
    global _cli_handle
    import bpy

    from . import operators, ui
    from .batch import cli

    operators.register()
    ui.register()
    if hasattr(bpy.utils, "register_cli_command"):
        _cli_handle = bpy.utils.register_cli_command("simplex_dual", cli.main)


def unregister():
    global _cli_handle
    import bpy

    from . import operators, ui

    if _cli_handle is not None:
        bpy.utils.unregister_cli_command(_cli_handle)
        _cli_handle = None
    ui.unregister()
    operators.unregister()
