# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""docs/results.md pinned: the numbers the code reaches, held to tight tolerances.

tests/paper/test_real_meshes.py asserts the paper's thresholds, far below what the code
reaches (the horse's max gain is 31.2 % against the paper's 15.7 %), so a change that costs
several points passes it. Here every number of docs/results.md's Table 1, of its table of
every mesh and of Figure 6 is pinned: gains within GAIN_POINTS percentage points, distances
within RELATIVE of their value; the paper's thresholds stay as floors.

The pins are written out below and also checked against docs/results.md itself
(:func:`test_pins_are_the_numbers_of_docs_results_md`), so the two cannot drift apart. When a
change really improves a number: run ``make results``, then update the pins here in the same
commit (the failing assertions print the new values).

Computed as ``make results`` computes them (tools/paper_results.py runs the batch command,
whose ``compare`` and ``cycle`` call the same functions), in-process: one cycle through
``core.round_trip`` and ``blender.nearest.surface_distance`` with the default budgets and seed.
The batch command's files store float32 coordinates; in-process results agree with
docs/results.md to its 6 printed digits (measured on Bunny, Horse and Block).
"""

import re

import pytest
from helpers import ROOT, shared_mesh

from simplex_dual.core import face_offsets_of_triangles
from simplex_dual.core.paper import TABLE_1, paper_gains

bpy = pytest.importorskip("bpy")

GAIN_POINTS = 0.5      # percentage points
RELATIVE = 0.01        # of a distance
FIGURE_6_RELATIVE = 0.01
RESULTS = ROOT / "docs" / "results.md"
KEYS = ("max", "mean", "rms")
METHODS = ("center_of_mass", "tangent_planes")

# Table 1 of docs/results.md: {(mesh, sampling): {method: (max, mean, rms)}} as ratios of the diagonal.
TABLE_1_PINS = {
    ("bun_zipper.ply", "metro"): {"center_of_mass": (0.003322, 0.000186, 0.000267),
                                  "tangent_planes": (0.001768, 0.000059, 0.000095)},
    ("horse.ply", "metro"): {"center_of_mass": (0.004595, 0.000111, 0.000189),
                             "tangent_planes": (0.003160, 0.000034, 0.000086)},
    ("block.ply", "metro"): {"center_of_mass": (0.019153, 0.001566, 0.002724),
                             "tangent_planes": (0.009205, 0.000799, 0.001209)},
    ("bun_zipper.ply", "area"): {"center_of_mass": (0.003322, 0.000180, 0.000256),
                                 "tangent_planes": (0.001768, 0.000052, 0.000083)},
    ("horse.ply", "area"): {"center_of_mass": (0.004595, 0.000111, 0.000192),
                            "tangent_planes": (0.003160, 0.000036, 0.000103)},
    ("block.ply", "area"): {"center_of_mass": (0.019153, 0.001158, 0.002053),
                            "tangent_planes": (0.009205, 0.000632, 0.000908)},
}
# Table 1's gains in %, as printed (one decimal): {(mesh, sampling): (max, mean, rms)}.
TABLE_1_GAINS = {
    ("bun_zipper.ply", "metro"): (46.8, 68.2, 64.5), ("horse.ply", "metro"): (31.2, 69.1, 54.6),
    ("block.ply", "metro"): (51.9, 49.0, 55.6), ("bun_zipper.ply", "area"): (46.8, 71.3, 67.5),
    ("horse.ply", "area"): (31.2, 68.0, 46.6), ("block.ply", "area"): (51.9, 45.4, 55.8),
}
# Rows where our gain is below the paper's (docs/results.md says so): no paper floor there.
SHORT_OF_THE_PAPER = {("horse.ply", "area", "rms")}

# "Maximum error on every mesh": {mesh: (max CoM, max planes, max gain, mean gain, RMS gain)}, metro.
EVERY_MESH_PINS = {
    "3holes.ply": (0.007089, 0.003069, 56.7, 89.7, 86.2),
    "9handles.ply": (0.000770, 0.000369, 52.0, 84.3, 81.4),
    "armadillo.obj": (0.001081, 0.000721, 33.3, 69.0, 65.8),
    "block.ply": (0.019153, 0.009205, 51.9, 49.0, 55.6),
    "brain.ply": (0.013226, 0.010640, 19.6, 49.5, 46.5),
    "bun_zipper.ply": (0.003322, 0.001768, 46.8, 68.2, 64.5),
    "camel.ply": (0.005246, 0.003977, 24.2, 87.2, 84.5),
    "decimated-knight.ply": (0.043136, 0.032802, 24.0, 56.3, 49.2),
    "eight.ply": (0.005111, 0.000511, 90.0, 94.9, 94.9),
    "elephant.obj": (0.003197, 0.001644, 48.6, 83.7, 77.9),
    "fandisk.obj": (0.008388, 0.004685, 44.1, 51.8, 53.5),
    "fertility.ply": (0.004764, 0.001945, 59.2, 75.9, 72.9),
    "horse.ply": (0.004595, 0.003160, 31.2, 69.1, 54.6),
    "max-planck_decimated.obj": (0.008023, 0.004682, 41.6, 63.8, 60.5),
    "rocker-arm.obj": (0.003762, 0.003390, 9.9, 71.6, 65.5),
    "spot_triangulated.obj": (0.005493, 0.002209, 59.8, 88.1, 85.5),
    "suzanne.obj": (0.035993, 0.018712, 48.0, 61.8, 60.5),
    "torus.ply": (0.010884, 0.000830, 92.4, 92.3, 92.5),
}

# Figure 6 on brain.ply: {cycle: (CoM TM, planes TM, CoM SM, planes SM)} in % of the diagonal.
FIGURE_6_PINS = {
    1: (0.4353, 0.3016, 0.0000, 0.0000),
    5: (0.9507, 0.5418, 0.6787, 0.3304),
    15: (1.6716, 0.7195, 1.4801, 0.5449),
    50: (3.5238, 0.9639, 3.4120, 0.8206),
    100: (5.6144, 1.1396, 5.5393, 1.0116),
    150: (7.4482, 1.2527, 7.3958, 1.1330),
}
FIGURE_6_FLOOR = 3.0   # "target: at least 3x" after 150 cycles


def gain(com, ours):
    return 100.0 * (1.0 - ours / com)


def load(name):
    """(V (n, 3), triangles (m, 3), faces (corner_verts, face_offsets) as the file holds them)."""
    from simplex_dual.blender.file_io import imported_mesh
    from simplex_dual.blender.mesh_data import mesh_points, mesh_polygons, triangulated_polygons

    with imported_mesh(str(shared_mesh(name))) as mesh:
        return mesh_points(mesh), triangulated_polygons(mesh)[0], mesh_polygons(mesh)


@pytest.fixture(scope="module")
def one_cycle():
    """one_cycle(name, method, sampling) -> {max, mean, rms}, each mesh read and converted once.

    As ``compare ORIGINAL RESULT`` measures: from the original's own faces (quads stay quads,
    fanned for sampling) to the result's triangles, with Metro's budget over both."""
    from simplex_dual.blender.nearest import surface_distance
    from simplex_dual.core import round_trip

    meshes, results = {}, {}

    def measure(name, method, sampling):
        if (name, method, sampling) not in results:
            if (name, method) not in meshes:
                V, F, faces = load(name)
                topology, _, back = round_trip(V, F, method)
                result_faces = (topology.triangles.ravel(), face_offsets_of_triangles(topology.n_triangles))
                meshes[name, method] = ((V, *faces), (back, *result_faces))
            A, B = meshes[name, method]
            summary = surface_distance(A, B, sampling=sampling)
            results[name, method, sampling] = {key: summary[key] for key in KEYS}
        return results[name, method, sampling]
    return measure


def close(value, pinned, relative=RELATIVE, printed=5e-7):
    """Within ``relative`` of the pin, or within the pin's printing precision (6 decimals)."""
    return abs(value - pinned) <= max(relative * abs(pinned), printed)


@pytest.mark.parametrize("name, sampling", list(TABLE_1_PINS), ids=lambda x: str(x))
def test_table_1_distances_and_gains_are_pinned(one_cycle, name, sampling):
    measured = {method: one_cycle(name, method, sampling) for method in METHODS}
    for method in METHODS:
        for key, pinned in zip(KEYS, TABLE_1_PINS[name, sampling][method]):
            assert close(measured[method][key], pinned), (method, key, measured[method][key], pinned)
    paper = paper_gains(name)
    for key, pinned in zip(KEYS, TABLE_1_GAINS[name, sampling]):
        ours = gain(measured["center_of_mass"][key], measured["tangent_planes"][key])
        assert abs(ours - pinned) <= GAIN_POINTS, (key, f"gain {ours:.2f} % pinned at {pinned} %")
        if (name, sampling, key) not in SHORT_OF_THE_PAPER:
            assert ours >= paper[key], (key, f"gain {ours:.2f} % below the paper's {paper[key]} %")


@pytest.mark.parametrize("name", list(EVERY_MESH_PINS))
def test_every_mesh_max_and_gains_are_pinned(one_cycle, name):
    com, ours = (one_cycle(name, method, "metro") for method in METHODS)
    com_max, ours_max, *gains = EVERY_MESH_PINS[name]
    assert close(com["max"], com_max) and close(ours["max"], ours_max), (com["max"], ours["max"])
    for key, pinned in zip(KEYS, gains):
        measured = gain(com[key], ours[key])
        assert abs(measured - pinned) <= GAIN_POINTS, (key, f"gain {measured:.2f} % pinned at {pinned} %")
    assert ours["max"] <= com["max"]                            # the floor: never worse than the baseline


@pytest.fixture(scope="module")
def figure_6():
    from simplex_dual.core import cycle_errors

    V, F, _ = load("brain.ply")
    return {method: cycle_errors(V, F, 150, method) for method in METHODS}


def test_figure_6_curves_are_pinned(figure_6):
    for cycle, pinned in FIGURE_6_PINS.items():
        com, ours = figure_6["center_of_mass"][cycle - 1], figure_6["tangent_planes"][cycle - 1]
        measured = (100 * com["triangulation_error"], 100 * ours["triangulation_error"],
                    100 * com["simplex_error"], 100 * ours["simplex_error"])
        for value, pin, what in zip(measured, pinned, ("CoM TM", "planes TM", "CoM SM", "planes SM")):
            assert close(value, pin, FIGURE_6_RELATIVE, printed=5e-5), (cycle, what, value, pin)
    last_com, last_ours = figure_6["center_of_mass"][-1], figure_6["tangent_planes"][-1]
    for key in ("triangulation_error", "simplex_error"):
        assert last_com[key] >= FIGURE_6_FLOOR * last_ours[key]


# ---------------------------------------------------------------- the pins are docs/results.md's numbers

def results_text():
    if not RESULTS.is_file():
        pytest.skip(f"{RESULTS} is not here")
    return RESULTS.read_text()


def numbers(cells):
    return [float(c.replace("%", "").replace(",", "").split()[0]) for c in cells]


def parsed_table_1(text):
    """{(mesh, sampling): {method: (max, mean, rms)}} and gains from the two Table 1 sections."""
    labels = {label: name for name, (label, _) in TABLE_1.items()}
    pins, gains = {}, {}
    for sampling in ("metro", "area"):
        section = text.split(f"### {sampling}:", 1)[1].split("###", 1)[0].split("\n## ", 1)[0]
        mesh = None
        for line in section.splitlines():
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) < 5:
                continue
            mesh = labels.get(cells[0], mesh)                       # the label stands on the min row
            if cells[1] not in KEYS:
                continue
            row = pins.setdefault((mesh, sampling), {m: [None] * 3 for m in METHODS})
            k = KEYS.index(cells[1])
            row["center_of_mass"][k], row["tangent_planes"][k] = numbers(cells[2:4])
            gains.setdefault((mesh, sampling), [None] * 3)[k] = numbers(cells[4:5])[0]
    return ({key: {m: tuple(v) for m, v in row.items()} for key, row in pins.items()},
            {key: tuple(v) for key, v in gains.items()})


def test_pins_are_the_numbers_of_docs_results_md():
    """Regenerated docs/results.md and these pins must change together."""
    text = results_text()
    pins, gains = parsed_table_1(text)
    assert pins == TABLE_1_PINS
    assert gains == TABLE_1_GAINS
    every = {}
    section = text.split("## Maximum error on every mesh", 1)[1].split("\n## ", 1)[0]
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 7 and re.search(r"\.(ply|obj)$", cells[0]):
            every[cells[0]] = tuple(numbers(cells[2:]))
    assert every == EVERY_MESH_PINS
    figure = {}
    section = text.split("## Figure 6", 1)[1].split("\n## ", 1)[0]
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 5 and cells[0].isdigit():
            figure[int(cells[0])] = tuple(numbers(cells[1:]))
    assert figure == FIGURE_6_PINS
    assert re.search(r"Defaults throughout: w = 1/6, tangential sharpening 2/3, kappa in \[1/2, 2\]", text)


def test_every_mesh_of_the_shared_folder_is_pinned():
    from helpers import SHARED_MESHES

    present = sorted(p.name for p in SHARED_MESHES.glob("*") if p.suffix in (".ply", ".obj"))
    if not present:
        pytest.skip(f"{SHARED_MESHES} is not available here")
    assert present == sorted(EVERY_MESH_PINS), "a mesh was added or removed: run make results and pin it"

