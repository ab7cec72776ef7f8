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


@dataclass(frozen=True)
class HalfEdges:
    """Corner/half-edge adjacency of a polygon mesh (k corners, e edges).

    face_of_corner, next_corner, prev_corner: (k,) int64, within the corner's face.
    twin: (k,) int64, the opposite half-edge's corner, -1 on the boundary.
    With ``with_edges``: edges (e, 2) int64 with ``edges[:,0] < edges[:,1]``,
    edge_of_corner (k,) into it and edge_face_count (e,) (1 boundary, 2 interior,
    >2 non-manifold); otherwise these three are None.
    """

    face_of_corner: np.ndarray
    next_corner: np.ndarray
    prev_corner: np.ndarray
    twin: np.ndarray
    edge_of_corner: np.ndarray = None
    edges: np.ndarray = None
    edge_face_count: np.ndarray = None


def face_offsets_of_triangles(n_triangles):
    """(m+1,) offsets of m triangles stored corner after corner."""
    return np.arange(0, 3 * n_triangles + 1, 3, dtype=np.int64)


def check_polygons(corner_verts, face_offsets, n_vertices):
    """Validate raw polygon arrays; return them as int64.

    Refuses (MeshError): malformed offsets, out-of-range indices, faces with fewer than
    3 corners, faces that use a vertex twice.
    """
    corner_verts = np.asarray(corner_verts, dtype=np.int64).ravel()
    face_offsets = np.asarray(face_offsets, dtype=np.int64).ravel()
    if face_offsets.size == 0 or face_offsets[0] != 0 or face_offsets[-1] != corner_verts.size:
        raise MeshError("malformed", "face offsets do not cover the corner array", (), "FACE")
    sizes = np.diff(face_offsets)
    refuse_if(sizes < 3, "degenerate_faces", "faces with fewer than 3 corners", "FACE")
    if corner_verts.size and (corner_verts.min() < 0 or corner_verts.max() >= n_vertices):
        bad = np.flatnonzero((corner_verts < 0) | (corner_verts >= n_vertices))
        faces = np.searchsorted(face_offsets, bad, side="right") - 1
        refuse_if(np.unique(faces), "bad_indices", "faces with vertex indices out of range", "FACE")
    repeated = []
    for L in np.unique(sizes):  # compare every pair of corners, one face size at a time
        faces = np.flatnonzero(sizes == L)
        if faces.size == sizes.size:  # one face size: columns of a view, nothing gathered
            columns = [corner_verts.reshape(-1, L)[:, i] for i in range(L)]
        else:  # gathered one column at a time: contiguous rows, ~1.5x faster to compare than 2-D fancy indexing
            starts = face_offsets[faces]
            columns = [np.take(corner_verts, starts + i) for i in range(L)]
        bad = np.zeros(faces.size, dtype=bool)
        for i in range(L):
            for j in range(i + 1, L):
                bad |= columns[i] == columns[j]
        repeated.append(faces[bad])
    refuse_if(np.sort(np.concatenate([np.zeros(0, np.int64), *repeated])), "degenerate_faces",
              "faces that use the same vertex twice", "FACE")  # no faces: nothing repeated, no error
    return corner_verts, face_offsets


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
               corner_edge=None):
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
    """
    face_of_corner, next_corner, prev_corner = corner_cycles(face_offsets)
    k = corner_verts.size
    src = corner_verts
    dst = corner_verts[next_corner]
    if corner_edge is not None:
        if with_edges:
            raise ValueError("with_edges builds the edges itself; do not pass corner_edge with it")
        twin = twins_from_corner_edges(src, dst, np.asarray(corner_edge, dtype=np.int64), require_manifold)
        return HalfEdges(face_of_corner, next_corner, prev_corner, twin)
    key = np.minimum(src, dst)                                 # built in place: (lo * n + hi) << 1 | a > b
    key *= n_vertices
    key += np.maximum(src, dst)
    key <<= 1
    key |= src > dst
    corner_bits = max(int(k - 1).bit_length(), 1)
    if (2 * int(n_vertices) ** 2).bit_length() + corner_bits <= 63:
        packed = key
        packed <<= corner_bits
        packed |= np.arange(k, dtype=np.int64)
        packed.sort()
        order = packed & ((1 << corner_bits) - 1)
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
        return HalfEdges(face_of_corner, next_corner, prev_corner, twin)
    starts_run = np.concatenate([[True], ~same_edge])
    run_starts = np.flatnonzero(starts_run)
    edge_of_corner = np.empty(k, dtype=np.int64)
    edge_of_corner[order] = np.cumsum(starts_run) - 1
    first_key = edge_key[run_starts]
    edges = np.stack([first_key // n_vertices, first_key % n_vertices], axis=1)
    return HalfEdges(face_of_corner, next_corner, prev_corner, twin,
                     edge_of_corner, edges, np.diff(np.append(run_starts, k)))


def sorted_edges(corner_verts, face_offsets, n_vertices):
    """(edges (e, 2) int64, edge_of_corner (k,) int64): the edges of any polygon mesh, sorted.

    The same as ``half_edges(..., require_manifold=False, with_edges=True)`` gives (edges
    ``(lo, hi)`` ascending, each corner's edge the one to its next corner), without the
    twins, cycles and orientation checks: a packed sort of the k corner keys, built in
    place, so the peak stays near 4 (k,) int64 arrays (about 190 MiB at 6 million corners,
    against 620 MiB for :func:`half_edges`).
    """
    corner_verts = np.asarray(corner_verts, dtype=np.int64)
    k = corner_verts.size
    n = int(n_vertices)
    next_corner = np.arange(1, k + 1, dtype=np.int64)
    next_corner[face_offsets[1:] - 1] = face_offsets[:-1]   # the last corner wraps to the first
    dst = np.take(corner_verts, next_corner)
    del next_corner
    key = np.minimum(corner_verts, dst)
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

    One scatter leaves one corner per edge; every other corner pairs with it, and the
    pair counts when the edge has exactly two corners. Refusals as :func:`half_edges`.
    """
    k = src.size
    if corner_edge.shape != (k,) or (k and corner_edge.min() < 0):
        raise MeshError("malformed", f"expected {k} non-negative corner edge indices", (), "EDGE")
    n_edges = int(corner_edge.max()) + 1 if k else 0
    corners_per_edge = np.bincount(corner_edge, minlength=n_edges)
    corner = np.arange(k, dtype=np.int64)
    if k and corners_per_edge.max() <= 2:
        # Every edge has one or two corners (the usual case): the other corner of an edge is the
        # sum of its first and last corner less this one, by two scatters and two gathers
        # (at 983,040 corners 2x faster than the general pass below, which pairs by masks).
        first = np.empty(n_edges, dtype=np.int64)
        first[corner_edge[::-1]] = corner[::-1]
        last = np.empty(n_edges, dtype=np.int64)
        last[corner_edge] = corner
        twin = np.take(first, corner_edge)
        twin += np.take(last, corner_edge)
        twin -= corner
        paired = twin != corner
        if (np.take(src, twin) == dst)[paired].all():   # all opposite: a consistent manifold
            twin[~paired] = -1
            return twin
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

    ring: (k,) int64 corner ids grouped by vertex; vertex v owns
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
    valence = np.bincount(corner_verts, minlength=n_vertices)
    offsets = np.zeros(n_vertices + 1, dtype=np.int64)
    np.cumsum(valence, out=offsets[1:])
    successor = np.take(he.twin, he.prev_corner)           # np.take: ~1.5x faster than indexing

    chain_starts = np.flatnonzero(he.twin < 0)
    starts_per_vertex = np.bincount(corner_verts[chain_starts], minlength=n_vertices)
    refuse_if(starts_per_vertex > 1, "non_manifold_vertices",
              "vertices where separate fans of faces meet", "VERT")
    is_boundary = starts_per_vertex == 1

    start = np.empty(n_vertices, dtype=np.int64)
    start[corner_verts] = np.arange(k, dtype=np.int64)      # any corner starts a closed ring
    start[corner_verts[chain_starts]] = chain_starts        # an open one starts at its boundary

    ring = np.empty(k, dtype=np.int64)
    visited = np.zeros(n_vertices, dtype=np.int64)
    active = np.flatnonzero(valence > 0)
    first = current = np.take(start, active)
    position = offsets[active]
    ring[position] = current
    step = 1
    while active.size:
        following = np.take(successor, current)
        going = (following >= 0) & (following != first)
        if going.all():  # nobody finished: skip the compaction
            current, position = following, position + 1
        else:
            visited[active[~going]] = step
            active, current, first = active[going], following[going], first[going]
            position = position[going] + 1
        ring[position] = current
        step += 1
    refuse_if(visited != valence, "non_manifold_vertices",
              "vertices where separate fans of faces meet", "VERT")
    return VertexRings(ring, offsets, valence, is_boundary)

