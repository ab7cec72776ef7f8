# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""`make demo`: the main job on built-in meshes (Blender's Suzanne and an icosphere).

Writes the inputs, converts them with the batch command (the same code path as
``python -m simplex_dual``), measures the round trip against center of mass, and
says where everything is.

    .venv/bin/python tools/demo.py OUT_DIR
"""

import os
import shlex
import sys

import bpy

from simplex_dual.batch.cli import main
from simplex_dual.blender.file_io import write_mesh


def run(*args):
    """Run the batch command in this process, first echoing it as a command that works when pasted
    anywhere: this interpreter (the venv's, which has bpy and the package) and absolute paths."""
    words = [absolute(str(a)) for a in args]
    print("$ " + " ".join(shlex.quote(w) for w in [sys.executable, "-m", "simplex_dual", *words]), flush=True)
    status = main(words)
    if status:
        sys.exit(status)


def absolute(word):
    """A path made absolute (a trailing / kept: it asks for a folder); options and numbers as they are."""
    if os.path.sep not in word:
        return word
    return os.path.abspath(word) + (os.path.sep if word.endswith(os.path.sep) else "")


def built_in_meshes(folder):
    """Suzanne (subdivided once, quads, open, 3 parts) and a unit icosphere, as PLY files."""
    bpy.ops.wm.read_homefile(use_empty=True)
    paths = []
    bpy.ops.mesh.primitive_monkey_add()
    monkey = bpy.context.active_object
    modifier = monkey.modifiers.new("Subdivision", "SUBSURF")
    modifier.levels = 1
    depsgraph = bpy.context.evaluated_depsgraph_get()
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=5, radius=1.0)
    for obj, name in ((monkey, "suzanne"), (bpy.context.active_object, "icosphere")):
        mesh = bpy.data.meshes.new_from_object(obj.evaluated_get(depsgraph))
        path = os.path.join(folder, f"{name}.ply")
        write_mesh(mesh, path)
        paths.append(path)
    return paths


def demo(out):
    inputs = os.path.join(out, "inputs")
    simplex = os.path.join(out, "simplex")
    back = os.path.join(out, "round_trip")
    for folder in (inputs, simplex, back):
        os.makedirs(folder, exist_ok=True)
    suzanne, sphere = built_in_meshes(inputs)
    run("to-simplex", suzanne, sphere, "-o", simplex + "/")
    run("to-triangles", os.path.join(simplex, "suzanne.ply"), os.path.join(simplex, "icosphere.ply"),
        "-o", back + "/")
    run("inspect", os.path.join(simplex, "suzanne.ply"), "--json", os.path.join(out, "suzanne_simplex.json"))
    for method in ("tangent-planes", "center-of-mass"):
        run("cycle", suzanne, "--cycles", "20", "--method", method, "--quiet",
            "--json", os.path.join(out, f"suzanne_cycles_{method}.json"))
    run("compare", suzanne, os.path.join(back, "suzanne.ply"), "--json", os.path.join(out, "suzanne_compare.json"))
    report = os.path.join(out, "report")
    run("report", suzanne, "-o", report, "--cycles", "50", "--quiet")
    print(f"\nDone. Results are in {os.path.abspath(out)}:")
    print(f"  simplex meshes      {os.path.abspath(simplex)}")
    print(f"  back to triangles   {os.path.abspath(back)}")
    print(f"  numbers (JSON)      {os.path.abspath(out)}/*.json")
    print(f"  report              {os.path.abspath(os.path.join(report, 'index.html'))}")


if __name__ == "__main__":
    demo(sys.argv[1] if len(sys.argv) > 1 else "out/demo")
