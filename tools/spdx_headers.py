# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Give every Python file of the project its SPDX license header (idempotent).

    python tools/spdx_headers.py          add the header where it is missing
    python tools/spdx_headers.py --check  list the files without it; exit status 1 if any

The header, from ``license`` and ``copyright`` of blender_manifest.toml::

    # SPDX-FileCopyrightText: 2026 Simplex Dual developers
    #
    # SPDX-License-Identifier: GPL-3.0-or-later

goes first in the file, after a shebang or an encoding line if there is one, and so
before the module docstring (comments before it keep it the docstring). A file that
already names its license (an ``SPDX-License-Identifier:`` comment before its first
statement) is left as it is; one that has only the copyright line gets the license line after it.
"""

import argparse
import pathlib
import re
import sys
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[1]
SKIPPED_DIRS = {"__pycache__", "dist", "build", "out", "node_modules"}  # and every dot or .venv* folder
LICENSE_TAG = "SPDX-License-Identifier:"
COPYRIGHT_TAG = "SPDX-FileCopyrightText:"
ENCODING = re.compile(r"^[ \t\f]*#.*?coding[:=][ \t]*[-\w.]+")  # PEP 263


def manifest_terms(root=ROOT):
    """(license id, copyright text) from blender_manifest.toml, e.g. ("GPL-3.0-or-later", "2026 Names")."""
    manifest = tomllib.loads((root / "blender_manifest.toml").read_text(encoding="utf-8"))
    (license_id,) = manifest["license"]
    return license_id.removeprefix("SPDX:"), manifest["copyright"][0]


def header_lines(license_id, copyright_text):
    return [f"# {COPYRIGHT_TAG} {copyright_text}", "#", f"# {LICENSE_TAG} {license_id}"]


def python_files(root=ROOT):
    """Every .py file of the project (package, tests, tools, benchmarks), sorted; no venvs, no builds."""
    files = []
    for path in root.rglob("*.py"):
        parts = path.relative_to(root).parts[:-1]
        if any(part.startswith(".") or part in SKIPPED_DIRS for part in parts):
            continue
        files.append(path)
    return sorted(files)


def preamble_length(lines):
    """How many first lines must stay first: a shebang (line 1) and an encoding line (line 1 or 2)."""
    count = 0
    if lines and lines[0].startswith("#!"):
        count = 1
    if len(lines) > count and count < 2 and ENCODING.match(lines[count]):
        count += 1
    return count


def leading_comments(lines):
    """How many first lines are comments or blank: where a header is looked for (never in a docstring)."""
    count = 0
    while count < len(lines) and (not lines[count].strip() or lines[count].startswith("#")):
        count += 1
    return count


def has_header(text):
    lines = text.splitlines()
    return any(line.startswith(f"# {LICENSE_TAG}") for line in lines[:leading_comments(lines)])


def with_header(text, license_id, copyright_text):
    """``text`` with the SPDX header added (unchanged when it has a license line already)."""
    if has_header(text):
        return text
    lines = text.splitlines(keepends=True)
    newline = "\r\n" if lines and lines[0].endswith("\r\n") else "\n"
    keep = preamble_length(lines)
    head = lines[:leading_comments(lines)]
    copyright_at = next((i for i, line in enumerate(head) if line.startswith(f"# {COPYRIGHT_TAG}")), None)
    if copyright_at is not None:  # only the license line is missing: it goes right after the copyright
        insert, block = copyright_at + 1, ["#", f"# {LICENSE_TAG} {license_id}"]
    else:
        insert, block = keep, header_lines(license_id, copyright_text)
    if insert > 0 and not lines[insert - 1].endswith(("\n", "\r")):
        lines[insert - 1] += newline
    rest = lines[insert:]
    spacer = [newline] if rest and rest[0].strip() and copyright_at is None else []
    return "".join(lines[:insert] + [line + newline for line in block] + spacer + rest)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only list the files without the header")
    args = parser.parse_args(argv)
    license_id, copyright_text = manifest_terms()
    missing = []
    for path in python_files():
        text = path.read_text(encoding="utf-8")
        if has_header(text):
            continue
        missing.append(path)
        if not args.check:
            path.write_text(with_header(text, license_id, copyright_text), encoding="utf-8", newline="")
    verb = "lack" if args.check else "were given"
    for path in missing:
        print(path.relative_to(ROOT))
    print(f"{len(missing)} file(s) {verb} the SPDX header")
    return 1 if args.check and missing else 0


if __name__ == "__main__":
    sys.exit(main())
