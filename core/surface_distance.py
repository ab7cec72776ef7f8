"""Metro's surface distance (Cignoni et al. 1998): sample surface A, measure to B.

Two sample sets, both from :func:`distance_summary` to a min / max / mean / RMS:

* ``metro`` (default): what the Metro tool does with its default options, the tool
  behind the paper's Table 1: every vertex, points along every edge, points on the
  faces, all weighted alike (:func:`metro_samples`);
* ``area``: area-uniform points only, an unbiased estimate of the area integrals with
  which the paper *defines* mean and RMS (:func:`sample_surface`).

The nearest-point query is not here: the Blender layer uses ``mathutils.bvhtree``.
"""

import numpy as np

from .geometry import norm, triangle_cross

METRO = "metro"
AREA = "area"
SAMPLINGS = (METRO, AREA)
METRO_SAMPLES_PER_FACE = 10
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
    return uniform_points(V, F, triangle, rng), triangle


def uniform_points(V, F, triangle, rng):
    """(s, 3) one uniform random point on each listed triangle (s,) of F over V."""
    u, v = rng.random(triangle.size), rng.random(triangle.size)
    flip = u + v > 1.0
    u[flip], v[flip] = 1.0 - u[flip], 1.0 - v[flip]
    a, b, c = (V[F[triangle, k]] for k in range(3))
    return a + u[:, None] * (b - a) + v[:, None] * (c - a)


def carried_counts(expected):
    """Integer counts (k,) from expected (k,) counts, each remainder carried to the next."""
    return np.diff(np.floor(np.cumsum(expected)), prepend=0.0).astype(np.int64)


def metro_samples(V, F, n_samples, seed=0):
    """Metro's samples of triangles F (m, 3) over V (n, 3): ((s, 3) points, v).

    As Metro 4 with default options (vcglib apps/metro, whose default budget is
    ``METRO_SAMPLES_PER_FACE`` times the larger face count of the two meshes): the
    budget goes first to the v vertices used by a face (the first v points, ascending
    index), then to points evenly spaced inside every edge (per unit length, the square
    root of the per-area density of what is left), then to the faces (per-area density
    of the rest, less the vertex count once more, as Metro computes it); counts carry
    their remainders from one element to the next. Face points are uniform random
    (Metro's Monte Carlo mode; its default mode puts the same number on a grid).
    """
    rng = np.random.default_rng(seed)
    vertices = np.flatnonzero(np.bincount(F.ravel(), minlength=V.shape[0]))
    area = 0.5 * norm(triangle_cross(np.ascontiguousarray(V.T), F))
    total_area = area.sum()
    left = max(int(n_samples) - vertices.size, 0)
    if total_area <= 0 or left == 0:
        return V[vertices], vertices.size
    edges = np.unique(np.sort(F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1), axis=0)
    start, step = V[edges[:, 0]], V[edges[:, 1]] - V[edges[:, 0]]
    per_edge = carried_counts(np.linalg.norm(step, axis=1) * np.sqrt(left / total_area))
    edge = np.repeat(np.arange(len(edges)), per_edge)
    rank = np.arange(edge.size) - np.repeat(np.cumsum(per_edge) - per_edge, per_edge) + 1   # 1 … count
    on_edges = start[edge] + step[edge] * (rank / (per_edge[edge] + 1))[:, None]
    left = max(left - vertices.size - edge.size, 0)  # Metro subtracts its vertex samples twice; so do we
    triangle = np.repeat(np.arange(len(F)), carried_counts(area * (left / total_area)))
    return np.concatenate([V[vertices], on_edges, uniform_points(V, F, triangle, rng)]), vertices.size


def distance_summary(distances, diagonal, extremes=()):
    """min / max / mean / rms of sample ``distances`` as ratios of ``diagonal``.

    Mean and RMS weigh every sample alike; ``extremes`` (e.g. the vertices of the
    ``area`` sampling) count in min and max only.
    """
    d = np.asarray(distances, dtype=np.float64)
    every = np.concatenate([d, np.asarray(extremes, dtype=np.float64)])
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
