# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The batch command, one code path for both launchers:

    blender --background --command simplex_dual <command> …   (extension installed)
    python -m simplex_dual <command> …                         (bpy module)

Exit status: 0 success, 2 usage error, 1 input or processing error, reported as one
line ``simplex_dual: error: FILE: problem`` on stderr. Nothing is written before the inputs
are validated, outputs are renamed into place with the umask's permissions, inputs are
never overwritten (an output that resolves to an input, through a symlink or a hard link,
is refused).

Reading is exact or refused (see core.mesh_files); ``--repair`` (to-simplex, to-triangles,
cycle, report, inspect) runs core.repair first and says what it changed.

Output folders, one rule for every command: the output named by ``-o`` is created, a file
or a folder (``-o DIR/`` for conversions, the report folder); the folder it goes in must
exist. ``--json FILE`` likewise needs its folder.
"""

import argparse
import json
import os
import sys
import time

import bpy
import numpy as np

from ..blender.conversion import CONVERTERS, TO_SIMPLEX, TO_TRIANGLES
from ..blender.file_io import (
    FORMATS,
    FileError,
    check_readable,
    check_writable,
    imported_mesh,
    read_mesh_arrays,
    read_polygon_mesh,
    same_file,
    write_mesh,
    write_text,
)
from ..blender.nearest import surface_distance
from ..core import (
    DEFAULT_W,
    METHODS,
    METRO,
    SAMPLINGS,
    DualTopology,
    MeshError,
    bounding_box_diagonal,
    cycle_errors,
    mesh_statistics,
    simplex_geometry,
)
from ..core.attributes import attribute_table
from ..core.mesh_files import degenerate_faces, duplicate_faces
from ..core.repair import not_repaired
from .progress import Progress, cli_method, core_method

PROG = "simplex_dual"
CLI_METHODS = tuple(cli_method(m) for m in METHODS)  # the command line spells core.METHODS with '-'
ENTRY = f"{__name__}:main"  # what a cluster's workers run (batch.cluster imports it there, in Blender's thread)


class UsageError(Exception):
    """Raised by the parser instead of exiting, so that the launchers choose the exit."""


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(f"{message} (see '{self.prog} --help')")


class HelpFormatter(argparse.HelpFormatter):
    """Every option's help ends with its default, unless the help already says what it is."""

    def _get_help_string(self, action):
        text = action.help or ""
        if "default" in text or action.default in (None, argparse.SUPPRESS) or not action.option_strings:
            return text
        default = "off" if action.default is False else action.default
        return f"{text} (default: {default})"


def number(kind, low, what, high=None):
    """An argparse type: ``kind`` (int or float), finite, at least ``low`` (and at most ``high``)."""

    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if not np.isfinite(value) or value < low or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f"expected {what}, got {text}")
        return value

    parse.__name__ = what  # argparse names the type in its messages
    return parse


WHOLE = number(int, 0, "a whole number >= 0")
COUNT = number(int, 1, "a whole number >= 1")
WEIGHT = number(float, 0.0, "a finite number >= 0")


def build_parser():
    parser = Parser(prog=PROG, formatter_class=HelpFormatter,
                    description="Convert triangle meshes to simplex meshes and back, keeping the shape "
                    "(Galdames & Jaillet 2010), and measure what a conversion costs. Every command reads "
                    f"{', '.join(FORMATS)} files and says `--help`.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=Parser)

    def command(name, **options):
        return commands.add_parser(name, formatter_class=HelpFormatter, **options)

    def repair_option(p):
        p.add_argument("--repair", action="store_true",
                       help="repair the input first (never done otherwise): remove degenerate and duplicate "
                       "faces, orient each component consistently, split non-manifold vertices (one copy per "
                       "fan), drop loose vertices; every change is reported. Elements keep the input's order, "
                       "less the removed ones; vertex copies come after the other vertices")

    def object_option(p):
        p.add_argument("--object", metavar="NAME",
                       help="the mesh object to read from a .blend input (default: its only mesh object)")

    def json_option(p):
        p.add_argument("--json", metavar="FILE", help="write the results as JSON to FILE, '-' for stdout "
                       "(default: a table on stdout)")

    def w_option(p):
        p.add_argument("--w", type=WEIGHT, default=DEFAULT_W,
                       help="smoothness: how far each dual vertex follows the normals (the paper's w, eq. 15; "
                       f"1/6 = {DEFAULT_W:.6f} is exact on a sphere, 0 ignores the normals)")

    def refine_option(p, what):
        p.add_argument("--refine", type=WHOLE, default=0, metavar="N",
                       help=f"{what}: at most N iterations of the refined inverse (docs/refine.md), 0 for the "
                       "paper's single pass; 3 reaches the documented gains and costs about 110 passes")

    def method_options(p):
        p.add_argument("--method", choices=CLI_METHODS, default=CLI_METHODS[0],
                       help="where dual vertices go: tangent-planes (Galdames & Jaillet) or center-of-mass "
                       "(as Blender's Dual Mesh node)")
        w_option(p)

    def quiet_option(p):
        p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")

    def cluster_options(p):
        engine = p.add_mutually_exclusive_group()
        engine.add_argument("--scheduler", metavar="ADDRESS",
                            help="run each input as one task on the Dask cluster at ADDRESS (tcp://HOST:PORT), "
                            "see docs/cluster.md (default: this process)")
        engine.add_argument("--workers", type=COUNT, metavar="N",
                            help="run each input as one task on a local Dask cluster of N worker processes "
                            "(default: this process)")
        p.add_argument("--json", metavar="FILE", help="with --scheduler or --workers: a summary, each input with "
                       "its status, time and worker, '-' for stdout (default: none)")

    for name, what, kind in (("to-simplex", "triangulations to simplex meshes (quads are triangulated first)",
                              "triangle mesh"),
                             ("to-triangles", "simplex meshes to triangulations", "simplex mesh")):
        p = command(name, help=f"convert {what}", description=f"Convert {what}. Files: {', '.join(FORMATS)}. "
                    "Output vertex i is dual element i.")
        p.add_argument("inputs", nargs="+", metavar="IN", help=f"{kind} file(s) to convert")
        p.add_argument("-o", "--output", required=True, metavar="OUT",
                       help="output file, or a folder (ending in /, created if missing) for several inputs")
        object_option(p)
        repair_option(p)
        method_options(p)
        refine_option(p, "the simplex mesh whose plain way back is the input" if name == "to-simplex" else
                      "the triangulation whose simplex mesh is closest to the input, in least squares")
        cluster_options(p)

    p = command("cycle", help="run the paper's chain TM1 -> SM1 -> TM2 -> … (Figure 6)",
                description="Convert back and forth N times and report the mean point-to-point error of every "
                "TM(k+1) against TM1 and SM(k) against SM1, as fractions of the first meshes' bounding-box "
                "diagonals.")
    p.add_argument("input", metavar="IN", help="triangle mesh file to cycle")
    p.add_argument("--cycles", type=COUNT, required=True, metavar="N",
                   help="number of round trips triangulation -> simplex mesh -> triangulation (required)")
    json_option(p)
    quiet_option(p)
    object_option(p)
    repair_option(p)
    method_options(p)
    refine_option(p, "each cycle's way back to triangles")

    p = command("compare", help="surface distance from A to B (the paper's Table 1 measure)",
                description="Sample surface A and measure the distance to surface B: min, max, mean and RMS as "
                "ratios of A's bounding-box diagonal. When B has A's faces (a round trip) samples are searched "
                "around where they were taken, with no spatial tree.")
    p.add_argument("a", metavar="A", help="mesh file sampled (the original)")
    p.add_argument("b", metavar="B", help="mesh file measured to (the result)")
    p.add_argument("--sampling", choices=SAMPLINGS, default=METRO,
                   help="metro: the Metro tool's vertex, edge and face samples, as in the paper's Table 1; "
                   "area: area-uniform face samples, the paper's integral definition")
    p.add_argument("--samples", type=COUNT, default=None,
                   help="sample budget on A (default: metro 10 per face of the larger mesh, "
                   "area max(10 per face of A, 100000))")
    json_option(p)
    quiet_option(p)

    p = command("report", help="one-cycle distances, heat-map renders, error curves: index.html",
                description="For every input: the Table 1 row (one cycle per method), renders of the original "
                "colored by its distance to each result on one shared scale (Figure 8), the error over N cycles "
                "(Figure 6), in DIR/index.html and DIR/report.json.")
    p.add_argument("inputs", nargs="+", metavar="IN", help="triangle mesh file(s) to report on")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="report folder (created if missing)")
    p.add_argument("--methods", default=",".join(CLI_METHODS),
                   help=f"comma-separated methods, from {', '.join(CLI_METHODS)}")
    p.add_argument("--cycles", type=WHOLE, default=150, metavar="N", help="cycles for the error curves, 0 for none")
    w_option(p)
    refine_option(p, "the way back to triangles, in the round trip and the cycles")
    quiet_option(p)
    repair_option(p)
    cluster_options(p)

    p = command("inspect", help="what a mesh is: kind, counts, genus, boundary, simplex angles",
                description="Describe a mesh: kind (triangulation, simplex, other), counts, components, "
                "boundary loops, genus, Euler characteristic, non-manifold elements.")
    p.add_argument("input", metavar="IN", help="mesh file to describe")
    json_option(p)
    object_option(p)
    repair_option(p)
    return parser


def main(argv):
    """Run the command line ``argv`` (without the program name); returns the exit status."""
    try:
        args = build_parser().parse_args(argv)
    except UsageError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    except SystemExit as done:  # --help
        return int(done.code or 0)
    try:
        return COMMANDS[args.command](args)
    except UsageError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    except (FileError, MeshError, InputError) as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
    except Exception as error:  # never a traceback for a user's run
        print(f"{PROG}: error: internal error ({type(error).__name__}: {error})", file=sys.stderr)
    return 1


class InputError(Exception):
    """An input or output problem found while planning, before any work."""


REPAIRS = {"non_manifold_vertices": "splits them", "duplicate_faces": "removes them",
           "degenerate_faces": "removes them",
           "inconsistent_orientation": "reorients the faces of every orientable component",
           "non_manifold_edges": "opens them where their faces meet nowhere else"}


def about(path, error, repairable=False, notes=()):
    """InputError 'PATH: problem', with the --repair hint where a repair would change the problem.

    ``notes`` are the repair's own (after ``--repair``): an orientation it could not fix is a
    non-orientable component (a Möbius band), which no repair can make convertible; say so.
    """
    hint = ""
    if repairable and isinstance(error, MeshError) and error.kind in REPAIRS:
        hint = f"; --repair {REPAIRS[error.kind]}"
    elif isinstance(error, MeshError) and error.kind == "inconsistent_orientation":
        left = not_repaired(notes)
        if left:
            hint = f"; the surface is not orientable, so no orientation of its faces agrees (--repair {left[0]})"
    return InputError(f"{path}: {error}{hint}")


def check_inputs(paths):
    """Refuse a missing, unreadable, folder or unknown-type input before anything else."""
    for path in paths:
        try:
            check_readable(path)
        except FileError as error:
            raise about(path, error) from None


def refuse_input_targets(targets, inputs):
    """Refuse an output that is one of the inputs (symlinks and hard links resolved)."""
    for target, shown in targets:
        for path in inputs:
            if same_file(target, path):
                raise InputError(f"{shown}: the output path is an input ({path}); refusing to overwrite it")


def check_folder_target(folder, shown):
    """An output folder: it exists as a folder, or can be created in a folder that exists."""
    if os.path.isdir(folder):
        if not os.access(folder, os.W_OK):
            raise InputError(f"{shown}: the output folder is not writable")
        return
    if os.path.exists(folder):
        raise InputError(f"{shown}: it exists and is not a folder")
    parent = os.path.dirname(os.path.abspath(folder))
    if not os.path.isdir(parent):
        raise InputError(f"{shown}: the folder it would go in ({parent}) does not exist")


def plan_conversions(args, direction):
    """[(input, output)] for a conversion command, validated before anything is written."""
    output = args.output
    folder_mode = output.endswith(("/", os.sep)) or os.path.isdir(output)
    if len(args.inputs) > 1 and not folder_mode:
        raise UsageError(f"-o {output}: several inputs need an output folder (an existing folder, or a name "
                         f"ending in /)")
    triangles_out = direction == TO_TRIANGLES
    inputs = [os.path.abspath(p) for p in args.inputs]
    if len(inputs) == 1:  # several inputs: each one's problem is reported as it comes, the rest go on
        check_inputs(args.inputs)
    if folder_mode:
        folder = os.path.abspath(output)
        check_folder_target(folder, output)
        plan = []
        for path in inputs:
            stem, ext = os.path.splitext(os.path.basename(path))
            ext = ext.lower()
            if ext == ".stl" and not triangles_out:
                ext = ".ply"
            plan.append((path, os.path.join(folder, stem + (ext if ext in FORMATS else ".ply"))))
    else:
        try:
            check_writable(output, triangles_only=triangles_out)
        except FileError as error:
            raise about(output, error) from None
        plan = [(inputs[0], os.path.abspath(output))]
    refuse_input_targets([(out, out) for _, out in plan], inputs)
    outputs = [os.path.realpath(out) for _, out in plan]
    for (_, out), real in zip(plan, outputs):
        if outputs.count(real) > 1:
            raise InputError(f"{out}: several inputs would be written to this one output")
    return plan


def listed(names, limit=5):
    return ", ".join(names[:limit]) + (f" and {len(names) - limit} more" if len(names) > limit else "")


def on_cluster(args):
    """Whether --scheduler or --workers was given (after checking what the parser cannot)."""
    if args.json and args.scheduler is None and args.workers is None:
        raise UsageError("--json goes with --scheduler or --workers")
    return args.scheduler is not None or args.workers is not None


def convert_command(args):
    direction = TO_SIMPLEX if args.command == "to-simplex" else TO_TRIANGLES
    plan = plan_conversions(args, direction)
    if on_cluster(args):
        from .cluster import run_on_cluster

        rest = ["--method", args.method, "--w", repr(args.w), "--refine", str(args.refine),
                *(["--object", args.object] if args.object else []),
                *(["--repair"] if args.repair else [])]
        return run_on_cluster(args.command, [source for source, _ in plan], [target for _, target in plan], rest,
                              scheduler=args.scheduler, workers=args.workers, json_path=args.json, entry=ENTRY)
    method = core_method(args.method)
    inputs = [source for source, _ in plan]
    failed = 0
    for source, target in plan:
        try:
            notes = []
            with imported_mesh(source, args.object, repair=args.repair, notes=notes) as mesh:
                name = os.path.splitext(os.path.basename(target))[0]
                conversion = CONVERTERS[direction](mesh, name, method, args.w, args.refine)
            try:
                os.makedirs(os.path.dirname(target), exist_ok=True)  # -o DIR/: the output folder itself
                left_out = write_mesh(conversion.mesh, target, {"simplex_dual_source": source,
                                                                "simplex_dual_method": method,
                                                                "simplex_dual_w": args.w}, protect=inputs)
            finally:
                bpy.data.meshes.remove(conversion.mesh)
            notes += conversion.notes + list(getattr(conversion, "warnings", []))
            if left_out:
                notes.append(f"{os.path.splitext(target)[1]} cannot hold the attributes {listed(left_out)}")
            print(f"{source} -> {target}" + (f" ({'; '.join(notes)})" if notes else ""))
        except (FileError, MeshError) as error:
            if len(plan) == 1:
                raise about(source, error, not args.repair, notes) from None
            print(f"{PROG}: error: {about(source, error, not args.repair, notes)}", file=sys.stderr)
            failed += 1
    return 1 if failed else 0


def read_arrays(path, object_name=None, triangulate=False, repair=False, notes=None, strict=True):
    """:func:`file_io.read_mesh_arrays`, its errors naming the file."""
    try:
        return read_mesh_arrays(path, object_name, triangulate, repair=repair, notes=notes, strict=strict)
    except (FileError, MeshError) as error:
        raise about(path, error, not repair, notes or ()) from None


def write_json(destination, data, inputs=()):
    text = json.dumps(data, indent=2) + "\n"
    if destination == "-":
        sys.stdout.write(text)
        return
    try:
        write_text(destination, text, protect=inputs)
    except FileError as error:
        raise about(destination, error) from None


def check_json_target(args, inputs):
    if args.json and args.json != "-":
        target = os.path.abspath(args.json)
        refuse_input_targets([(target, args.json)], inputs)
        if os.path.isdir(target):
            raise InputError(f"{args.json}: it is a folder; give a file name")
        folder = os.path.dirname(os.path.realpath(target))
        if not os.path.isdir(folder):
            raise InputError(f"{args.json}: the folder it would go in ({folder}) does not exist")


def say_repairs(path, notes, quiet=False):
    if notes and not quiet:
        done = "repaired" if len(not_repaired(notes)) < len(notes) else "not repaired"
        print(f"{path}: {done} ({'; '.join(notes)})", file=sys.stderr)


def cycle_command(args):
    check_inputs([args.input])
    check_json_target(args, [args.input])
    notes = []
    V, _, _, F = read_arrays(args.input, args.object, triangulate=True, repair=args.repair, notes=notes)
    say_repairs(args.input, notes, args.quiet)
    quiet = args.quiet or args.cycles < 10
    progress = None if quiet else Progress(lambda line: print(line, file=sys.stderr, flush=True),
                                           os.path.basename(args.input))
    try:
        rows = cycle_errors(V, F, args.cycles, core_method(args.method), args.w, progress, refine=args.refine)
    except MeshError as error:
        raise about(args.input, error, not args.repair, notes) from None
    data = {"method": args.method, "w": args.w, "input": args.input, "cycles": rows}
    if args.repair:
        data["repaired"] = notes
    if args.json:
        write_json(args.json, data, [args.input])
    else:
        print("cycle  triangulation_error  simplex_error")
        for row in rows:
            print(f"{row['cycle']:5d}  {row['triangulation_error']:19.6e}  {row['simplex_error']:13.6e}")
    return 0


def scale_exponent(*point_sets):
    """k such that every coordinate / 2**k lies in [-1, 1]: scaling by a power of two is exact."""
    largest = max((float(np.abs(p).max()) for p in point_sets if p.size), default=0.0)
    return int(np.frexp(largest)[1]) if largest > 0 else 0


class CompareProgress:
    """``compare``'s progress on stderr, 'label: measured k of N samples, elapsed', every ``interval`` s.

    Nothing for a run done within the first interval (a small mesh's compare stays silent); the
    last line once anything was said."""

    def __init__(self, label, interval=1.0, say=None):
        self.label, self.interval = label, interval
        self.say = say or (lambda line: print(line, file=sys.stderr, flush=True))
        self.start = self.last = time.perf_counter()
        self.said = False

    def __call__(self, done, total):
        now = time.perf_counter()
        if now - self.last < self.interval and not (done == total and self.said):
            return
        self.last, self.said = now, True
        self.say(f"{self.label}: measured {done:,} of {total:,} samples, {now - self.start:.1f} s elapsed")


def compare_command(args):
    check_inputs([args.a, args.b])
    check_json_target(args, [args.a, args.b])
    A, B = read_arrays(args.a)[:3], read_arrays(args.b)[:3]
    used = np.zeros(len(A[0]), dtype=bool)
    used[A[1]] = True
    try:
        diagonal = bounding_box_diagonal(A[0][used])
    except MeshError as error:
        raise about(args.a, error) from None
    if not diagonal > 0:
        raise InputError(f"{args.a}: the mesh has zero size (its bounding-box diagonal is 0), so distances "
                         f"relative to it are undefined")
    # The nearest-point query works in float32: measure at a scale near 1 (2**-k is exact, so the
    # ratios are those of the meshes as given) and report the true diagonal.
    k = scale_exponent(A[0], B[0])
    scaled = [(np.ldexp(points, -k), cv, offsets) for points, cv, offsets in (A, B)]
    progress = None if args.quiet else CompareProgress(os.path.basename(args.a))
    summary = surface_distance(*scaled, n_samples=args.samples, sampling=args.sampling, progress=progress)
    summary.pop("vertex_distances")
    summary["diagonal"] = diagonal
    data = {"a": args.a, "b": args.b, **summary}
    if args.json:
        write_json(args.json, data, [args.a, args.b])
    else:
        print("  ".join(f"{key} {data[key]:.6g}" for key in ("min", "max", "mean", "rms")) +
              f"  (ratios of A's bounding-box diagonal {data['diagonal']:.6g}; {data['samples']} "
              f"{data['sampling']} samples)")
    return 0


def inspect_arrays(points, corner_verts, face_offsets):
    """The ``inspect`` dict of a mesh given as arrays."""
    stats = mesh_statistics(points.shape[0], corner_verts, face_offsets)
    stats.pop("problem_edges")
    stats.pop("problem_vertices")
    topology = stats.pop("dual")
    if topology is not None:
        angle = simplex_geometry(points, topology.neighbours).angle
        angle = angle[np.isfinite(angle)]
        stats["simplex_angle"] = {"min": float(angle.min()), "max": float(angle.max()),
                                  "mean": float(angle.mean()), "std": float(angle.std()), "unit": "radian"}
    return stats


def inspect_command(args):
    check_inputs([args.input])
    check_json_target(args, [args.input])
    try:
        mesh, notes = read_polygon_mesh(args.input, args.object, repair=args.repair, strict=False)
    except (FileError, MeshError) as error:
        raise about(args.input, error, not args.repair) from None
    points, cv, offsets = mesh.points, mesh.corner_verts, mesh.face_offsets
    stats = {"input": args.input, **inspect_arrays(points, cv, offsets)}
    stats["attributes"] = [{"name": name, "domain": domain, "data_type": data_type}
                           for name, domain, data_type in attribute_table(mesh.attributes)]
    stats["degenerate_faces"] = int(degenerate_faces(cv, offsets).size)
    stats["duplicate_faces"] = int(len(duplicate_faces(cv, offsets))) if not stats["degenerate_faces"] else None
    if args.repair:
        stats["repaired"] = notes
    if args.json:
        write_json(args.json, stats, [args.input])
    else:
        for key, value in stats.items():
            print(f"{key}: {value}")
    return 0


def report_command(args):
    from .report import build_report

    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    unknown = [m for m in methods if m not in CLI_METHODS]
    if unknown or not methods:
        raise UsageError(f"--methods: unknown {', '.join(unknown) or '(none)'}; choose from {', '.join(CLI_METHODS)}")
    check_folder_target(os.path.abspath(args.output), args.output)
    if on_cluster(args):
        from .cluster import run_on_cluster

        rest = ["--methods", args.methods, "--cycles", str(args.cycles), "--w", repr(args.w),
                "--refine", str(args.refine),
                *(["--quiet"] if args.quiet else []), *(["--repair"] if args.repair else [])]
        return run_on_cluster("report", args.inputs, args.output, rest, scheduler=args.scheduler,
                              workers=args.workers, json_path=args.json, entry=ENTRY)
    good, failures = [], []
    for path in args.inputs:  # every input is read and validated before anything is written
        try:
            check_inputs([path])
            notes = []
            V, _, _, F = read_arrays(path, triangulate=True, repair=args.repair, notes=notes)
            try:
                DualTopology.from_triangles(F, len(V))
            except MeshError as error:
                raise about(path, error, not args.repair, notes) from None
        except InputError as error:
            print(f"{PROG}: error: {error}", file=sys.stderr)
            failures.append({"input": path, "error": str(error).removeprefix(f"{path}: ")})
            continue
        good.append(path)
    if not good:
        return 1
    os.makedirs(args.output, exist_ok=True)
    start = time.perf_counter()

    def say(message):
        if not args.quiet:
            print(f"[{time.perf_counter() - start:6.1f} s] {message}", file=sys.stderr, flush=True)

    report = build_report(good, args.output, methods, args.cycles, say, failures=failures, repair=args.repair,
                          w=args.w, refine=args.refine)
    for failure in report.get("failed", [])[len(failures):]:  # inputs that failed while the report was made
        print(f"{PROG}: error: {failure['input']}: {failure['error']}", file=sys.stderr)
    print(os.path.abspath(os.path.join(args.output, "index.html")))
    return 1 if report.get("failed") else 0


COMMANDS = {"report": report_command,
            "to-simplex": convert_command, "to-triangles": convert_command,
            "cycle": cycle_command, "compare": compare_command, "inspect": inspect_command}
