"""``python -m simplex_dual …``: the batch command on the bpy module (same code as Blender's --command)."""

import sys

import bpy  # noqa: F401  (the bpy module must be importable: pip install bpy)

from .batch.cli import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
