# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Conventions a user or a platform reviewer checks, read from the source files as text (no bpy).

* Interface strings are US English, like Blender's: labels (``bl_label``, property
  ``name=``, ``text=`` of layout calls, enum item labels) and prose (tooltips: property
  ``description=`` and operator docstrings; ``self.report`` messages; poll messages;
  progress texts; MeshError messages).
* Labels are Title Case, as Blender's own.
* The licensing: LICENSE is the GPL-3.0 text, the manifest names it and a copyright,
  and the SPDX header tool is idempotent.
"""

import ast
import importlib.util
import re
import tomllib

import pytest
from helpers import ROOT

PACKAGE_FOLDERS = ("blender", "core", "operators", "ui", "batch")
BRITISH = re.compile(
    r"\b(colour\w*|analys(e|ed|es|ing)|centre\w*|behaviour\w*|grey\w*|neighbour\w*|favour\w*"
    r"|licence\w*|metre\w*|modelling|labelled|travelled|cancelled|cancelling"
    r"|(normali|optimi|visuali|minimi|maximi|initiali|organi|recogni|reali|summari|customi|synchroni"
    r"|seriali|triangulari)s(e|ed|es|ing|ation)\w*)\b",
    re.IGNORECASE)
SMALL_WORDS = {"a", "an", "the", "and", "but", "or", "nor", "of", "to", "in", "on", "by", "for", "with",
               "at", "from", "as", "per", "vs", "into", "via"}


def package_files():
    files = [ROOT / "__init__.py"]
    for folder in PACKAGE_FOLDERS:
        files += sorted((ROOT / folder).rglob("*.py"))
    return files


def text_of(node):
    """The literal text of a str constant, or of an f-string's literal parts joined by spaces."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.JoinedStr):
        return " ".join(part.value for part in node.values if isinstance(part, ast.Constant))
    return None


def call_name(node):
    func = node.func
    return func.attr if isinstance(func, ast.Attribute) else func.id if isinstance(func, ast.Name) else ""


def interface_strings(path):
    """[(kind, line, text)] of a source file; kind "label" or "prose"."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []

    def add(kind, node):
        text = text_of(node)
        if text:
            found.append((kind, node.lineno, text))

    for node in ast.walk(tree):
        if isinstance(node, ast.ClassDef):
            attributes = {target.id for item in node.body if isinstance(item, ast.Assign)
                          for target in item.targets if isinstance(target, ast.Name)}
            if {"bl_idname", "bl_label"} & attributes and ast.get_docstring(node):
                found.append(("prose", node.lineno, ast.get_docstring(node)))  # the operator's tooltip
        elif isinstance(node, ast.Assign):
            if any(isinstance(t, ast.Name) and t.id.endswith("_TEXT") for t in node.targets) and \
                    isinstance(node.value, ast.Dict):  # by convention {key: (label, tooltip)}
                for value in node.value.values:
                    if isinstance(value, ast.Tuple) and len(value.elts) == 2:
                        add("label", value.elts[0])
                        add("prose", value.elts[1])
            if any(isinstance(t, ast.Name) and t.id in ("bl_label", "bl_description") for t in node.targets):
                add("label" if node.targets[0].id == "bl_label" else "prose", node.value)
        elif isinstance(node, ast.Call):
            name = call_name(node)
            for keyword in node.keywords:
                if keyword.arg in ("name", "text") and name != "Thread":
                    add("label", keyword.value)
                elif keyword.arg == "description":
                    add("prose", keyword.value)
            if name == "report" and len(node.args) == 2:
                add("prose", node.args[1])  # self.report({...}, message) and a job's report(fraction, text)
            elif name in ("poll_message_set", "status_text_set") and node.args:
                add("prose", node.args[0])
            elif name == "refuse" and len(node.args) == 2:
                add("prose", node.args[1])
            elif name == "MeshError" and len(node.args) >= 2:
                add("prose", node.args[1])
        elif isinstance(node, ast.Tuple) and len(node.elts) >= 3 and all(text_of(e) is not None for e in node.elts[:3]):
            identifier = text_of(node.elts[0])
            if re.fullmatch(r"[A-Z][A-Z0-9_]*", identifier):  # an enum item: (IDENTIFIER, label, tooltip, …)
                add("label", node.elts[1])
                add("prose", node.elts[2])
    return found


def all_interface_strings():
    return [(path.relative_to(ROOT), kind, line, text) for path in package_files()
            for kind, line, text in interface_strings(path)]


def is_title_case(label):
    """Every word capitalized except small words inside the label (Blender's labels, MLA style)."""
    words = re.findall(r"[A-Za-z][A-Za-z']*", label)
    for index, word in enumerate(words):
        if word[0].isupper() or (word.lower() in SMALL_WORDS and index > 0):
            continue
        return False
    return True


def test_the_scan_finds_the_interface():
    """Guards the scanner itself: it must see the strings the conventions are about."""
    found = {text for _, _, _, text in all_interface_strings()}
    for expected in ("Round Trip Check", "Color By", "Smoothness", "Keep Original", "Tangent Planes"):
        assert expected in found
    assert any("Esc" in text for text in found)  # a progress hint
    assert any(text.startswith("Switch to Object Mode") for text in found)  # a poll message


def test_interface_strings_are_us_english():
    offenders = [f"{path}:{line}: {text!r}" for path, _, line, text in all_interface_strings() if BRITISH.search(text)]
    assert not offenders, "British spellings in interface strings:\n" + "\n".join(offenders)


def test_labels_are_title_case():
    offenders = [f"{path}:{line}: {text!r}" for path, kind, line, text in all_interface_strings()
                 if kind == "label" and not is_title_case(text)]
    assert not offenders, "Labels not in Title Case:\n" + "\n".join(offenders)


def test_tooltips_do_not_quote_the_paper():
    """A tooltip speaks to a user: equation numbers belong in comments and docstrings of the code."""
    offenders = [f"{path}:{line}: {text!r}" for path, kind, line, text in all_interface_strings()
                 if kind == "prose" and re.search(r"\b(eqs?\.|equation)\s*\(?\d", text, re.IGNORECASE)]
    assert not offenders, "Tooltips quoting equation numbers:\n" + "\n".join(offenders)


@pytest.mark.parametrize("text, british", [("Colour by", True), ("Analyse", True), ("normalised", True),
                                           ("grey", True), ("Color by", False), ("analyze", False),
                                           ("center", False), ("promise", False), ("Canceled", False)])
def test_spelling_pattern(text, british):
    assert bool(BRITISH.search(text)) == british


@pytest.mark.parametrize("label, title", [("Round Trip Check", True), ("Distance to Original", True),
                                          ("Non-Manifold Edges", True), ("Boundary loops", False),
                                          ("to Simplex", False), ("Max", True)])
def test_title_case_rule(label, title):
    assert is_title_case(label) == title


def test_manifest_names_the_license_and_a_copyright():
    manifest = tomllib.loads((ROOT / "blender_manifest.toml").read_text(encoding="utf-8"))
    assert manifest["license"] == ["SPDX:GPL-3.0-or-later"]
    assert re.fullmatch(r"\d{4}(-\d{4})? \S.*", manifest["copyright"][0])
    assert "website" not in manifest or not manifest["website"].startswith("https://github.com/simplex-dual/")
    license_text = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert license_text.split()[:5] == ["GNU", "GENERAL", "PUBLIC", "LICENSE", "Version"]
    assert "END OF TERMS AND CONDITIONS" in license_text and len(license_text.splitlines()) > 600


def spdx_tool():
    spec = importlib.util.spec_from_file_location("spdx_headers", ROOT / "tools" / "spdx_headers.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("before", [
    "",
    '"""Doc."""\nimport os\n',
    '#!/usr/bin/env python3\n"""Doc."""\n',
    "#!/usr/bin/env python3\n# -*- coding: utf-8 -*-\nx = 1\n",
    "# SPDX-FileCopyrightText: 2020 Someone\n\nx = 1\n",
    '"""Doc."""\r\nx = 1\r\n',
], ids=["empty", "docstring", "shebang", "encoding", "copyright-only", "crlf"])
def test_spdx_tool_adds_the_header_once(before):
    tool = spdx_tool()
    after = tool.with_header(before, "GPL-3.0-or-later", "2026 Simplex Dual developers")
    assert tool.with_header(after, "GPL-3.0-or-later", "2026 Simplex Dual developers") == after
    lines = after.splitlines()
    assert "# SPDX-License-Identifier: GPL-3.0-or-later" in lines[:6]
    assert sum("SPDX-FileCopyrightText" in line for line in lines) == 1
    if before.startswith("#!"):
        assert lines[0] == before.splitlines()[0]  # the shebang stays first
    if "coding" in before:
        assert lines[1] == "# -*- coding: utf-8 -*-"
    compile(after, "after.py", "exec")
    if '"""Doc."""' in before:
        assert ast.get_docstring(ast.parse(after)) == "Doc."  # still the module docstring

    def content(text):  # the lines besides the header and blank lines
        return [line for line in text.splitlines() if line.strip() and "SPDX" not in line and line != "#"]

    assert content(after) == content(before)


def test_spdx_tool_reads_the_manifest_and_finds_every_kind_of_file():
    tool = spdx_tool()
    assert tool.manifest_terms() == ("GPL-3.0-or-later", "2026 Simplex Dual developers")
    files = {path.relative_to(ROOT).parts[0] for path in tool.python_files()}
    assert {"__init__.py", "core", "operators", "ui", "blender", "batch", "tests", "tools", "benchmarks"} <= files
    assert not any(part.startswith(".venv") for path in tool.python_files() for part in path.parts)
