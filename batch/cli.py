"""The batch command, one code path for both launchers:

    blender --background --command simplex_dual <command> …   (extension installed)
    python -m simplex_dual <command> …                         (bpy module)

Exit status: 0 success, 2 usage error, 1 input or processing error, reported as one
line ``simplex_dual: error: …`` on stderr. Nothing is written before the inputs are
validated, outputs are renamed into place, inputs are never overwritten.
"""

import argparse
import json
import os
import sys
import time

import bpy
import numpy as np

from ..blender.conversion import CONVERTERS, TO_SIMPLEX, TO_TRIANGLES
from ..blender.file_io import (FORMATS, FileError, check_writable, extension_of, imported_mesh, read_mesh_arrays,
                               write_mesh, write_text)
from ..blender.nearest import surface_distance
from ..core import (DEFAULT_W, METHODS, METRO, SAMPLINGS, DualTopology, MeshError, cycle_errors, mesh_statistics,
                    simplex_geometry)
from .progress import Progress, cli_method, core_method

PROG = "simplex_dual"
CLI_METHODS = tuple(cli_method(m) for m in METHODS)  # the command line spells core.METHODS with '-'


class UsageError(Exception):
    """Raised by the parser instead of exiting, so that the launchers choose the exit."""


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(f"{message} (see '{self.prog} --help')")


def build_parser():
    parser = Parser(prog=PROG, description="Convert triangle meshes to simplex meshes and back, "
                    "keeping the shape (Galdames & Jaillet 2010), and measure what a conversion costs.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=Parser)

    def method_options(p):
        p.add_argument("--method", choices=CLI_METHODS, default=CLI_METHODS[0],
                       help="where dual vertices go (default: tangent-planes)")
        p.add_argument("--w", type=float, default=DEFAULT_W,
                       help=f"smoothness w of eq. (15) (default {DEFAULT_W:.6f}, exact on spheres)")

    for name, what in (("to-simplex", "triangulations to simplex meshes (quads are triangulated first)"),
                       ("to-triangles", "simplex meshes to triangulations")):
        p = commands.add_parser(name, help=f"convert {what}", description=f"Convert {what}. "
                                f"Files: {', '.join(FORMATS)}. Output vertex i is dual element i.")
        p.add_argument("inputs", nargs="+", metavar="IN")
        p.add_argument("-o", "--output", required=True, metavar="OUT",
                       help="output file, or a folder (ending in /) for several inputs")
        p.add_argument("--object", metavar="NAME", help="object to read from a .blend input")
        method_options(p)

    p = commands.add_parser("cycle", help="run the paper's chain TM1 -> SM1 -> TM2 -> … (Figure 6)",
                            description="Convert back and forth N times and report the mean point-to-point "
                            "error of every TM(k+1) against TM1 and SM(k) against SM1, as fractions of the "
                            "first meshes' bounding-box diagonals.")
    p.add_argument("input", metavar="IN")
    p.add_argument("--cycles", type=int, required=True, metavar="N")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON ('-' for stdout)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--object", metavar="NAME")
    method_options(p)

    p = commands.add_parser("compare", help="surface distance from A to B (the paper's Table 1 measure)",
                            description="Sample surface A and measure the distance to surface B: min, max, "
                            "mean and RMS as ratios of A's bounding-box diagonal.")
    p.add_argument("a", metavar="A")
    p.add_argument("b", metavar="B")
    p.add_argument("--sampling", choices=SAMPLINGS, default=METRO,
                   help="metro: the Metro tool's vertex, edge and face samples, as in the paper's Table 1 "
                   "(default); area: area-uniform face samples, the paper's integral definition")
    p.add_argument("--samples", type=int, default=None,
                   help="sample budget on A (default: metro 10 per face of the larger mesh, "
                   "area max(10 per face of A, 100000))")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON ('-' for stdout)")

    p = commands.add_parser("report", help="one-cycle distances, heat-map renders, error curves: index.html",
                            description="For every input: the Table 1 row (one cycle per method), renders of "
                            "the original colored by its distance to each result on one shared scale (Figure 8), "
                            "the error over N cycles (Figure 6), in DIR/index.html and DIR/report.json.")
    p.add_argument("inputs", nargs="+", metavar="IN")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="report folder (created if missing)")
    p.add_argument("--methods", default="tangent-planes,center-of-mass",
                   help="comma-separated methods (default: tangent-planes,center-of-mass)")
    p.add_argument("--cycles", type=int, default=150, metavar="N", help="cycles for the error curves (0: none)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")

    p = commands.add_parser("inspect", help="what a mesh is: kind, counts, genus, boundary, simplex angles",
                            description="Describe a mesh: kind (triangulation, simplex, other), counts, "
                            "components, boundary loops, genus, Euler characteristic, non-manifold elements.")
    p.add_argument("input", metavar="IN")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON ('-' for stdout)")
    p.add_argument("--object", metavar="NAME")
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


def about(path, error):
    return InputError(f"{path}: {error}")


def check_method(args):
    if not (np.isfinite(args.w) and args.w >= 0):
        raise UsageError(f"--w must be a finite number >= 0, got {args.w}")


def plan_conversions(args, direction):
    """[(input, output)] for a conversion command, validated before anything is written."""
    folder_mode = len(args.inputs) > 1 or args.output.endswith(("/", os.sep)) or os.path.isdir(args.output)
    triangles_out = direction == TO_TRIANGLES
    inputs = [os.path.abspath(p) for p in args.inputs]
    if folder_mode:
        folder = os.path.abspath(args.output)
        if not os.path.isdir(folder):
            raise InputError(f"{args.output}: the output folder does not exist")
        plan = []
        for path in inputs:
            stem, ext = os.path.splitext(os.path.basename(path))
            ext = ext.lower()
            if ext == ".stl" and not triangles_out:
                ext = ".ply"
            plan.append((path, os.path.join(folder, stem + (ext if ext in FORMATS else ".ply"))))
    else:
        try:
            check_writable(args.output, triangles_only=triangles_out)
        except FileError as error:
            raise about(args.output, error) from None
        plan = [(inputs[0], os.path.abspath(args.output))]
    outputs = [out for _, out in plan]
    for out in outputs:
        if out in inputs:
            raise InputError(f"{out}: the output path is an input; refusing to overwrite it")
        if outputs.count(out) > 1:
            raise InputError(f"{out}: several inputs would be written to this one output")
    return plan


def convert_command(args):
    check_method(args)
    direction = TO_SIMPLEX if args.command == "to-simplex" else TO_TRIANGLES
    plan = plan_conversions(args, direction)
    method = core_method(args.method)
    failed = 0
    for source, target in plan:
        try:
            extension_of(source)
            with imported_mesh(source, args.object) as mesh:
                name = os.path.splitext(os.path.basename(target))[0]
                conversion = CONVERTERS[direction](mesh, name, method, args.w)
            try:
                write_mesh(conversion.mesh, target, {"simplex_dual_source": source,
                                                     "simplex_dual_method": method, "simplex_dual_w": args.w})
            finally:
                bpy.data.meshes.remove(conversion.mesh)
            notes = f" ({', '.join(conversion.notes)})" if conversion.notes else ""
            print(f"{source} -> {target}{notes}")
        except (FileError, MeshError) as error:
            if len(plan) == 1:
                raise about(source, error) from None
            print(f"{PROG}: error: {source}: {error}", file=sys.stderr)
            failed += 1
    return 1 if failed else 0


def read_arrays(path, object_name=None, triangulate=False):
    """:func:`file_io.read_mesh_arrays`, its errors naming the file."""
    try:
        return read_mesh_arrays(path, object_name, triangulate)
    except (FileError, MeshError) as error:
        raise about(path, error) from None


def write_json(destination, data):
    text = json.dumps(data, indent=2) + "\n"
    if destination == "-":
        sys.stdout.write(text)
        return
    if not os.path.isdir(os.path.dirname(os.path.abspath(destination))):
        raise InputError(f"{destination}: the output folder does not exist")
    write_text(destination, text)


def check_json_target(args, inputs):
    if args.json and args.json != "-":
        target = os.path.abspath(args.json)
        if target in [os.path.abspath(p) for p in inputs]:
            raise InputError(f"{args.json}: the output path is an input; refusing to overwrite it")
        if not os.path.isdir(os.path.dirname(target)):
            raise InputError(f"{args.json}: the output folder does not exist")


def cycle_command(args):
    check_method(args)
    if args.cycles < 1:
        raise UsageError("--cycles must be at least 1")
    check_json_target(args, [args.input])
    V, _, _, F = read_arrays(args.input, args.object, triangulate=True)
    quiet = args.quiet or args.cycles < 10
    progress = None if quiet else Progress(lambda line: print(line, file=sys.stderr, flush=True),
                                           os.path.basename(args.input))
    try:
        rows = cycle_errors(V, F, args.cycles, core_method(args.method), args.w, progress)
    except MeshError as error:
        raise about(args.input, error) from None
    data = {"method": args.method, "w": args.w, "input": args.input, "cycles": rows}
    if args.json:
        write_json(args.json, data)
    else:
        print("cycle  triangulation_error  simplex_error")
        for row in rows:
            print(f"{row['cycle']:5d}  {row['triangulation_error']:19.6e}  {row['simplex_error']:13.6e}")
    return 0


def compare_command(args):
    check_json_target(args, [args.a, args.b])
    A, B = read_arrays(args.a)[:3], read_arrays(args.b)[:3]
    summary = surface_distance(A, B, n_samples=args.samples, sampling=args.sampling)
    summary.pop("vertex_distances")
    data = {"a": args.a, "b": args.b, **summary}
    if args.json:
        write_json(args.json, data)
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
    check_json_target(args, [args.input])
    stats = {"input": args.input, **inspect_arrays(*read_arrays(args.input, args.object)[:3])}
    if args.json:
        write_json(args.json, stats)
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
    if args.cycles < 0:
        raise UsageError("--cycles must be 0 or more")
    parent = os.path.dirname(os.path.abspath(args.output))
    if not os.path.isdir(parent):
        raise InputError(f"{args.output}: the folder it would go in does not exist")
    for path in args.inputs:  # every input is read and validated before anything is written
        V, _, _, F = read_arrays(path, triangulate=True)
        try:
            DualTopology.from_triangles(F, len(V))
        except MeshError as error:
            raise about(path, error) from None
    os.makedirs(args.output, exist_ok=True)
    start = time.perf_counter()

    def say(message):
        if not args.quiet:
            print(f"[{time.perf_counter() - start:6.1f} s] {message}", file=sys.stderr, flush=True)

    build_report(args.inputs, args.output, methods, args.cycles, say)
    print(os.path.abspath(os.path.join(args.output, "index.html")))
    return 0


COMMANDS = {"report": report_command,
            "to-simplex": convert_command, "to-triangles": convert_command,
            "cycle": cycle_command, "compare": compare_command, "inspect": inspect_command}
