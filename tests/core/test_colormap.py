# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""Color maps: anchors, interpolation in sRGB, the conversion to linear light, NaN, ranges.

Expected values are computed here from the sRGB standard (IEC 61966-2-1) and the anchors'
hex codes, not from the module's helpers.
"""

import numpy as np

from simplex_dual.core.colormap import DIVERGING, SEQUENTIAL, colormap, finite_range, srgb_to_linear, symmetric_range


def linear(hex_color):
    """The standard's sRGB -> linear transfer, on one '#rrggbb' color."""
    c = np.array([int(hex_color[i:i + 2], 16) / 255.0 for i in (1, 3, 5)])
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def test_srgb_to_linear_follows_the_standard_on_both_sides_of_its_knee():
    c = np.array([0.0, 0.02, 0.04045, 0.0405, 0.5, 1.0])
    expected = [0.0, 0.02 / 12.92, 0.04045 / 12.92, ((0.0405 + 0.055) / 1.055) ** 2.4,
                ((0.5 + 0.055) / 1.055) ** 2.4, 1.0]
    np.testing.assert_allclose(srgb_to_linear(c), expected, rtol=1e-12)


def test_sequential_ends_middle_and_clipping():
    colors = colormap(np.array([0.0, 10.0, -5.0, 25.0, 5.0]), 0.0, 10.0)
    assert colors.shape == (5, 4) and (colors[:, 3] == 1.0).all()
    np.testing.assert_allclose(colors[0, :3], linear(SEQUENTIAL[0]), rtol=1e-12)
    np.testing.assert_allclose(colors[1, :3], linear(SEQUENTIAL[-1]), rtol=1e-12)
    np.testing.assert_allclose(colors[2], colors[0])                     # clipped below
    np.testing.assert_allclose(colors[3], colors[1])                     # clipped above
    # 5 of 10 is position 4.5 of the 9 steps: halfway between anchors 4 and 5, mixed in sRGB
    a, b = (np.array([int(h[i:i + 2], 16) / 255.0 for i in (1, 3, 5)]) for h in SEQUENTIAL[4:6])
    np.testing.assert_allclose(colors[4, :3], srgb_to_linear(0.5 * (a + b)), rtol=1e-12)


def test_every_anchor_is_reached_in_order():
    n = len(SEQUENTIAL)
    colors = colormap(np.arange(n, dtype=float), 0.0, n - 1.0)
    np.testing.assert_allclose(colors[:, :3], [linear(h) for h in SEQUENTIAL], rtol=1e-12)


def test_diverging_is_white_in_the_middle_and_blue_to_red():
    colors = colormap(np.array([-1.0, 0.0, 1.0]), -1.0, 1.0, kind="diverging")
    np.testing.assert_allclose(colors[:, :3], [linear(DIVERGING[0]), linear(DIVERGING[4]), linear(DIVERGING[-1])],
                               rtol=1e-12)


def test_nan_is_grey_and_an_empty_range_does_not_divide_by_zero():
    colors = colormap(np.array([np.nan, np.inf, 3.0]), 3.0, 3.0)
    np.testing.assert_array_equal(colors[:2], [[0.2, 0.2, 0.2, 1.0]] * 2)
    np.testing.assert_allclose(colors[2, :3], linear(SEQUENTIAL[0]), rtol=1e-12)
    np.testing.assert_allclose(colormap([2.0], 1.0, 0.0)[0, :3], linear(SEQUENTIAL[-1]), rtol=1e-12)  # span 1


def test_ranges_ignore_non_finite_values():
    values = np.array([np.nan, -3.0, 2.0, np.inf, -np.inf])
    assert symmetric_range(values) == (-3.0, 3.0) and isinstance(symmetric_range(values)[1], float)
    assert finite_range(values) == (-3.0, 2.0)
    assert symmetric_range(np.array([np.nan])) == (-1.0, 1.0)
    assert finite_range(np.array([np.nan])) == (0.0, 1.0)
    assert symmetric_range(np.array([0.5, -0.25])) == (-0.5, 0.5)
