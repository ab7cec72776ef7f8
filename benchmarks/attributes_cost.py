# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""What carrying attributes costs the operators: ten attributes on the 327,680-triangle icosphere.

One process, the extension built from this tree and installed (like the tests), Blender's
primitive (subdivisions 8). The bare mesh has no attributes at all (the primitive's UV map and
sharp_face removed); the rich one has ten, of mixed domains and types: a UV map, material
indices (two materials), flat/smooth shading, seams, a point color, a corner color, a point
float, an edge float, a face vector and a point quaternion. Each repeat times every mesh back
to back (paired), in both directions; the medians and the median of the paired ratios to the
bare mesh are printed. Timed on top, separately: a corner BYTE_COLOR (Blender converts byte
colors element by element in foreach_get/foreach_set, ~120 ns each: no bulk path exists),
and one vertex group with one shape key (a shape key is a second geometry: the method again).
Measured twice, by wall time and by process time (CPU of all threads: steadier on a busy machine).

    .venv/bin/python benchmarks/attributes_cost.py
"""

import os
import pathlib
import sys
import tempfile
import time

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="simplex_dual_bench_"))

import bpy  # noqa: E402
import numpy as np  # noqa: E402
from extension import install_extension  # noqa: E402  (benchmarks/extension.py)

REPEATS = 9
ROOT = pathlib.Path(__file__).resolve().parents[1]
TEN = {  # name: (domain, data type)
    "UVMap": ("CORNER", "FLOAT2"), "material_index": ("FACE", "INT"), "sharp_face": ("FACE", "BOOLEAN"),
    "uv_seam": ("EDGE", "BOOLEAN"), "Paint": ("POINT", "FLOAT_COLOR"), "Corner Paint": ("CORNER", "FLOAT_COLOR"),
    "weight": ("POINT", "FLOAT"), "edge_value": ("EDGE", "FLOAT"), "face_vector": ("FACE", "FLOAT_VECTOR"),
    "rotation": ("POINT", "QUATERNION"),
}


def install():
    """The extension built from this tree, installed and enabled (benchmarks/extension.py)."""
    return install_extension()


def sphere(name):
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=8)
    obj = bpy.context.active_object
    obj.name = obj.data.name = name
    for attribute in [a for a in obj.data.attributes if a.name in ("UVMap", "sharp_face")]:
        obj.data.attributes.remove(attribute)
    return obj


def add_ten(extension, obj, attributes=TEN):
    mesh = obj.data
    rng = np.random.default_rng(0)
    sizes = extension.blender.attributes.domain_sizes(mesh)
    data_types = extension.core.attributes.DATA_TYPES
    values = {}
    for name, (domain, data_type) in attributes.items():
        dtype, shape = data_types[data_type]
        raw = rng.random((sizes[domain], *shape))
        values[name] = extension.core.attributes.Attribute(
            domain, data_type, (raw < 0.5) if dtype == np.bool_ else (raw * 2).astype(np.int32) if name ==
            "material_index" else (raw * 255).astype(dtype) if dtype == np.uint8 else raw.astype(dtype))
    extension.blender.attributes.write_attributes(mesh, values)
    for material in ("Red", "Blue"):
        if attributes is TEN:
            mesh.materials.append(bpy.data.materials.new(material))


def timed_operator(obj, operator, clock):
    """Seconds of ``operator`` on ``obj`` alone by ``clock``; returns (seconds, the result object)."""
    for other in bpy.context.selected_objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    start = clock()
    operator(use_evaluated=False)
    return clock() - start, bpy.context.active_object


def paired(objects, clock, repeats=REPEATS):
    """{label: (simplex seconds list, triangulation seconds list)} timing the objects back to back,
    in alternating order (ABBA), so that drifts of the machine's load fall on all of them alike."""
    times = {label: ([], []) for label in objects}
    for repeat in range(repeats):
        for label, obj in (list(objects.items()) if repeat % 2 == 0 else list(objects.items())[::-1]):
            seconds, simplex = timed_operator(obj, bpy.ops.object.to_simplex_mesh, clock)
            times[label][0].append(seconds)
            seconds, back = timed_operator(simplex, bpy.ops.object.to_triangulation, clock)
            times[label][1].append(seconds)
            for result in (simplex, back):
                mesh = result.data
                bpy.data.objects.remove(result)
                bpy.data.meshes.remove(mesh)
    return times


def main():
    extension = install()
    bpy.ops.wm.read_homefile(use_empty=True)
    bare, rich = sphere("Bare"), sphere("Rich")
    add_ten(extension, rich)
    byte = sphere("Rich + byte color")
    add_ten(extension, byte)
    add_ten(extension, byte, {"Bytes": ("CORNER", "BYTE_COLOR")})
    extra = sphere("Rich + group + key")
    add_ten(extension, extra)
    group = extra.vertex_groups.new(name="Weights")
    group.add(list(range(0, len(extra.data.vertices), 2)), 0.5, "REPLACE")
    extra.shape_key_add(name="Basis")
    extra.shape_key_add(name="Key")
    print(f"icosphere: {len(bare.data.polygons):,} triangles; {len(TEN)} attributes: "
          + ", ".join(f"{n} ({d} {t})" for n, (d, t) in TEN.items()))
    objects = {"bare": bare, "rich": rich, "byte": byte, "extra": extra}
    result = {}
    # wall time is what the user waits; process time (all threads' CPU) is far less disturbed by
    # other work on the machine, so its ratio is the steadier measure of what attributes cost
    for clock_name, clock in (("wall", time.perf_counter), ("process", time.process_time)):
        times = paired(objects, clock)
        for k, direction in enumerate(("object.to_simplex_mesh", "object.to_triangulation")):
            b, r, c, e = (np.array(times[label][k]) for label in ("bare", "rich", "byte", "extra"))
            ratio = float(np.median(r / b))
            result[f"{direction} {clock_name}"] = ratio
            print(f"{direction} ({clock_name} time): bare {np.median(b):.3f} s, ten attributes {np.median(r):.3f} s, "
                  f"median paired ratio {ratio:.3f} (+{100 * (ratio - 1):.1f} %)")
            print(f"    + a corner byte color {np.median(c - r) * 1000:+.0f} ms; + a vertex group and a shape key "
                  f"{np.median(e - r) * 1000:+.0f} ms ({np.median(e / b):.2f} x bare)")
    return result


if __name__ == "__main__":
    sys.exit(0 if main() else 1)
