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
  et al. 1998; Table 1), from samples of A and a nearest-point query on B; with
  ``measured`` (the Round Trip Check, :data:`CHECK_SAMPLES`), a part of the samples
  standing for the rest, the same max.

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
from .nearest import CorrespondingSurface, blocks
from .refine import refine_triangulation
from .tangent_planes import DEFAULT_W
from .topology import face_offsets_of_triangles

METRO = "metro"
AREA = "area"
SAMPLINGS = (METRO, AREA)
METRO_SAMPLES_PER_FACE = 10
DEFAULT_SAMPLES_PER_TRIANGLE = 10
MIN_SAMPLES = 100_000
# The Round Trip Check's budget (``measured`` of :func:`surface_distance`): every vertex sample,
# every sample of the edges and triangles that could hold the max, and one in every k of
# Metro's other edge and face samples, about this many, each weighing the k it stands for.
# Against the full measurement (benchmarks/round_trip_check.py: Blender's icosphere at 327,680
# triangles, a torus, bunny, horse, armadillo, both methods): max equal, mean and RMS within
# 0.4 % (within 1.8 % at 20,000); at 327,680 triangles 0.8 s instead of 2.2 s. Meshes under about
# 30,000 triangles have fewer samples than this: they are measured in full.
CHECK_SAMPLES = 250_000
QUERY_BLOCK = 1 << 16  # samples per call of the nearest-point query on the general path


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
    return folded_points(V, F, triangle, rng.random(triangle.size), rng.random(triangle.size))


def folded_points(V, F, triangle, u, v):
    """(s, 3) the points of triangles (s,) of F over V at (s,) uniform draws u, v in [0, 1)
    (a draw beyond the diagonal u + v = 1 folded back inside); ``u``, ``v`` are overwritten."""
    flip = u + v > 1.0
    u[flip], v[flip] = 1.0 - u[flip], 1.0 - v[flip]
    # A block at a time into one array (each point is its own): the corners of every point at
    # once were three (s, 3) arrays and their differences, 2 GB at 13M area samples.
    points = np.empty((triangle.size, 3), dtype=np.result_type(V, u, v))
    for block in blocks(triangle.size, QUERY_BLOCK):
        a, b, c = (V[F[triangle[block], k]] for k in range(3))
        points[block] = a + u[block, None] * (b - a) + v[block, None] * (c - a)
    return points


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

    Subsampled (``measured`` in :func:`metro_sample_sites`): some of Metro's edge and face
    samples only, each where the full set has it; ``edge_sample`` (e,) / ``face_sample`` (f,)
    the rank of each among all of Metro's edge / face samples, ``edge_weight`` (e,) /
    ``face_weight`` (f,) how many of Metro's each stands for (1 or about k); the vertex
    samples are all there.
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
    edge_sample: np.ndarray = None
    edge_weight: np.ndarray = None
    face_sample: np.ndarray = None
    face_weight: np.ndarray = None

    @property
    def n_vertices(self):
        return self.vertices.size

    @property
    def n_edge_samples(self):
        return self.edge_of_sample.size

    @property
    def subsampled(self):
        """Whether only some of Metro's edge and face samples are here (``edge_sample`` is set)."""
        return self.edge_sample is not None

    def __post_init__(self):
        # Where each edge's samples begin in Metro's edge sequence (k,): once, not once a block
        # (a cumulative sum of every edge's count per block was 0.5 s at 1.3M triangles).
        object.__setattr__(self, "_edge_first", np.cumsum(self.edge_counts) - self.edge_counts)

    def edge_points(self, block=slice(None)):
        """(e_block, 3) the edge samples of ``block`` (a slice of the edge samples)."""
        return self.edge_points_transposed(block).T

    def edge_points_transposed(self, block=slice(None)):
        """(3, e_block) the edge samples of ``block``, coordinate rows (C-contiguous: what the
        local search computes with; :meth:`edge_points` is its transpose, value for value)."""
        edge = self.edge_of_sample[block]
        if self.edge_sample is None:
            index = np.arange(*block.indices(self.n_edge_samples))          # this block's ranks only
        else:
            index = self.edge_sample[block]
        rank = index - self._edge_first[edge] + 1                                     # 1 … count
        fraction = rank / (self.edge_counts[edge] + 1)
        # start + step * fraction, coordinate by coordinate: the same products and sums as on
        # (e, 3) rows, made in the layout the search reads.
        return np.take(self.edge_start.T, edge, axis=1) + np.take(self.edge_step.T, edge, axis=1) * fraction

    def weights(self, measured_vertices):
        """(s,) how many of Metro's samples each sample stands for, in the order vertices (the
        first ``measured_vertices``, weight 1), edges, faces; None when every sample is here."""
        if not self.subsampled:
            return None
        return np.concatenate([np.ones(measured_vertices), self.edge_weight, self.face_weight])

    @property
    def points(self):
        """(s, 3) every sample, in Metro's order (made at once: for small meshes and the BVH path)."""
        return np.concatenate([self.vertex_points, self.edge_points(), self.face_points])


def kept_samples(counts, whole, stride, rng):
    """The samples kept of a sequence with ``counts`` (k,) samples per element, element after element.

    Every sample of the elements flagged ``whole`` (k,) bool (None: none), one at random in every
    run of ``stride`` of the others (:func:`one_in_every`). Returns (ascending indices (s,) into
    the full sequence, weights (s,): 1, or how many of the others each kept one stands for).
    """
    n = int(counts.sum())
    in_whole = np.zeros(n, dtype=bool) if whole is None else np.repeat(whole, counts)
    others = np.flatnonzero(~in_whole)
    picked = others[one_in_every(others.size, stride, rng)]
    kept = in_whole.copy()
    kept[picked] = True
    index = np.flatnonzero(kept)
    return index, np.where(in_whole[index], 1.0, others.size / max(picked.size, 1))


def one_in_every(n, stride, rng):
    """(ceil(n / stride),) ascending indices into range(n): one at random in every run of ``stride``.

    Evenly spread, as every k-th would be, but without its aliasing: Metro's edge samples
    come a few per edge, and every k-th of them would fall at the same few places along
    the edges (measured: +0.34 % on the mean of an icosphere, where the distance varies
    along its edges). The last run may be shorter than ``stride``.
    """
    start = np.arange(0, n, stride)
    return start + np.floor(rng.random(start.size) * np.minimum(stride, n - start)).astype(np.int64)


def index_dtype(n):
    """np.int32 when every index into range(n) fits in it, else np.int64."""
    return np.int32 if n <= np.iinfo(np.int32).max else np.int64


def metro_sample_sites(V, F, n_samples, seed=0, measured=None, edges=None, whole_around=None):
    """Metro's samples of triangles F (m, 3) over V (n, 3), with where each was taken.

    As Metro 4 with default options (vcglib apps/metro, whose default budget is
    ``METRO_SAMPLES_PER_FACE`` times the larger face count of the two meshes): the
    budget goes first to the v vertices used by a face (the first v points, ascending
    index), then to points evenly spaced inside every edge (per unit length, the square
    root of the per-area density of what is left), then to the faces (per-area density
    of the rest, less the vertex count once more, as Metro computes it); counts carry
    their remainders from one element to the next. Face points are uniform random
    (Metro's Monte Carlo mode; its default mode puts the same number on a grid).
    ``measured``: keep about this many of the edge and face samples (one in every k of each,
    k = ceil((edge + face samples) / measured); the vertex samples are always all kept),
    a cheaper estimate of the same measurement (:func:`surface_distance`); None keeps all.
    ``whole_around`` (n,) bool: with ``measured``, every sample of the edges and triangles
    with a flagged corner is kept too. The kept samples are those of the full set, at the
    same places (the face points from the same draws).
    ``edges``: F's distinct edges (k, 2) as found here (u < v, ascending u * n + v), when they
    are known already (:meth:`.nearest.CorrespondingSurface.unique_edges`).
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
    if edges is None:
        # Unique edges in (u, v) order, u < v, as one integer key each (np.unique on rows sorts
        # pairs lexicographically, several times slower).
        pairs = F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
        n = np.int64(V.shape[0])
        keys = np.unique(np.minimum(pairs[:, 0], pairs[:, 1]).astype(np.int64) * n
                         + np.maximum(pairs[:, 0], pairs[:, 1]))
        edges = np.stack([keys // n, keys % n], axis=1)
    # (k, 3) edge starts and steps held as (3, k) rows (``.T``), the layout edge samples are made in.
    Vt = np.ascontiguousarray(V.T)
    start_t = np.take(Vt, edges[:, 0], axis=1)
    start, step = start_t.T, (np.take(Vt, edges[:, 1], axis=1) - start_t).T
    per_edge = carried_counts(np.linalg.norm(step, axis=1) * np.sqrt(left / total_area))
    n_edge = int(per_edge.sum())
    left = max(left - vertices.size - n_edge, 0)  # Metro subtracts its vertex samples twice; so do we
    per_face = carried_counts(area * (left / total_area))
    n_face = int(per_face.sum())
    stride = 1 if measured is None else max(1, -(-(n_edge + n_face) // max(int(measured), 1)))
    if stride == 1:
        # int32 element indices where they fit (half the memory of 10 samples a face; the same indices).
        edge = np.repeat(np.arange(len(edges), dtype=index_dtype(len(edges))), per_edge)
        triangle = np.repeat(np.arange(len(F), dtype=index_dtype(len(F))), per_face)
        return MetroSamples(V[vertices], vertices, start, step, edges, per_edge, edge,
                            uniform_points(V, F, triangle, rng), triangle)
    # The draws of every face sample, as the full set makes them, before any other use of rng.
    u, v = rng.random(n_face), rng.random(n_face)
    whole_edges, whole_faces = (None, None) if whole_around is None else \
        (whole_around[edges].any(axis=1), whole_around[F].any(axis=1))
    edge_sample, edge_weight = kept_samples(per_edge, whole_edges, stride, rng)
    face_sample, face_weight = kept_samples(per_face, whole_faces, stride, rng)
    # Each kept sample's element, found by rank (the full lists are never made).
    edge = np.searchsorted(np.cumsum(per_edge), edge_sample, side="right")
    triangle = np.searchsorted(np.cumsum(per_face), face_sample, side="right")
    return MetroSamples(V[vertices], vertices, start, step, edges, per_edge, edge,
                        folded_points(V, F, triangle, u[face_sample], v[face_sample]), triangle, edge_sample,
                        edge_weight, face_sample, face_weight)


def metro_samples(V, F, n_samples, seed=0):
    """Metro's samples of triangles F (m, 3) over V (n, 3): ((s, 3) points, v), the first v at
    the vertices; see :func:`metro_sample_sites`."""
    sites = metro_sample_sites(V, F, n_samples, seed)
    return sites.points, sites.n_vertices


def distance_summary(distances, diagonal, extremes=(), weights=None, overwrite=False):
    """min / max / mean / rms of sample ``distances`` as ratios of ``diagonal``.

    Mean and RMS weigh every sample alike, or by ``weights`` (s,) when given (how many
    samples each stands for); ``extremes`` (e.g. the vertices of the
    ``area`` sampling) count in min and max only. Every distance is divided by the
    diagonal first, so the squares of the RMS neither overflow (1e30) nor underflow
    (1e-30): the ratios are the same at any finite scale. Refuses a zero or non-finite
    diagonal (MeshError ``zero_size``): distances relative to it mean nothing.
    ``overwrite``: ``distances`` (a float64 array) may be overwritten by the ratios and their
    squares (no copy of a 12M-sample array; the same numbers).
    """
    if not (np.isfinite(diagonal) and diagonal > 0):
        from .errors import MeshError

        raise MeshError("zero_size", f"the mesh's bounding-box diagonal is {diagonal}, so distances relative "
                        f"to it are undefined")
    distances = np.asarray(distances, dtype=np.float64)
    if overwrite and distances.flags.writeable:
        ratio = np.divide(distances, diagonal, out=distances)
    else:
        ratio = distances / diagonal
    extremes = np.asarray(extremes, dtype=np.float64) / diagonal
    # The min and max of the samples and the extremes together, without concatenating them.
    parts = [part for part in (ratio, extremes) if part.size] or [ratio]
    low = float(np.min([part.min() for part in parts]))                  # NaN as np.min would have it
    high = float(np.max([part.max() for part in parts]))
    if weights is None:
        mean = ratio.mean()
        mean_square = np.multiply(ratio, ratio, out=ratio).mean()               # ratio is ours now
    else:
        weights = np.asarray(weights, dtype=np.float64)
        total = weights.sum()
        mean = np.dot(weights, ratio) / total
        mean_square = np.dot(weights, np.multiply(ratio, ratio, out=ratio)) / total
    return {
        "min": low,
        "max": high,
        "mean": float(mean),
        "rms": float(np.sqrt(mean_square)),
        "samples": int(ratio.size + extremes.size),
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


def shifted_progress(progress, offset, total):
    """``progress(done, total)`` of a part whose samples start at ``offset`` of ``total``; None for None."""
    if progress is None:
        return None
    return lambda done, _part_total: progress(offset + done, total)


def surface_distance(A, B, distance_to_b=None, n_samples=None, seed=0, sampling=METRO, progress=None, local=None,
                     measured=None):
    """Distance from surface A to surface B, each (points, corner_verts, face_offsets).

    ``distance_to_b``: callable, (s, 3) points -> (s,) distances to surface B (the exact
    nearest-point query). When B shares A's faces (a round trip), the samples are
    searched locally around where they were taken (:class:`.nearest.CorrespondingSurface`,
    no spatial tree) and ``distance_to_b`` answers only the few the local search cannot
    vouch for (without it they keep an upper bound); otherwise every sample goes to
    ``distance_to_b``, which is then required (``local=False`` forces that path). ``sampling``: ``METRO`` (the Metro tool's
    samples, default budget 10 per face of the larger mesh) or ``AREA`` (area-uniform;
    default max(10 per face of A, 100 000)). ``progress(done, total)``: called as blocks
    of samples are measured (``METRO``: done and total count every sample, the vertices'
    first; ``AREA``: the local search's face samples). Returns the summary of
    :func:`distance_summary` (ratios of the bounding-box diagonal of A's face vertices)
    plus ``vertex_distances`` (n_A,), each A vertex's distance to B (NaN for A's loose
    vertices in the local search). Loose vertices of A are not sampled.

    ``measured`` (``METRO`` only): measure about this many of Metro's edge and face samples,
    one at random in every k of each (all the vertex samples still), each weighing k in mean
    and RMS: an estimate of the full measurement at a fraction of its cost (the Round Trip
    Check, :data:`CHECK_SAMPLES`). Where B shares A's faces, every sample of the edges and
    triangles with a corner displaced by more than the vertices' largest distance is
    measured too (only those can exceed it), so the max is the full measurement's (the
    cost rises toward the full one where most vertices moved that far). ``samples`` then
    counts the samples measured, ``represented`` those of the full measurement.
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
        whole_around = None
        if measured is not None and search is not None and used.any():
            # A sample p on A's edge or triangle is no farther from B than the point with its
            # barycentric coordinates on the same element of B, whose distance is at most the
            # largest of the corners' displacements (convexity): where none moved by more than
            # the vertices' largest distance, no sample there can exceed it. Measuring every
            # sample of the other elements keeps the max of the full measurement exactly.
            displaced = np.sqrt(np.sum((np.asarray(B[0], dtype=np.float64) - VA) ** 2, axis=1))
            whole_around = displaced > np.max(vertex_d[used])
        sites = metro_sample_sites(VA, triangles, budget, seed, measured,
                                   edges=None if search is None else search.unique_edges(),
                                   whole_around=whole_around)
        # Every sample's distance in one array, in Metro's order, filled in place (at 1.3M triangles
        # 12.6M samples: each concatenated copy was 100 MB at the peak). Metro's first samples are
        # A's vertices, whose distances are already known.
        n_used, n_edge = int(used.sum()), sites.n_edge_samples
        distances = np.empty(n_used + n_edge + len(sites.face_points))
        distances[:n_used] = vertex_d[used]
        if search is None:
            # A block at a time (each point's distance is its own): progress, and no list of every
            # point at once for a per-point query.
            for block in blocks(distances.size - n_used, QUERY_BLOCK):
                edge_part = slice(min(block.start, n_edge), min(block.stop, n_edge))
                face_part = slice(max(block.start - n_edge, 0), max(block.stop - n_edge, 0))
                points = np.concatenate([sites.edge_points(edge_part), sites.face_points[face_part]])
                distances[n_used + block.start:n_used + block.stop] = distance_to_b(points)
                if progress:
                    progress(n_used + block.stop, distances.size)
        else:
            # Progress over every sample of the measurement (vertices, edges, faces), not per part.
            search.progress = shifted_progress(progress, n_used, distances.size)
            search.on_edges(sites, out=distances[n_used:n_used + n_edge])
            search.progress = shifted_progress(progress, n_used + n_edge, distances.size)
            search.on_triangles(sites.face_points, sites.triangle_of_sample, out=distances[n_used + n_edge:])
        weights = sites.weights(n_used)
        summary = distance_summary(distances, diagonal, weights=weights, overwrite=True)
        if weights is not None:
            summary["represented"] = int(round(weights.sum()))
    else:
        samples, triangle = sample_surface(VA, triangles, n_samples, seed)
        distances = distance_to_b(samples) if search is None else search.on_triangles(samples, triangle)
        summary = distance_summary(distances, diagonal, extremes=vertex_d[used], overwrite=search is not None)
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
