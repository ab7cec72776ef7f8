# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Median wall-clock times, shared by the benchmark scripts in this folder."""

import time

import numpy as np


def median_seconds(call, repeats, setup=None, warm_up=False):
    """Median time of ``call()`` over ``repeats`` runs.

    ``setup()``, when given, runs untimed before each run; ``warm_up`` runs the call once,
    untimed, first (the first touches of fresh memory are page faults, not the algorithm).
    """
    if warm_up:
        call()
    times = []
    for _ in range(repeats):
        if setup is not None:
            setup()
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return float(np.median(times))
