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


def refuse_if(mask_or_indices, kind, what, domain="VERT", *, pairs=None):
    """Raise :class:`MeshError` when any element is flagged.

    ``mask_or_indices``: a boolean mask or an index array of offending elements.
    ``what``: the sentence body, e.g. ``"edges shared by more than two faces"``;
    the count and the first few indices are appended.
    ``pairs``: for edges, an (e, 2) array giving each flagged element's vertex pair.
    """
    arr = np.asarray(mask_or_indices)
    idx = np.flatnonzero(arr) if arr.dtype == bool else arr.astype(np.int64).ravel()
    if idx.size == 0:
        return
    shown = pairs[idx] if pairs is not None else idx
    preview = ", ".join(str(tuple(x) if np.ndim(x) else int(x)) for x in shown[:5])
    more = ", …" if idx.size > 5 else ""
    raise MeshError(kind, f"{idx.size} {what} ({preview}{more})",
                    shown if pairs is not None else idx, domain)
