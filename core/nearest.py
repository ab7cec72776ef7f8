# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Distances from points to a triangle surface, searched locally where the correspondence is known.

A round trip keeps the connectivity: triangle t of the result is triangle t of the original,
moved by a small fraction of its size. A sample taken on the original near triangle t then
has its nearest point on the result in t or the triangles around it, so the search needs no
spatial tree: each sample is measured against a handful of *candidate* triangles, all at
once in numpy. This is exact whenever the true nearest point lies among the candidates (a
round trip moves vertices by ~1e-4 of the diagonal, far less than an edge), and otherwise
an upper bound: never smaller than the true distance.

Candidates, by where Metro took the sample:
* on triangle t: t and its (up to) three edge neighbours;
* on edge (u, v): the (up to) two triangles of the edge and their edge neighbours;
* at vertex v: every triangle around v.

The general case (surfaces of unrelated connectivity) is the Blender layer's BVH query.
"""

from dataclasses import dataclass

import numpy as np

from .geometry import cross, dot

# Samples per block. Small blocks keep every temporary small enough for the allocator to reuse
# (at 1 << 18 a candidate's (16, s) gather was a fresh 33 MB mapping each time, first touches at
# every block) and near the cache: at 1.3M triangles the edge samples took 3.9 s at 1 << 18,
# 2.7 s at 1 << 15. The numbers do not depend on it: every sample is measured on its own.
BLOCK = 1 << 15
VERTEX_BLOCK = 1 << 13   # vertices per block of :meth:`CorrespondingSurface.at_vertices` (~6 ring entries each)
TABLE_BLOCK = 1 << 15    # triangles per block of the per-triangle tables


def point_triangle_distances(p, a, b, c):
    """(s,) Euclidean distance from points p to triangles (a, b, c), row by row; all (3, s).

    Inside the triangle's prism the distance is the height above its plane, else the
    distance to the nearest of its three edges (clamped segments). Degenerate triangles
    (zero area) have no inside and fall to their edges, so the result is always finite.
    """
    ab, bc, ca = b - a, c - b, a - c
    normal = cross(ab, -ca)
    n2 = dot(normal, normal)
    ap, bp, cp = p - a, p - b, p - c
    # p projects inside iff it lies on the inner side of all three edge planes.
    inside = (dot(cross(ab, ap), normal) >= 0) & (dot(cross(bc, bp), normal) >= 0) & \
             (dot(cross(ca, cp), normal) >= 0) & (n2 > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        height = np.abs(dot(ap, normal)) / np.sqrt(n2)
    edge = np.minimum(np.minimum(segment_distances(ap, ab), segment_distances(bp, bc)), segment_distances(cp, ca))
    return np.where(inside, height, edge)


def segment_distances(offset, direction):
    """(s,) distance from points at ``offset`` from segment starts to segments ``direction``; (3, s)."""
    length2 = dot(direction, direction)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.clip(np.where(length2 > 0, dot(offset, direction) / length2, 0.0), 0.0, 1.0)
    d = offset - t * direction
    return np.sqrt(dot(d, d))


@dataclass(frozen=True)
class TriangleNeighbourhoods:
    """Which triangles lie at a vertex or along an edge of a triangulation.

    triangles: (m, 3) the surface's triangles. neighbours: (m, 4) each triangle, then the
    triangles across its three edges (itself where an edge has no other side).
    ring_offsets (n+1,), ring (3m,): the triangles around each vertex (CSR). edge_keys:
    (3m,) sorted keys u * n + v (u < v) of every triangle edge, edge_triangle: (3m,) the
    triangle of each key.
    """

    triangles: np.ndarray
    neighbours: np.ndarray
    ring_offsets: np.ndarray
    ring: np.ndarray
    edge_keys: np.ndarray
    edge_triangle: np.ndarray
    n_vertices: int

    @classmethod
    def of(cls, triangles, n_vertices):
        """Build from (m, 3) triangles over ``n_vertices`` (any mesh: open, non-manifold, …)."""
        F = np.asarray(triangles, dtype=np.int64)
        u, v = F.ravel(), F[:, [1, 2, 0]].ravel()               # corner k's edge: F[k] -> F[k + 1]
        keys = np.minimum(u, v) * n_vertices + np.maximum(u, v)
        order = np.argsort(keys)  # any order within a run of equal keys pairs the same sides
        sorted_keys, owner = keys[order], order // 3
        # Equal keys are the triangles on one edge: each takes the next one of its run (the last
        # the one before), which on a manifold is the edge's other side.
        same_next = np.append(sorted_keys[1:] == sorted_keys[:-1], False)
        same_prev = np.insert(sorted_keys[1:] == sorted_keys[:-1], 0, False)
        across = np.empty_like(owner)
        across[order] = np.where(same_next, np.roll(owner, -1), np.where(same_prev, np.roll(owner, 1), owner))
        neighbours = np.concatenate([np.arange(len(F))[:, None], across.reshape(-1, 3)], axis=1)
        ring_order = np.argsort(u)
        ring_offsets = np.concatenate([[0], np.cumsum(np.bincount(u, minlength=n_vertices))])
        return cls(F, neighbours, ring_offsets, ring_order // 3, sorted_keys, owner, int(n_vertices))

    def unique_edges(self):
        """((k, 2) the distinct edges (u, v), u < v, in ascending key u * n + v, as ``np.unique`` of
        the keys gives them; (k, 2) the triangles on either side of each, as :meth:`edge_sides`)."""
        keys = self.edge_keys
        first = np.flatnonzero(np.insert(keys[1:] != keys[:-1], 0, keys.size > 0))   # the first of every run
        unique = keys[first]
        after = np.minimum(first + 1, len(keys) - 1)
        side = self.edge_triangle[first]
        sides = np.stack([side, np.where(keys[after] == unique, self.edge_triangle[after], side)], axis=1)
        return np.stack([unique // self.n_vertices, unique % self.n_vertices], axis=1), sides

    def edge_sides(self, edges):
        """(k, 2) the triangles on either side of (k, 2) edges (the same one twice on a boundary)."""
        keys = np.minimum(edges[:, 0], edges[:, 1]) * self.n_vertices + np.maximum(edges[:, 0], edges[:, 1])
        first = np.minimum(np.searchsorted(self.edge_keys, keys), len(self.edge_keys) - 1)
        after = np.minimum(first + 1, len(self.edge_keys) - 1)
        side = self.edge_triangle[first]
        return np.stack([side, np.where(self.edge_keys[after] == keys, self.edge_triangle[after], side)], axis=1)


def triangle_table(points, triangles):
    """(16, m) per-triangle data for :func:`projected_distances`, computed once per surface.

    Rows: corner a (3), edges e0 = b - a (3) and e1 = c - a (3), the unit normal (3), the
    Gram entries e0.e0, e0.e1, e1.e1 and 1 / det (4; det 0 for a degenerate triangle).
    Made ``TABLE_BLOCK`` triangles at a time into the one table (the same numbers: every row
    is per triangle), so that the temporaries stay small (at 1.3M triangles the table at
    once was 1.2 s and 400 MB of temporaries, a block at a time 0.3 s).
    """
    points_t = np.ascontiguousarray(np.asarray(points).T)
    table = np.empty((16, len(triangles)), dtype=np.result_type(points_t.dtype, np.float16))
    for block in blocks(len(triangles), TABLE_BLOCK):
        fill_triangle_table(table[:, block], *corner_rows(points_t, triangles[block]))
    return table


def corner_rows(points_t, triangles):
    """The (3, m) coordinate rows of corners 0, 1, 2 of (m, 3) triangles over (3, n) points."""
    return tuple(np.take(points_t, triangles[:, k], axis=1) for k in range(3))


def fill_triangle_table(rows, a, b, c):
    """Write :func:`triangle_table`'s (16, m) ``rows`` of triangles with corners a, b, c (3, m)."""
    e0, e1 = b - a, c - a
    normal = cross(e0, e1)
    length = np.sqrt(dot(normal, normal))
    d00, d01, d11 = dot(e0, e0), dot(e0, e1), dot(e1, e1)
    det = d00 * d11 - d01 * d01
    with np.errstate(divide="ignore"):
        inverse = np.where(length > 0, 1.0 / np.where(det > 0, det, 1.0), 0.0)
    rows[0:3], rows[3:6], rows[6:9] = a, e0, e1
    rows[9:12] = normal / np.where(length > 0, length, np.inf)
    rows[12], rows[13], rows[14], rows[15] = d00, d01, d11, inverse


def projected_distances(p, rows, with_edges):
    """(distance (s,), inside (s,) bool) from points p (3, s) to triangles ``rows`` (16, s).

    Barycentric coordinates of p's projection (from two dot products and the stored Gram
    entries) tell whether it falls inside; there the distance is the height above the
    plane. Elsewhere it is the distance to the nearest edge when ``with_edges``, else inf
    (callers that send those samples to an exact query need no edge distances).
    """
    a, e0, e1, unit = rows[0:3], rows[3:6], rows[6:9], rows[9:12]
    d00, d01, d11, inverse = rows[12], rows[13], rows[14], rows[15]
    v = p - a
    d20, d21 = dot(v, e0), dot(v, e1)
    beta = (d11 * d20 - d01 * d21) * inverse
    gamma = (d00 * d21 - d01 * d20) * inverse
    inside = (beta >= 0) & (gamma >= 0) & (beta + gamma <= 1) & (inverse > 0)
    distance = np.abs(dot(v, unit))
    outside = np.flatnonzero(~inside)
    if outside.size:
        if with_edges:
            po, ao, b0, c0 = p[:, outside], a[:, outside], e0[:, outside], e1[:, outside]
            distance[outside] = point_triangle_distances(po, ao, ao + b0, ao + c0)
        else:
            distance[outside] = np.inf
    return distance, inside


def nearest_among(points, candidates, table, with_edges=True):
    """(distance (s,), inside (s,) bool) from (s, 3) points to the nearest of their candidate
    triangles (s, k): whether that nearest point is inside its triangle (not on an edge).

    table: :func:`triangle_table` of the surface searched; ``with_edges`` as in
    :func:`projected_distances`.
    """
    return nearest_among_rows(np.ascontiguousarray(points.T), candidates, table, with_edges)


def nearest_among_rows(pt, candidates, table, with_edges=True):
    """:func:`nearest_among` of points given as (3, s) coordinate rows ``pt``."""
    if candidates.shape[1] == 0:
        return np.full(pt.shape[1], np.inf), np.zeros(pt.shape[1], dtype=bool)
    columns = iter(candidates.T)
    # The first candidate's answer as it is (what ``d < inf`` would keep of it: all but inf and NaN).
    best, inside = projected_distances(pt, np.take(table, next(columns), axis=1), with_edges)
    unknown = ~(best < np.inf)
    if unknown.any():
        best[unknown], inside[unknown] = np.inf, False
    for column in columns:
        d, within = projected_distances(pt, np.take(table, column, axis=1), with_edges)
        nearer = d < best
        best[nearer], inside[nearer] = d[nearer], within[nearer]
    return best, inside


def shortest_altitudes(points, triangles):
    """(m,) each triangle's shortest altitude (twice its area over its longest edge; 0 if degenerate)."""
    return normals_and_altitudes(points, triangles)[1]


def normals_and_altitudes(points, triangles):
    """((3, m) unit normals (0 for a degenerate triangle), (m,) shortest altitudes) of (m, 3) triangles.

    The normals are :func:`triangle_table`'s rows 9:12 and the altitudes :func:`shortest_altitudes`,
    value for value, from one gather of the corners (what the local search needs of the sampled
    surface); ``TABLE_BLOCK`` triangles at a time, as :func:`triangle_table`.
    """
    points_t = np.ascontiguousarray(np.asarray(points).T)
    dtype = np.result_type(points_t.dtype, np.float16)
    normals, altitudes = np.empty((3, len(triangles)), dtype=dtype), np.empty(len(triangles), dtype=dtype)
    for block in blocks(len(triangles), TABLE_BLOCK):
        normals[:, block], altitudes[block] = block_normals_and_altitudes(*corner_rows(points_t, triangles[block]))
    return normals, altitudes


def block_normals_and_altitudes(a, b, c):
    """:func:`normals_and_altitudes` of triangles with corners a, b, c (3, m)."""
    e0, e1 = b - a, c - a
    normal = cross(e0, e1)
    double_area = np.sqrt(dot(normal, normal))
    longest = np.sqrt(np.maximum(np.maximum(dot(e0, e0), dot(c - b, c - b)), dot(e1, e1)))
    with np.errstate(divide="ignore", invalid="ignore"):
        altitude = np.where(longest > 0, double_area / longest, 0.0)
    return normal / np.where(double_area > 0, double_area, np.inf), altitude


def blocks(n, size=BLOCK):
    """Slices covering range(n), ``size`` long."""
    return (slice(s, min(s + size, n)) for s in range(0, n, size))


def ring_slots(vertices, neighbourhoods):
    """(counts (v,), slots (sum,)) the ring entries of ``vertices``, grouped by vertex in order."""
    starts = neighbourhoods.ring_offsets[vertices]
    counts = neighbourhoods.ring_offsets[vertices + 1] - starts
    first = np.cumsum(counts) - counts
    slots = np.arange(counts.sum()) - np.repeat(first - starts, counts)
    return counts, slots


def ring_minimum(values, counts, fill=np.inf):
    """(v,) the minimum of ``values`` grouped by ``counts`` (v,) consecutive entries; ``fill`` where none."""
    out = np.full(len(counts), fill)
    has = counts > 0
    if has.any():
        out[has] = np.minimum.reduceat(values, (np.cumsum(counts) - counts)[has])
    return out


class CorrespondingSurface:
    """Surface B with the connectivity of the sampled surface A: distances by local search.

    points: (n, 3) B's vertices; triangles: (m, 3) the triangles both surfaces share;
    reference: (n, 3) A's vertices (where the samples were taken). ``exact``: optional
    nearest-point query (s, 3) -> (s,) on B for the samples the local search cannot vouch
    for; without it those keep their local distance, an upper bound. ``progress(done,
    total)`` is called after each block of samples.

    Each sample is measured against its home triangles in B: the triangle it was taken
    on and those across its edges, the two sides of its edge, or the triangles around its
    vertex. The result is
    exact when the nearest point lies there, which holds when the distance is small
    next to those triangles (a round trip moves a vertex by ~1e-4 of the diagonal;
    another triangle could only be nearer by folding back over the sample). A sample
    whose nearest point is on an edge, or farther than ``TRUST`` times its home
    triangles' shortest altitude (in A), or near a triangle whose normal turned by more
    than ``MAX_TURN``, is searched again among all triangles around the home triangle's
    vertices, and where that cannot vouch either, goes to ``exact``: the few of a mesh
    that the round trip moved by a good part of a triangle, which make the maximum.
    Elsewhere the result is an upper bound that equals the exact distance but where a
    triangle folds over a sample: measured against B's BVH on real meshes, max equal,
    mean and RMS within 4e-4 (benchmarks/compare_speed.py).
    """

    TRUST = 0.25
    MAX_TURN = np.radians(20.0)

    def __init__(self, points, triangles, reference, exact=None, progress=None):
        self.points = np.asarray(points, dtype=np.float64)
        reference = np.asarray(reference, dtype=np.float64)
        self.neighbourhoods = TriangleNeighbourhoods.of(triangles, len(self.points))
        triangles = self.neighbourhoods.triangles
        self.table = np.empty((16, len(triangles)))
        self.altitude = np.empty(len(triangles))
        points_t, reference_t = np.ascontiguousarray(self.points.T), np.ascontiguousarray(reference.T)
        for block in blocks(len(triangles), TABLE_BLOCK):       # B's table and A's trust, block by block
            rows = self.table[:, block]
            fill_triangle_table(rows, *corner_rows(points_t, triangles[block]))
            # A triangle that turned in the round trip may have folded over its neighbours' samples:
            # no vouching there. Its trust is its shortest altitude in A, or 0 when it turned.
            reference_normals, altitude = block_normals_and_altitudes(*corner_rows(reference_t, triangles[block]))
            turned = dot(reference_normals, rows[9:12]) < np.cos(self.MAX_TURN)
            self.altitude[block] = np.where(turned, 0.0, altitude)
        self.exact, self.progress = exact, progress
        self.exact_queries = 0  # samples sent to ``exact`` (for the record)
        self._edges = None      # (edges, sides) of :meth:`unique_edges`, once asked for

    def unique_edges(self):
        """(k, 2) the shared triangles' distinct edges, in the order of
        :func:`.measurement.metro_sample_sites` (which need not find them again, a sort of every
        edge); :meth:`on_edges` then knows their sides without a search."""
        if self._edges is None:
            self._edges = self.neighbourhoods.unique_edges()
        return self._edges[0]

    def at_vertices(self, sample_points, vertices):
        """(v,) distances of samples taken at A's ``vertices`` (v,); inf for a vertex in no triangle.

        A block of vertices at a time: all rings at once were a (16, 6 v) gather, 125 MB at
        327,680 triangles, whose first touches cost more than blocks that stay in memory
        already touched."""
        out = np.empty(len(vertices))
        for block in blocks(len(vertices), VERTEX_BLOCK):
            out[block] = self._at_vertices(np.ascontiguousarray(sample_points[block].T), vertices[block])
        return out

    def _at_vertices(self, pt, vertices):
        counts, slots = ring_slots(vertices, self.neighbourhoods)
        triangle = self.neighbourhoods.ring[slots]
        sample = np.repeat(np.arange(len(vertices)), counts)
        entry_d, entry_inside = nearest_among_rows(np.take(pt, sample, axis=1), triangle[:, None], self.table,
                                                   self.exact is None)
        d = ring_minimum(entry_d, counts)
        # Inside where the ring triangle that gives the minimum has the sample's projection inside.
        at_minimum = entry_inside & (entry_d == np.repeat(d, counts))
        inside = ring_minimum(np.where(at_minimum, 0.0, 1.0), counts, fill=1.0) == 0.0
        home = self.neighbourhoods.ring[self.neighbourhoods.ring_offsets[vertices]]
        return self._vouch(pt, d, inside, ring_minimum(self.altitude[triangle], counts), home)

    def on_edges(self, sites, out=None):
        """(e,) distances of the edge samples of ``sites`` (:class:`.measurement.MetroSamples`),
        made and measured a block at a time; into ``out`` (e,) when given."""
        if self._edges is not None and sites.edges is self._edges[0]:
            sides = self._edges[1]                                          # (k, 2), once per edge
        else:
            sides = self.neighbourhoods.edge_sides(sites.edges)
        trust = self.altitude[sides].min(axis=1)                # per edge, not per sample: the same minima
        out = np.empty(sites.n_edge_samples) if out is None else out
        for block in blocks(sites.n_edge_samples):
            edge = sites.edge_of_sample[block]
            out[block] = self._measure(sites.edge_points_transposed(block), sides[edge], trust[edge])
            self._report(block.stop, out.size)
        return out

    def on_triangles(self, sample_points, triangles, out=None):
        """(f,) distances of samples taken on A's triangles (f,): the triangle and those across its
        edges; into ``out`` (f,) when given."""
        out = np.empty(len(sample_points)) if out is None else out
        for block in blocks(len(sample_points)):
            home = self.neighbourhoods.neighbours[triangles[block]]
            out[block] = self._measure(np.ascontiguousarray(sample_points[block].T), home)
            self._report(block.stop, out.size)
        return out

    def _report(self, done, total):
        if self.progress:
            self.progress(done, total)

    def _measure(self, pt, home, trust=None):
        """(s,) distances of samples (3, s) ``pt`` with their home triangles (s, k); ``trust`` (s,)
        the smallest altitude among each sample's home triangles, when known."""
        d, inside = nearest_among_rows(pt, home, self.table, self.exact is None)
        trust = self.altitude[home].min(axis=1) if trust is None else trust
        return self._vouch(pt, d, inside, trust, home[:, 0])

    def _vouch(self, pt, d, inside, altitude, home):
        """``d`` where its nearest point is inside a home triangle and it is small next to them;
        else the wider search around the home triangle's vertices, and where even that
        cannot vouch, the exact query. ``pt``: the samples, (3, s)."""
        doubtful = np.flatnonzero(~(inside & (d <= self.TRUST * altitude)))
        if doubtful.size == 0:
            return d
        d = d.copy()
        doubtful_points = np.take(pt, doubtful, axis=1)
        d[doubtful], sure = self._wide(doubtful_points, home[doubtful])
        unsure = np.flatnonzero(~sure)
        if unsure.size and self.exact is not None:
            d[doubtful[unsure]] = self.exact(np.ascontiguousarray(doubtful_points[:, unsure].T))
            self.exact_queries += unsure.size
        return d

    def _wide(self, pt, home):
        """(distance (q,), vouched (q,) bool) over every triangle around the vertices of each
        sample's ``home`` triangle (q,), edges included: vouched where the distance is small
        next to all of them. ``pt``: the samples, (3, q)."""
        near = self.neighbourhoods
        corners = near.triangles[home]                                   # (q, 3)
        entries = [ring_slots(corners[:, k], near) for k in range(3)]
        sample = np.concatenate([np.repeat(np.arange(len(home)), counts) for counts, _ in entries])
        triangle = near.ring[np.concatenate([slots for _, slots in entries])]
        order = np.argsort(sample, kind="stable")                       # group the three rings by sample
        sample, triangle = sample[order], triangle[order]
        counts = np.bincount(sample, minlength=len(home))
        entry_d, _ = nearest_among_rows(np.take(pt, sample, axis=1), triangle[:, None], self.table,
                                        with_edges=True)
        d = ring_minimum(entry_d, counts)
        return d, d <= self.TRUST * ring_minimum(self.altitude[triangle], counts)
