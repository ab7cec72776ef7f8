# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The Round Trip Check on a mesh large enough for its reduced budget (core.measurement.CHECK_SAMPLES).

Above about 30,000 triangles the operator measures a part of Metro's samples; what it shows
must still be the full measurement's figures (the batch ``compare``'s): the max exactly, mean
and RMS within a percent, and it must say how many samples it measured.
"""

import numpy as np
import pytest

from simplex_dual.core.generators import icosphere

bpy = pytest.importorskip("bpy")

from scene_helpers import mesh_object, select_only  # noqa: E402  (after bpy is known to import)


@pytest.mark.parametrize("method", ["TANGENT_PLANES", "CENTER_OF_MASS"])
def test_the_check_on_81920_triangles_shows_the_full_measurements_figures(scene, installed, method):
    V, F = icosphere(6)
    V = V * (1 + 0.03 * np.sin(6 * V[:, 0]) * np.cos(4 * V[:, 1]))[:, None]   # relief: the round trip moves it
    obj = mesh_object("Ball", V, F)
    select_only(obj)
    settings = scene.simplex_dual
    settings.method = method
    assert bpy.ops.object.simplex_dual_round_trip() == {"FINISHED"}

    mesh_data, core = installed.blender.mesh_data, installed.core
    points, (corner_verts, offsets) = mesh_data.mesh_points(obj.data), mesh_data.mesh_polygons(obj.data)
    original, back = core.round_trip_of_arrays(points, corner_verts, offsets, method.lower(), settings.w)
    full = installed.blender.nearest.surface_distance(original, back)
    assert settings.check_samples < 0.6 * full["samples"]                  # the reduced budget was used
    # The settings hold float32 percentages.
    assert settings.check_max == pytest.approx(100 * full["max"], rel=1e-6)
    assert settings.check_mean == pytest.approx(100 * full["mean"], rel=0.01)
    assert settings.check_rms == pytest.approx(100 * full["rms"], rel=0.01)
