# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Helpers for tests, free of side effects (conftest.py does the one-time set-up)."""

import contextlib
import io
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
SHARED_MESHES = ROOT.parent / "shared" / "data" / "meshes"


def shared_mesh(name):
    """Path of a mesh in ../shared/data/meshes, or skip the test where it is absent."""
    path = SHARED_MESHES / name
    if not path.is_file():
        pytest.skip(f"{path} is not available here (the evaluation meshes live in ../shared/data/meshes)")
    return path


def run_cli(*args, cwd=None):
    """Run the batch command in this process through ``batch.cli.main(argv)``.

    Returns a CompletedProcess (text) like :func:`run_cli_subprocess`: what ``main`` printed
    on sys.stdout / sys.stderr and its exit status. In-process runs spare a Blender start
    per call; the launchers themselves are smoke-tested with :func:`run_cli_subprocess`.
    """
    from simplex_dual.batch.cli import main

    argv = [str(a) for a in args]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.ExitStack() as stack:
        if cwd is not None:
            stack.enter_context(contextlib.chdir(cwd))
        stack.enter_context(contextlib.redirect_stdout(out))
        stack.enter_context(contextlib.redirect_stderr(err))
        status = main(argv)
    return subprocess.CompletedProcess(["simplex_dual", *argv], status, out.getvalue(), err.getvalue())


def run_cli_subprocess(*args, cwd=None):
    """Run ``python -m simplex_dual`` as a subprocess; returns CompletedProcess (text)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.environ["SIMPLEX_DUAL_IMPORT_PATH"] + os.pathsep + env.get("PYTHONPATH", "")
    return subprocess.run([sys.executable, "-m", "simplex_dual", *map(str, args)], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=600)
