# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""Fault injection into the batch command's writes and error paths, in-process through ``main(argv)``.

A write that fails part-way (the exporter raises after writing half a file, the disk fills,
the rename fails, the folder refuses new files) must leave an existing target byte for byte
as it was and no temporary ``.simplex_dual-*`` file behind, and must say so in one line.
Every error type that reaches ``main`` gives the status docs/architecture.md documents
("Errors and exit codes"): MeshError, FileError, InputError 1; UsageError 2; anything else 1
as ``internal error (…)``; never 0, never a traceback.

The faults are injected where any writer must pass, not into file_io's helpers by name:
``open`` / ``os.fdopen`` / ``os.open`` for paths inside the output folder (numpy writers,
``tempfile``), Blender's exporters ``bpy.ops.wm.*_export`` (C writers), and ``os.replace``.
Each test asserts that its fault was actually hit, so a writer that bypasses all of them
makes the test fail with a message saying so instead of passing vacuously. (Tests run as
root here, so a read-only folder is simulated: chmod does not stop root.)
"""

import builtins
import errno
import hashlib
import io
import json
import os

import numpy as np
import pytest
from helpers import run_cli

from simplex_dual.core import MeshError
from simplex_dual.core.generators import icosphere, write_ply

bpy = pytest.importorskip("bpy")

TEMPORARY_PREFIX = ".simplex_dual-"
PASSED = 16  # bytes (or characters) a failing stream writes before it raises: less than any header
ORIGINAL_TARGET = b"ply\nformat ascii 1.0\ncomment the target as it was before the failed run\n"


def digest(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def one_error_line(result):
    """The single ``simplex_dual: error: …`` line of a failed run (no traceback, no second line)."""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("simplex_dual: error: ") and "Traceback" not in result.stderr, result.stderr
    return lines[0]


@pytest.fixture
def work(tmp_path):
    """An input mesh, an output folder holding an existing target, and a snapshot of that folder."""
    write_ply(tmp_path / "ball.ply", *icosphere(2))
    out = tmp_path / "out"
    out.mkdir()
    (out / "target.ply").write_bytes(ORIGINAL_TARGET)
    (out / "report.json").write_text('{"before": true}\n')
    return tmp_path


def folder_state(folder):
    return {name: digest(folder / name) for name in sorted(os.listdir(folder))}


def inside(path, folder):
    try:
        return os.path.commonpath([os.path.abspath(os.fsdecode(path)), str(folder)]) == str(folder)
    except (TypeError, ValueError):
        return False  # a file descriptor or another drive


class FailingStream(io.RawIOBase):
    """Passes ``limit`` bytes (or characters) to the real stream, then raises ``error``."""

    def __init__(self, stream, limit, error, hits):
        self.stream, self.left, self.error, self.hits = stream, limit, error, hits

    def write(self, data):
        size = len(memoryview(data).cast("B")) if not isinstance(data, str) else len(data)
        if size > self.left:
            self.stream.write(data[:self.left] if isinstance(data, str) else memoryview(data).cast("B")[:self.left])
            self.stream.flush()
            self.hits.append("stream")
            raise self.error
        self.left -= size
        return self.stream.write(data)

    def writable(self):
        return True

    def close(self):
        self.stream.close()
        super().close()

    def __getattr__(self, name):
        return getattr(self.stream, name)


class ExporterProxy:
    """Stands in for ``bpy.ops.wm``: its ``*_export`` operators into ``folder`` fail as ``mode`` says."""

    def __init__(self, real, folder, mode, hits):
        self.real, self.folder, self.mode, self.hits = real, folder, mode, hits

    def __getattr__(self, name):
        operator = getattr(self.real, name)
        if not name.endswith("_export"):
            return operator

        def export(*args, **options):
            path = options.get("filepath", "")
            if not inside(path, self.folder):
                return operator(*args, **options)
            self.hits.append(name)
            if self.mode == "part-way":  # as Blender does when its write fails: half a file, then an error
                operator(*args, **options)
                os.truncate(path, os.path.getsize(path) // 2)
            raise RuntimeError(f"Error: {os.strerror(errno.ENOSPC)}: cannot write '{path}'\n")
        return export


@pytest.fixture
def faults(monkeypatch):
    """faults(folder, mode, error): make writes into ``folder`` fail; returns the list of hits.

    mode ``part-way``: streams pass PASSED bytes then raise ``error``, exporters write half and raise;
    ``at-open``: creating or opening a file for writing in ``folder`` raises ``error``.
    """
    def install(folder, mode, error):
        hits = []
        real_open, real_fdopen, real_os_open = builtins.open, os.fdopen, os.open
        writing = ("w", "a", "x", "+")

        def failing_open(file, mode_="r", *args, **kwargs):
            if isinstance(file, (str, bytes, os.PathLike)) and inside(file, folder) and any(c in mode_ for c in writing):
                if mode == "at-open":
                    hits.append("open")
                    raise error
                return FailingStream(real_open(file, mode_, *args, **kwargs), PASSED, error, hits)
            return real_open(file, mode_, *args, **kwargs)

        opened = {}

        def failing_os_open(path, flags, *args, **kwargs):
            if inside(path, folder) and flags & (os.O_WRONLY | os.O_RDWR | os.O_CREAT):
                if mode == "at-open":
                    hits.append("os.open")
                    raise error
                fd = real_os_open(path, flags, *args, **kwargs)
                opened[fd] = path
                return fd
            return real_os_open(path, flags, *args, **kwargs)

        def failing_fdopen_by_fd(fd, mode_="r", *args, **kwargs):
            stream = real_fdopen(fd, mode_, *args, **kwargs)
            if isinstance(fd, int) and opened.pop(fd, None) is not None and any(c in mode_ for c in writing):
                return FailingStream(stream, PASSED, error, hits)
            return stream

        monkeypatch.setattr(builtins, "open", failing_open)
        monkeypatch.setattr(io, "open", failing_open)
        monkeypatch.setattr(os, "open", failing_os_open)
        monkeypatch.setattr(os, "fdopen", failing_fdopen_by_fd)
        monkeypatch.setattr(bpy.ops, "wm", ExporterProxy(bpy.ops.wm, folder, mode, hits))
        return hits
    return install


def assert_nothing_changed(work, before, hits, result):
    assert hits, ("no write into the output folder went through open, os.open, os.fdopen or "
                  "bpy.ops.wm.*_export: the writer changed, teach this test where it writes now")
    assert result.returncode == 1, (result.returncode, result.stderr)
    line = one_error_line(result)
    after = folder_state(work / "out")
    assert not [name for name in after if name.startswith(TEMPORARY_PREFIX)], f"temporary file left: {after}"
    assert after == before, "the existing target changed or a partial file was left"
    return line


DISK_FULL = OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
NO_PERMISSION = PermissionError(errno.EACCES, os.strerror(errno.EACCES))
ERRORS = [pytest.param(DISK_FULL, id="disk-full"), pytest.param(NO_PERMISSION, id="permission")]


def fail_rename(monkeypatch, folder):
    """os.replace / os.rename into ``folder`` raise ENOSPC (the file was written, the rename fails)."""
    hits = []
    real_replace = os.replace

    def failing(source, target, *args, **kwargs):
        if inside(target, folder):
            hits.append(target)
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_replace(source, target, *args, **kwargs)

    monkeypatch.setattr(os, "replace", failing)
    monkeypatch.setattr(os, "rename", failing)
    return hits


def run_with_fault(work, faults, monkeypatch, command, fault, error):
    """Run ``command`` (to-simplex or compare --json) into out/ with ``fault``; (hits, result)."""
    folder = work / "out"
    hits = fail_rename(monkeypatch, folder) if fault == "rename" else faults(folder, fault, error)
    if command == "to-simplex":
        result = run_cli("to-simplex", work / "ball.ply", "-o", folder / "target.ply")
    else:
        result = run_cli("compare", work / "ball.ply", work / "ball.ply", "--json", folder / "report.json")
    return hits, result


@pytest.mark.parametrize("fault", ["part-way", "at-open", "rename"])
@pytest.mark.parametrize("error", ERRORS)
@pytest.mark.parametrize("command", ["to-simplex", "compare"])
def test_failed_write_leaves_the_target_and_no_temporary_file(work, faults, monkeypatch, command, fault, error):
    before = folder_state(work / "out")
    hits, result = run_with_fault(work, faults, monkeypatch, command, fault, error)
    assert_nothing_changed(work, before, hits, result)


# A full disk or a folder that refuses files is the user's problem, not a bug: a FileError line
# ("simplex_dual: error: FILE: problem") naming the OS's reason, not "internal error (OSError: …)".
@pytest.mark.parametrize("fault", ["part-way", "at-open", "rename"])
@pytest.mark.parametrize("command", ["to-simplex", "compare"])
def test_failed_write_is_a_file_error_not_an_internal_error(work, faults, monkeypatch, command, fault):
    _, result = run_with_fault(work, faults, monkeypatch, command, fault, DISK_FULL)
    line = one_error_line(result)
    assert result.returncode == 1 and "internal error" not in line, line
    assert os.strerror(errno.ENOSPC) in line, line
    assert ("ball.ply" in line or "target.ply" in line) if command == "to-simplex" else "report.json" in line, line


def test_unexpected_exception_in_the_exporter_is_an_internal_error_and_cleans_up(work, monkeypatch):
    """A bug inside the writer (not an OSError): status 1, 'internal error', still no partial file."""
    before = folder_state(work / "out")
    hits = []

    class Broken(ExporterProxy):
        def __getattr__(self, name):
            operator = super().__getattr__(name)
            if not name.endswith("_export"):
                return operator

            def export(*args, **options):
                try:
                    operator(*args, **options)
                except RuntimeError:
                    pass
                raise ZeroDivisionError("a bug")
            return export

    real_open = builtins.open

    def broken_open(file, mode="r", *args, **kwargs):
        stream = real_open(file, mode, *args, **kwargs)
        if isinstance(file, (str, bytes, os.PathLike)) and inside(file, work / "out") and "w" in mode:
            hits.append("open")
            stream.write(b"partial" if "b" in mode else "partial")
            stream.close()
            raise ZeroDivisionError("a bug")
        return stream

    monkeypatch.setattr(bpy.ops, "wm", Broken(bpy.ops.wm, work / "out", "part-way", hits))
    monkeypatch.setattr(builtins, "open", broken_open)
    monkeypatch.setattr(io, "open", broken_open)
    result = run_cli("to-simplex", work / "ball.ply", "-o", work / "out" / "target.ply")
    assert hits, "no write went through open or bpy.ops.wm.*_export"
    assert result.returncode == 1
    assert "internal error (ZeroDivisionError: a bug)" in one_error_line(result)
    after = folder_state(work / "out")
    assert not [n for n in after if n.startswith(TEMPORARY_PREFIX)] and after == before


# ---------------------------------------------------------------- every error type through main

def file_error_types():
    """Every FileError class that can reach main: blender.file_io's (documented), and that of any
    other loaded module of the package (core.mesh_files defines one) once the command line imports it."""
    import sys

    import simplex_dual.batch.cli  # noqa: F401  (loads what the command line uses)
    from simplex_dual.blender import file_io

    types = [file_io.FileError]
    for name, module in sorted(sys.modules.items()):
        found = getattr(module, "FileError", None) if name.startswith("simplex_dual.") else None
        if isinstance(found, type) and issubclass(found, Exception) and found not in types:
            types.append(found)
    return types


def error_cases():
    from simplex_dual.batch import cli

    cases = [("MeshError", lambda: MeshError("non_manifold_edges", "edges shared by more than two faces (1: (0, 3))",
                                             [[0, 3]], "EDGE"), 1, "edges shared by more than two faces")]
    cases += [(f"FileError-{t.__module__.split('.', 1)[1]}", lambda t=t: t("the file is not readable"), 1,
               "the file is not readable") for t in file_error_types()]
    cases += [("InputError", lambda: cli.InputError("out.ply: the output path is an input"), 1, "is an input"),
              ("UsageError", lambda: cli.UsageError("--cycles must be at least 1"), 2, "--cycles must be at least 1"),
              ("RuntimeError", lambda: RuntimeError("boom"), 1, "internal error (RuntimeError: boom)"),
              ("KeyError", lambda: KeyError("position"), 1, "internal error (KeyError: 'position')"),
              ("ZeroDivisionError", lambda: ZeroDivisionError("float division by zero"), 1,
               "internal error (ZeroDivisionError: float division by zero)")]
    return cases


def commands_table():
    from simplex_dual.batch import cli

    table = getattr(cli, "COMMANDS", None)
    if not isinstance(table, dict) or "inspect" not in table:
        pytest.fail("batch.cli.COMMANDS (command name -> function) is gone: raise the errors from "
                    "wherever main now dispatches to")
    return table


@pytest.mark.parametrize("case", error_cases(), ids=lambda c: c[0])
@pytest.mark.parametrize("command", ["inspect", "to-simplex", "cycle"])
def test_every_error_type_reaching_main_gives_its_documented_status(work, monkeypatch, case, command):
    _, make_error, status, fragment = case

    def raising(args):
        raise make_error()

    monkeypatch.setitem(commands_table(), command, raising)
    argv = {"inspect": ["inspect", work / "ball.ply"],
            "to-simplex": ["to-simplex", work / "ball.ply", "-o", work / "out" / "new.ply"],
            "cycle": ["cycle", work / "ball.ply", "--cycles", "1"]}[command]
    result = run_cli(*argv)
    assert result.returncode == status, (result.returncode, result.stderr)
    line = one_error_line(result)
    assert fragment in line, line
    assert ("internal error" in line) == (status == 1 and fragment.startswith("internal error")), line
    assert result.stdout == ""


def test_a_mesh_error_from_the_core_is_status_1_and_writes_nothing(work, monkeypatch):
    """A MeshError raised by the conversion itself (not by the file reader) reaches main as status 1.
    Every conversion builds its DualTopology, so the refusal is injected there."""
    from simplex_dual.core import DualTopology

    def refuse(cls, *args, **kwargs):
        raise MeshError("non_manifold_vertices", "vertices where separate fans of faces meet (1: 4)", [4])

    monkeypatch.setattr(DualTopology, "from_triangles", classmethod(refuse))
    before = folder_state(work / "out")
    result = run_cli("to-simplex", work / "ball.ply", "-o", work / "out" / "target.ply")
    assert result.returncode == 1
    assert "separate fans of faces meet" in one_error_line(result)
    assert folder_state(work / "out") == before


def test_one_failing_input_of_several_is_status_1_and_the_others_are_written(work):
    write_ply(work / "a.ply", *icosphere(1))
    write_ply(work / "b.ply", np.eye(3).tolist() + [[0, 0, 0], [0, -1, 0]], [(3, 0, 1), (0, 3, 2), (3, 0, 4)])
    write_ply(work / "c.ply", *icosphere(1))
    target = work / "many"
    target.mkdir()
    result = run_cli("to-simplex", work / "a.ply", work / "b.ply", work / "c.ply", "-o", f"{target}/")
    assert result.returncode == 1
    assert "b.ply" in one_error_line(result)
    assert sorted(os.listdir(target)) == ["a.ply", "c.ply"]


def test_success_is_status_0_with_nothing_on_stderr(work):
    result = run_cli("to-simplex", work / "ball.ply", "-o", work / "out" / "target.ply")
    assert (result.returncode, result.stderr) == (0, "")
    assert digest(work / "out" / "target.ply") != hashlib.sha256(ORIGINAL_TARGET).hexdigest()
    assert not [n for n in os.listdir(work / "out") if n.startswith(TEMPORARY_PREFIX)]


# ---------------------------------------------------------------- planning errors: found before any work

def refused_before_any_work(work, args, status, start, *fragments):
    """Run; one error line beginning ``simplex_dual: error: START`` with ``fragments``; nothing written."""
    before = {p: digest(p) for p in work.rglob("*") if p.is_file()}
    result = run_cli(*args)
    assert result.returncode == status, (result.returncode, result.stderr)
    line = one_error_line(result)
    assert line.startswith(f"simplex_dual: error: {start}"), line
    for fragment in fragments:
        assert fragment in line, line
    assert {p: digest(p) for p in work.rglob("*") if p.is_file()} == before
    return line


def test_several_inputs_need_an_output_folder(work):
    write_ply(work / "cap.ply", *icosphere(1))
    refused_before_any_work(work, ["to-simplex", work / "ball.ply", work / "cap.ply", "-o", work / "out" / "x.ply"],
                            2, f"-o {work / 'out' / 'x.ply'}: several inputs need an output folder")


def test_output_folders_that_cannot_be(work, monkeypatch):
    ball = work / "ball.ply"
    refused_before_any_work(work, ["to-simplex", ball, "-o", f"{work / 'out' / 'target.ply'}/"], 1,
                            f"{work / 'out' / 'target.ply'}/: it exists and is not a folder")
    refused_before_any_work(work, ["to-simplex", ball, "-o", f"{work / 'no' / 'such'}/"], 1,
                            f"{work / 'no' / 'such'}/: the folder it would go in ({work / 'no'}) does not exist")
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda path, mode, *a, **k: False if (
        inside(path, work / "out") and mode & os.W_OK) else real_access(path, mode, *a, **k))
    refused_before_any_work(work, ["to-simplex", ball, "-o", f"{work / 'out'}/"], 1,
                            f"{work / 'out'}/: the output folder is not writable")


def test_a_single_output_that_cannot_be_written_is_named(work):
    refused_before_any_work(work, ["to-simplex", work / "ball.ply", "-o", work / "out" / "ball.stl"], 1,
                            f"{work / 'out' / 'ball.stl'}: ", "STL")


def test_folder_outputs_are_named_after_their_inputs(work):
    from simplex_dual.core.attributes import PolygonMesh
    from simplex_dual.core.mesh_files import write_mesh

    V, F = icosphere(1)
    write_mesh(str(work / "rock.STL"), PolygonMesh(V, F.ravel(), np.arange(0, F.size + 1, 3)))
    target = work / "many"
    target.mkdir()
    result = run_cli("to-simplex", work / "rock.STL", work / "ball.ply", "-o", f"{target}/")
    assert result.returncode == 0, result.stderr
    assert sorted(os.listdir(target)) == ["ball.ply", "rock.ply"]          # a simplex mesh cannot be STL
    back = work / "back"
    back.mkdir()
    result = run_cli("to-triangles", target / "rock.ply", "-o", f"{back}/")
    assert result.returncode == 0 and os.listdir(back) == ["rock.ply"], result.stderr


def test_two_inputs_for_one_output_are_refused(work):
    (work / "other").mkdir()
    write_ply(work / "other" / "ball.ply", *icosphere(1))
    target = work / "many"
    target.mkdir()
    refused_before_any_work(work, ["to-simplex", work / "ball.ply", work / "other" / "ball.ply", "-o", f"{target}/"],
                            1, f"{target / 'ball.ply'}: several inputs would be written to this one output")


def test_json_targets_that_cannot_be(work):
    ball = work / "ball.ply"
    refused_before_any_work(work, ["inspect", ball, "--json", work / "out"], 1,
                            f"{work / 'out'}: it is a folder; give a file name")
    refused_before_any_work(work, ["inspect", ball, "--json", work / "no" / "x.json"], 1,
                            f"{work / 'no' / 'x.json'}: the folder it would go in ({work / 'no'}) does not exist")
    refused_before_any_work(work, ["compare", ball, ball, "--json", ball], 1, f"{ball}: ", "input")


def test_json_is_written_indented_to_stdout_and_to_files(work):
    out = run_cli("inspect", work / "ball.ply", "--json", "-")
    assert out.returncode == 0, out.stderr
    assert out.stdout == json.dumps(json.loads(out.stdout), indent=2) + "\n"
    out = run_cli("inspect", work / "ball.ply", "--json", work / "out" / "report.json")
    assert out.returncode == 0 and out.stdout == "", out.stderr
    text = (work / "out" / "report.json").read_text()
    assert text == json.dumps(json.loads(text), indent=2) + "\n"
