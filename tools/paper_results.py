# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Regenerate docs/results.md: the paper's Table 1 and Figure 6, our numbers beside theirs, timings.

Everything goes through the batch command (the same calls a user types), on the meshes
in ../shared/data/meshes. Rerun with ``make results``.
"""

import contextlib
import glob
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

from simplex_dual.batch.cli import main as cli
from simplex_dual.batch.plots import line_plot_svg
from simplex_dual.core.paper import TABLE_1

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESHES = os.path.join(os.path.dirname(ROOT), "shared", "data", "meshes")
DOCS = os.path.join(ROOT, "docs")
METHODS = ("center-of-mass", "tangent-planes")
PAPER = TABLE_1


def run(*args):
    """The batch command in this process, its stdout swallowed; stops on failure."""
    with contextlib.redirect_stdout(io.StringIO()):
        status = cli([str(a) for a in args])
    if status:
        raise SystemExit(f"simplex_dual {' '.join(map(str, args))} failed with status {status}")


def one_cycle(path, method, work, sampling="metro", refine=0):
    """TM -> SM -> TM with ``method`` (converted once per method; the way back refined ``refine`` times);
    distance from the original to the result."""
    stem = os.path.splitext(os.path.basename(path))[0]
    simplex = os.path.join(work, f"{stem}-{method}-sm.ply")
    back, result = (os.path.join(work, f"{stem}-{method}-r{refine}{suffix}") for suffix in ("-tm.ply", f"-{sampling}.json"))
    if not os.path.exists(simplex):
        run("to-simplex", path, "-o", simplex, "--method", method)
    if not os.path.exists(back):
        run("to-triangles", simplex, "-o", back, "--method", method, "--refine", refine)
    run("compare", path, back, "--sampling", sampling, "--json", result)
    return json.load(open(result))


def gain(com, ours):
    return 100.0 * (1.0 - ours / com) if com > 0 else 0.0


SAMPLING_TITLES = {
    "metro": "samples as the Metro tool takes them (every vertex, points along every edge, points on the faces, "
             "10 per face in all; the paper's instrument)",
    "area": "area-uniform samples only (an unbiased estimate of the area integrals that define mean and RMS in "
            "the paper; max(10 per face, 100,000))",
}


def table_1(work):
    lines = ["## Table 1: one cycle TM → SM → TM, distance from the original surface to the result",
             "",
             "Ratios of the original's bounding-box diagonal; gain = 1 − tangent planes / center of mass. "
             "The same results measured two ways: the paper measured with Metro, whose mean and RMS weigh "
             "vertex and edge samples like face samples; the second way integrates over the area.",
             ""]
    for sampling, title in SAMPLING_TITLES.items():
        lines += [f"### {sampling}: {title}", "",
                  "| mesh | | center of mass | tangent planes (ours) | gain (ours) | gain (paper) |"
                  " paper: CoM / planes |",
                  "|---|---|---|---|---|---|---|"]
        verdicts = []
        for name, (label, paper) in PAPER.items():
            com, ours = (one_cycle(os.path.join(MESHES, name), m, work, sampling) for m in METHODS)
            lines.append(f"| {label} | min | {com['min']:.6f} | {ours['min']:.6f} | | | |")
            for key in ("max", "mean", "rms"):
                g, p = gain(com[key], ours[key]), paper[key]
                lines.append(f"| | {key} | {com[key]:.6f} | {ours[key]:.6f} | {g:.1f} % | {p[2]:.1f} % | "
                             f"{p[0]:.6f} / {p[1]:.6f} |")
                verdicts.append((label, key, g, p[2]))
        beaten = [v for v in verdicts if v[2] >= v[3]]
        lines += ["", f"Our gain is at least the paper's in {len(beaten)} of {len(verdicts)} rows."]
        missed = [f"{label} {key} ({g:.1f} % against {p:.1f} %)" for label, key, g, p in verdicts if g < p]
        if missed:
            lines.append("Short of the paper: " + ", ".join(missed) + ".")
        lines.append("")
    deviations = []
    for name, (label, paper) in PAPER.items():
        com = one_cycle(os.path.join(MESHES, name), "center-of-mass", work, "metro")
        deviations.append(label + " " + ", ".join(f"{key} {100 * (com[key] / paper[key][0] - 1):+.1f} %"
                                                  for key in ("max", "mean", "rms")))
    lines.append("Our center of mass (metro) against the paper's: " + "; ".join(deviations) + ". The means and "
                 "RMS differ more than the max; the mesh files or the paper's center-of-mass code may differ, "
                 "we cannot tell which.")
    return lines


REFINE = 3  # the documented count (docs/refine.md): the smallest that meets every judged number


def refined(work):
    """The refined inverse (--refine 3 on the way back): Table 1's meshes, Metro's samples."""
    lines = [f"## Refined inverse: Table 1 with `--refine {REFINE}`", "",
             f"The way back refined by {REFINE} Gauss-Newton iterations (docs/refine.md); the simplex mesh is the "
             "paper's. Metro's samples on the original, ratios of its diagonal; gains over center of mass.", "",
             "| mesh | | center of mass | tangent planes | refined | gain, tangent planes | gain, refined |",
             "|---|---|---|---|---|---|---|"]
    for name, (label, _) in PAPER.items():
        path = os.path.join(MESHES, name)
        com, ours, best = (one_cycle(path, m, work, refine=r) for m, r in
                           (("center-of-mass", 0), ("tangent-planes", 0), ("tangent-planes", REFINE)))
        for key in ("max", "mean", "rms"):
            lines.append(f"| {label if key == 'max' else ''} | {key} | {com[key]:.3e} | {ours[key]:.3e} | "
                         f"{best[key]:.3e} | {gain(com[key], ours[key]):.1f} % | {gain(com[key], best[key]):.1f} % |")
    return lines


def every_mesh(work):
    lines = ["## Maximum error on every mesh in shared/data/meshes",
             "",
             "Metro's samples, as in Table 1.",
             "",
             "| mesh | samples | max, center of mass | max, tangent planes | gain | mean gain | RMS gain |",
             "|---|---|---|---|---|---|---|"]
    worse = []
    for name in sorted(f for f in os.listdir(MESHES) if f.endswith((".ply", ".obj"))):
        com, ours = (one_cycle(os.path.join(MESHES, name), m, work) for m in METHODS)
        g = gain(com["max"], ours["max"])
        lines.append(f"| {name} | {com['samples']:,} samples | {com['max']:.6f} | {ours['max']:.6f} | {g:.1f} % | "
                     f"{gain(com['mean'], ours['mean']):.1f} % | {gain(com['rms'], ours['rms']):.1f} % |")
        if ours["max"] > com["max"]:
            worse.append(name)
        print(f"  {name}: max gain {g:.1f} %", file=sys.stderr, flush=True)
    lines += ["", "Tangent planes are worse than center of mass on max for: " + (", ".join(worse) or "no mesh") + "."]
    return lines


def figure_6(work):
    brain = os.path.join(MESHES, "brain.ply")
    curves = {}
    for method in METHODS:
        out = os.path.join(work, f"brain-cycles-{method}.json")
        run("cycle", brain, "--cycles", 150, "--method", method, "--quiet", "--json", out)
        curves[method] = json.load(open(out))["cycles"]
    out = os.path.join(work, "brain-cycles-refined.json")
    run("cycle", brain, "--cycles", 150, "--refine", REFINE, "--quiet", "--json", out)
    refined_curve = json.load(open(out))["cycles"]
    with open(os.path.join(DOCS, "figure6.svg"), "w") as svg:
        svg.write(line_plot_svg(
            {f"{m} (triangulations)": ([c["cycle"] for c in rows], [100 * c["triangulation_error"] for c in rows])
             for m, rows in curves.items()} |
            {f"{m} (simplex meshes)": ([c["cycle"] for c in rows], [100 * c["simplex_error"] for c in rows])
             for m, rows in curves.items()} |
            {f"tangent-planes, refine {REFINE} (triangulations)": ([c["cycle"] for c in refined_curve],
                                                                   [100 * c["triangulation_error"] for c in refined_curve])},
            "brain.ply: mean point-to-point error over cycles", "cycle", "% of bounding-box diagonal"))
    com, ours = curves["center-of-mass"][-1], curves["tangent-planes"][-1]
    ratio_t = com["triangulation_error"] / ours["triangulation_error"]
    ratio_s = com["simplex_error"] / ours["simplex_error"]
    lines = ["## Figure 6: 150 cycles on brain.ply (the paper's ventricles are not public)",
             "",
             "Mean point-to-point distance of TM(k+1) to TM1 and of SM(k) to SM1, % of their bounding-box diagonals.",
             "",
             "| after cycle | center of mass, TM | tangent planes, TM | center of mass, SM | tangent planes, SM |",
             "|---|---|---|---|---|"]
    for k in (1, 5, 15, 50, 100, 150):
        c, o = curves["center-of-mass"][k - 1], curves["tangent-planes"][k - 1]
        lines.append(f"| {k} | {100 * c['triangulation_error']:.4f} | {100 * o['triangulation_error']:.4f} | "
                     f"{100 * c['simplex_error']:.4f} | {100 * o['simplex_error']:.4f} |")
    lines += ["", f"After 150 cycles center of mass is {ratio_t:.1f}x worse on the triangulations and "
                  f"{ratio_s:.1f}x worse on the simplex meshes (target: at least 3x).", "",
              f"With `--refine {REFINE}` on the way back the triangulations drift "
              f"{100 * refined_curve[-1]['triangulation_error']:.4f} % after 150 cycles "
              f"({ours['triangulation_error'] / refined_curve[-1]['triangulation_error']:.0f}x less than the paper's "
              "pass); the simplex meshes "
              f"{100 * refined_curve[-1]['simplex_error']:.4f} %.", "",
              "![error over cycles](figure6.svg)"]
    return lines


def figure_8():
    """The report for bunny, horse and block into docs/report (round-trip meshes left out)."""
    target = os.path.join(DOCS, "report")
    shutil.rmtree(target, ignore_errors=True)
    os.makedirs(target)
    lines = ["## Figure 8: the originals colored by their distance to the result (one scale per mesh)", "",
             "Left center of mass, right tangent planes; the full report with the error curves is "
             "[report/index.html](report/index.html).", ""]
    for name in PAPER:
        started = time.perf_counter()
        run("report", os.path.join(MESHES, name), "-o", os.path.join(target, "_" + name), "--cycles", 150, "--quiet")
        seconds = time.perf_counter() - started
        stem = os.path.splitext(name)[0]
        shutil.move(os.path.join(target, "_" + name, stem), os.path.join(target, stem))
        entry = json.load(open(os.path.join(target, "_" + name, "report.json")))["meshes"][0]
        shutil.rmtree(os.path.join(target, "_" + name))
        for ply in glob.glob(os.path.join(target, stem, "*.ply")):
            os.remove(ply)  # the meshes are large and regenerated by the command
        scale = entry["color_scale"]["max_ratio"]
        lines += [f"**{PAPER[name][0]}** ({entry['faces']:,} triangles; report with 150 cycles and two renders "
                  f"in {seconds:.0f} s; color scale 0 to {scale:.6f} of the diagonal and above)", "",
                  f"![center of mass](report/{stem}/center-of-mass.png) ![tangent planes](report/{stem}/tangent-planes.png)",
                  "", f"![error over cycles](report/{stem}/cycles.svg)", ""]
    annotated_picture(os.path.join(target, "bun_zipper", "tangent-planes.png"),
                      os.path.join(DOCS, "reading-the-report.svg"), "Reading a heat map of the report")
    with open(os.path.join(target, "index.html"), "w") as page:
        page.write("<!doctype html><meta charset='utf-8'><title>Simplex Dual: Figure 8</title>"
                   "<h1>Bunny, horse, block</h1>" + "".join(
                       f"<h2>{label}</h2><img src='{os.path.splitext(n)[0]}/center-of-mass.png' width='49%'>"
                       f"<img src='{os.path.splitext(n)[0]}/tangent-planes.png' width='49%'>"
                       f"<img src='{os.path.splitext(n)[0]}/cycles.svg'>" for n, (label, _) in PAPER.items()))
    return lines


def annotated_picture(image, target, title):
    """docs/reading-the-report.svg: one report render with callouts saying what each part means.

    The PNG is embedded (an SVG shown as an image may not load other files); positions follow
    the legend layout of blender/render.py (the bar in the bottom LEGEND_BAND of the image).
    """
    import base64

    from simplex_dual.blender.render import IMAGE_SIZE, LEGEND_BAND

    width, height = IMAGE_SIZE
    band = LEGEND_BAND * height
    bar_y, title_y = height - 0.56 * band, height - 0.12 * band
    data = base64.b64encode(open(image, "rb").read()).decode("ascii")
    margin = 330
    callouts = [  # (text lines, where it points (x, y) on the image, where the text sits (y))
        (["Each vertex of the original, colored by its", "distance to the result of one round trip"],
         (0.5 * width, 0.35 * height), 0.2 * height),
        (["The color bar: one scale for every method", "of the report, dark = no distance"],
         (0.35 * width, bar_y), 0.6 * height),
        (["The top of the scale: the 99th percentile", "of all vertex distances; farther vertices", "take the top color"],
         (0.81 * width, bar_y - 26), 0.74 * height),
        (["Unit: % of the original's bounding-box", "diagonal, as everywhere in the report"],
         (0.9 * width, title_y - 6), 0.9 * height)]
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
             f'width="{width + margin}" height="{height}" font-family="sans-serif" font-size="14">',
             f'<rect width="{width + margin}" height="{height}" fill="white"/>',
             f'<image width="{width}" height="{height}" xlink:href="data:image/png;base64,{data}"/>',
             f'<text x="{width + 16}" y="28" font-size="16" font-weight="bold">{title}</text>']
    for k, (lines, (x, y), text_y) in enumerate(callouts, start=1):
        parts.append(f'<line x1="{x:.0f}" y1="{y:.0f}" x2="{width + 8}" y2="{text_y:.0f}" stroke="#d62728" '
                     'stroke-width="1.5"/>')
        parts.append(f'<circle cx="{x:.0f}" cy="{y:.0f}" r="11" fill="#d62728"/>'
                     f'<text x="{x:.0f}" y="{y + 5:.0f}" fill="white" text-anchor="middle" font-weight="bold">{k}</text>')
        parts += [f'<text x="{width + 16}" y="{text_y + 5 + 18 * i:.0f}">{"" if i else f"{k}. "}{line}</text>'
                  for i, line in enumerate(lines)]
    parts.append("</svg>")
    with open(target, "w") as out:
        out.write("\n".join(parts) + "\n")


def benchmark(script, *args):
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", script), *args],
                         capture_output=True, text=True, check=True).stdout
    return [line for line in out.splitlines() if not line.startswith(("Info", "STATUS", "/"))]


def main():
    if not os.path.isdir(MESHES):
        raise SystemExit(f"{MESHES} is not here: the paper's meshes are needed")
    os.makedirs(DOCS, exist_ok=True)
    with tempfile.TemporaryDirectory() as work:
        sections = [table_1(work), refined(work), figure_8(), every_mesh(work), figure_6(work)]
    sections.append(["## Timings (this machine: 2 cores)", "", "```"] + benchmark("core_speed.py") +
                    benchmark("blender_vs_dual_mesh.py") + benchmark("batch_throughput.py") + ["```"])
    header = ["# Results", "", "Generated by `make results` (tools/paper_results.py); do not edit by hand.",
              "Defaults throughout: w = 1/6, tangential sharpening 2/3, kappa in [1/2, 2].", ""]
    with open(os.path.join(DOCS, "results.md"), "w") as out:
        out.write("\n".join(header + [line for section in sections for line in section + [""]]))
    print(os.path.join(DOCS, "results.md"))


if __name__ == "__main__":
    main()
