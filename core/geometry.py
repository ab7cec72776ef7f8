# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Small vectorised geometry helpers.

Hot paths store vectors *components first*: (3, ...) arrays, so that every operation
is a contiguous elementwise one (2-4x faster in numpy than (..., 3) rows).
"""

import numpy as np

CHUNK = 16384  # elements per block: keeps a block's (CHUNK,) float64 rows in cache


def chunks(n):
    """Slices covering ``range(n)``, CHUNK long: per-element work done block by block."""
    return (slice(s, min(s + CHUNK, n)) for s in range(0, n, CHUNK))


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


def triangle_cross(Vt, F):
    """(3, m) cross products (v1 - v0) x (v2 - v0) of triangles F (m, 3) over Vt (3, n)."""
    p = gather(Vt, F.T)                                   # (3, 3 corners, m)
    return cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])


def vertex_normals(Vt, F, n_vertices):
    """Angle-weighted vertex normals (paper eq. 21) and incident areas (eq. 22).

    Vt: (3, n) vertex positions; F: (m, 3) triangles.
    Returns (normals (3, n) unit or zero, incident_area (n,)): zero-area triangles add nothing.
    """
    corners = np.ascontiguousarray(F.T)                   # (3 corners, m)
    m = corners.shape[1]
    weighted = np.empty((3, 3, m))                         # (component, corner, triangle): normal * angle
    double_area = np.empty(m)
    for block in chunks(m):                                # per-triangle work in cache-sized blocks
        p0, p1, p2 = np.take(Vt, corners[:, block], axis=1).transpose(1, 0, 2)
        e0, e1, e2 = p1 - p0, p2 - p1, p0 - p2             # the edge leaving each corner
        face_cross = cross(e2, e0)                         # (p1 - p0) x (p2 - p0)
        area = norm(face_cross)
        double_area[block] = area
        face_normal = face_cross / np.where(area > 0, area, np.inf)
        # At every corner |e_out x e_in| is twice the triangle's area: one norm serves all three.
        for k, (leaving, entering) in enumerate(((e0, e2), (e1, e0), (e2, e1))):
            np.multiply(face_normal, np.arctan2(area, -dot(leaving, entering)), out=weighted[:, k, block])
    flat = corners.ravel()                                 # one bincount per component over all corners
    normals = np.empty((3, n_vertices))
    for c in range(3):
        normals[c] = np.bincount(flat, weights=weighted[c].ravel(), minlength=n_vertices)
    # The area of each triangle at its 3 corners, in the buffer of weighted (done with): the same
    # weights as np.tile(double_area, 3) without another (3m,) array at the conversion's peak.
    areas = weighted[0].reshape(3, m)
    areas[:] = double_area
    incident_area = np.bincount(flat, weights=areas.ravel(), minlength=n_vertices)
    return normalize(normals), 0.5 * incident_area
