# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The paper's claims on the real meshes of ../shared/data/meshes (skipped where absent).

Known shortfalls are strict xfails with the measured numbers: they fail loudly the day
they start passing, so the record stays true.
"""

import numpy as np
import pytest
from helpers import shared_mesh

from simplex_dual.core import face_offsets_of_triangles
from simplex_dual.core.paper import TABLE_1, paper_gains

bpy = pytest.importorskip("bpy")

PAPER_GAINS = {name: paper_gains(name) for name in TABLE_1}


def load(name):
    from simplex_dual.blender.file_io import imported_mesh
    from simplex_dual.blender.mesh_data import mesh_points, triangulated_polygons

    with imported_mesh(str(shared_mesh(name))) as mesh:
        return mesh_points(mesh), triangulated_polygons(mesh)[0]


def one_cycle(name, method, sampling="area", n_samples=300_000):
    from simplex_dual.blender.nearest import surface_distance
    from simplex_dual.core import round_trip

    V, F = load(name)
    topology, original, back = round_trip(V, F, method)
    faces = (topology.triangles.ravel(), face_offsets_of_triangles(topology.n_triangles))
    return surface_distance((original, *faces), (back, *faces), n_samples=n_samples, sampling=sampling)


@pytest.fixture(scope="module")
def gains():
    """gains(name, sampling) -> {max, mean, rms} %: Metro with its default budget, or area-uniform."""
    cache = {}

    def gain(name, sampling):
        if (name, sampling) not in cache:
            budget = None if sampling == "metro" else 300_000
            com, ours = (one_cycle(name, method, sampling, budget) for method in ("center_of_mass", "tangent_planes"))
            cache[name, sampling] = {k: 100 * (1 - ours[k] / com[k]) for k in ("max", "mean", "rms")}
        return cache[name, sampling]
    return gain


@pytest.mark.parametrize("name, genus", [("block.ply", 3), ("fertility.ply", 4), ("9handles.ply", 9)])
def test_higher_genus_round_trips_exactly(name, genus):
    from simplex_dual.core import mesh_statistics, to_simplex, to_triangles

    V, F = load(name)
    stats = mesh_statistics(len(V), F.ravel(), face_offsets_of_triangles(len(F)))
    assert stats["genus"] == genus
    sm = to_simplex(V, F)
    tm = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face)
    np.testing.assert_array_equal(tm.triangles, F)
    assert len(V) - len(sm.points) / 2 == 2 * (1 - genus)       # eq. (1)


@pytest.mark.parametrize("name, key", [(n, k) for n in PAPER_GAINS for k in ("max", "mean", "rms")])
def test_table_1_gains_at_least_the_papers_measured_as_metro_does(gains, name, key):
    assert gains(name, "metro")[key] >= PAPER_GAINS[name][key]


@pytest.mark.parametrize("name, key", [(n, k) for n in PAPER_GAINS for k in ("max", "mean", "rms")
                                       if (n, k) != ("horse.ply", "rms")])
def test_table_1_gains_at_least_the_papers_with_area_uniform_samples(gains, name, key):
    assert gains(name, "area")[key] >= PAPER_GAINS[name][key]


@pytest.mark.xfail(strict=True, reason="area-uniform samples: 46.5 % against the paper's 48.1 % (docs/results.md)")
def test_table_1_horse_rms_gain_with_area_uniform_samples(gains):
    assert gains("horse.ply", "area")["rms"] >= PAPER_GAINS["horse.ply"]["rms"]


def all_meshes():
    from helpers import SHARED_MESHES

    return sorted(p.name for p in SHARED_MESHES.glob("*") if p.suffix in (".ply", ".obj")) or ["horse.ply"]


@pytest.mark.parametrize("name", all_meshes())
def test_max_never_worse_than_center_of_mass(name):
    assert one_cycle(name, "tangent_planes")["max"] <= one_cycle(name, "center_of_mass")["max"]


def test_figure_6_brain_150_cycles_at_least_3x_better():
    from simplex_dual.core import cycle_errors

    V, F = load("brain.ply")
    com = cycle_errors(V, F, 150, "center_of_mass")[-1]
    ours = cycle_errors(V, F, 150, "tangent_planes")[-1]
    assert com["triangulation_error"] >= 3 * ours["triangulation_error"]
    assert com["simplex_error"] >= 3 * ours["simplex_error"]
