# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Perceptual color maps for per-vertex values, as linear-light RGBA for Blender attributes.

Anchors are given in sRGB (as color maps are designed) and interpolated there, then
converted to linear light, which is what Blender's FLOAT_COLOR attributes store.
"""

import numpy as np

# A viridis-like sequential map: dark blue -> green -> yellow, uniform in lightness.
SEQUENTIAL = ["#440154", "#482878", "#3e4a89", "#31688e", "#26828e", "#1f9e89", "#35b779", "#6dcd59",
              "#b4de2c", "#fde725"]
# A blue-white-red diverging map for signed values (zero is white).
DIVERGING = ["#3b4cc0", "#6a8bef", "#a3c2fe", "#dddcdc", "#f7f7f7", "#f5c2aa", "#ee8468", "#d24b40", "#b40426"]


def _rgb(hex_colors):
    return np.array([[int(h[i:i + 2], 16) / 255.0 for i in (1, 3, 5)] for h in hex_colors])


def srgb_to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def colormap(values, lo, hi, kind="sequential"):
    """(n, 4) linear RGBA of ``values`` (n,) mapped from [lo, hi] (clipped); NaN -> grey.

    ``kind``: "sequential" (viridis-like) or "diverging" (centered on the middle of [lo, hi]).
    """
    anchors = _rgb(SEQUENTIAL if kind == "sequential" else DIVERGING)
    values = np.asarray(values, dtype=np.float64)
    span = hi - lo if hi > lo else 1.0
    t = np.clip((values - lo) / span, 0.0, 1.0)
    position = np.nan_to_num(t) * (len(anchors) - 1)
    k = np.minimum(position.astype(np.int64), len(anchors) - 2)
    f = (position - k)[:, None]
    rgb = srgb_to_linear(anchors[k] * (1 - f) + anchors[k + 1] * f)
    rgb[~np.isfinite(values)] = 0.2
    return np.concatenate([rgb, np.ones((len(values), 1))], axis=1)


def symmetric_range(values):
    """(-m, m) with m the largest finite |value| (a diverging map's range)."""
    finite = np.abs(values[np.isfinite(values)])
    m = float(finite.max()) if finite.size else 1.0
    return -m, m


def finite_range(values):
    finite = values[np.isfinite(values)]
    return (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
