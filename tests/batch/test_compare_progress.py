# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""`compare`'s progress lines: on stderr for a long run, counting every sample; none for a quick one."""

import functools
import json
import re

import pytest
from helpers import run_cli

from simplex_dual.batch import cli
from simplex_dual.core.generators import icosphere, torus_grid, write_ply

LINE = re.compile(r"^ball\.ply: measured ([\d,]+) of ([\d,]+) samples, [\d.]+ s elapsed$")


@pytest.fixture
def pair(tmp_path):
    V, F = icosphere(3)
    write_ply(tmp_path / "ball.ply", V, F)
    write_ply(tmp_path / "bigger.ply", V * 1.001, F)
    return tmp_path / "ball.ply", tmp_path / "bigger.ply"


def test_a_quick_compare_says_nothing_on_stderr(pair):
    out = run_cli("compare", *pair)
    assert out.returncode == 0 and out.stderr == "" and "max" in out.stdout


@pytest.mark.parametrize("sampling", ["metro", "area"])
def test_a_long_compare_says_how_many_samples_are_measured(pair, sampling, monkeypatch):
    # Every call is "long" with no interval: each block of samples gives a line.
    monkeypatch.setattr(cli, "CompareProgress", functools.partial(cli.CompareProgress, interval=0.0))
    out = run_cli("compare", *pair, "--sampling", sampling, "--json", "-")
    assert out.returncode == 0
    lines = out.stderr.splitlines()
    counts = [tuple(int(n.replace(",", "")) for n in LINE.match(line).groups()) for line in lines]
    samples = json.loads(out.stdout)["samples"]
    assert counts and counts[-1][0] == counts[-1][1]
    assert [done for done, _ in counts] == sorted(done for done, _ in counts)
    # metro: every sample (vertices, edges, faces); area: the face samples, the vertices on top.
    vertices = 642
    assert {total for _, total in counts} == {samples if sampling == "metro" else samples - vertices}
    quiet = run_cli("compare", *pair, "--sampling", sampling, "--quiet")
    assert quiet.returncode == 0 and quiet.stderr == ""


def test_the_progress_line_is_said_at_the_interval_and_at_the_end_once_begun():
    said = []
    progress = cli.CompareProgress("m.ply", interval=3600.0, say=said.append)
    progress(10, 100)
    progress(100, 100)
    assert said == []                                   # done within the interval: silent
    progress.last -= 7200.0
    progress(50, 100)
    progress(60, 100)
    progress(100, 100)
    assert said[0].startswith("m.ply: measured 50 of 100 samples, ") and said[1].startswith("m.ply: measured 100 of 100")
    assert len(said) == 2


def test_a_torus_compare_is_unchanged_by_the_progress(tmp_path, monkeypatch):
    V, F = torus_grid(20, 30)
    write_ply(tmp_path / "t.ply", V, F)
    write_ply(tmp_path / "u.ply", V * 1.0001, F)
    quiet = json.loads(run_cli("compare", tmp_path / "t.ply", tmp_path / "u.ply", "--json", "-", "--quiet").stdout)
    monkeypatch.setattr(cli, "CompareProgress", functools.partial(cli.CompareProgress, interval=0.0))
    loud = run_cli("compare", tmp_path / "t.ply", tmp_path / "u.ply", "--json", "-")
    assert json.loads(loud.stdout) == quiet and loud.stderr
