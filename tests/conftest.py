# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Test set-up shared by every test module.

Layers, one folder and one marker each: ``core`` (pure numpy, runs where ``bpy``
cannot be imported: ``make test-core``), ``blender`` (the installed extension),
``batch`` (the command line and the report), ``paper`` (the paper's claims on the
real meshes of ../shared, skipped where absent).

* ``simplex_dual`` is importable from the source tree (core tests need no Blender).
* With ``SIMPLEX_DUAL_NO_BPY=1`` Blender's modules cannot be imported at all, which
  proves that the core layer does not need them.
* ``BLENDER_USER_RESOURCES`` points at a temporary folder before anything imports
  bpy, in this process and in the subprocesses the CLI tests start, so no test ever
  touches a real Blender profile.
* Blender tests use the *installed* extension: the zip is built with Blender's own
  tool and installed with ``bpy.ops.extensions.package_install_files``.
"""

import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

import pytest
from helpers import ROOT  # tests/ is on sys.path under pytest

LAYERS = ("core", "blender", "batch", "paper")
BLENDER_MODULES = ("bpy", "bmesh", "mathutils", "addon_utils", "gpu", "bl_ext")


class NoBlender:
    """Meta-path finder that refuses Blender's modules (``SIMPLEX_DUAL_NO_BPY=1``)."""

    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLENDER_MODULES:
            raise ImportError(f"{name} is blocked: this test run proves the core needs no Blender")
        return None


if os.environ.get("SIMPLEX_DUAL_NO_BPY") == "1":
    sys.meta_path.insert(0, NoBlender())

# CI runs the property tests on fixed examples (a red CI must be reproducible); locally they
# explore anew every run and keep what fails in .hypothesis/.
from hypothesis import settings  # noqa: E402

settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("CI"):
    settings.load_profile("ci")
EXTENSION_MODULE = "bl_ext.user_default.simplex_dual"

_scratch = pathlib.Path(tempfile.mkdtemp(prefix="simplex_dual_tests_"))
(_scratch / "import").mkdir()
os.symlink(ROOT, _scratch / "import" / "simplex_dual")
sys.path.insert(0, str(_scratch / "import"))
os.environ["BLENDER_USER_RESOURCES"] = str(_scratch / "blender_user")
os.environ["SIMPLEX_DUAL_IMPORT_PATH"] = str(_scratch / "import")


def pytest_collection_modifyitems(config, items):
    """Mark every test with its layer, from the folder it lives in."""
    for item in items:
        layer = pathlib.Path(str(item.fspath)).parent.name
        if layer in LAYERS:
            item.add_marker(getattr(pytest.mark, layer))


def pytest_sessionfinish(session, exitstatus):
    shutil.rmtree(_scratch, ignore_errors=True)


@pytest.fixture(scope="session")
def extension_zip():
    """The extension zip, built by Blender's extension tool from this source tree."""
    import bpy

    tool = pathlib.Path(bpy.utils.system_resource("SCRIPTS")) / "addons_core/bl_pkg/cli/blender_ext.py"
    out = _scratch / "dist"
    out.mkdir(exist_ok=True)
    subprocess.run([sys.executable, str(tool), "build", "--source-dir", str(ROOT), "--output-dir", str(out)],
                   check=True, capture_output=True)
    (zip_path,) = out.glob("simplex_dual-*.zip")
    return zip_path


@pytest.fixture(scope="session")
def installed(extension_zip):
    """The installed extension module (bl_ext.user_default.simplex_dual), enabled."""
    import importlib

    import bpy

    result = bpy.ops.extensions.package_install_files(
        filepath=str(extension_zip), repo="user_default", enable_on_install=True)
    assert result == {"FINISHED"}
    return importlib.import_module(EXTENSION_MODULE)


@pytest.fixture
def scene(installed):
    """An empty scene with the extension enabled (reset before every Blender test)."""
    import addon_utils
    import bpy

    bpy.ops.wm.read_homefile(use_empty=True)
    if not addon_utils.check(EXTENSION_MODULE)[1]:
        addon_utils.enable(EXTENSION_MODULE, default_set=True)
    return bpy.context.scene
