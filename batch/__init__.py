# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The batch command (``simplex_dual …`` on the command line) and its HTML report."""
