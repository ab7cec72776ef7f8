# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The sidebar's Round Trip Check: its time at 327,680 triangles and its figures against the full measurement.

One process, the extension built from this tree and installed (benchmarks/extension.py).

1. Time: ``object.simplex_dual_round_trip`` end to end (its ``execute``: the mesh read, both
   conversions, the sampling and the distances) on Blender's icosphere, subdivisions 8
   (327,680 triangles); the median of REPEATS runs, then the same split into the conversions
   (``core.round_trip_of_arrays``) and the measurement (``surface_distance`` with the check's
   budget, ``core.measurement.CHECK_SAMPLES``), and the full measurement for reference. The
   machine may be shared: the load average is printed beside the medians.
2. Accuracy: on that icosphere, a torus and the real meshes of ../shared (those present), each
   converted with both methods, the check's max / mean / RMS (``operators.inspect.round_trip_work``,
   what the operator computes) against the full measurement (``blender.nearest.surface_distance``
   with the default budget, as the batch ``compare`` and docs/results.md measure); relative
   deviations and the worst of them.

    .venv/bin/python benchmarks/round_trip_check.py [--repeats 9] [--skip-accuracy]
"""

import argparse
import importlib
import os
import sys
import tempfile
import time

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="simplex_dual_bench_"))

import bpy  # noqa: E402
from extension import install_extension  # noqa: E402
from timing import median_seconds  # noqa: E402

SHARED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data", "meshes")
REAL_MESHES = ("bun_zipper.ply", "horse.ply", "armadillo.obj", "fandisk.obj", "brain.ply")
METHODS = ("tangent_planes", "center_of_mass")
KEYS = ("max", "mean", "rms")
TARGET_SECONDS = 2.0
TOLERANCE = 0.05


def load():
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def icosphere_object():
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=8)
    return bpy.context.active_object


def timing(extension, sphere, repeats):
    """Median seconds of the operator, of its two parts, and of the full measurement."""
    mesh_data, core = extension.blender.mesh_data, extension.core
    surface_distance = extension.blender.nearest.surface_distance
    check_samples = extension.core.measurement.CHECK_SAMPLES
    bpy.context.view_layer.objects.active = sphere
    operator = median_seconds(lambda: bpy.ops.object.simplex_dual_round_trip(), repeats, warm_up=True)
    settings = bpy.context.scene.simplex_dual
    print(f"Round Trip Check, {len(sphere.data.polygons):,} triangles: median {operator:.3f} s over {repeats} runs "
          f"({load()}); target {TARGET_SECONDS} s; it shows max {settings.check_max:.4g} %, "
          f"mean {settings.check_mean:.4g} %, RMS {settings.check_rms:.4g} % ({settings.check_samples:,} samples)")
    points, (corner_verts, offsets) = mesh_data.mesh_points(sphere.data), mesh_data.mesh_polygons(sphere.data)
    original, back = core.round_trip_of_arrays(points, corner_verts, offsets)
    conversions = median_seconds(lambda: core.round_trip_of_arrays(points, corner_verts, offsets), repeats)
    check = median_seconds(lambda: surface_distance(original, back, measured=check_samples), repeats)
    full = median_seconds(lambda: surface_distance(original, back), max(3, repeats // 3))
    print(f"  of which the conversions {conversions:.3f} s, the check's measurement {check:.3f} s "
          f"({check_samples:,} edge and face samples besides the vertices); the full measurement "
          f"{full:.3f} s ({load()})")
    return operator


def meshes(extension, sphere):
    """(name, (points, corner_verts, face_offsets)) of every mesh the accuracy is checked on."""
    mesh_data, core = extension.blender.mesh_data, extension.core
    generators, mesh_files = (importlib.import_module(f"{extension.__name__}.core.{name}")
                              for name in ("generators", "mesh_files"))
    yield "icosphere 8", (mesh_data.mesh_points(sphere.data), *mesh_data.mesh_polygons(sphere.data))
    V, F = generators.torus_grid(256, 128)
    yield "torus 256x128", (V, F.ravel(), core.face_offsets_of_triangles(len(F)))
    for name in REAL_MESHES:
        path = os.path.join(SHARED, name)
        if os.path.isfile(path):
            mesh = mesh_files.read_mesh(path)
            yield name, (mesh.points, mesh.corner_verts, mesh.face_offsets)


def accuracy(extension, sphere):
    """The worst relative deviation of the check's figures from the full measurement's."""
    round_trip_work = extension.operators.inspect.round_trip_work
    surface_distance = extension.blender.nearest.surface_distance
    print("mesh            method          triangles  full max    full mean   full RMS    | check - full, relative: "
          "max        mean       RMS        samples measured / full")
    worst = 0.0
    for name, (points, corner_verts, offsets) in meshes(extension, sphere):
        for method in METHODS:
            check = round_trip_work(points, corner_verts, offsets, method, extension.core.DEFAULT_W)(
                lambda fraction, text: None)
            full = surface_distance(*extension.core.round_trip_of_arrays(points, corner_verts, offsets, method))
            deviation = [check[key] / full[key] - 1 if full[key] else check[key] - full[key] for key in KEYS]
            worst = max(worst, *map(abs, deviation))
            print(f"{name:15s} {method:15s} {len(offsets) - 1:9,d}  " + "  ".join(f"{full[k]:.4e}" for k in KEYS)
                  + "  | " + " ".join(f"{d:+.2e}" for d in deviation)
                  + f"  {check['samples']:,} / {full['samples']:,}")
    print(f"worst relative deviation of max / mean / RMS: {worst:.2%} (tolerance {TOLERANCE:.0%})")
    return worst


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--skip-accuracy", action="store_true")
    args = parser.parse_args()
    extension = install_extension()
    sphere = icosphere_object()
    started = time.perf_counter()
    seconds = timing(extension, sphere, args.repeats)
    worst = 0.0 if args.skip_accuracy else accuracy(extension, sphere)
    print(f"({time.perf_counter() - started:.0f} s in all)")
    return seconds <= TARGET_SECONDS and worst <= TOLERANCE


if __name__ == "__main__":
    sys.exit(0 if main() else 1)
