# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""``python -m simplex_dual …``: the batch command on the bpy module (same code as Blender's --command)."""

import sys

if __name__ == "__main__":
    try:
        import bpy  # noqa: F401  (the batch command runs on Blender's Python module)
    except ImportError:
        print(f"simplex_dual: error: this Python ({sys.executable}) has no bpy module; run the venv's Python "
              "(.venv/bin/python -m simplex_dual, made by `make demo`) or Blender "
              "(blender --background --command simplex_dual)", file=sys.stderr)
        sys.exit(1)
    from .batch.cli import main

    sys.exit(main(sys.argv[1:]))
