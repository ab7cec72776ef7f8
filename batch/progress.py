# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Progress lines on stderr, and the command line's spelling of the core's names."""

import time


def cli_method(method):
    """The command line's name of a core method: ``tangent_planes`` -> ``tangent-planes``."""
    return method.replace("_", "-")


def core_method(name):
    """The core method of a command-line name: ``tangent-planes`` -> ``tangent_planes``."""
    return name.replace("-", "_")


class Progress:
    """Progress of a cycle run through ``say(line)``: 'label: cycle k/N, elapsed, rate', every ``interval`` s."""

    def __init__(self, say, label, interval=0.5):
        self.say, self.label, self.interval = say, label, interval
        self.start = self.last = time.perf_counter()

    def __call__(self, k, n):
        now = time.perf_counter()
        if now - self.last < self.interval and k != n:
            return
        self.last = now
        elapsed = now - self.start
        self.say(f"{self.label}: cycle {k}/{n}, {elapsed:.1f} s elapsed, {k / max(elapsed, 1e-9):.1f} cycles/s")
