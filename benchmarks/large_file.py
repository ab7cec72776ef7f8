# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""A 2-million-triangle PLY converted by `to-simplex`, in-process: wall time and peak memory.

The input (torus_grid(1000, 1000): 1,000,000 vertices, 2,000,000 triangles, binary PLY,
38 MB) is generated in a child process, so that its arrays do not count here. Then this
process imports bpy, resets its peak resident set (``/proc/self/clear_refs``), and runs
``to-simplex IN -o OUT`` through ``batch.cli.main`` ``--runs`` times (default 3). Printed:
each run's wall time and peak RSS (VmHWM: the whole process, Blender included), their
medians, the RSS of the process with bpy loaded before any run, and the file sizes.
The target of issue 12 is a peak under 1 GB (it was 1.2-1.35 GB with Blender's importer
and exporter, at 7-8 s a run). Units: MiB = 2**20 bytes (what /proc reports, in KiB), GB =
10**9 bytes; 1 GB = 953.7 MiB.

    .venv/bin/python benchmarks/large_file.py [--runs N] [--ascii]
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="simplex_dual_bench_"))

GENERATE = """
import sys
import numpy as np
from simplex_dual.core.attributes import PolygonMesh
from simplex_dual.core.generators import torus_grid, write_ply
V, F = torus_grid(1000, 1000)
if sys.argv[2] == "ascii":
    write_ply(sys.argv[1], V, F)
else:
    from simplex_dual.core.mesh_files import write_mesh
    write_mesh(sys.argv[1], PolygonMesh(V, F.ravel(), np.arange(0, F.size + 1, 3)))
"""


def status_kb(key):
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    raise KeyError(key)


def reset_peak():
    """Make VmHWM start again from the current RSS (Linux >= 4.0)."""
    with open("/proc/self/clear_refs", "w") as refs:
        refs.write("5")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--ascii", action="store_true", help="an ASCII PLY input (83 MB) instead of binary")
    args = parser.parse_args()
    folder = tempfile.mkdtemp(prefix="simplex_dual_large_")
    source, target = os.path.join(folder, "torus.ply"), os.path.join(folder, "torus_simplex.ply")
    subprocess.run([sys.executable, "-c", GENERATE, source, "ascii" if args.ascii else "binary"], check=True,
                   env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})

    import bpy  # noqa: F401  (loaded before the baseline is taken)
    import numpy as np

    from simplex_dual.batch.cli import main as cli

    baseline = status_kb("VmRSS")
    times, peaks = [], []
    for run in range(args.runs):
        reset_peak()
        start = time.perf_counter()
        status = cli(["to-simplex", source, "-o", target])
        times.append(time.perf_counter() - start)
        peaks.append(status_kb("VmHWM"))
        if status:
            sys.exit(f"to-simplex failed with status {status}")
        print(f"run {run + 1}: {times[-1]:.2f} s, peak RSS {peaks[-1] / 1024:.0f} MiB", flush=True)
    print(f"input {os.path.getsize(source) / 1e6:.1f} MB ({'ascii' if args.ascii else 'binary'}), "
          f"output {os.path.getsize(target) / 1e6:.1f} MB; RSS with bpy loaded {baseline / 1024:.0f} MiB")
    print(f"median {np.median(times):.2f} s, median peak RSS {np.median(peaks) / 1024:.0f} MiB "
          f"= {np.median(peaks) * 1024 / 1e9:.3f} GB (target < 1 GB = {1e9 / 2**20:.1f} MiB)")
    for name in os.listdir(folder):
        os.remove(os.path.join(folder, name))
    os.rmdir(folder)


if __name__ == "__main__":
    main()
