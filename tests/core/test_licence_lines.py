# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Every Python file of the project names its license in an SPDX header (``tools/spdx_headers.py`` adds it).

Read as text, independently of the tool: a file the tool overlooks fails here.
"""

import re

from helpers import ROOT

SKIPPED_DIRS = {"__pycache__", "dist", "build", "out", "node_modules"}
LICENSE_LINE = "# SPDX-License-Identifier: GPL-3.0-or-later"
COPYRIGHT_LINE = re.compile(r"# SPDX-FileCopyrightText: \d{4}(-\d{4})? \S")


def project_python_files():
    for path in sorted(ROOT.rglob("*.py")):
        folders = path.relative_to(ROOT).parts[:-1]
        if not any(part.startswith(".") or part in SKIPPED_DIRS for part in folders):
            yield path


def test_every_python_file_has_the_spdx_header():
    missing = []
    for path in project_python_files():
        head = path.read_text(encoding="utf-8").splitlines()[:8]
        if LICENSE_LINE not in head or not any(COPYRIGHT_LINE.match(line) for line in head):
            missing.append(str(path.relative_to(ROOT)))
    assert not missing, f"{len(missing)} file(s) without the SPDX header (run tools/spdx_headers.py):\n" + \
        "\n".join(missing)
