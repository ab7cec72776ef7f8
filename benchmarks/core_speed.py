# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Core speed and memory: the dual of icospheres of 20k, 80k, 327k and 1.3M triangles.

Pure numpy, no Blender. Times are medians over repeats in this one process; the first
(cold) run of each size is discarded. Peak memory is numpy's allocations (tracemalloc), MiB.
Also printed: the topology stage alone (``DualTopology.from_triangles`` / ``from_simplex``,
no corner edges given, as in ``to_simplex`` / ``to_triangles`` here). Targets (issues 13, 12):
``to_simplex`` within 0.12 s at 327,680 triangles; peaks at 1.3M triangles at most 308 / 384 MiB.

    .venv/bin/python benchmarks/core_speed.py [--quick]
"""

import json
import sys
import tracemalloc

from timing import median_seconds  # noqa: E402

from simplex_dual.core import DualTopology, to_simplex, to_triangles  # noqa: E402
from simplex_dual.core.generators import icosphere  # noqa: E402


def peak_mib(call):
    tracemalloc.start()
    call()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


def main(quick=False):
    levels = (5, 6, 7) if quick else (5, 6, 7, 8)
    rows = []
    for level in levels:
        V, F = icosphere(level)
        repeats = 3 if level == 8 else 9
        sm = to_simplex(V, F)
        simplex_s = median_seconds(lambda: to_simplex(V, F), repeats, warm_up=True)
        triangles_s = median_seconds(
            lambda: to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face), repeats, warm_up=True)
        topology_s = median_seconds(lambda: DualTopology.from_triangles(F, len(V)), repeats, warm_up=True)
        back_topology_s = median_seconds(
            lambda: DualTopology.from_simplex(sm.corner_verts, sm.face_offsets, len(sm.points), sm.lead_face),
            repeats, warm_up=True)
        rows.append({"triangles": int(len(F)), "to_simplex_s": simplex_s, "to_triangles_s": triangles_s,
                     "from_triangles_s": topology_s, "from_simplex_s": back_topology_s,
                     "to_simplex_ns_per_triangle": 1e9 * simplex_s / len(F),
                     "to_triangles_ns_per_triangle": 1e9 * triangles_s / len(F),
                     "to_simplex_peak_mib": peak_mib(lambda: to_simplex(V, F)),
                     "to_triangles_peak_mib": peak_mib(
                         lambda: to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face))})
        print(f"{len(F):>9,} triangles  to_simplex {simplex_s:7.3f} s ({rows[-1]['to_simplex_ns_per_triangle']:5.0f} ns/tri,"
              f" peak {rows[-1]['to_simplex_peak_mib']:6.0f} MiB)   to_triangles {triangles_s:7.3f} s "
              f"({rows[-1]['to_triangles_ns_per_triangle']:5.0f} ns/tri, peak {rows[-1]['to_triangles_peak_mib']:6.0f} MiB)",
              flush=True)
        print(f"{'':9s}            topology: from_triangles {topology_s:7.3f} s, from_simplex {back_topology_s:7.3f} s",
              flush=True)
    base = rows[0]
    for row in rows[1:]:
        print(f"growth {base['triangles']:,} -> {row['triangles']:,} triangles (x{row['triangles'] / base['triangles']:.0f}): "
              f"time x{row['to_simplex_s'] / base['to_simplex_s']:.1f} to_simplex, "
              f"x{row['to_triangles_s'] / base['to_triangles_s']:.1f} to_triangles")
    target = next((r for r in rows if r["triangles"] == 327_680), None)
    if target:
        seconds = target["to_simplex_s"]
        print(f"327,680 triangles: to_simplex {seconds:.3f} s = {seconds / 0.12:.2f} x the 0.12 s target")
    return rows


if __name__ == "__main__":
    results = main(quick="--quick" in sys.argv)
    if "--json" in sys.argv:
        print(json.dumps(results, indent=2))
