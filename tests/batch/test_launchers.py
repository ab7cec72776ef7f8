# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The launchers as a user runs them: ``python -m simplex_dual`` in a fresh process.

Everything else about the batch command runs in-process through ``main(argv)``
(tests/helpers.run_cli); these few check that the process boundary adds nothing:
exit codes, one error line, no traceback, output written.
"""

from helpers import run_cli_subprocess

from simplex_dual.core.generators import icosphere, write_ply


def test_module_launcher_converts_a_file(tmp_path):
    write_ply(tmp_path / "ball.ply", *icosphere(1))
    result = run_cli_subprocess("to-simplex", tmp_path / "ball.ply", "-o", tmp_path / "ball_sm.ply")
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "ball_sm.ply").stat().st_size > 0
    assert "ball.ply -> " in result.stdout


def test_module_launcher_reports_bad_input_in_one_line(tmp_path):
    (tmp_path / "broken.ply").write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\n")
    result = run_cli_subprocess("to-simplex", tmp_path / "broken.ply", "-o", tmp_path / "out.ply")
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("simplex_dual: error: "), result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "out.ply").exists()


def test_module_launcher_usage_error_exits_2():
    result = run_cli_subprocess("to-simplex")
    assert result.returncode == 2 and result.stderr.startswith("simplex_dual: error: ")
