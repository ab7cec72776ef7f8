# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The published numbers of Galdames & Jaillet (2010) that our results are held against.

TABLE_1: {mesh file: (label, {"max" | "mean" | "rms": (center of mass, distance to planes, gain %)})},
one cycle TM -> SM -> TM, distances as ratios of the bounding-box diagonal (measured by
the authors with the Metro tool).
"""

TABLE_1 = {
    "bun_zipper.ply": ("Bunny", {"max": (0.003321, 0.002761, 16.85), "mean": (0.000220, 0.000096, 56.36),
                                 "rms": (0.000324, 0.000160, 50.62)}),
    "horse.ply": ("Horse", {"max": (0.004596, 0.003873, 15.74), "mean": (0.000126, 0.000047, 62.50),
                            "rms": (0.000205, 0.000107, 48.08)}),
    "block.ply": ("Block", {"max": (0.019153, 0.014321, 25.23), "mean": (0.002397, 0.001820, 24.07),
                            "rms": (0.003855, 0.002840, 26.34)}),
}


def paper_gains(name):
    """{"max" | "mean" | "rms": gain %} of Table 1 for mesh file ``name``."""
    return {key: row[2] for key, row in TABLE_1[name][1].items()}
