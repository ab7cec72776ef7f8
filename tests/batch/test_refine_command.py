# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""--refine on the command line: refined round trips come back closer, and the triangles unchanged."""

import json

import numpy as np
from helpers import run_cli

from simplex_dual.core.generators import torus_grid, write_ply


def test_refined_way_back_is_closer_and_keeps_the_triangles(tmp_path):
    V, F = torus_grid(24, 12)
    V[:, 2] *= 1.0 + 0.3 * np.cos(3 * np.arctan2(V[:, 1], V[:, 0]))
    write_ply(tmp_path / "torus.ply", V, F)
    assert run_cli("to-simplex", tmp_path / "torus.ply", "-o", tmp_path / "sm.ply").returncode == 0
    distance = {}
    for refine in (0, 2):
        back = tmp_path / f"back{refine}.ply"
        result = run_cli("to-triangles", tmp_path / "sm.ply", "-o", back, "--refine", refine)
        assert result.returncode == 0, result.stderr
        out = run_cli("compare", tmp_path / "torus.ply", back, "--json", "-")
        distance[refine] = json.loads(out.stdout)
        faces = json.loads(run_cli("inspect", back, "--json", "-").stdout)
        assert faces["faces"] == len(F) and faces["kind"] == "triangulation"
    for key in ("max", "mean", "rms"):
        assert distance[2][key] < 0.5 * distance[0][key], key


def test_refined_cycles_drift_less(tmp_path):
    write_ply(tmp_path / "torus.ply", *torus_grid(16, 8))
    drift = {}
    for refine in (0, 2):
        out = run_cli("cycle", tmp_path / "torus.ply", "--cycles", 5, "--refine", refine, "--json", "-")
        assert out.returncode == 0, out.stderr
        drift[refine] = json.loads(out.stdout)["cycles"][-1]["triangulation_error"]
    assert drift[2] < 0.2 * drift[0]
