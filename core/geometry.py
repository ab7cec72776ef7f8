"""Small vectorised geometry helpers on (n, 3) float64 arrays."""

import numpy as np


def norm(vectors):
    """(..., 3) -> (...,) Euclidean length."""
    return np.sqrt(np.einsum("...i,...i->...", vectors, vectors))


def normalize(vectors, *, tiny=0.0):
    """(..., 3) unit vectors; vectors no longer than ``tiny`` become zero (never NaN)."""
    length = norm(vectors)
    safe = np.where(length > tiny, length, np.inf)
    return vectors / safe[..., None]


def scatter_sum(index, values, size):
    """Sum rows of ``values`` (k,) or (k, d) into ``size`` bins given by ``index`` (k,)."""
    if values.ndim == 1:
        return np.bincount(index, weights=values, minlength=size)
    return np.stack([np.bincount(index, weights=values[:, j], minlength=size)
                     for j in range(values.shape[1])], axis=1)


def triangle_areas_and_normals(V, F):
    """Per-triangle area (m,) and unit normal (m, 3); degenerate triangles get a zero normal."""
    cross = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    double_area = norm(cross)
    return 0.5 * double_area, normalize(cross)


def vertex_normals(V, F, n_vertices):
    """Angle-weighted vertex normals (paper eq. 21), (n, 3) unit or zero.

    Each triangle's unit normal is weighted by its interior angle at the vertex.
    Returns (normals, incident_area (n,)), the area summed over incident triangles (eq. 22).
    """
    area, face_normal = triangle_areas_and_normals(V, F)
    corners = V[F]                                    # (m, 3, 3)
    to_next = np.roll(corners, -1, axis=1) - corners  # edge leaving each corner
    to_prev = np.roll(corners, 1, axis=1) - corners
    angle = np.arctan2(norm(np.cross(to_next, to_prev)),
                       np.einsum("ijk,ijk->ij", to_next, to_prev))  # (m, 3)
    weighted = (angle[:, :, None] * face_normal[:, None, :]).reshape(-1, 3)
    index = F.ravel()
    normals = normalize(scatter_sum(index, weighted, n_vertices))
    incident_area = np.bincount(index, weights=np.repeat(area, 3), minlength=n_vertices)
    return normals, incident_area


def circumradius(a, b, c):
    """Circumradius (n,) of triangles with vertices (n, 3) a, b, c; inf when degenerate."""
    ab, bc, ca = norm(b - a), norm(c - b), norm(a - c)
    double_area = norm(np.cross(b - a, c - a))
    with np.errstate(divide="ignore", invalid="ignore"):
        r = ab * bc * ca / (2.0 * double_area)
    return np.where(double_area > 0, r, np.inf)
