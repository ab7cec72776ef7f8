# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The Geometry Nodes groups against Blender's bare Dual Mesh node, at 1 and 2 threads.

One process, the extension zip built from this source tree (Blender's own extension tool,
into a temporary folder) and installed; the 327,680-triangle icosphere
(``primitive_ico_sphere_add(subdivisions=8)``) and its simplex mesh. Each time is one
depsgraph evaluation of the object's Geometry Nodes modifier after ``mesh.update()``
(as an edit does): medians and minima of REPEATS runs, wall clock, with
``scene.render.threads_mode = 'FIXED'`` and ``threads`` = 1, 2 (Blender's task scheduler
follows that setting). The ratio is group / bare node on the same mesh.

    .venv/bin/python benchmarks/node_groups.py [--subdivisions 8] [--repeats 9] [--json out.json]
"""

import argparse
import importlib
import json
import os
import pathlib
import sys
import tempfile
import time

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="simplex_dual_bench_"))

import bpy  # noqa: E402
import numpy as np  # noqa: E402
from extension import install_extension  # noqa: E402  (benchmarks/extension.py)

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXTENSION = "bl_ext.user_default.simplex_dual"


def install_node_groups():
    """The installed extension's node-group module (the extension built from this tree)."""
    return install_extension().blender.node_groups


def bare_dual_mesh(keep_boundaries):
    """A group with only Blender's Dual Mesh node (what the groups are measured against)."""
    tree = bpy.data.node_groups.new("Bare Dual Mesh", "GeometryNodeTree")
    tree.interface.new_socket("Geometry", in_out="INPUT", socket_type="NodeSocketGeometry")
    tree.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    group_in, group_out = tree.nodes.new("NodeGroupInput"), tree.nodes.new("NodeGroupOutput")
    dual = tree.nodes.new("GeometryNodeDualMesh")
    dual.inputs["Keep Boundaries"].default_value = keep_boundaries
    tree.links.new(group_in.outputs[0], dual.inputs[0])
    tree.links.new(dual.outputs[0], group_out.inputs[0])
    return tree


def evaluation_seconds(obj, tree, repeats, node_groups=None, **inputs):
    """(median wall, min wall, min CPU) seconds of evaluating ``tree`` as a modifier of ``obj`` after
    an edit. CPU time sums all threads: on a shared machine it is the steadier measure of work."""
    modifier = obj.modifiers.new("Benchmark", "NODES")
    modifier.node_group = tree
    if inputs:
        node_groups.set_modifier_inputs(modifier, **inputs)
    times, cpu = [], []
    for run in range(repeats + 1):                 # the first run warms up (allocations, normals)
        obj.data.update()
        start, start_cpu = time.perf_counter(), time.process_time()
        len(obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).data.polygons)
        if run:
            times.append(time.perf_counter() - start)
            cpu.append(time.process_time() - start_cpu)
    obj.modifiers.remove(modifier)
    return float(np.median(times)), float(np.min(times)), float(np.min(cpu))


def applied(obj, tree, node_groups, **inputs):
    """A new object with ``tree`` applied to ``obj`` (an ordinary mesh)."""
    modifier = obj.modifiers.new("Apply", "NODES")
    modifier.node_group = tree
    node_groups.set_modifier_inputs(modifier, **inputs)
    mesh = bpy.data.meshes.new_from_object(obj.evaluated_get(bpy.context.evaluated_depsgraph_get()))
    obj.modifiers.remove(modifier)
    result = bpy.data.objects.new(mesh.name, mesh)
    bpy.context.scene.collection.objects.link(result)
    return result


def accuracy(obj, simplex, node_groups):
    """Max distance between the group's evaluated points and the core's on the same arrays, relative to
    the bounding-box diagonal (a closed mesh: every point matched by index)."""
    core = importlib.import_module(EXTENSION + ".core")
    mesh_data = importlib.import_module(EXTENSION + ".blender.mesh_data")
    points = mesh_data.mesh_points(obj.data)
    corner_verts, offsets = mesh_data.mesh_polygons(obj.data)
    if simplex is not None:   # obj is the triangulation, simplex its applied group
        expected, actual = core.to_simplex(points, corner_verts.reshape(-1, 3)).points, simplex.data
    else:
        tree = node_groups.ensure_group(node_groups.TRIANGLES_GROUP)
        expected = core.to_triangles(points, corner_verts, offsets).vertices
        actual = applied(obj, tree, node_groups).data
    distance = np.linalg.norm(mesh_data.mesh_points(actual) - expected, axis=1).max()
    return float(distance / np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--subdivisions", type=int, default=8)
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--json", type=pathlib.Path)
    args = parser.parse_args(argv)

    node_groups = install_node_groups()
    bpy.ops.wm.read_homefile(use_empty=True)
    simplex_group, triangles_group = node_groups.ensure_node_groups()
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=args.subdivisions)
    sphere = bpy.context.active_object
    simplex = applied(sphere, simplex_group, node_groups)
    scene = bpy.context.scene
    print(f"icosphere: {len(sphere.data.polygons):,} triangles; its simplex mesh {len(simplex.data.vertices):,} "
          f"vertices, {len(simplex.data.polygons):,} faces; nodes (with inner groups): "
          f"{node_groups.node_count(simplex_group)}, {node_groups.node_count(triangles_group)}; "
          f"Blender {bpy.app.version_string}")
    print(f"largest distance to the core, / bounding-box diagonal: {accuracy(sphere, simplex, node_groups):.2e} "
          f"(Simplex Dual), {accuracy(simplex, None, node_groups):.2e} (Simplex Dual to Triangles)")
    cases = (("Simplex Dual", sphere, simplex_group, bare_dual_mesh(True)),
             ("Simplex Dual to Triangles", simplex, triangles_group, bare_dual_mesh(False)))
    rows = []
    print("| group | threads | bare Dual Mesh: median (min) s | group: median (min) s | ratio of medians (of minima)"
          " | CPU-time ratio | Center of Mass: median s |")
    print("|---|---|---|---|---|---|---|")
    for threads in args.threads:
        scene.render.threads_mode = "FIXED"
        scene.render.threads = threads
        for name, obj, group, bare in cases:
            bare_median, bare_min, bare_cpu = evaluation_seconds(obj, bare, args.repeats)
            ours_median, ours_min, ours_cpu = evaluation_seconds(obj, group, args.repeats, node_groups)
            center_median, _, _ = evaluation_seconds(obj, group, args.repeats, node_groups, method="CENTER_OF_MASS")
            rows.append({"group": name, "threads": threads, "bare_median_s": bare_median, "bare_min_s": bare_min,
                         "median_s": ours_median, "min_s": ours_min, "center_of_mass_median_s": center_median,
                         "ratio_median": ours_median / bare_median, "ratio_min": ours_min / bare_min,
                         "cpu_ratio": ours_cpu / bare_cpu})
            print(f"| {name} | {threads} | {bare_median:.3f} ({bare_min:.3f}) | {ours_median:.3f} ({ours_min:.3f}) | "
                  f"{ours_median / bare_median:.2f} ({ours_min / bare_min:.2f}) | {ours_cpu / bare_cpu:.2f} | "
                  f"{center_median:.3f} |")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2))
    return rows


if __name__ == "__main__":
    sys.exit(0 if main() else 1)
