# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The headless report: Table 1 row, Figure 8 heat maps, Figure 6 curves, index.html + report.json.

For every input: one cycle per method (the round-trip meshes are written beside the
report and measured exactly as ``compare`` measures them), the original colored by
the distance of its vertices to each result on one shared scale, rendered with
Workbench, and the error-versus-cycle curves as SVG.
"""

import html
import json
import os
import time

import bpy
import numpy as np

from ..blender.conversion import CONVERTERS, TO_SIMPLEX, TO_TRIANGLES
from ..blender.file_io import imported_mesh, read_mesh_arrays, write_mesh, write_text
from ..blender.mesh_data import mesh_points, mesh_polygons, new_mesh, set_point_colors, triangulated_polygons
from ..blender.nearest import surface_distance
from ..blender.render import ColorScale, render_colored
from ..core import DEFAULT_W, colormap, cycle_errors
from .plots import line_plot_svg
from .progress import Progress, core_method


def write_colored(points, corner_verts, offsets, rgba, path):
    """The original mesh with its distance colors as a PLY (sRGB vertex colors); returns the file name."""
    mesh = new_mesh("colored", points, corner_verts, offsets)
    try:
        set_point_colors(mesh, "distance", rgba)
        write_mesh(mesh, path, colors="SRGB")
    finally:
        bpy.data.meshes.remove(mesh)
    return os.path.basename(path)


def write_round_trip(mesh, target, method, w=DEFAULT_W, refine=0):
    """TM -> SM -> TM of bpy ``mesh`` with ``method``, written to ``target`` (PLY) as ``to-triangles`` writes it."""
    core_method_name = core_method(method)
    simplex = CONVERTERS[TO_SIMPLEX](mesh, "simplex", core_method_name, w).mesh
    try:
        back = CONVERTERS[TO_TRIANGLES](simplex, "round_trip", core_method_name, w, refine).mesh
    finally:
        bpy.data.meshes.remove(simplex)
    try:
        write_mesh(back, target)
    finally:
        bpy.data.meshes.remove(back)


def mesh_report(path, folder, methods, cycles, say, w=DEFAULT_W, refine=0):
    """Everything about one input; returns its report.json entry."""
    stem = os.path.splitext(os.path.basename(path))[0]
    os.makedirs(folder, exist_ok=True)
    with imported_mesh(path) as mesh:  # read once, converted once per method
        points, (cv, offsets) = mesh_points(mesh), mesh_polygons(mesh)
        triangles, _ = triangulated_polygons(mesh)
        for method in methods:
            write_round_trip(mesh, os.path.join(folder, f"{method}.ply"), method, w, refine)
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
            rows = cycle_errors(points, triangles, cycles, core_method(method), w, progress=progress, refine=refine)
            entry["methods"][method]["cycles"] = rows
    if {"center-of-mass", "tangent-planes"} <= set(methods):
        com, ours = (entry["methods"][m]["distance"] for m in ("center-of-mass", "tangent-planes"))
        entry["gain_percent"] = {k: (100.0 * (1 - ours[k] / com[k]) if com[k] > 0 else 0.0)
                                 for k in ("max", "mean", "rms")}
    used = np.zeros(len(points), dtype=bool)
    used[cv] = True
    # One scale for every method, topped at the 99th percentile of all their vertex distances
    # (a few outliers would otherwise leave the whole surface at the bottom color); larger
    # distances are clipped to the top color, the largest included.
    every = np.concatenate([e["_vertex_distances"][used] for e in entry["methods"].values()])
    top = float(np.percentile(every, 99.0)) or float(every.max()) or 1.0
    diagonal = next(iter(entry["methods"].values()))["distance"]["diagonal"]
    entry["color_scale"] = {"min": 0.0, "max": top, "max_ratio": top / diagonal, "max_percent": 100.0 * top / diagonal,
                            "map": "viridis-like",
                            "clipped_above": "99th percentile of the vertex distances of all methods"}
    scale = ColorScale(0.0, 100.0 * top / diagonal, "%", "distance to the result, % of the bounding-box diagonal")
    for method, data in entry["methods"].items():
        rgba = colormap(data.pop("_vertex_distances"), 0.0, top)
        data["images"] = []
        for side, suffix in ((1, ""), (-1, "-back")):  # the same two views for every method
            image = f"{method}{suffix}.png"
            render_colored(points, triangles, rgba, os.path.join(folder, image), scale, side)
            data["images"].append(image)
        data["image"] = data["images"][0]
        data["colored_mesh"] = write_colored(points, cv, offsets, rgba, os.path.join(folder, f"{method}-colored.ply"))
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


def build_report(inputs, out, methods, cycles, say, failures=None, repair=False, w=DEFAULT_W, refine=0):
    """Write DIR/index.html, DIR/report.json and one folder per input; returns the report dict.

    An input that fails (FileError, MeshError) does not stop the others: it is listed under
    ``failed`` ({"input", "error"}, after the given ``failures``) in report.json and
    index.html, and the folder made for it is removed. ``repair``: each input is repaired
    first (core.repair), the repaired mesh written as DIR/NAME/repaired/NAME.ply and
    reported on; the entry's ``repaired`` says what changed.
    """
    import shutil

    from ..blender.file_io import FileError, read_polygon_mesh, write_polygon_mesh
    from ..core import MeshError

    entries, failed = [], list(failures or [])
    for path in inputs:
        stem = os.path.splitext(os.path.basename(path))[0]
        folder = os.path.join(out, stem)
        existed = os.path.isdir(folder)
        try:
            source, repaired = os.path.abspath(path), None
            if repair:
                polygon_mesh, notes = read_polygon_mesh(source, repair=True)
                os.makedirs(os.path.join(folder, "repaired"), exist_ok=True)
                source = os.path.join(folder, "repaired", f"{stem}.ply")
                write_polygon_mesh(polygon_mesh, source)
                repaired = {"file": f"{stem}/repaired/{stem}.ply", "notes": notes}
            entry = mesh_report(source, folder, methods, cycles, say, w, refine)
        except (FileError, MeshError) as error:
            failed.append({"input": path, "error": str(error)})
            if not existed:
                shutil.rmtree(folder, ignore_errors=True)
            continue
        entry["input"] = os.path.abspath(path)
        if repaired is not None:
            entry["repaired"] = repaired
        entries.append(entry)
        for method_data in entries[-1]["methods"].values():
            for key in ("image", "round_trip", "colored_mesh"):
                method_data[key] = f"{stem}/{method_data[key]}"
            method_data["images"] = [f"{stem}/{image}" for image in method_data["images"]]
        if "cycles_plot" in entries[-1]:
            entries[-1]["cycles_plot"] = f"{stem}/{entries[-1]['cycles_plot']}"
    report = {"methods": list(methods), "cycles": cycles, "w": w, "refine": refine, "meshes": entries,
              "units": "ratios of the bounding-box diagonal of each original mesh", "failed": failed}
    write_text(os.path.join(out, "report.json"), json.dumps(report, indent=2) + "\n")
    write_text(os.path.join(out, "index.html"), report_html(report))
    return report


GAIN_DEFINITION = ("gain = 1 − tangent planes ÷ center of mass: how much smaller the tangent-plane error is "
                   "than Blender's Dual Mesh placement (higher is better; 50 % is half the error)")


def percent(ratio):
    """A distance given as a ratio of the diagonal, written in % of the diagonal."""
    return f"{100.0 * ratio:.4f}"


def report_html(report):
    """index.html of a report: every figure in % of the original's bounding-box diagonal, each defined
    where it is shown."""
    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>Simplex Dual report</title>",
             "<style>body{font-family:sans-serif;max-width:1700px;margin:2em auto;padding:0 1em;line-height:1.4}"
             "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;text-align:right}"
             ".row{display:flex;gap:1em;flex-wrap:wrap}.row figure{margin:0}img{max-width:100%}"
             ".note{color:#444;max-width:60em}</style></head><body>",
             "<h1>Simplex Dual report</h1>",
             "<p class='note'>Each mesh is converted to its simplex mesh and back to a triangulation (one cycle "
             "TM &rarr; SM &rarr; TM) with each method. <b>Every figure is in % of the original mesh's "
             "bounding-box diagonal.</b> Distances are measured from the original surface to the result: the "
             "original is sampled as the Metro tool does (every vertex, points along every edge, points on the "
             "faces: 10 samples per face in all, as in the paper's Table 1) and each sample's distance to the "
             "nearest point of the result is taken.</p>"]
    for entry in report["meshes"]:
        parts.append(f"<h2>{html.escape(entry['name'])}</h2><p>{entry['vertices']:,} vertices, "
                     f"{entry['faces']:,} faces ({html.escape(entry['input'])})</p>")
        if "repaired" in entry:
            notes = "; ".join(entry["repaired"]["notes"]) or "nothing to repair"
            parts.append(f"<p>Repaired first (<a href='{html.escape(entry['repaired']['file'])}'>the repaired "
                         f"mesh</a>): {html.escape(notes)}</p>")
        parts.append("<table><tr><th>distance to the result, % of the diagonal</th><th>min</th><th>max</th>"
                     "<th>mean</th><th>RMS</th></tr>")
        for method, data in entry["methods"].items():
            d = data["distance"]
            parts.append(f"<tr><th>{method}</th>" + "".join(f"<td>{percent(d[k])}</td>"
                                                             for k in ("min", "max", "mean", "rms")) + "</tr>")
        if "gain_percent" in entry:
            g = entry["gain_percent"]
            parts.append("<tr><th>gain of tangent planes</th><td></td>" + "".join(
                f"<td>{g[k]:.1f} %</td>" for k in ("max", "mean", "rms")) + "</tr>")
        parts.append("</table>")
        if "gain_percent" in entry:
            parts.append(f"<p class='note'>{html.escape(GAIN_DEFINITION)}.</p>")
        scale = entry["color_scale"]
        parts.append(f"<p class='note'>The original, colored by each vertex's distance to the result: the same "
                     f"scale for every method, 0 to {percent(scale['max_ratio'])} % of the diagonal (the 99th "
                     "percentile of all methods' vertex distances; larger distances take the top color), the "
                     "same two views (front and back), the color bar in every image.</p><div class='row'>")
        for method, data in entry["methods"].items():
            for image, side in zip(data["images"], ("front", "back")):
                parts.append(f"<figure><img src='{html.escape(image)}' alt='{method}, {side}'>"
                             f"<figcaption>{method}, {side}</figcaption></figure>")
        parts.append("</div>")
        if "cycles_plot" in entry:
            parts.append(f"<p class='note'>Over {report['cycles']} cycles (the paper's Figure 6): the mean distance "
                         "of each cycle's triangulation to the first one, vertex to vertex, and likewise for the "
                         "simplex meshes, % of their bounding-box diagonals.</p>")
            parts.append(f"<p><img src='{html.escape(entry['cycles_plot'])}' alt='error over cycles'></p>")
    if report.get("failed"):
        parts.append("<h2>Inputs that failed</h2><ul class='failed'>")
        parts += [f"<li><code>{html.escape(f['input'])}</code>: {html.escape(f['error'])}</li>"
                  for f in report["failed"]]
        parts.append("</ul>")
    parts.append("</body></html>")
    return "\n".join(parts)
