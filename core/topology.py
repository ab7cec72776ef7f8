# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Half-edge connectivity of polygon meshes, vectorised.

A polygon mesh is given as Blender stores it: ``corner_verts`` (k,) int, the vertex
of every face corner, faces stored one after another, and ``face_offsets`` (f+1,)
int, where face ``i`` owns corners ``face_offsets[i]:face_offsets[i+1]``. Triangles
(m, 3) are the special case ``corner_verts = F.ravel()``, offsets ``0, 3, 6, …``.

A *corner* index also names the half-edge that leaves it: corner ``c`` of face ``f``
is the half-edge from ``corner_verts[c]`` to ``corner_verts[next_corner[c]]``.
Faces are counter-clockwise seen from outside (normal by the right-hand rule).
"""

from dataclasses import dataclass

import numpy as np

from .errors import MeshError, refuse_edges, refuse_if


class HalfEdges:
    """Corner/half-edge adjacency of a polygon mesh (k corners, e edges).

    face_of_corner, next_corner, prev_corner: (k,) int64, within the corner's face. Built on
    first use (then kept): for triangles they are arithmetic (corner 3t + j is followed by
    3t + (j + 1) % 3), and the core's own passes use :attr:`all_triangles` and
    :func:`next_in_faces` instead; materialising the three costs 138 MiB at 6 million
    corners (measured at the peak of a 2-million-triangle conversion).
    twin: (k,) the opposite half-edge's corner, -1 on the boundary: int64, or int32 when paired
    from corner edges below 2**30 corners (:func:`twins_from_corner_edges`).
    With ``with_edges``: edges (e, 2) int64 with ``edges[:,0] < edges[:,1]``,
    edge_of_corner (k,) into it and edge_face_count (e,) (1 boundary, 2 interior,
    >2 non-manifold); otherwise these three are None.
    """

    def __init__(self, face_offsets, twin, edge_of_corner=None, edges=None, edge_face_count=None, cycles=None):
        self.face_offsets = face_offsets
        self.twin = twin
        self.edge_of_corner = edge_of_corner
        self.edges = edges
        self.edge_face_count = edge_face_count
        self._cycles = cycles   # (face_of_corner, next_corner, prev_corner) once built

    @property
    def all_triangles(self):
        """Whether every face has 3 corners (then the cycles are arithmetic)."""
        return is_all_triangles(self.face_offsets, self.twin.size)

    def corner_cycles(self):
        """(face_of_corner, next_corner, prev_corner), each (k,) int64: built on first use, then kept."""
        if self._cycles is None:
            self._cycles = corner_cycles(self.face_offsets)
        return self._cycles

    @property
    def face_of_corner(self):
        return self.corner_cycles()[0]

    @property
    def next_corner(self):
        return self.corner_cycles()[1]

    @property
    def prev_corner(self):
        return self.corner_cycles()[2]


def is_all_triangles(face_offsets, n_corners):
    """Whether validated faces (every one of at least 3 corners) are all triangles: then and only
    then there are a third as many faces as corners (no pass over the offsets)."""
    return 3 * (len(face_offsets) - 1) == int(n_corners)


def index_array(values):
    """``values`` as a flat integer index array: int32 and int64 arrays as they are (no copy; the
    Blender readers give int32, and widening them costs 23 MiB per 6 million corners), anything
    else as int64. Arithmetic that can exceed 2**31 (sort keys, sums of corners) widens itself."""
    values = np.asarray(values)
    if values.dtype not in (np.int32, np.int64):
        values = values.astype(np.int64)
    return values.ravel()


def next_in_faces(values, face_offsets, step=1):
    """(k,) ``values[next_corner]`` (step 1) or ``values[prev_corner]`` (step -1) for (k,) corner values.

    Triangles: the values shifted by one corner (a contiguous copy), then the third of them that
    wrap within their triangle fixed (a strided copy): no (k,) index array built (48 MiB at 6
    million corners), and 1.7x faster than three column copies of the (m, 3) view (measured).
    Other faces: the same shift, each face's wrapping corner fixed from ``face_offsets``.
    """
    values = np.asarray(values)
    k = values.size
    if is_all_triangles(face_offsets, k):
        flat = values.ravel()
        out = np.empty_like(flat)
        if step == 1:
            out[:-1] = flat[1:]
            out[2::3] = flat[0::3]        # corner 3t + 2 is followed by 3t
        else:
            out[1:] = flat[:-1]
            out[0::3] = flat[2::3]        # corner 3t is preceded by 3t + 2
        return out
    # Polygons: the same shifted copy, then each face's last (step 1) or first corner fixed from
    # the face's other end: two (f,) gathers, no (k,) index array read even when the cycles are
    # built (1.4 ms against 2.4 for the gather through them and 9 to build them, at 983,040
    # corners, measured).
    offsets = np.asarray(face_offsets)
    flat = values.ravel()
    out = np.empty_like(flat)
    if k == 0:
        return out
    starts, ends = offsets[:-1], offsets[1:] - 1
    if step == 1:
        out[:-1] = flat[1:]
        out[ends] = flat[starts]
    else:
        out[1:] = flat[:-1]
        out[starts] = flat[ends]
    return out


def corner_step(corners, face_offsets, he=None, step=1):
    """The next (step 1) or previous (step -1) corner in its face of each of ``corners`` (any shape)."""
    corners = np.asarray(corners)
    if he is not None:
        triangles = he.all_triangles
    else:
        triangles = is_all_triangles(face_offsets, face_offsets[-1])
    if triangles:
        return corners - corners % 3 + (corners % 3 + (1 if step == 1 else 2)) % 3
    cycles = he.corner_cycles() if he is not None else corner_cycles(face_offsets)
    return np.take(cycles[1] if step == 1 else cycles[2], corners)


def face_offsets_of_triangles(n_triangles):
    """(m+1,) offsets of m triangles stored corner after corner."""
    return np.arange(0, 3 * n_triangles + 1, 3, dtype=np.int64)


def check_polygons(corner_verts, face_offsets, n_vertices, *, widen=True, repeats=True):
    """Validate raw polygon arrays; return them as int64 (``widen=False``: int32 arrays stay int32,
    see :func:`index_array`; the core's own passes take either).

    Refuses (MeshError): malformed offsets, out-of-range indices, faces with fewer than
    3 corners, faces that use a vertex twice (``repeats=False`` leaves this last check to the
    caller: :func:`check_repeated_vertices`, or an equivalent of its own).
    """
    if widen:
        corner_verts = np.asarray(corner_verts, dtype=np.int64).ravel()
        face_offsets = np.asarray(face_offsets, dtype=np.int64).ravel()
    else:
        corner_verts, face_offsets = index_array(corner_verts), index_array(face_offsets)
    if face_offsets.size == 0 or face_offsets[0] != 0 or face_offsets[-1] != corner_verts.size:
        raise MeshError("malformed", "face offsets do not cover the corner array", (), "FACE")
    sizes = np.diff(face_offsets)
    refuse_if(sizes < 3, "degenerate_faces", "faces with fewer than 3 corners", "FACE")
    check_vertex_indices(corner_verts, face_offsets, n_vertices)
    if repeats:
        check_repeated_vertices(corner_verts, face_offsets)
    return corner_verts, face_offsets


def check_vertex_indices(corner_verts, face_offsets, n_vertices):
    """Refuse (``bad_indices``, naming the faces) corners whose vertex is outside ``range(n_vertices)``;
    ``face_offsets`` well formed. The part of :func:`check_polygons` that a caller with offsets of its
    own (:meth:`.DualTopology.from_triangles`) needs."""
    if corner_verts.size and (corner_verts.min() < 0 or corner_verts.max() >= n_vertices):
        bad = np.flatnonzero((corner_verts < 0) | (corner_verts >= n_vertices))
        faces = np.searchsorted(face_offsets, bad, side="right") - 1
        refuse_if(np.unique(faces), "bad_indices", "faces with vertex indices out of range", "FACE")


def check_repeated_vertices(corner_verts, face_offsets):
    """Refuse (``degenerate_faces``) faces that use a vertex twice; polygons checked otherwise by
    :func:`check_polygons`."""
    sizes = np.diff(face_offsets)
    repeated = []
    # Every face has at least 3 corners now, so a third as many faces as corners means triangles
    # only: no sort of the sizes (np.unique) and no face list (2-3 ms at 327,680 triangles).
    triangles_only = is_all_triangles(face_offsets, corner_verts.size)
    for L in [3] if triangles_only else np.unique(sizes):  # compare every pair of corners, one face size at a time
        faces = None if triangles_only else np.flatnonzero(sizes == L)
        if faces is None or faces.size == sizes.size:  # one face size: columns of a view, nothing gathered
            columns = [corner_verts.reshape(-1, L)[:, i] for i in range(L)]
        else:  # gathered one column at a time: contiguous rows, ~1.5x faster to compare than 2-D fancy indexing
            starts = face_offsets[faces]
            columns = [np.take(corner_verts, starts + i) for i in range(L)]
        bad = np.zeros(columns[0].size, dtype=bool)
        for i in range(L):
            for j in range(i + 1, L):
                bad |= columns[i] == columns[j]
        repeated.append(np.flatnonzero(bad) if faces is None else faces[bad])
    refuse_if(np.sort(np.concatenate([np.zeros(0, np.int64), *repeated])), "degenerate_faces",
              "faces that use the same vertex twice", "FACE")  # no faces: nothing repeated, no error


def corner_cycles(face_offsets):
    """(face_of_corner, next_corner, prev_corner), each (k,) int64, of polygon faces."""
    sizes = np.diff(face_offsets)
    k = int(face_offsets[-1])
    if sizes.size and (sizes == 3).all():
        next_corner = np.arange(1, k + 1, dtype=np.int64)
        next_corner[2::3] -= 3
        prev_corner = np.arange(-1, k - 1, dtype=np.int64)
        prev_corner[0::3] += 3
        return np.repeat(np.arange(sizes.size, dtype=np.int64), 3), next_corner, prev_corner
    face_of_corner = np.repeat(np.arange(sizes.size, dtype=np.int64), sizes)
    next_corner, prev_corner = np.arange(1, k + 1, dtype=np.int64), np.arange(-1, k - 1, dtype=np.int64)
    next_corner[face_offsets[1:] - 1] = face_offsets[:-1]   # the last corner wraps to the first
    prev_corner[face_offsets[:-1]] = face_offsets[1:] - 1
    return face_of_corner, next_corner, prev_corner


def half_edges(corner_verts, face_offsets, n_vertices, *, require_manifold=True, with_edges=False,
               corner_edge=None, next_vertices=None):
    """Build :class:`HalfEdges` for a validated polygon mesh.

    With ``require_manifold`` (default), refuses edges used by more than two faces
    (``non_manifold_edges``) and edges two faces traverse in the same direction
    (``inconsistent_orientation``), reported as vertex pairs. Otherwise ``twin``
    pairs only edges used exactly twice in opposite directions.

    One sort does it all: the key of half-edge a->b is (min, max, a > b), so the two
    halves of a good edge sort next to each other with different direction bits. The
    corner index rides in the key's low bits when they fit in 63, because sorting values
    is about twice as fast as ``argsort`` and leaves the sorted keys in hand.

    ``corner_edge`` (k,) int, optional: the edge of every corner when the caller already
    knows them (Blender stores them as ``.corner_edge``); twins are then paired in
    O(k) without the sort. Not combinable with ``with_edges``.
    ``next_vertices`` (k,) optional: :func:`next_in_faces` of ``corner_verts`` when the caller has
    it (not modified; without ``corner_edge`` the sort builds its keys in a copy).
    """
    k = corner_verts.size
    # Triangles: no cycles at all (arithmetic, see HalfEdges); other faces: built once, kept.
    cycles = None if is_all_triangles(face_offsets, k) else corner_cycles(face_offsets)
    src = corner_verts
    if next_vertices is not None:
        dst = next_vertices if corner_edge is not None else next_vertices.copy()
    else:
        dst = next_in_faces(corner_verts, face_offsets) if cycles is None else np.take(corner_verts, cycles[1])
    if corner_edge is not None:
        if with_edges:
            raise ValueError("with_edges builds the edges itself; do not pass corner_edge with it")
        twin = twins_from_corner_edges(src, dst, index_array(corner_edge), require_manifold)
        return HalfEdges(face_offsets, twin, cycles=cycles)
    key = np.minimum(src, dst, dtype=np.int64)                 # built in place: (lo * n + hi) << 1 | a > b
    key *= n_vertices                                          # (int64 whatever the indices' type)
    backwards = src > dst
    key += np.maximum(src, dst, out=dst)                       # dst is spent: no (k,) temporary
    del dst
    key <<= 1
    key |= backwards
    del backwards
    corner_bits = max(int(k - 1).bit_length(), 1)
    if (2 * int(n_vertices) ** 2).bit_length() + corner_bits <= 63:
        packed = key
        packed <<= corner_bits
        packed |= np.arange(k, dtype=np.int64)
        packed.sort()
        order = packed & ((1 << corner_bits) - 1)
        if not with_edges and k % 2 == 0:
            # A closed, consistently oriented manifold (the usual input) sorts into pairs of keys
            # 2e, 2e + 1 (edge e once each way) at positions 2i, 2i + 1; their keys xor to exactly
            # 1 only then (and no third half-edge can share e). Two passes over half the keys
            # instead of the eight full passes of the general pairing below (0.8x half_edges at
            # 983,040 corners, measured).
            pair_bits = np.bitwise_xor(packed[0::2], packed[1::2])
            pair_bits >>= corner_bits
            if (pair_bits == 1).all():
                twin = np.empty(k, dtype=np.int64)
                a, b = order[0::2], order[1::2]
                twin[a] = b
                twin[b] = a
                return HalfEdges(face_offsets, twin, cycles=cycles)
            del pair_bits
        sorted_key = packed
        sorted_key >>= corner_bits
    else:
        order = np.argsort(key)
        sorted_key = key[order]
    edge_key = sorted_key >> 1
    same_edge = edge_key[1:] == edge_key[:-1]                  # (k-1,) position i pairs with i+1
    triple = np.flatnonzero(edge_key[2:] == edge_key[:-2])
    crowded = np.zeros(k, dtype=bool)                         # member of a run of 3 or more
    crowded[triple] = crowded[triple + 1] = crowded[triple + 2] = True
    same_direction = same_edge & (sorted_key[1:] == sorted_key[:-1])
    if require_manifold:
        def pairs_at(positions):
            key_ = edge_key[positions]
            return np.unique(np.stack([key_ // n_vertices, key_ % n_vertices], axis=1), axis=0)
        if triple.size:
            refuse_edges(pairs_at(np.flatnonzero(crowded)), "non_manifold_edges",
                         "edges shared by more than two faces")
        refuse_edges(pairs_at(np.flatnonzero(same_direction)), "inconsistent_orientation",
                     "edges whose two faces disagree on orientation")
    pairs = same_edge & ~same_direction
    if triple.size:
        pairs &= ~crowded[:-1] & ~crowded[1:]
    twin = np.full(k, -1, dtype=np.int64)
    if k % 2 == 0 and pairs[0::2].all():  # closed and manifold: sorted positions pair up 0-1, 2-3, …
        a, b = order[0::2], order[1::2]
    else:
        i = np.flatnonzero(pairs)
        a, b = order[i], order[i + 1]
    twin[a] = b
    twin[b] = a
    if not with_edges:
        return HalfEdges(face_offsets, twin, cycles=cycles)
    starts_run = np.concatenate([[True], ~same_edge])
    run_starts = np.flatnonzero(starts_run)
    edge_of_corner = np.empty(k, dtype=np.int64)
    edge_of_corner[order] = np.cumsum(starts_run) - 1
    first_key = edge_key[run_starts]
    edges = np.stack([first_key // n_vertices, first_key % n_vertices], axis=1)
    return HalfEdges(face_offsets, twin, edge_of_corner, edges, np.diff(np.append(run_starts, k)), cycles=cycles)


def sorted_edges(corner_verts, face_offsets, n_vertices):
    """(edges (e, 2) int64, edge_of_corner (k,) int64): the edges of any polygon mesh, sorted.

    The same as ``half_edges(..., require_manifold=False, with_edges=True)`` gives (edges
    ``(lo, hi)`` ascending, each corner's edge the one to its next corner), without the
    twins, cycles and orientation checks: a packed sort of the k corner keys, built in
    place, so the peak stays near 4 (k,) int64 arrays (about 190 MiB at 6 million corners,
    against 620 MiB for :func:`half_edges`).
    """
    corner_verts = index_array(corner_verts)
    k = corner_verts.size
    n = int(n_vertices)
    dst = next_in_faces(corner_verts, face_offsets)
    key = np.minimum(corner_verts, dst, dtype=np.int64)     # int64 keys whatever the indices' type
    np.maximum(corner_verts, dst, out=dst)
    key *= n
    key += dst                                               # lo * n + hi
    del dst
    corner_bits = max(int(k - 1).bit_length(), 1)
    if (int(n) ** 2).bit_length() + corner_bits <= 63:
        key <<= corner_bits
        key |= np.arange(k, dtype=np.int64)
        key.sort()
        order = key & ((1 << corner_bits) - 1)
        key >>= corner_bits
    else:
        order = np.argsort(key)
        key = key[order]
    starts_run = np.empty(k, dtype=bool)
    starts_run[:1] = True
    np.not_equal(key[1:], key[:-1], out=starts_run[1:])
    run_index = np.cumsum(starts_run, dtype=np.int64)
    run_index -= 1
    edge_of_corner = np.empty(k, dtype=np.int64)
    edge_of_corner[order] = run_index
    del order, run_index
    first_key = key[starts_run]
    del key, starts_run
    edges = np.empty((first_key.size, 2), dtype=np.int64)
    np.floor_divide(first_key, n, out=edges[:, 0])
    np.remainder(first_key, n, out=edges[:, 1])
    return edges, edge_of_corner


def twins_from_corner_edges(src, dst, corner_edge, require_manifold=True):
    """(k,) twin of every half-edge src -> dst (k,) given each corner's edge id (k,); -1 if none.

    int32 on the usual path below 2**30 corners (first + last corner of an edge fits), int64 otherwise.

    One scatter leaves one corner per edge; every other corner pairs with it, and the
    pair counts when the edge has exactly two corners. Refusals as :func:`half_edges`.
    """
    k = src.size
    if corner_edge.shape != (k,) or (k and corner_edge.min() < 0):
        raise MeshError("malformed", f"expected {k} non-negative corner edge indices", (), "EDGE")
    n_edges = int(corner_edge.max()) + 1 if k else 0
    if k:
        # The usual case, every edge with one or two corners: the other corner of an edge is the
        # sum of its first and last corner less this one, by two scatters and two gathers (at
        # 983,040 corners 2x faster than the general pass below, which pairs by masks). An edge
        # has at most two corners exactly when every corner is its edge's first or last one, so
        # no bincount is needed. Scratch in int32 below 2**31 corners (the sum is int64): 150
        # MiB instead of 210 at the peak of 6 million corners.
        index_type = np.int32 if k < 2 ** 31 else np.int64
        # the twin in int32 too when first + last fits (below 2**30 corners): the ring walk that
        # follows reads it max-valence times (vertex_rings 0.8x with int32 twins, measured)
        twin_type = np.int32 if 2 * k < 2 ** 31 else np.int64
        # One intp copy of the edge ids for the two scatters and two gathers: numpy scatters through
        # int32 indices converting them piecewise, and np.take copies a non-intp index per call
        # (the four 0.6x the time with the copy, measured at 983,040 corners). The copy (8 bytes a
        # corner) is held here only, below the conversion's peak (to_simplex's at 3.9 million corners
        # unchanged, measured).
        edge = corner_edge.astype(np.intp, copy=False)
        corner = np.arange(k, dtype=index_type)
        first = np.empty(n_edges, dtype=index_type)
        first[edge[::-1]] = corner[::-1]
        last = np.empty(n_edges, dtype=index_type)
        last[edge] = corner
        twin = np.take(first, edge).astype(twin_type, copy=False)
        del first
        at_an_end = twin == corner
        gathered = np.take(last, edge)
        del last, edge
        at_an_end |= gathered == corner
        twin += gathered
        del gathered
        twin -= corner
        paired = twin != corner
        if at_an_end.all():
            opposite = src[twin] == dst          # fancy indexing: no widened copy of the int32 twins
            closed = bool(paired.all())          # (then no masks over the corners)
            if opposite.all() if closed else opposite[paired].all():   # a consistent manifold
                if not closed:
                    twin[~paired] = -1
                return twin
            del opposite
        del twin, paired, at_an_end
    corner_edge = corner_edge.astype(np.int64, copy=False)
    corners_per_edge = np.bincount(corner_edge, minlength=n_edges)
    corner = np.arange(k, dtype=np.int64)
    kept = np.empty(n_edges, dtype=np.int64)
    kept[corner_edge] = corner
    partner = kept[corner_edge]
    b = np.flatnonzero(partner != corner)
    a = partner[b]
    two = corners_per_edge[corner_edge[b]] == 2
    a, b = a[two], b[two]
    opposite = src[a] == dst[b]
    if not (opposite | (src[a] == src[b])).all():
        raise MeshError("malformed", "corner edges disagree with the corners' vertices", (), "EDGE")
    if require_manifold:
        def pairs_of(corners):
            return np.unique(np.stack([np.minimum(src[corners], dst[corners]),
                                       np.maximum(src[corners], dst[corners])], axis=1), axis=0)
        refuse_edges(pairs_of(kept[corners_per_edge > 2]), "non_manifold_edges",
                     "edges shared by more than two faces")
        refuse_edges(pairs_of(a[~opposite]), "inconsistent_orientation",
                     "edges whose two faces disagree on orientation")
    twin = np.full(k, -1, dtype=np.int64)
    twin[a[opposite]] = b[opposite]
    twin[b[opposite]] = a[opposite]
    return twin


@dataclass(frozen=True)
class VertexRings:
    """The corners around every vertex, counter-clockwise seen from outside.

    ring: (k,) corner ids grouped by vertex, in the twins' type (int32 from Blender's corner
    edges, see :func:`twins_from_corner_edges`; int64 otherwise); vertex v owns
    ``ring[offsets[v]:offsets[v+1]]``. For a boundary vertex the ring is the open fan
    from the face after its outgoing boundary edge to the face before its incoming one.
    offsets: (n+1,) int64. valence: (n,) corners per vertex. is_boundary: (n,) bool.
    """

    ring: np.ndarray
    offsets: np.ndarray
    valence: np.ndarray
    is_boundary: np.ndarray


def vertex_rings(corner_verts, he, n_vertices):
    """Order the corners around each vertex (``non_manifold_vertices`` refused).

    The face after corner c counter-clockwise around its vertex is the one across the
    edge entering c: ``twin[prev_corner[c]]``. All rings are walked in lockstep, one
    step per ring position, so the loop runs max-valence times over shrinking arrays.
    A vertex whose walk ends before visiting all its corners has a second fan.
    """
    k = corner_verts.size
    # one intp copy of the vertex ids for the bincount and the start scatter: both convert int32
    # indices piecewise (0.8x the two with the copy, measured at 983,040 corners)
    vertex = corner_verts.astype(np.intp, copy=False)
    valence = np.bincount(vertex, minlength=n_vertices)
    offsets = np.zeros(n_vertices + 1, dtype=np.int64)
    np.cumsum(valence, out=offsets[1:])
    successor = next_in_faces(he.twin, he.face_offsets, step=-1)   # twin[prev_corner]

    chain_starts = np.flatnonzero(he.twin < 0)
    starts_per_vertex = np.bincount(vertex[chain_starts], minlength=n_vertices)
    refuse_if(starts_per_vertex > 1, "non_manifold_vertices",
              "vertices where separate fans of faces meet", "VERT")
    is_boundary = starts_per_vertex == 1

    # corner ids in the twins' type (int32 from Blender's corner edges): half the bytes per step
    corner_type = successor.dtype if successor.dtype == np.int32 else np.int64
    start = np.empty(n_vertices, dtype=corner_type)
    start[vertex] = np.arange(k, dtype=corner_type)   # any corner starts a closed ring
    start[vertex[chain_starts]] = chain_starts        # an open one starts at its boundary
    del vertex

    # No walk of a true ring outlasts the largest valence; twins that disagree with the faces (a
    # caller's corner edges off by a corner) can lead one round a cycle that never comes back to
    # its start: such walks stop there, unfinished (refused below), their last steps written past
    # the k slots into a margin instead of out of bounds.
    longest = int(valence.max()) if k else 0
    ring = np.empty(k + longest + 1, dtype=corner_type)
    visited = np.zeros(n_vertices, dtype=np.int64)
    if valence.all():  # no loose vertices (the usual case): every vertex walks, nothing gathered
        active = np.arange(n_vertices, dtype=np.int64)
        first = current = start
        # ring positions in intp (offsets' own type, copied: advanced in place): the ring scatter
        # converts int32 indices piecewise (the walk 0.9x this way, measured)
        position = offsets[:-1].copy()
    else:
        active = np.flatnonzero(valence > 0)
        first = current = np.take(start, active)
        position = offsets[active]
    ring[position] = current
    closed = chain_starts.size == 0        # then no walk meets a boundary (-1): one compare per step
    step = 1
    while active.size and step <= longest:
        following = np.take(successor, current)
        going = following != first
        if not closed:
            going &= following >= 0
        if going.all():  # nobody finished: skip the compaction
            current = following
            position += 1                  # our own array: in place
        else:
            visited[active[~going]] = step
            active, current, first = active[going], following[going], first[going]
            position = position[going] + 1
        ring[position] = current
        step += 1
    refuse_if(visited != valence, "non_manifold_vertices",
              "vertices where separate fans of faces meet", "VERT")
    return VertexRings(ring[:k], offsets, valence, is_boundary)

