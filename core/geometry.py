"""Small vectorised geometry helpers.

Hot paths store vectors *components first*: (3, ...) arrays, so that every operation
is a contiguous elementwise one (2-4x faster in numpy than (..., 3) rows).
"""

import numpy as np


def gather(vectors, index):
    """``vectors[:, index]`` for (3, n) arrays: np.take is ~3x faster than fancy indexing."""
    return np.take(vectors, index, axis=1)


def cross(a, b):
    """Cross product of (3, ...) arrays."""
    ax, ay, az = a
    bx, by, bz = b
    return np.stack([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])


def dot(a, b):
    """Dot product of (3, ...) arrays -> (...)."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a):
    """Length of (3, ...) vectors -> (...)."""
    return np.sqrt(dot(a, a))


def normalize(a):
    """(3, ...) unit vectors; zero vectors stay zero (never NaN)."""
    length = norm(a)
    return a / np.where(length > 0, length, np.inf)


def scatter_sum(index, values, size):
    """Sum ``values`` (k,) or (3, k) into ``size`` bins given by ``index`` (k,)."""
    if values.ndim == 1:
        return np.bincount(index, weights=values, minlength=size)
    return np.stack([np.bincount(index, weights=x, minlength=size) for x in values])


def triangle_cross(Vt, F):
    """(3, m) cross products (v1 - v0) x (v2 - v0) of triangles F (m, 3) over Vt (3, n)."""
    p = gather(Vt, F.T)                                   # (3, 3 corners, m)
    return cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])


def vertex_normals(Vt, F, n_vertices):
    """Angle-weighted vertex normals (paper eq. 21) and incident areas (eq. 22).

    Vt: (3, n) vertex positions; F: (m, 3) triangles.
    Returns (normals (3, n) unit or zero, incident_area (n,)): zero-area triangles add nothing.
    """
    p = gather(Vt, F.T)                                   # (3, 3 corners, m)
    edge = np.roll(p, -1, axis=1) - p                     # edge leaving each corner
    face_cross = cross(edge[:, 0], -edge[:, 2])
    double_area = norm(face_cross)
    # At every corner |e_out x e_in| is twice the triangle's area: one norm serves all three.
    angle = np.arctan2(double_area, -dot(edge, np.roll(edge, 1, axis=1)))   # (3 corners, m)
    face_normal = face_cross / np.where(double_area > 0, double_area, np.inf)
    index = F.T.ravel()
    weighted = (face_normal[:, None, :] * angle).reshape(3, -1)
    normals = normalize(scatter_sum(index, weighted, n_vertices))
    incident_area = np.bincount(index, weights=np.repeat(0.5 * double_area, 3), minlength=n_vertices)
    return normals, incident_area
