# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""A conversion result's link to its source object: a real ID pointer, not a name.

The pointer lives in ``Object.simplex_dual`` (the :class:`..ui.properties.SimplexDualObject`
property group that the interface registers), so it survives renames of either object,
undo restores it like any other property, and deleting the source leaves ``None``
(Blender clears pointers to removed IDs). The custom properties the result also carries
(``simplex_dual_source`` and friends, the names written to files by the batch command)
stay as a readable record of how the result was made; only results of version 0.1.0,
which have no pointer, are resolved through the name (:func:`source_of`).
"""

import bpy


def link_source(result, source, settings):
    """Record on ``result`` that it was converted from ``source`` with ``settings``.

    ``settings``: what repeats the conversion (``operators.update``): ``direction``
    (``"to_simplex"``/``"to_triangles"``), ``method`` (core spelling, e.g.
    ``"tangent_planes"``), ``w``, ``refine``, ``use_evaluated``; each is stored as the custom
    property ``simplex_dual_<key>``, with ``simplex_dual_source`` (the source's name at
    conversion time) and, where the interface registered it, the pointer
    ``result.simplex_dual.source``. ``source`` may be removed afterwards (Replace Original):
    the pointer then reads ``None``.
    """
    if hasattr(result, "simplex_dual"):  # the pointer property the interface registers
        result.simplex_dual.source = source
        result.simplex_dual.linked = True
    result["simplex_dual_source"] = source.name
    for key, value in settings.items():
        result[f"simplex_dual_{key}"] = value


def source_of(result):
    """The object ``result`` was converted from, or None (not a result, or its source was deleted).

    A result made before the pointer existed (version 0.1.0) carries only its source's
    name: that name is looked up, which finds the source unless it was renamed since.
    """
    if result is None or not hasattr(result, "simplex_dual"):
        return None
    if result.simplex_dual.source is not None:
        return result.simplex_dual.source
    if is_linked(result):
        return None  # linked once, and the source was deleted since
    return bpy.data.objects.get(result.get("simplex_dual_source", ""))


def is_linked(result):
    """True when ``result`` was given a pointer by :func:`link_source` (even if its source is gone)."""
    return bool(result.simplex_dual.linked)
