# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The one exception type the core raises for input it cannot convert."""

import numpy as np


class MeshError(ValueError):
    """A mesh that fails validation.

    Attributes:
        kind: short machine-readable name of the problem, e.g. ``"non_manifold_edges"``.
        domain: ``"VERT"``, ``"EDGE"`` or ``"FACE"``: what ``indices`` index.
        indices: (k,) int64, the offending elements (so a UI can select them).
            Edges are given as vertex pairs, shape (k, 2), when ``domain == "EDGE"``.
    """

    def __init__(self, kind, message, indices=(), domain="VERT"):
        super().__init__(message)
        self.kind = kind
        self.domain = domain
        self.indices = np.asarray(indices, dtype=np.int64)


def _refuse(kind, what, shown, domain):
    preview = ", ".join(str(tuple(int(v) for v in x)) if np.ndim(x) else str(int(x)) for x in shown[:5])
    more = ", …" if len(shown) > 5 else ""
    raise MeshError(kind, f"{what} ({len(shown)}: {preview}{more})", shown, domain)


def refuse_if(mask_or_indices, kind, what, domain="VERT"):
    """Raise :class:`MeshError` when any element is flagged.

    ``mask_or_indices``: a boolean mask or an index array of offending elements.
    ``what``: the sentence body, e.g. ``"vertices where separate fans of faces meet"``;
    the count and the first few indices are added.
    """
    arr = np.asarray(mask_or_indices)
    idx = np.flatnonzero(arr) if arr.dtype == bool else arr.astype(np.int64).ravel()
    if idx.size:
        _refuse(kind, what, idx, domain)


def refuse_edges(pairs, kind, what):
    """Raise :class:`MeshError` (domain ``"EDGE"``) when ``pairs`` (k, 2) vertex pairs is not empty."""
    if len(pairs):
        _refuse(kind, what, np.asarray(pairs, dtype=np.int64), "EDGE")
