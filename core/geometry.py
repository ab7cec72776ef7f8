# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Small vectorised geometry helpers.

Hot paths store vectors *components first*: (3, ...) arrays, so that every operation
is a contiguous elementwise one (2-4x faster in numpy than (..., 3) rows).

Precision follows the positions given, as numpy's own arithmetic does: float32 positions
(what Blender holds) are computed in float32, anything else in float64
(:func:`working_dtype`). At 327,680 triangles the point functions are bound by their
random gathers and elementwise passes, and float32 halves the bytes of both.
"""

import numpy as np

CHUNK = 16384  # elements per block: keeps a block's (CHUNK,) float64 rows in cache


def working_dtype(array):
    """float32 for a float32 array, float64 for anything else (float64, integers, lists)."""
    return np.dtype(np.float32) if np.asarray(array).dtype == np.float32 else np.dtype(np.float64)


def local_frame(points):
    """(origin (3,), scale, (3, n) local positions) of (n, 3) float32 ``points``: local = (points - origin) * scale.

    origin: the bounding box's center; scale: the power of two bringing its largest extent
    to [1, 2). Float32 arithmetic on coordinates errs by ulp(|x|): a mesh far from the world
    origin would lose precision relative to its own size. Relative to its center each
    coordinate is one correctly rounded subtraction away, at most ulp(diagonal) / 2, so the
    float32 computations err by a few 1e-8 of the diagonal wherever the mesh sits. The
    scaling is exact (a power of two) and keeps squared areas clear of float32's underflow
    and overflow (a mesh 1e-12 across lost its normals, one 1e12 across overflowed to NaN).
    The result is components first; the extremes are taken along its contiguous rows (on the
    (n, 3) rows ``min(axis=0)`` is a strided reduction, 10x slower: 17 ms at 327,680 points).
    Undo with :func:`global_frame`.
    """
    local = np.array(points.T, order="C")           # a copy always: it is modified in place below
    if local.size == 0:                              # no points: nothing to move (min of nothing raises)
        return np.zeros(3, points.dtype), 1.0, local
    low, high = local.min(axis=1).astype(np.float64), local.max(axis=1).astype(np.float64)
    origin = (0.5 * (low + high)).astype(points.dtype)
    extent = float((high - low).max())
    scale = 2.0 ** np.clip(-np.floor(np.log2(extent)), -120, 120) if extent > 0 else 1.0   # float32-representable
    local -= origin[:, None]
    local *= local.dtype.type(scale)
    return origin, scale, local


def working_frame(points):
    """(origin or None, scale, (3, n) positions components first) of (n, 3) ``points``, as the point
    functions compute: float32 in :func:`local_frame`, anything else as float64, unmoved (origin None)."""
    points = np.asarray(points)
    if points.dtype == np.float32:
        return local_frame(points)
    return None, 1.0, np.ascontiguousarray(points.T, dtype=np.float64)


def global_frame(local, origin, scale):
    """Positions (3, f) of :func:`local_frame`'s local ones, in place: local / scale + origin."""
    local *= local.dtype.type(1.0 / scale)             # exact: a power of two
    local += origin[:, None]
    return local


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
    In the precision of Vt (:func:`working_dtype`), sums per vertex included.
    """
    dtype = working_dtype(Vt)
    corners = np.ascontiguousarray(F.T, dtype=np.intp)   # (3 corners, m); intp: bincount would copy int32 4 times
    m = corners.shape[1]
    # In Vt's precision: bincount widens float32 weights exactly, and writing float32 products into
    # a float64 buffer is a casting pass (0.93x the time this way at 327,680 triangles, bit-identical).
    weighted = np.empty((3, 3, m), dtype)                  # (component, corner, triangle): normal * angle
    double_area = np.empty(m, dtype)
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
    flat = corners.ravel()                                 # one sum per component over all corners
    # The area of each triangle at its 3 corners goes in the buffer of weighted once its normal
    # components are summed: the same weights as np.tile(double_area, 3) without another (3m,)
    # array at the conversion's peak.
    areas = weighted[0].reshape(3, m)
    if dtype == np.float64:    # np.bincount: float64 sums (the reference path, bit-identical since issue 2)
        normals = np.empty((3, n_vertices))
        for c in range(3):
            normals[c] = np.bincount(flat, weights=weighted[c].ravel(), minlength=n_vertices)
        areas[:] = double_area
        return normalize(normals), 0.5 * np.bincount(flat, weights=areas.ravel(), minlength=n_vertices)
    # float32: summed in float32 by np.add.at (bincount widens every weight to float64 and back:
    # 0.78x vertex_normals this way at 327,680 triangles, measured). A vertex sums a handful of
    # terms, so the sums err by a few float32 steps: 1.2e-7 in the normals, 2e-7 relative in the
    # areas against the float64 sums (within the float32 path's bound, tests/core/test_float32_path.py).
    normals = np.zeros((3, n_vertices), dtype)
    for c in range(3):
        np.add.at(normals[c], flat, weighted[c].ravel())
    areas[:] = double_area
    incident_area = np.zeros(n_vertices, dtype)
    np.add.at(incident_area, flat, areas.ravel())
    incident_area *= dtype.type(0.5)
    return normalize(normals), incident_area
