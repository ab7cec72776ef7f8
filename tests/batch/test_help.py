# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Every option of every command says what it does and what it defaults to; numbers are range-checked."""

import argparse

import pytest
from helpers import run_cli

from simplex_dual.batch.cli import HelpFormatter, build_parser


def commands():
    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return sub.choices


@pytest.mark.parametrize("name", sorted(commands()))
def test_every_option_has_help_that_states_its_default(name):
    parser = commands()[name]
    formatter = HelpFormatter(name)
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction):
            continue
        text = formatter._get_help_string(action)
        assert text and len(text) > 12, f"{name} {action.dest}: no help"
        if action.option_strings and not action.required:
            assert "default" in text, f"{name} {action.option_strings}: the default is not stated"


@pytest.mark.parametrize("argv, fragment", [
    (["compare", "a.ply", "b.ply", "--samples", "-5"], "--samples"),
    (["compare", "a.ply", "b.ply", "--samples", "ten"], "--samples"),
    (["cycle", "a.ply", "--cycles", "0"], "--cycles"),
    (["report", "a.ply", "-o", "out", "--cycles", "-1"], "--cycles"),
    (["to-simplex", "a.ply", "-o", "b.ply", "--w", "nan"], "--w"),
    (["to-simplex", "a.ply", "-o", "b.ply", "--w", "-0.1"], "--w"),
    (["report", "a.ply", "-o", "out", "--w", "inf"], "--w"),
    (["to-simplex", "a.ply", "-o", "out/", "--workers", "0"], "--workers"),
    (["report", "a.ply", "-o", "out", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "--scheduler"),
])
def test_numeric_options_are_range_checked_before_anything_runs(argv, fragment, tmp_path):
    result = run_cli(*argv, cwd=tmp_path)
    assert result.returncode == 2 and fragment in result.stderr
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("simplex_dual: error: ")
    assert list(tmp_path.iterdir()) == []


def test_a_cluster_summary_needs_a_cluster(tmp_path):
    from simplex_dual.core.generators import icosphere, write_ply

    write_ply(tmp_path / "ball.ply", *icosphere(1))
    result = run_cli("to-simplex", tmp_path / "ball.ply", "-o", f"{tmp_path}/out/", "--json", "-")
    assert result.returncode == 2 and "--json goes with --scheduler or --workers" in result.stderr
    assert not (tmp_path / "out").exists()


def test_inspect_lists_the_attributes_a_file_carries(tmp_path):
    import json

    import numpy as np

    from simplex_dual.core import face_offsets_of_triangles
    from simplex_dual.core.attributes import Attribute, PolygonMesh
    from simplex_dual.core.generators import icosphere
    from simplex_dual.core.mesh_files import write_mesh

    V, F = icosphere(1)
    attributes = {"temperature": Attribute("POINT", "FLOAT", np.arange(len(V), dtype=np.float32)),
                  "part": Attribute("FACE", "INT", np.arange(len(F), dtype=np.int32) % 2)}
    write_mesh(str(tmp_path / "ball.ply"), PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)), None, attributes))
    out = run_cli("inspect", tmp_path / "ball.ply", "--json", "-")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["attributes"] == [{"name": "temperature", "domain": "POINT", "data_type": "FLOAT"},
                                                    {"name": "part", "domain": "FACE", "data_type": "INT"}]
