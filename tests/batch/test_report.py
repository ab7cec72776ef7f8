# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The headless report and the coloring tools, checked on generated meshes."""

import json
import os
import re

import numpy as np
import pytest
from helpers import run_cli

from simplex_dual.core.generators import icosphere, torus_grid, write_ply

bpy = pytest.importorskip("bpy")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    folder = tmp_path_factory.mktemp("report")
    V, F = torus_grid(48, 20)
    V[:, 2] *= 1.0 + 0.3 * np.cos(3 * np.arctan2(V[:, 1], V[:, 0]))  # curvature that varies
    write_ply(folder / "torus.ply", V, F)
    out = run_cli("report", folder / "torus.ply", "-o", folder / "out", "--cycles", "12")
    assert out.returncode == 0, out.stderr
    assert "cycle 12/12" in out.stderr and out.stdout.strip().endswith("index.html")
    return folder, json.load(open(folder / "out" / "report.json"))


def image_pixels(path):
    image = bpy.data.images.load(str(path))
    try:
        pixels = np.empty(image.size[0] * image.size[1] * image.channels, dtype=np.float32)
        image.pixels.foreach_get(pixels)
        return tuple(image.size), pixels.reshape(-1, image.channels)
    finally:
        bpy.data.images.remove(image)


def test_images_are_real_renders(report):
    folder, data = report
    for method in data["methods"]:
        size, pixels = image_pixels(folder / "out" / data["meshes"][0]["methods"][method]["image"])
        assert size == (800, 600)
        assert pixels[:, :3].std(axis=0).min() > 0.02                # not uniform
        background = np.all(pixels[:, :3] > 0.99, axis=1).mean()
        assert 0.1 < background < 0.95                              # the mesh fills part of the frame


def test_colors_follow_the_distances_on_one_shared_scale(report):
    from simplex_dual.blender.file_io import imported_mesh
    from simplex_dual.blender.mesh_data import get_attribute, mesh_points, mesh_polygons
    from simplex_dual.blender.nearest import vertex_distances
    from simplex_dual.core.colormap import SEQUENTIAL, _rgb, colormap, srgb_to_linear

    folder, data = report
    entry = data["meshes"][0]
    distances, colors = {}, {}
    for method, info in entry["methods"].items():
        with imported_mesh(str(folder / "out" / info["colored_mesh"])) as mesh:
            original = mesh_points(mesh)
            colors[method] = next(get_attribute(mesh, a.name) for a in mesh.color_attributes)[:, :3]
        with imported_mesh(str(folder / "out" / info["round_trip"])) as mesh:
            distances[method] = vertex_distances(original, (mesh_points(mesh), *mesh_polygons(mesh)))
    top, bottom = srgb_to_linear(_rgb(SEQUENTIAL)[[-1, 0]])
    worst = max(distances, key=lambda m: distances[m].max())       # center of mass, as it shrinks
    assert worst == "center-of-mass"
    np.testing.assert_allclose(colors[worst][np.argmax(distances[worst])], top, atol=0.01)
    for method in distances:  # every vertex: the color of its distance on the shared scale (8-bit PLY)
        expected = colormap(distances[method], 0.0, entry["color_scale"]["max"])[:, :3]
        np.testing.assert_allclose(colors[method], expected, atol=0.01)
    assert np.abs(colors["tangent-planes"] - bottom).sum(axis=1).min() < 0.02
    # One scale: the better method is darker on average.
    assert colors["tangent-planes"].sum(axis=1).mean() < colors["center-of-mass"].sum(axis=1).mean()


def test_html_references_files_that_exist(report):
    folder, _ = report
    html = open(folder / "out" / "index.html").read()
    references = re.findall(r"(?:src|href)='([^']+)'", html)
    assert len(references) >= 3
    for reference in references:
        assert os.path.isfile(folder / "out" / reference), reference


def test_report_numbers_equal_compare(report):
    folder, data = report
    entry = data["meshes"][0]
    for method, info in entry["methods"].items():
        out = run_cli("compare", folder / "torus.ply", folder / "out" / info["round_trip"], "--json", "-")
        compared = json.loads(out.stdout)
        for key in ("min", "max", "mean", "rms", "samples"):
            assert compared[key] == info["distance"][key], (method, key)
    gain = entry["gain_percent"]
    assert gain["mean"] > 50 and gain["rms"] > 40
    assert [c["cycle"] for c in entry["methods"]["tangent-planes"]["cycles"]] == list(range(1, 13))


def test_report_refuses_bad_input_cleanly(tmp_path):
    out = run_cli("report", tmp_path / "missing.ply", "-o", tmp_path / "r")
    assert out.returncode == 1 and out.stderr.count("\n") == 1 and "missing.ply" in out.stderr
    assert not (tmp_path / "r").exists()
    out = run_cli("report", tmp_path / "missing.ply", "-o", tmp_path / "r", "--methods", "magic")
    assert out.returncode == 2


# --- in Blender ----------------------------------------------------------------------------

def add_mesh(name, V, F):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(v) for v in V], [], [tuple(map(int, f)) for f in F])
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    for other in bpy.context.selected_objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    return obj


def colors_of(obj, name):
    attribute = obj.data.color_attributes[name]
    values = np.empty(4 * len(attribute.data), dtype=np.float32)
    attribute.data.foreach_get("color", values)
    return values.reshape(-1, 4)


@pytest.mark.parametrize("field", ["SIMPLEX_ANGLE", "MEAN_CURVATURE", "METRIC_DEVIATION"])
def test_color_a_simplex_mesh_by_its_geometry(scene, field):
    add_mesh("Ball", *icosphere(3))
    bpy.ops.object.to_simplex_mesh()
    simplex = bpy.context.active_object
    assert bpy.ops.object.simplex_dual_color_by(field=field) == {"FINISHED"}
    settings = bpy.context.scene.simplex_dual
    name = [a.name for a in simplex.data.color_attributes][0]
    assert simplex.data.color_attributes.active_color.name == name
    colors = colors_of(simplex, name)
    assert np.isfinite(colors).all() and colors[:, :3].std(axis=0).max() > 0.01
    assert settings.legend_object == simplex.name and settings.legend_min < settings.legend_max


def test_color_by_geometry_refuses_a_triangulation(scene):
    add_mesh("Ball", *icosphere(1))
    with pytest.raises(RuntimeError) as info:
        bpy.ops.object.simplex_dual_color_by(field="SIMPLEX_ANGLE")
    assert "needs a simplex mesh" in str(info.value)


def test_color_by_distance_to_the_round_trip_and_to_a_reference(scene):
    ball = add_mesh("Ball", *icosphere(3))
    settings = bpy.context.scene.simplex_dual
    settings.method = "CENTER_OF_MASS"
    assert bpy.ops.object.simplex_dual_color_by(field="DISTANCE") == {"FINISHED"}
    shrunk = settings.legend_max
    assert shrunk > 1e-3                                     # center of mass shrinks the unit sphere
    V, F = icosphere(3)
    reference = add_mesh("Bigger", 1.01 * V, F)
    bpy.context.view_layer.objects.active = ball
    settings.reference = reference
    bpy.ops.object.simplex_dual_color_by(field="DISTANCE")
    assert settings.legend_max == pytest.approx(0.01, rel=0.05)


def test_show_colors_and_overlay(scene):
    add_mesh("Ball", *icosphere(2))
    bpy.ops.object.to_simplex_mesh()
    result = bpy.context.active_object
    window = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.view3d.simplex_dual_show_colors() == {"FINISHED"}
        shadings = [s.shading for a in window.screen.areas if a.type == "VIEW_3D" for s in a.spaces
                    if s.type == "VIEW_3D"]
        assert shadings and all(s.color_type == "VERTEX" for s in shadings)  # "Attribute" in the UI
        assert bpy.ops.object.simplex_dual_overlay() == {"FINISHED"}
        assert all(s.color_type == "OBJECT" for s in shadings)
    source = bpy.data.objects["Ball"]
    assert result.matrix_world == source.matrix_world and result.show_wire
    assert tuple(result.color) != tuple(source.color)


def frame_regions(path):
    """(model part above the legend band (h, w, 3), legend band (h, w, 3)) of a heat-map render, top row first."""
    from simplex_dual.blender.render import LEGEND_BAND

    (width, height), pixels = image_pixels(path)
    rgb = pixels[:, :3].reshape(height, width, 3)[::-1]            # Blender stores the bottom row first
    band = int(round(LEGEND_BAND * height))
    return rgb[:height - band], rgb[height - band:]


def test_every_view_shows_the_model_filling_most_of_the_frame(report):
    folder, data = report
    for method_data in data["meshes"][0]["methods"].values():
        assert len(method_data["images"]) == 2                      # front and back
        for image in method_data["images"]:
            model, _ = frame_regions(folder / "out" / image)
            drawn = np.argwhere(~np.all(model > 0.99, axis=2))
            extent = (drawn.max(axis=0) - drawn.min(axis=0) + 1) / model.shape[:2]
            assert extent.max() > 0.85 and extent.min() > 0.3, (image, extent)


def test_every_heat_map_carries_its_color_bar_with_the_colormap_ends(report):
    """The bar runs from the colormap's first color (dark purple) to its last (yellow), on the model's row
    of the image where the scale is written; the scale printed in the page is the one drawn in the image."""
    from simplex_dual.blender.render import ColorScale

    folder, data = report
    entry = data["meshes"][0]
    for method_data in entry["methods"].values():
        for image in method_data["images"]:
            _, legend = frame_regions(folder / "out" / image)
            colored = ~np.all(legend > 0.9, axis=2) & (legend.max(axis=2) - legend.min(axis=2) > 0.15)
            rows = np.flatnonzero(colored.sum(axis=1) > 0.3 * legend.shape[1])
            assert rows.size, f"{image}: no color bar in the bottom band"
            bar = legend[rows[rows.size // 2]]
            columns = np.flatnonzero(colored[rows[rows.size // 2]])
            low, high = bar[columns[2]], bar[columns[-3]]
            assert low[2] > low[1] and low[0] > low[1]             # purple: blue and red over green
            assert high[1] > high[2] and high[0] > high[2]         # yellow: red and green over blue
    scale = entry["color_scale"]
    top = ColorScale(0.0, scale["max_percent"], "%", "").end_labels()[1]
    html_text = (folder / "out" / "index.html").read_text()
    assert f"{100 * scale['max_ratio']:.4f} % of the diagonal" in html_text
    assert top.startswith("≥ ") and top.endswith(" %")
    assert float(top[2:-2]) == pytest.approx(scale["max_percent"], rel=5e-3)


def test_the_page_states_one_unit_and_defines_the_gain(report):
    folder, data = report
    page = (folder / "out" / "index.html").read_text()
    assert "Every figure is in % of the original mesh's bounding-box diagonal" in page
    assert "gain = 1 − tangent planes ÷ center of mass" in page
    assert "sampled as the Metro tool does" in page
    entry = data["meshes"][0]
    ours = entry["methods"]["tangent-planes"]["distance"]["mean"]
    assert f"<td>{100 * ours:.4f}</td>" in page                    # the table in % of the diagonal
