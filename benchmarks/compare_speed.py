# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""`compare` of a mesh against its round trip: the local search against the BVH, and its cost at scale.

1. Agreement: on the real meshes of ../shared (generated ones where absent) the local
   search (core/nearest.py, the default when B shares A's faces) against the general path
   (every sample through B's BVH), one cycle of each method: relative differences of
   max / mean / RMS, and how many samples went to the exact query.
2. Scale: `compare` end to end (the batch command in this process: both files read,
   Metro's 10 samples per face, the summary) on a 1.3M-triangle mesh against its round trip,
   with its wall time, the process's peak memory (the conversions that made the round trip
   ran in this process before: "before the compare") and its progress lines on stderr.
3. PyMeshLab, where it can be imported (it is not a dependency: `pip install --target DIR
   pymeshlab` and PYTHONPATH=DIR): its Hausdorff sampler's mean / RMS / max on the same pair.

    .venv/bin/python benchmarks/compare_speed.py [--triangles 1310720] [--skip-agreement]
"""

import argparse
import contextlib
import io
import os
import resource
import tempfile
import time

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="simplex_dual_bench_"))

import bpy  # noqa: E402, F401  (the BVH and the batch command need Blender)
import numpy as np  # noqa: E402

from simplex_dual.batch.cli import main as cli  # noqa: E402
from simplex_dual.blender.file_io import read_mesh_arrays  # noqa: E402
from simplex_dual.blender.nearest import distance_query  # noqa: E402
from simplex_dual.core import face_offsets_of_triangles, measurement, round_trip  # noqa: E402
from simplex_dual.core.generators import icosphere, torus_grid, write_ply  # noqa: E402

SHARED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data", "meshes")
AGREEMENT_MESHES = ("horse.ply", "bun_zipper.ply", "block.ply", "fandisk.obj", "armadillo.obj")


def agreement():
    meshes = [(n, read_mesh_arrays(os.path.join(SHARED, n), triangulate=True)) for n in AGREEMENT_MESHES
              if os.path.isfile(os.path.join(SHARED, n))] or [("icosphere(5)", (*icosphere(5), None, None))]
    print("mesh                 method          local s  BVH s   ratio  max rel    mean rel   RMS rel    exact queries")
    for name, arrays in meshes:
        V, F = arrays[0], arrays[3] if arrays[3] is not None else arrays[1]
        for method in ("center_of_mass", "tangent_planes"):
            topology, original, back = round_trip(V, F, method)
            faces = (topology.triangles.ravel(), face_offsets_of_triangles(topology.n_triangles))
            A, B = (original, *faces), (back, *faces)
            calls = []
            query = distance_query(B)
            counted = lambda p: calls.append(len(p)) or query(p)  # noqa: E731
            t = time.perf_counter()
            local = measurement.surface_distance(A, B, counted)
            local_s = time.perf_counter() - t
            t = time.perf_counter()
            general = measurement.surface_distance(A, B, query, local=False)
            general_s = time.perf_counter() - t
            rel = [local[k] / general[k] - 1 for k in ("max", "mean", "rms")]
            print(f"{name:20s} {method:15s} {local_s:7.2f} {general_s:7.2f} {general_s / local_s:6.1f}x "
                  + " ".join(f"{r:+.2e}" for r in rel) + f"  {sum(calls):,} of {local['samples']:,}")


def peak_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def scale(triangles, folder):
    rows = int(round((triangles / 2) ** 0.5))
    V, F = torus_grid(rows, rows)
    V = V * (1 + 0.05 * np.sin(9 * np.arctan2(V[:, 1], V[:, 0])))[:, None]  # relief, so the round trip moves it
    source = os.path.join(folder, "big.ply")
    write_ply(source, V, F)
    simplex, back = os.path.join(folder, "big_sm.ply"), os.path.join(folder, "big_tm.ply")
    with contextlib.redirect_stdout(io.StringIO()):
        assert cli(["to-simplex", source, "-o", simplex]) == 0
        assert cli(["to-triangles", simplex, "-o", back]) == 0
    before = peak_mib()
    out, err = io.StringIO(), io.StringIO()
    t = time.perf_counter()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = cli(["compare", source, back])
    seconds = time.perf_counter() - t
    print(f"compare, {len(F):,} triangles against its round trip: {seconds:.1f} s end to end (exit {status}); "
          f"peak memory {peak_mib():.0f} MiB (before the compare: {before:.0f} MiB)")
    print("  " + out.getvalue().strip())
    lines = err.getvalue().strip().splitlines()
    print(f"  {len(lines)} progress lines on stderr" + (f", the last: {lines[-1]}" if lines else ""))
    figures = dict(zip(out.getvalue().split()[0::2], out.getvalue().split()[1::2]))
    return source, back, {k: float(figures[k]) for k in ("max", "mean", "rms")}


def pymeshlab_check(source, back, ours):
    try:
        import pymeshlab
    except ImportError:
        print("PyMeshLab is not importable here: skipped (see the docstring)")
        return
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(source)
    ms.load_new_mesh(back)
    t = time.perf_counter()
    result = ms.get_hausdorff_distance(sampledmesh=0, targetmesh=1, samplevert=True, sampleedge=True,
                                       sampleface=True, samplenum=10 * ms.mesh(0).face_number())
    seconds, diagonal = time.perf_counter() - t, result["diag_mesh_0"]
    theirs = {"max": result["max"] / diagonal, "mean": result["mean"] / diagonal, "rms": result["RMS"] / diagonal}
    print(f"PyMeshLab Hausdorff sampler, {seconds:.1f} s: " + "  ".join(
        f"{k} {theirs[k]:.6g} (ours {ours[k] / theirs[k] - 1:+.1%})" for k in theirs) + "  (ratios of the diagonal)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--triangles", type=int, default=1_310_720)
    parser.add_argument("--skip-agreement", action="store_true")
    args = parser.parse_args()
    if not args.skip_agreement:
        agreement()
    with tempfile.TemporaryDirectory() as folder:
        source, back, ours = scale(args.triangles, folder)
        pymeshlab_check(source, back, ours)


if __name__ == "__main__":
    main()
