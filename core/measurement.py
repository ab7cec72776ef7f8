"""The measurement protocol: round trips, the paper's cycles, and Metro's surface distance.

Everything the paper's Table 1 and Figure 6 measure reads here, in one file:

* :func:`round_trip` / :func:`round_trip_of_arrays`: one cycle TM -> SM -> TM (or
  SM -> TM -> SM) on a fixed topology;
* :func:`cycle_errors`: the chain TM1 -> SM1 -> TM2 -> … with point-to-point errors
  (Figure 6);
* :func:`surface_distance`: Metro's distance from surface A to surface B (Cignoni
  et al. 1998; Table 1), from samples of A and a nearest-point query on B.

The nearest-point query is a callable, ``distance_to_b((s, 3) points) -> (s,)``: the
Blender layer passes one built on ``mathutils.bvhtree``, the tests a brute-force one,
so the protocol itself needs no Blender.

Two sample sets, both from :func:`distance_summary` to a min / max / mean / RMS:

* ``metro`` (default): what the Metro tool does with its default options, the tool
  behind the paper's Table 1: every vertex, points along every edge, points on the
  faces, all weighted alike (:func:`metro_samples`);
* ``area``: area-uniform points only, an unbiased estimate of the area integrals with
  which the paper *defines* mean and RMS (:func:`sample_surface`).

"""

import numpy as np

from .dual import TANGENT_PLANES, simplex_points, triangulation_points
from .dual_topology import DualTopology
from .geometry import norm, triangle_cross
from .tangent_planes import DEFAULT_W
from .topology import face_offsets_of_triangles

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


def surface_points(surface):
    """(triangles fanning its faces (t, 3), mask (n,) of the points some face uses) of a surface."""
    points, corner_verts, face_offsets = surface
    used = np.zeros(len(points), dtype=bool)
    used[corner_verts] = True  # loose vertices are not on the surface
    return fan_triangles(corner_verts, face_offsets), used


def surface_distance(A, B, distance_to_b, n_samples=None, seed=0, sampling=METRO):
    """Distance from surface A to surface B, each (points, corner_verts, face_offsets).

    ``distance_to_b``: callable, (s, 3) points -> (s,) distances to surface B (the
    nearest-point query). ``sampling``: ``METRO`` (the Metro tool's samples, default
    budget 10 per face of the larger mesh) or ``AREA`` (area-uniform; default
    max(10 per face of A, 100 000)). Returns the summary of :func:`distance_summary`
    (ratios of the bounding-box diagonal of A's face vertices) plus ``vertex_distances``
    (n_A,), each A vertex's distance to B. Loose vertices of A are not sampled.
    """
    VA = A[0]
    triangles, used = surface_points(A)
    vertex_d = distance_to_b(VA)
    diagonal = bounding_box_diagonal(VA[used])
    if sampling == METRO:
        budget = n_samples or METRO_SAMPLES_PER_FACE * max(len(triangles), int(np.sum(np.diff(B[2]) - 2)))
        samples, n_vertices = metro_samples(VA, triangles, budget, seed)
        # Metro's first samples are A's vertices, whose distances are already known.
        distances = np.concatenate([vertex_d[used], distance_to_b(samples[n_vertices:])])
        summary = distance_summary(distances, diagonal)
    elif sampling == AREA:
        samples, _ = sample_surface(VA, triangles, n_samples, seed)
        summary = distance_summary(distance_to_b(samples), diagonal, extremes=vertex_d[used])
    else:
        raise ValueError(f"unknown sampling {sampling!r}; expected one of {', '.join(SAMPLINGS)}")
    summary["sampling"] = sampling
    summary["vertex_distances"] = vertex_d
    return summary


def round_trip(V, F, method=TANGENT_PLANES, w=DEFAULT_W, topology=None):
    """One cycle TM -> SM -> TM; returns (topology, V (N, 3), V_back (N, 3)) with loose vertices dropped."""
    topology = topology or DualTopology.from_triangles(F, V.shape[0])
    V = V[topology.source_vertex]
    return topology, V, triangulation_points(simplex_points(V, topology, method, w), topology, method, w)


def round_trip_of_arrays(points, corner_verts, face_offsets, method=TANGENT_PLANES, w=DEFAULT_W):
    """Convert a triangulation or a simplex mesh to its dual and back.

    Returns (original, back), each (points, corner_verts, face_offsets) with the same
    connectivity (loose vertices dropped), ready for :func:`surface_distance`.
    """
    sizes = np.diff(face_offsets)
    if (sizes == 3).all():
        topology, V, back = round_trip(points, corner_verts.reshape(-1, 3), method, w)
        faces = (topology.triangles.ravel(), face_offsets_of_triangles(topology.n_triangles))
        return (V, *faces), (back, *faces)
    topology = DualTopology.from_simplex(corner_verts, face_offsets, points.shape[0])
    V = triangulation_points(points, topology, method, w)
    back = simplex_points(V, topology, method, w)
    return (points, corner_verts, face_offsets), (back, corner_verts, face_offsets)


def cycle_errors(V, F, cycles, method=TANGENT_PLANES, w=DEFAULT_W, progress=None):
    """The paper's chain TM1 -> SM1 -> TM2 -> …: per-cycle point-to-point mean errors (Figure 6).

    Returns a list of {"cycle", "triangulation_error", "simplex_error"}: e_t compares
    TM(k+1) with TM1, e_s compares SM(k) with SM1, as fractions of their bounding-box
    diagonals. ``progress(k, n)`` is called after each cycle.
    """
    topology = DualTopology.from_triangles(F, V.shape[0])
    tm1 = V[topology.source_vertex]
    tm = tm1
    sm1 = None
    rows = []
    for k in range(1, cycles + 1):
        sm = simplex_points(tm, topology, method, w)
        sm1 = sm if sm1 is None else sm1
        tm = triangulation_points(sm, topology, method, w)
        rows.append({"cycle": k,
                     "triangulation_error": point_to_point_error(tm, tm1, bounding_box_diagonal(tm1)),
                     "simplex_error": point_to_point_error(sm, sm1, bounding_box_diagonal(sm1))})
        if progress:
            progress(k, cycles)
    return rows
