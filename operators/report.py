"""The headless report: Table 1 row, Figure 8 heat maps, Figure 6 curves, index.html + report.json.

For every input: one cycle per method (the round-trip meshes are written beside the
report and measured exactly as ``compare`` measures them), the original coloured by
the distance of its vertices to each result on one shared scale, rendered with
Workbench, and the error-versus-cycle curves as SVG.
"""

import html
import json
import os
import time

import bpy
import numpy as np
from mathutils import Vector

from ..core import DEFAULT_W, colormap
from .conversion import CONVERTERS, TO_SIMPLEX, TO_TRIANGLES
from .evaluation import METHODS, Progress, cycle_errors, surface_distance
from .file_io import blender_output_silenced, imported_mesh, read_mesh_arrays, write_mesh, write_text
from .mesh_data import mesh_points, mesh_polygons, new_mesh, triangulated_polygons
from .plots import line_plot_svg

IMAGE_SIZE = (800, 600)


def frame_camera(camera, points, aspect):
    """Orthographic camera looking along the bounding box's thinnest axis (tilted a little), its
    middle axis up (a landscape picture), centred on the points as projected and framing them all."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    center, extent = (lo + hi) / 2, hi - lo
    order = np.argsort(extent)
    view, up = np.eye(3)[order[0]], np.eye(3)[order[1]]
    direction = view + 0.35 * np.cross(up, view) + 0.25 * up
    direction /= np.linalg.norm(direction)
    rotation = Vector(-direction).to_track_quat("-Z", "Y").to_matrix()
    right, image_up = np.array(rotation.col[0]), np.array(rotation.col[1])
    offset = points - center
    u, v = offset @ right, offset @ image_up
    mid = right * (u.max() + u.min()) / 2 + image_up * (v.max() + v.min()) / 2
    width, height = u.max() - u.min(), v.max() - v.min()
    distance = 2.0 * np.linalg.norm(extent) + 1e-9
    camera.data.type = "ORTHO"
    camera.data.ortho_scale = 1.08 * max(width, height * aspect, 1e-9)
    camera.location = Vector(center + mid + direction * distance)
    camera.rotation_euler = rotation.to_euler()
    camera.data.clip_start, camera.data.clip_end = distance * 1e-3, distance * 4


def render_colored(points, triangles, rgba, path, size=IMAGE_SIZE):
    """Render triangles coloured per vertex (linear RGBA (n, 4)) with Workbench into PNG ``path``."""
    scene = bpy.data.scenes.new("simplex_dual_render")
    mesh = new_mesh("simplex_dual_render", points, triangles.ravel(), np.arange(0, triangles.size + 1, 3))
    colours = mesh.color_attributes.new("colour", "FLOAT_COLOR", "POINT")
    colours.data.foreach_set("color", rgba.astype(np.float32).ravel())
    mesh.color_attributes.active_color = colours
    obj = bpy.data.objects.new("simplex_dual_render", mesh)
    camera = bpy.data.objects.new("simplex_dual_camera", bpy.data.cameras.new("simplex_dual_camera"))
    try:
        scene.collection.objects.link(obj)
        scene.collection.objects.link(camera)
        scene.camera = camera
        render = scene.render
        render.engine = "BLENDER_WORKBENCH"
        render.resolution_x, render.resolution_y = size
        render.resolution_percentage = 100
        render.image_settings.file_format = "PNG"
        render.filepath = path
        scene.display.shading.light = "STUDIO"
        scene.display.shading.color_type = "VERTEX"
        scene.display_settings.display_device = "sRGB"
        scene.view_settings.view_transform = "Standard"
        scene.world = bpy.data.worlds.new("simplex_dual_world")
        scene.world.color = (1.0, 1.0, 1.0)
        frame_camera(camera, points, size[0] / size[1])
        with blender_output_silenced():
            bpy.ops.render.render(write_still=True, scene=scene.name)
    finally:
        bpy.data.objects.remove(obj)
        bpy.data.objects.remove(camera)
        bpy.data.meshes.remove(mesh)
        world = scene.world
        bpy.data.scenes.remove(scene)
        if world is not None:
            bpy.data.worlds.remove(world)


def write_coloured(points, corner_verts, offsets, rgba, path):
    """The original mesh with its distance colours as a PLY (sRGB vertex colours); returns the file name."""
    mesh = new_mesh("coloured", points, corner_verts, offsets)
    try:
        colours = mesh.color_attributes.new("distance", "FLOAT_COLOR", "POINT")
        colours.data.foreach_set("color", rgba.astype(np.float32).ravel())
        mesh.color_attributes.active_color = colours
        write_mesh(mesh, path, colors="SRGB")
    finally:
        bpy.data.meshes.remove(mesh)
    return os.path.basename(path)


def write_round_trip(mesh, target, method):
    """TM -> SM -> TM of bpy ``mesh`` with ``method``, written to ``target`` (PLY) as ``to-triangles`` writes it."""
    core_method = METHODS[method]
    simplex = CONVERTERS[TO_SIMPLEX](mesh, "simplex", core_method, DEFAULT_W).mesh
    try:
        back = CONVERTERS[TO_TRIANGLES](simplex, "round_trip", core_method, DEFAULT_W).mesh
    finally:
        bpy.data.meshes.remove(simplex)
    try:
        write_mesh(back, target)
    finally:
        bpy.data.meshes.remove(back)


def mesh_report(path, folder, methods, cycles, say):
    """Everything about one input; returns its report.json entry."""
    stem = os.path.splitext(os.path.basename(path))[0]
    os.makedirs(folder, exist_ok=True)
    with imported_mesh(path) as mesh:  # read once, converted once per method
        points, (cv, offsets) = mesh_points(mesh), mesh_polygons(mesh)
        triangles, _ = triangulated_polygons(mesh)
        for method in methods:
            write_round_trip(mesh, os.path.join(folder, f"{method}.ply"), method)
    entry = {"input": path, "name": stem, "vertices": int(len(points)), "faces": int(len(offsets) - 1),
             "methods": {}}
    for method in methods:
        started = time.perf_counter()
        result = os.path.join(folder, f"{method}.ply")
        back = read_mesh_arrays(result)
        summary = surface_distance((points, cv, offsets), back[:3])
        distances = summary.pop("vertex_distances")
        entry["methods"][method] = {"distance": summary, "round_trip": os.path.basename(result),
                                    "_vertex_distances": distances}
        say(f"{stem}: {method} one cycle measured ({time.perf_counter() - started:.1f} s)")
        if cycles:
            progress = Progress(say, f"{stem}: {method}", interval=2.0)
            rows = cycle_errors(points, triangles, cycles, METHODS[method], progress=progress)
            entry["methods"][method]["cycles"] = rows
    if {"center-of-mass", "tangent-planes"} <= set(methods):
        com, ours = (entry["methods"][m]["distance"] for m in ("center-of-mass", "tangent-planes"))
        entry["gain_percent"] = {k: (100.0 * (1 - ours[k] / com[k]) if com[k] > 0 else 0.0)
                                 for k in ("max", "mean", "rms")}
    used = np.zeros(len(points), dtype=bool)
    used[cv] = True
    # One scale for every method, topped at the 99th percentile of all their vertex distances
    # (a few outliers would otherwise leave the whole surface at the bottom colour); larger
    # distances are clipped to the top colour, the largest included.
    every = np.concatenate([e["_vertex_distances"][used] for e in entry["methods"].values()])
    top = float(np.percentile(every, 99.0)) or float(every.max()) or 1.0
    diagonal = next(iter(entry["methods"].values()))["distance"]["diagonal"]
    entry["colour_scale"] = {"min": 0.0, "max": top, "max_ratio": top / diagonal, "map": "viridis-like",
                             "clipped_above": "99th percentile of the vertex distances of all methods"}
    for method, data in entry["methods"].items():
        image = f"{method}.png"
        rgba = colormap(data.pop("_vertex_distances"), 0.0, top)
        render_colored(points, triangles, rgba, os.path.join(folder, image))
        data["image"] = image
        data["coloured_mesh"] = write_coloured(points, cv, offsets, rgba, os.path.join(folder, f"{method}-coloured.ply"))
        say(f"{stem}: {method} rendered")
    if cycles:
        series = {}
        for method, data in entry["methods"].items():
            ks = [c["cycle"] for c in data["cycles"]]
            series[f"{method}, triangulations"] = (ks, [100 * c["triangulation_error"] for c in data["cycles"]])
            series[f"{method}, simplex meshes"] = (ks, [100 * c["simplex_error"] for c in data["cycles"]])
        with open(os.path.join(folder, "cycles.svg"), "w") as svg:
            svg.write(line_plot_svg(series, f"{stem}: mean point-to-point error over cycles", "cycle",
                                    "% of bounding-box diagonal"))
        entry["cycles_plot"] = "cycles.svg"
    return entry


def build_report(inputs, out, methods, cycles, say):
    """Write DIR/index.html, DIR/report.json and one folder per input; returns the report dict."""
    entries = []
    for path in inputs:
        stem = os.path.splitext(os.path.basename(path))[0]
        entries.append(mesh_report(os.path.abspath(path), os.path.join(out, stem), methods, cycles, say))
        for method_data in entries[-1]["methods"].values():
            for key in ("image", "round_trip", "coloured_mesh"):
                method_data[key] = f"{stem}/{method_data[key]}"
        if "cycles_plot" in entries[-1]:
            entries[-1]["cycles_plot"] = f"{stem}/{entries[-1]['cycles_plot']}"
    report = {"methods": list(methods), "cycles": cycles, "meshes": entries,
              "units": "ratios of the bounding-box diagonal of each original mesh"}
    write_text(os.path.join(out, "report.json"), json.dumps(report, indent=2) + "\n")
    write_text(os.path.join(out, "index.html"), report_html(report))
    return report


def report_html(report):
    def number(x):
        return f"{x:.6f}"

    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>Simplex Dual report</title>",
             "<style>body{font-family:sans-serif;max-width:1700px;margin:2em auto;padding:0 1em}"
             "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;text-align:right}"
             ".row{display:flex;gap:1em;flex-wrap:wrap}.row figure{margin:0}img{max-width:100%}"
             ".bar{height:14px;width:400px;background:linear-gradient(to right,#440154,#482878,#3e4a89,#31688e,"
             "#26828e,#1f9e89,#35b779,#6dcd59,#b4de2c,#fde725)}</style></head><body>",
             "<h1>Simplex Dual report</h1>",
             f"<p>One cycle TM &rarr; SM &rarr; TM per method; distances from the original surface to the result, "
             f"{html.escape(report['units'])}.</p>"]
    for entry in report["meshes"]:
        parts.append(f"<h2>{html.escape(entry['name'])}</h2><p>{entry['vertices']:,} vertices, "
                     f"{entry['faces']:,} faces ({html.escape(entry['input'])})</p>")
        parts.append("<table><tr><th>method</th><th>min</th><th>max</th><th>mean</th><th>RMS</th></tr>")
        for method, data in entry["methods"].items():
            d = data["distance"]
            parts.append(f"<tr><th>{method}</th>" + "".join(f"<td>{number(d[k])}</td>"
                                                             for k in ("min", "max", "mean", "rms")) + "</tr>")
        if "gain_percent" in entry:
            g = entry["gain_percent"]
            parts.append("<tr><th>gain</th><td></td>" + "".join(f"<td>{g[k]:.1f} %</td>"
                                                               for k in ("max", "mean", "rms")) + "</tr>")
        parts.append("</table>")
        scale = entry["colour_scale"]
        parts.append(f"<p>Vertices coloured by their distance to each result, one scale for all: 0 "
                     f"<span class='bar' style='display:inline-block;vertical-align:middle'></span> "
                     f"{scale['max_ratio']:.6f} (and above)</p><div class='row'>")
        for method, data in entry["methods"].items():
            parts.append(f"<figure><img src='{html.escape(data['image'])}' alt='{method}'>"
                         f"<figcaption>{method}</figcaption></figure>")
        parts.append("</div>")
        if "cycles_plot" in entry:
            parts.append(f"<p><img src='{html.escape(entry['cycles_plot'])}' alt='error over cycles'></p>")
    parts.append("</body></html>")
    return "\n".join(parts)
