# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""The benchmarks' extension: built from this tree with Blender's own tool, installed and enabled."""

import importlib
import pathlib
import subprocess
import sys
import tempfile

import bpy

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXTENSION = "bl_ext.user_default.simplex_dual"


def install_extension():
    """Build the zip from this tree, install it into the user repository; returns the extension module."""
    tool = pathlib.Path(bpy.utils.system_resource("SCRIPTS")) / "addons_core/bl_pkg/cli/blender_ext.py"
    out = pathlib.Path(tempfile.mkdtemp(prefix="simplex_dual_bench_dist_"))
    subprocess.run([sys.executable, str(tool), "build", "--source-dir", str(ROOT), "--output-dir", str(out)],
                   check=True, capture_output=True)
    (zip_path,) = out.glob("simplex_dual-*.zip")
    bpy.ops.extensions.package_install_files(filepath=str(zip_path), repo="user_default", enable_on_install=True)
    return importlib.import_module(EXTENSION)
