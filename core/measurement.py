# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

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

from dataclasses import dataclass

import numpy as np

from .dual_geometry import TANGENT_PLANES, simplex_points, triangulation_points
from .dual_topology import DualTopology
from .geometry import norm, triangle_cross
from .nearest import CorrespondingSurface
from .refine import refine_triangulation
from .tangent_planes import DEFAULT_W
from .topology import face_offsets_of_triangles

METRO = "metro"
AREA = "area"
SAMPLINGS = (METRO, AREA)
METRO_SAMPLES_PER_FACE = 10
DEFAULT_SAMPLES_PER_TRIANGLE = 10
MIN_SAMPLES = 100_000


def bounding_box_diagonal(points):
    """Length of the axis-aligned bounding box diagonal of (n, 3) finite points; 0.0 for none.

    Scale-free: the extent is taken as max/2 - min/2 (no overflow at 1e308) and its length
    as s * |extent / s| with s its largest component (no overflow or underflow of the
    squares at 1e±200), so only a diagonal beyond the largest float is inf.
    """
    points = np.asarray(points, dtype=np.float64)
    if points.size == 0:
        return 0.0
    half_extent = points.max(axis=0) * 0.5 - points.min(axis=0) * 0.5
    largest = float(half_extent.max())
    if largest == 0.0:
        return 0.0
    return float(2.0 * largest * np.sqrt(np.sum((half_extent / largest) ** 2)))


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


@dataclass(frozen=True)
class MetroSamples:
    """Metro's samples of a triangulation and where each was taken (see :func:`metro_sample_sites`).

    The samples, in Metro's order: the v vertex samples at ``vertices`` (v,); the e edge
    samples, ``edge_of_sample`` (e,) indexing the unique ``edges`` (k, 2), spaced evenly
    inside each edge (``edge_counts`` (k,) per edge); the f face samples ``face_points``
    (f, 3) on ``triangle_of_sample`` (f,). Edge samples are made on demand, a block at a
    time (:meth:`edge_points`): at 10 samples per face most samples lie on edges, and a
    1.3M-triangle mesh would otherwise hold 10M points at once.
    """

    vertex_points: np.ndarray
    vertices: np.ndarray
    edge_start: np.ndarray
    edge_step: np.ndarray
    edges: np.ndarray
    edge_counts: np.ndarray
    edge_of_sample: np.ndarray
    face_points: np.ndarray
    triangle_of_sample: np.ndarray

    @property
    def n_vertices(self):
        return self.vertices.size

    @property
    def n_edge_samples(self):
        return self.edge_of_sample.size

    def edge_points(self, block=slice(None)):
        """(e_block, 3) the edge samples of ``block`` (a slice of the edge samples)."""
        edge = self.edge_of_sample[block]
        first = np.cumsum(self.edge_counts) - self.edge_counts
        rank = np.arange(self.n_edge_samples)[block] - first[edge] + 1               # 1 … count
        return self.edge_start[edge] + self.edge_step[edge] * (rank / (self.edge_counts[edge] + 1))[:, None]

    @property
    def points(self):
        """(s, 3) every sample, in Metro's order (made at once: for small meshes and the BVH path)."""
        return np.concatenate([self.vertex_points, self.edge_points(), self.face_points])


def metro_sample_sites(V, F, n_samples, seed=0):
    """Metro's samples of triangles F (m, 3) over V (n, 3), with where each was taken.

    As Metro 4 with default options (vcglib apps/metro, whose default budget is
    ``METRO_SAMPLES_PER_FACE`` times the larger face count of the two meshes): the
    budget goes first to the v vertices used by a face (the first v points, ascending
    index), then to points evenly spaced inside every edge (per unit length, the square
    root of the per-area density of what is left), then to the faces (per-area density
    of the rest, less the vertex count once more, as Metro computes it); counts carry
    their remainders from one element to the next. Face points are uniform random
    (Metro's Monte Carlo mode; its default mode puts the same number on a grid).
    Returns :class:`MetroSamples`.
    """
    rng = np.random.default_rng(seed)
    vertices = np.flatnonzero(np.bincount(F.ravel(), minlength=V.shape[0]))
    area = 0.5 * norm(triangle_cross(np.ascontiguousarray(V.T), F))
    total_area = area.sum()
    left = max(int(n_samples) - vertices.size, 0)
    if total_area <= 0 or left == 0:
        none, no_points = np.zeros(0, dtype=np.int64), np.zeros((0, 3))
        return MetroSamples(V[vertices], vertices, no_points, no_points, np.zeros((0, 2), np.int64), none, none,
                            no_points, none)
    # Unique edges in (u, v) order, u < v, as one integer key each (np.unique on rows sorts
    # pairs lexicographically, several times slower).
    pairs = F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    n = np.int64(V.shape[0])
    keys = np.unique(np.minimum(pairs[:, 0], pairs[:, 1]).astype(np.int64) * n + np.maximum(pairs[:, 0], pairs[:, 1]))
    edges = np.stack([keys // n, keys % n], axis=1)
    start, step = V[edges[:, 0]], V[edges[:, 1]] - V[edges[:, 0]]
    per_edge = carried_counts(np.linalg.norm(step, axis=1) * np.sqrt(left / total_area))
    edge = np.repeat(np.arange(len(edges)), per_edge)
    left = max(left - vertices.size - edge.size, 0)  # Metro subtracts its vertex samples twice; so do we
    triangle = np.repeat(np.arange(len(F)), carried_counts(area * (left / total_area)))
    return MetroSamples(V[vertices], vertices, start, step, edges, per_edge, edge,
                        uniform_points(V, F, triangle, rng), triangle)


def metro_samples(V, F, n_samples, seed=0):
    """Metro's samples of triangles F (m, 3) over V (n, 3): ((s, 3) points, v), the first v at
    the vertices; see :func:`metro_sample_sites`."""
    sites = metro_sample_sites(V, F, n_samples, seed)
    return sites.points, sites.n_vertices


def distance_summary(distances, diagonal, extremes=()):
    """min / max / mean / rms of sample ``distances`` as ratios of ``diagonal``.

    Mean and RMS weigh every sample alike; ``extremes`` (e.g. the vertices of the
    ``area`` sampling) count in min and max only. Every distance is divided by the
    diagonal first, so the squares of the RMS neither overflow (1e30) nor underflow
    (1e-30): the ratios are the same at any finite scale. Refuses a zero or non-finite
    diagonal (MeshError ``zero_size``): distances relative to it mean nothing.
    """
    if not (np.isfinite(diagonal) and diagonal > 0):
        from .errors import MeshError

        raise MeshError("zero_size", f"the mesh's bounding-box diagonal is {diagonal}, so distances relative "
                        f"to it are undefined")
    ratio = np.asarray(distances, dtype=np.float64) / diagonal
    every = np.concatenate([ratio, np.asarray(extremes, dtype=np.float64) / diagonal])
    return {
        "min": float(every.min()),
        "max": float(every.max()),
        "mean": float(ratio.mean()),
        "rms": float(np.sqrt(np.mean(ratio * ratio))),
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


def same_connectivity(A, B):
    """Whether surfaces A and B, each (points, corner_verts, face_offsets), share faces and vertex count."""
    return (len(A[0]) == len(B[0]) and np.array_equal(A[1], B[1]) and np.array_equal(A[2], B[2]))


def surface_distance(A, B, distance_to_b=None, n_samples=None, seed=0, sampling=METRO, progress=None, local=None):
    """Distance from surface A to surface B, each (points, corner_verts, face_offsets).

    ``distance_to_b``: callable, (s, 3) points -> (s,) distances to surface B (the exact
    nearest-point query). When B shares A's faces (a round trip), the samples are
    searched locally around where they were taken (:class:`.nearest.CorrespondingSurface`,
    no spatial tree) and ``distance_to_b`` answers only the few the local search cannot
    vouch for (without it they keep an upper bound); otherwise every sample goes to
    ``distance_to_b``, which is then required (``local=False`` forces that path). ``sampling``: ``METRO`` (the Metro tool's
    samples, default budget 10 per face of the larger mesh) or ``AREA`` (area-uniform;
    default max(10 per face of A, 100 000)). ``progress(done, total)``: called as blocks
    of samples are measured (local search). Returns the summary of
    :func:`distance_summary` (ratios of the bounding-box diagonal of A's face vertices)
    plus ``vertex_distances`` (n_A,), each A vertex's distance to B (NaN for A's loose
    vertices in the local search). Loose vertices of A are not sampled.
    """
    if sampling not in SAMPLINGS:
        raise ValueError(f"unknown sampling {sampling!r}; expected one of {', '.join(SAMPLINGS)}")
    VA = A[0]
    triangles, used = surface_points(A)
    diagonal = bounding_box_diagonal(VA[used])
    search = None  # the local search, where B shares A's faces
    if local is not False and same_connectivity(A, B):
        search = CorrespondingSurface(B[0], triangles, VA, distance_to_b, progress)
        vertex_d = np.full(len(VA), np.nan)
        vertex_d[used] = search.at_vertices(VA[used], np.flatnonzero(used))
    elif distance_to_b is None:
        raise ValueError("B does not share A's faces: a nearest-point query on B is needed")
    else:
        vertex_d = distance_to_b(VA)
    if sampling == METRO:
        budget = n_samples or METRO_SAMPLES_PER_FACE * max(len(triangles), int(np.sum(np.diff(B[2]) - 2)))
        sites = metro_sample_sites(VA, triangles, budget, seed)
        if search is None:
            rest_d = distance_to_b(np.concatenate([sites.edge_points(), sites.face_points]))
        else:
            rest_d = np.concatenate([search.on_edges(sites), search.on_triangles(sites.face_points,
                                                                                  sites.triangle_of_sample)])
        # Metro's first samples are A's vertices, whose distances are already known.
        summary = distance_summary(np.concatenate([vertex_d[used], rest_d]), diagonal)
    else:
        samples, triangle = sample_surface(VA, triangles, n_samples, seed)
        distances = distance_to_b(samples) if search is None else search.on_triangles(samples, triangle)
        summary = distance_summary(distances, diagonal, extremes=vertex_d[used])
    summary["sampling"] = sampling
    summary["vertex_distances"] = vertex_d
    return summary


def round_trip(V, F, method=TANGENT_PLANES, w=DEFAULT_W, topology=None, refine=0):
    """One cycle TM -> SM -> TM; returns (topology, V (N, 3), V_back (N, 3)) with loose vertices dropped.

    ``refine``: Gauss-Newton iterations of the way back (:func:`.refine.refine_triangulation`);
    0 is the paper's single pass.
    """
    topology = topology or DualTopology.from_triangles(F, V.shape[0])
    V = V[topology.source_vertex]
    P = simplex_points(V, topology, method, w)
    return topology, V, back_to_triangles(P, topology, method, w, refine)


def back_to_triangles(P, topology, method, w, refine):
    """triangulation_points(P), refined by ``refine`` Gauss-Newton iterations when refine > 0."""
    if refine:
        return refine_triangulation(P, topology, iterations=refine, method=method, w=w)[0]
    return triangulation_points(P, topology, method, w)


def round_trip_of_arrays(points, corner_verts, face_offsets, method=TANGENT_PLANES, w=DEFAULT_W, refine=0):
    """Convert a triangulation or a simplex mesh to its dual and back.

    Returns (original, back), each (points, corner_verts, face_offsets) with the same
    connectivity (loose vertices dropped), ready for :func:`surface_distance`.
    ``refine`` refines the to-triangles step (the way back from a triangulation, the way
    out from a simplex mesh), never the to-simplex one: see :func:`cycle_errors`.
    """
    sizes = np.diff(face_offsets)
    if (sizes == 3).all():
        topology, V, back = round_trip(points, corner_verts.reshape(-1, 3), method, w, refine=refine)
        faces = (topology.triangles.ravel(), face_offsets_of_triangles(topology.n_triangles))
        return (V, *faces), (back, *faces)
    topology = DualTopology.from_simplex(corner_verts, face_offsets, points.shape[0])
    V = back_to_triangles(points, topology, method, w, refine)
    back = simplex_points(V, topology, method, w)
    return (points, corner_verts, face_offsets), (back, corner_verts, face_offsets)


def cycle_errors(V, F, cycles, method=TANGENT_PLANES, w=DEFAULT_W, progress=None, refine=0):
    """The paper's chain TM1 -> SM1 -> TM2 -> …: per-cycle point-to-point mean errors (Figure 6).

    Returns a list of {"cycle", "triangulation_error", "simplex_error"}: e_t compares
    TM(k+1) with TM1, e_s compares SM(k) with SM1, as fractions of their bounding-box
    diagonals. ``progress(k, n)`` is called after each cycle.
    ``refine``: Gauss-Newton iterations of every SM -> TM step. The TM -> SM step stays the
    exact forward map F: refining both would pair SM = G^-1(TM) with TM' = F^-1(SM), two
    inverses of different maps, and overshoot (measured on brain.ply with 3 plain
    iterations each: 8 % drift after 5 cycles, diverging after 15; docs/refine.md).
    """
    topology = DualTopology.from_triangles(F, V.shape[0])
    tm1 = V[topology.source_vertex]
    tm = tm1
    sm1 = None
    rows = []
    for k in range(1, cycles + 1):
        sm = simplex_points(tm, topology, method, w)
        sm1 = sm if sm1 is None else sm1
        tm = back_to_triangles(sm, topology, method, w, refine)
        rows.append({"cycle": k,
                     "triangulation_error": point_to_point_error(tm, tm1, bounding_box_diagonal(tm1)),
                     "simplex_error": point_to_point_error(sm, sm1, bounding_box_diagonal(sm1))})
        if progress:
            progress(k, cycles)
    return rows
