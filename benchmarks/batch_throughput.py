# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Batch throughput: a folder of 20 meshes converted by one `to-simplex` run (one Blender load).

Uses the meshes in ../shared/data/meshes (the first 20 triangle meshes; suzanne's
quads are triangulated), or generated icospheres and tori where that folder is absent.
Prints triangles per second for the whole command (file reading, conversion, writing).

    .venv/bin/python benchmarks/batch_throughput.py
"""

import os
import shutil
import sys
import tempfile
import time

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="simplex_dual_bench_"))

from simplex_dual.batch.cli import main as cli  # noqa: E402
from simplex_dual.batch.cli import read_arrays  # noqa: E402
from simplex_dual.core.generators import icosphere, torus_grid, write_ply  # noqa: E402

SHARED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data", "meshes")


def inputs(folder):
    if os.path.isdir(SHARED):
        files = sorted(f for f in os.listdir(SHARED) if f.endswith((".ply", ".obj")))
        paths = [os.path.join(SHARED, f) for f in files]
        while len(paths) < 20:
            paths.append(paths[len(paths) % len(files)])
        linked = []
        for k, path in enumerate(paths[:20]):
            target = os.path.join(folder, f"{k:02d}_{os.path.basename(path)}")
            shutil.copyfile(path, target)
            linked.append(target)
        return linked
    paths = []
    for k in range(20):
        V, F = icosphere(3 + k % 3) if k % 2 else torus_grid(40 + 10 * k, 20 + 4 * k)
        path = os.path.join(folder, f"{k:02d}.ply")
        write_ply(path, V, F)
        paths.append(path)
    return paths


def main():
    with tempfile.TemporaryDirectory() as work:
        source, target = os.path.join(work, "in"), os.path.join(work, "out")
        os.makedirs(source)
        os.makedirs(target)
        paths = inputs(source)
        triangles = sum(len(read_arrays(p, triangulate=True)[3]) for p in paths)
        start = time.perf_counter()
        status = cli(["to-simplex", *paths, "-o", target + "/"])
        elapsed = time.perf_counter() - start
        print(f"{len(paths)} meshes, {triangles:,} triangles in {elapsed:.2f} s: "
              f"{triangles / elapsed:,.0f} triangles/s (exit status {status}, {len(os.listdir(target))} written)")
        return status


if __name__ == "__main__":
    sys.exit(main())
