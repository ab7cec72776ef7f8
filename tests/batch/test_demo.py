# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Commands the demo prints can be pasted anywhere; the launcher never shows a traceback."""

import importlib.util
import os
import shlex
import subprocess
import sys

from helpers import ROOT

from simplex_dual.core.generators import icosphere, write_ply


def demo_module():
    spec = importlib.util.spec_from_file_location("simplex_dual_demo", ROOT / "tools" / "demo.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_printed_commands_run_as_printed_from_another_folder(tmp_path, capsys, monkeypatch):
    work = tmp_path / "work"
    work.mkdir()
    write_ply(work / "ball.ply", *icosphere(1))
    (work / "simplex").mkdir()
    monkeypatch.chdir(work)
    demo_module().run("to-simplex", "./ball.ply", "-o", "./simplex/")  # relative, as the demo passes them
    (echo,) = [line for line in capsys.readouterr().out.splitlines() if line.startswith("$ ")]
    words = shlex.split(echo[2:])
    assert words[:3] == [sys.executable, "-m", "simplex_dual"]
    assert words[-1] == str(work / "simplex") + os.sep                    # absolute, the folder's / kept
    os.remove(work / "simplex" / "ball.ply")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = dict(os.environ, PYTHONPATH=os.environ["SIMPLEX_DUAL_IMPORT_PATH"])
    result = subprocess.run(words, cwd=elsewhere, env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert (work / "simplex" / "ball.ply").stat().st_size > 0


def test_launcher_without_bpy_says_so_in_one_line(tmp_path):
    """A Python without Blender's module (the system's) gets one line, not a traceback."""
    env = {"PATH": os.environ["PATH"], "PYTHONPATH": os.environ["SIMPLEX_DUAL_IMPORT_PATH"],
           "SIMPLEX_DUAL_NO_BPY": "1"}
    code = (f"import sys, runpy; sys.path.insert(0, {str(ROOT / 'tests')!r}); import conftest; "
            "sys.argv = ['simplex_dual', 'inspect', 'x.ply']; runpy.run_module('simplex_dual', run_name='__main__')")
    result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("simplex_dual: error: ") and "no bpy module" in lines[0]
