# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Cost of one refinement iteration at 327,680 triangles (icosphere level 7), in one process.

Prints medians of: one plain conversion (to_triangles / to_simplex, topology included, and
the geometry passes alone), one Gauss-Newton iteration of refine_triangulation at the
default inner count (linearisation + CGLS + line search) with its parts, and one Anderson
iteration of refine_simplex. The calls are interleaved round by round and each ratio is
the median of per-round ratios, so a load that drifts (2 shared cores) hits both sides.

    .venv/bin/python benchmarks/refine_cost.py [--level 7] [--repeats 5]
"""

import argparse
import time

import numpy as np

from simplex_dual.core import DualTopology, simplex_points, to_simplex, to_triangles, triangulation_points  # noqa: E402
from simplex_dual.core.generators import icosphere  # noqa: E402
from simplex_dual.core.refine import (  # noqa: E402
    DEFAULT_INNER,
    DEFAULT_REFINE,
    SimplexPointsJacobian,
    free_vertices,
    refine_simplex,
    refine_triangulation,
    residual_rows,
)


def interleaved(calls, repeats):
    """{name: [seconds per repeat]}: every call once per round, rounds repeated, so load drifts hit all alike."""
    times = {name: [] for name in calls}
    for call in calls.values():  # warm-up round: first touches of fresh memory are page faults
        call()
    for _ in range(repeats):
        for name, call in calls.items():
            start = time.perf_counter()
            call()
            times[name].append(time.perf_counter() - start)
    return times


def main(level=7, repeats=5):
    V, F = icosphere(level)
    # noise of 1 % of an edge, so that the iteration has real work to do (a clean sphere converges at once)
    edge = np.linalg.norm(V[F[:, 0]] - V[F[:, 1]], axis=1).mean()
    V = V + 0.01 * edge * np.random.default_rng(0).standard_normal(V.shape)
    top = DualTopology.from_triangles(F, len(V))
    sm = to_simplex(V, F)
    P = sm.points
    start = triangulation_points(P, top)
    free, rows = free_vertices(top), residual_rows(top)
    J = SimplexPointsJacobian(start, top, free=free)
    u = np.zeros((top.n_simplex_vertices, 3))
    u[rows] = P[rows] - simplex_points(start, top)[rows]
    d = J.transpose(u)
    print(f"{len(F):,} triangles, {len(V):,} vertices; defaults: refine {DEFAULT_REFINE}, inner {DEFAULT_INNER}; "
          f"{repeats} interleaved rounds")
    times = interleaved({
        "to_triangles": lambda: to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face),
        "to_simplex": lambda: to_simplex(V, F),
        "F pass": lambda: simplex_points(start, top),
        # refine_triangulation(iterations=1) = one residual evaluation (an F pass) + one iteration
        "refine_triangulation(1)": lambda: refine_triangulation(P, top, V0=start, iterations=1),
        "linearisation": lambda: SimplexPointsJacobian(start, top, free=free),
        "J v": lambda: J.apply(d),
        "J^T u": lambda: J.transpose(u),
        "G pass": lambda: triangulation_points(P, top),
        # refine_simplex(iterations=1) with P0 = one G pass + one iteration
        "refine_simplex(1)": lambda: refine_simplex(V, top, P0=P, iterations=1),
    }, repeats)
    t = {name: np.array(values) for name, values in times.items()}
    median = {name: float(np.median(values)) for name, values in t.items()}
    iteration = t["refine_triangulation(1)"] - t["F pass"]
    simplex_iteration = t["refine_simplex(1)"] - t["G pass"]
    ratio = float(np.median(iteration / t["to_triangles"]))
    cgls = t["J v"] + t["J^T u"]
    for name, value in median.items():
        print(f"  {name:24s} {value:8.3f} s")
    print(f"refine_triangulation, one iteration: {np.median(iteration):.3f} s = {ratio:.1f} x one to_triangles "
          f"(median of per-round ratios)")
    print(f"  of which linearisation {np.median(t['linearisation'] / t['F pass']):.1f} F passes, "
          f"{DEFAULT_INNER} CGLS iterations of {np.median(cgls / t['F pass']):.1f} F passes each")
    print(f"  default refine {DEFAULT_REFINE}: about {DEFAULT_REFINE * ratio + 1:.0f} x one to_triangles")
    simplex_ratio = float(np.median(simplex_iteration / t["to_simplex"]))
    print(f"refine_simplex, one iteration: {np.median(simplex_iteration):.3f} s = {simplex_ratio:.1f} x one to_simplex")
    return {"triangles": len(F), "iteration_s": float(np.median(iteration)), "ratio_to_to_triangles": ratio,
            "simplex_iteration_s": float(np.median(simplex_iteration)), "simplex_ratio_to_to_simplex": simplex_ratio}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--level", type=int, default=7)
    parser.add_argument("--repeats", type=int, default=5)
    arguments = parser.parse_args()
    main(arguments.level, arguments.repeats)
