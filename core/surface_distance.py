"""Metro-style surface distance (Cignoni et al. 1998): sample surface A, measure to B.

The nearest-point query is not here: pass the distances of the samples to
:func:`distance_summary` (the Blender layer uses ``mathutils.bvhtree``).
"""

import numpy as np

from .geometry import norm, triangle_cross

DEFAULT_SAMPLES_PER_TRIANGLE = 10
MIN_SAMPLES = 100_000


def bounding_box_diagonal(points):
    """Length of the axis-aligned bounding box diagonal of (n, 3) points."""
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def sample_surface(V, F, n_samples=None, seed=0):
    """Area-uniform random points on triangles (m, 3) over vertices (n, 3).

    Default count: max(10 m, 100 000). Stratified by triangle (each gets its share of
    the area, rounded stochastically) so small meshes are still covered evenly.
    Returns (s, 3) float64 points and (s,) int64 triangle index of each.
    """
    m = F.shape[0]
    n_samples = max(DEFAULT_SAMPLES_PER_TRIANGLE * m, MIN_SAMPLES) if n_samples is None else int(n_samples)
    rng = np.random.default_rng(seed)
    area = 0.5 * norm(triangle_cross(np.ascontiguousarray(V.T), F))
    total = area.sum()
    if total <= 0:
        return V[F[:, 0]].copy(), np.arange(m)
    expected = area * (n_samples / total)
    count = np.floor(expected + rng.random(m)).astype(np.int64)
    triangle = np.repeat(np.arange(m), count)
    u, v = rng.random(triangle.size), rng.random(triangle.size)
    flip = u + v > 1.0
    u[flip], v[flip] = 1.0 - u[flip], 1.0 - v[flip]
    a, b, c = (V[F[triangle, k]] for k in range(3))
    return a + u[:, None] * (b - a) + v[:, None] * (c - a), triangle


def distance_summary(face_sample_distances, vertex_distances, diagonal):
    """min / max / mean / rms as ratios of ``diagonal``.

    Mean and RMS estimate the area integrals of the paper's Table 1 from the
    area-uniform face samples; min and max also include A's vertices.
    """
    d = np.asarray(face_sample_distances, dtype=np.float64)
    every = np.concatenate([d, np.asarray(vertex_distances, dtype=np.float64)])
    return {
        "min": float(every.min() / diagonal),
        "max": float(every.max() / diagonal),
        "mean": float(d.mean() / diagonal),
        "rms": float(np.sqrt(np.mean(d * d)) / diagonal),
        "samples": int(every.size),
        "diagonal": float(diagonal),
    }


def fan_triangles(corner_verts, face_offsets):
    """(t, 3) triangles fanning every polygon from its first corner (for sampling polygons)."""
    sizes = np.diff(face_offsets)
    first = np.repeat(face_offsets[:-1], sizes - 2)
    step = np.arange(first.size) - np.repeat(np.cumsum(sizes - 2) - (sizes - 2), sizes - 2)
    return np.stack([corner_verts[first], corner_verts[first + step + 1], corner_verts[first + step + 2]], axis=1)


def point_to_point_error(A, B, diagonal):
    """Mean |A_i - B_i| / diagonal of corresponding points (n, 3): the paper's Figure 6 measure."""
    return float(np.linalg.norm(A - B, axis=1).mean() / diagonal)
