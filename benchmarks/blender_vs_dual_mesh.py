# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The operators end to end against Blender's Geometry Nodes Dual Mesh node (C++, center of mass).

One process, the extension built from this tree and installed (benchmarks/extension.py), a
327,680-triangle icosphere (Blender's primitive, subdivisions 8). The machine may be shared and loaded, so the ratio is
the median of paired ratios: each operator run is timed between two node evaluations and
divided by their mean (REPEATS pairs, interleaved); the times printed are medians.
The last lines time the installed core alone on the same arrays: the floor under the
operators, whatever the Blender side costs; in float32, the operators' precision (Blender's
positions as they are, blender/conversion.py PRECISIONS), and in float64 for reference.

    .venv/bin/python benchmarks/blender_vs_dual_mesh.py
"""

import os
import sys
import tempfile

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="simplex_dual_bench_"))

import bpy  # noqa: E402
import numpy as np  # noqa: E402
from extension import install_extension  # noqa: E402
from timing import median_seconds  # noqa: E402

REPEATS = 15


def dual_mesh_node_group():
    tree = bpy.data.node_groups.new("Dual Mesh", "GeometryNodeTree")
    tree.interface.new_socket("Geometry", in_out="INPUT", socket_type="NodeSocketGeometry")
    tree.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    group_in, group_out = tree.nodes.new("NodeGroupInput"), tree.nodes.new("NodeGroupOutput")
    dual = tree.nodes.new("GeometryNodeDualMesh")
    tree.links.new(group_in.outputs[0], dual.inputs[0])
    tree.links.new(dual.outputs[0], group_out.inputs[0])
    return tree


def node_evaluation(obj, tree):
    """A callable timing one depsgraph evaluation of the Dual Mesh modifier on ``obj`` (added and
    removed around it, so the operator in between sees the plain mesh)."""
    import time

    def seconds():
        modifier = obj.modifiers.new("Dual", "NODES")
        modifier.node_group = tree
        obj.data.update()
        start = time.perf_counter()
        len(obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).data.polygons)
        elapsed = time.perf_counter() - start
        obj.modifiers.remove(modifier)
        bpy.context.evaluated_depsgraph_get().update()
        return elapsed
    return seconds


def operator_run(obj, operator):
    """A callable timing one ``operator`` run on ``obj`` alone (the previous result and its mesh removed
    first: orphan meshes piling up would time the allocator's fresh pages, 200 -> 280 ms at 327k);
    returns (callable, list of the result objects, the last one kept)."""
    import time

    results = []

    def seconds():
        while results:  # the object and its mesh: the node's result is freed after each evaluation too
            bpy.data.meshes.remove(results.pop().data)
        for other in bpy.context.selected_objects:
            other.select_set(False)
        obj.select_set(True)
        bpy.context.view_layer.objects.active = obj
        start = time.perf_counter()
        operator(use_evaluated=False)
        elapsed = time.perf_counter() - start
        results.append(bpy.context.active_object)
        return elapsed
    return seconds, results


def paired(obj, tree, operator):
    """(median node s, median operator s, median of paired ratios, last result object)."""
    node, (ours, results) = node_evaluation(obj, tree), operator_run(obj, operator)
    node(), ours()  # warm up: first touches of fresh memory are page faults, not the algorithm
    node_times, our_times, ratios = [], [], []
    for _ in range(REPEATS):
        before, mine, after = node(), ours(), node()
        node_times += [before, after]
        our_times.append(mine)
        ratios.append(2.0 * mine / (before + after))
    return float(np.median(node_times)), float(np.median(our_times)), float(np.median(ratios)), results[-1]


def core_seconds(extension, sphere, simplex, dtype):
    """Median times of the installed extension's core alone on the two meshes' arrays, positions in
    ``dtype`` (no Blender I/O, no attributes): the floor under the operators' times."""
    core, mesh_data = extension.core, extension.blender.mesh_data
    triangles = mesh_data.mesh_polygons(sphere.data)[0].reshape(-1, 3)
    to_simplex = (mesh_data.mesh_points(sphere.data, dtype), triangles)
    to_triangles = (mesh_data.mesh_points(simplex.data, dtype), *mesh_data.mesh_polygons(simplex.data),
                    mesh_data.get_attribute(simplex.data, "simplex_lead_face").astype(np.int64))
    sphere_edges, simplex_edges = (lambda: mesh_data.mesh_corner_edges(sphere.data),
                                   lambda: mesh_data.mesh_corner_edges(simplex.data))
    return (median_seconds(lambda: core.to_simplex(*to_simplex, corner_edge=sphere_edges()), REPEATS),
            median_seconds(lambda: core.to_triangles(*to_triangles, corner_edge=simplex_edges()), REPEATS))


def main():
    extension = install_extension()
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=8)
    sphere = bpy.context.active_object
    tree = dual_mesh_node_group()
    print(f"icosphere: {len(sphere.data.polygons):,} triangles")
    node_tm, ours_tm, ratio_tm, simplex = paired(sphere, tree, bpy.ops.object.to_simplex_mesh)
    print(f"triangulation -> simplex: Dual Mesh node {node_tm:.3f} s, object.to_simplex_mesh (tangent planes) "
          f"{ours_tm:.3f} s, median paired ratio {ratio_tm:.2f}")
    node_sm, ours_sm, ratio_sm, _ = paired(simplex, tree, bpy.ops.object.to_triangulation)
    print(f"simplex -> triangulation: Dual Mesh node {node_sm:.3f} s, object.to_triangulation (tangent planes) "
          f"{ours_sm:.3f} s, median paired ratio {ratio_sm:.2f}")
    for dtype in (np.float32, np.float64):
        core_tm, core_sm = core_seconds(extension, sphere, simplex, dtype)
        print(f"the core alone, {np.dtype(dtype).name} (no Blender I/O, no attributes): to_simplex {core_tm:.3f} s = "
              f"{core_tm / node_tm:.2f} x the node, to_triangles {core_sm:.3f} s = {core_sm / node_sm:.2f} x the node")
    return {"to_simplex_ratio": ratio_tm, "to_triangulation_ratio": ratio_sm,
            "node_to_simplex_s": node_tm, "ours_to_simplex_s": ours_tm,
            "node_to_triangulation_s": node_sm, "ours_to_triangulation_s": ours_sm}


if __name__ == "__main__":
    sys.exit(0 if main() else 1)
