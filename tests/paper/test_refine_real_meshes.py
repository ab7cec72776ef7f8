# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The refined inverse on the real meshes of ../shared/data/meshes (skipped where absent).

Metro's samples, error sampled on the original, as in Table 1. Each gain is pinned to the
value measured (docs/refine.md) within half a point, with the issue's floor beneath it.
The maximum is one worst point and sensitive to rounding: a change of summation order alone
(the same algorithm) moved the horse's max gain by 2.9 points; re-measure before re-pinning.
"""

import numpy as np
import pytest
from helpers import SHARED_MESHES, shared_mesh

from simplex_dual.core import (
    CENTER_OF_MASS,
    TANGENT_PLANES,
    cycle_errors,
    face_offsets_of_triangles,
    round_trip,
    to_simplex,
    to_triangles,
)

bpy = pytest.importorskip("bpy")

REFINE = 3
FLOOR = {"max": 55.0, "mean": 80.0, "rms": 75.0}     # the thresholds, gain over center of mass in %
MEASURED = {                                          # refine 3, Metro, docs/refine.md
    "bun_zipper.ply": {"max": 97.09, "mean": 99.76, "rms": 99.64},
    "horse.ply": {"max": 77.68, "mean": 97.50, "rms": 96.92},
    "block.ply": {"max": 87.59, "mean": 86.96, "rms": 88.43},
}
TOLERANCE = 0.5                                       # points of gain
BRAIN_DRIFT = 0.000219                                # TM151 vs TM1 after 150 refined cycles (0.0219 %)
BRAIN_FLOOR = 0.0055                                  # the bound, 0.55 % of the diagonal
ALL_MESHES = sorted(p.name for p in SHARED_MESHES.glob("*") if p.suffix in (".ply", ".obj")) or ["horse.ply"]


def load(name):
    from simplex_dual.blender.file_io import read_mesh_arrays

    points, _, _, triangles = read_mesh_arrays(str(shared_mesh(name)), triangulate=True)
    return points, np.asarray(triangles)


@pytest.fixture(scope="module")
def metro():
    """metro(name, method, refine) -> Metro's {max, mean, rms} of one round trip (cached)."""
    from simplex_dual.blender.nearest import surface_distance

    cache = {}

    def measure(name, method, refine=0):
        if (name, method, refine) not in cache:
            V, F = load(name)
            topology, original, back = round_trip(V, F, method, refine=refine)
            faces = (topology.triangles.ravel(), face_offsets_of_triangles(topology.n_triangles))
            cache[name, method, refine] = surface_distance((original, *faces), (back, *faces))
        return cache[name, method, refine]
    return measure


@pytest.mark.parametrize("name", list(MEASURED))
def test_refine_3_gains_over_center_of_mass(name, metro):
    com, ours = metro(name, CENTER_OF_MASS), metro(name, TANGENT_PLANES, REFINE)
    for key, floor in FLOOR.items():
        gain = 100 * (1 - ours[key] / com[key])
        assert gain >= floor, (name, key, gain)
        assert gain == pytest.approx(MEASURED[name][key], abs=TOLERANCE), (name, key, gain)


@pytest.mark.parametrize("name", list(MEASURED))
def test_refined_conversion_gives_the_same_triangles(name):
    V, F = load(name)
    sm = to_simplex(V, F)
    tm = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face, refine=REFINE)
    np.testing.assert_array_equal(tm.triangles, sm.topology.triangles)
    assert np.isfinite(tm.vertices).all()


def test_brain_drifts_little_over_150_refined_cycles():
    V, F = load("brain.ply")
    drift = cycle_errors(V, F, 150, refine=REFINE)[-1]["triangulation_error"]
    assert drift <= BRAIN_FLOOR
    assert drift <= BRAIN_DRIFT * 1.1, drift


@pytest.mark.parametrize("name", ALL_MESHES)
def test_refined_maximum_is_at_most_the_unrefined_one(name, metro):
    assert metro(name, TANGENT_PLANES, REFINE)["max"] <= metro(name, TANGENT_PLANES)["max"]
