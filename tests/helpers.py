"""Helpers for tests, free of side effects (conftest.py does the one-time set-up)."""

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
        pytest.skip(f"{path} is not available here")
    return path


def run_cli(*args, cwd=None):
    """Run ``python -m simplex_dual`` as a subprocess; returns CompletedProcess (text)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.environ["SIMPLEX_DUAL_IMPORT_PATH"] + os.pathsep + env.get("PYTHONPATH", "")
    return subprocess.run([sys.executable, "-m", "simplex_dual", *map(str, args)], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=600)
