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

from .errors import MeshError, refuse_if


@dataclass(frozen=True)
class HalfEdges:
    """Corner/half-edge adjacency of a polygon mesh (k corners, e edges).

    face_of_corner, next_corner, prev_corner: (k,) int64, within the corner's face.
    twin: (k,) int64, the opposite half-edge's corner, -1 on the boundary.
    edge_of_corner: (k,) int64 into ``edges``; edges: (e, 2) int64, ``edges[:,0] < edges[:,1]``.
    edge_face_count: (e,) int64, faces using each edge (1 boundary, 2 interior, >2 non-manifold).
    """

    face_of_corner: np.ndarray
    next_corner: np.ndarray
    prev_corner: np.ndarray
    twin: np.ndarray
    edge_of_corner: np.ndarray
    edges: np.ndarray
    edge_face_count: np.ndarray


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
    face_of_corner = np.repeat(np.arange(sizes.size, dtype=np.int64), sizes)
    key = face_of_corner * n_vertices + corner_verts
    sorted_key = np.sort(key)
    repeated = sorted_key[1:] == sorted_key[:-1]
    refuse_if(np.unique(sorted_key[1:][repeated] // n_vertices), "degenerate_faces",
              "faces that use the same vertex twice", "FACE")
    return corner_verts, face_offsets


def half_edges(corner_verts, face_offsets, n_vertices, *, require_manifold=True):
    """Build :class:`HalfEdges` for a validated polygon mesh.

    With ``require_manifold`` (default), refuses edges used by more than two faces
    (``non_manifold_edges``) and edges whose two faces traverse them in the same
    direction (``inconsistent_orientation``); offending edges are reported as vertex
    pairs. Without it, ``twin`` pairs only edges used exactly twice in opposite directions.
    """
    k = corner_verts.size
    sizes = np.diff(face_offsets)
    face_of_corner = np.repeat(np.arange(sizes.size, dtype=np.int64), sizes)
    corner = np.arange(k, dtype=np.int64)
    first = face_offsets[:-1][face_of_corner]
    last = face_offsets[1:][face_of_corner] - 1
    next_corner = np.where(corner == last, first, corner + 1)
    prev_corner = np.where(corner == first, last, corner - 1)

    src = corner_verts
    dst = corner_verts[next_corner]
    lo = np.minimum(src, dst)
    hi = np.maximum(src, dst)
    key = lo * np.int64(n_vertices) + hi
    order = np.argsort(key)
    sorted_key = key[order]
    starts_run = np.empty(k, dtype=bool)
    starts_run[:1] = True
    np.not_equal(sorted_key[1:], sorted_key[:-1], out=starts_run[1:])
    run_starts = np.flatnonzero(starts_run)
    edge_face_count = np.diff(np.append(run_starts, k))
    edge_of_corner = np.empty(k, dtype=np.int64)
    edge_of_corner[order] = np.cumsum(starts_run) - 1
    first_corner_of_edge = order[run_starts]
    edges = np.stack([lo[first_corner_of_edge], hi[first_corner_of_edge]], axis=1)

    paired = run_starts[edge_face_count == 2]
    a, b = order[paired], order[paired + 1]
    opposite = src[a] != src[b]
    if require_manifold:
        refuse_if(edge_face_count > 2, "non_manifold_edges",
                  "edges shared by more than two faces", "EDGE", pairs=edges)
        refuse_if(edge_of_corner[a[~opposite]], "inconsistent_orientation",
                  "edges whose two faces disagree on orientation", "EDGE", pairs=edges)
    twin = np.full(k, -1, dtype=np.int64)
    twin[a[opposite]] = b[opposite]
    twin[b[opposite]] = a[opposite]
    return HalfEdges(face_of_corner, next_corner, prev_corner, twin,
                     edge_of_corner, edges, edge_face_count)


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
    edge entering c: ``twin[prev_corner[c]]``. Rings are ranked by pointer jumping, so
    the cost is O(k log(max valence)) with no loop over vertices.
    """
    k = corner_verts.size
    valence = np.bincount(corner_verts, minlength=n_vertices)
    offsets = np.zeros(n_vertices + 1, dtype=np.int64)
    np.cumsum(valence, out=offsets[1:])
    successor = he.twin[he.prev_corner]

    chain_starts = np.flatnonzero(he.twin < 0)
    starts_per_vertex = np.bincount(corner_verts[chain_starts], minlength=n_vertices)
    refuse_if(starts_per_vertex > 1, "non_manifold_vertices",
              "vertices where separate fans of faces meet", "VERT")
    is_boundary = starts_per_vertex == 1

    start = np.full(n_vertices, -1, dtype=np.int64)
    start[corner_verts] = np.arange(k, dtype=np.int64)
    start[corner_verts[chain_starts]] = chain_starts
    closed = np.flatnonzero(~is_boundary & (valence > 0))
    # Open each closed ring just before its start corner so that every ring is a chain.
    successor[he.next_corner[he.twin[start[closed]]]] = -1

    distance = (successor >= 0).astype(np.int64)
    pointer = successor.copy()
    active = np.flatnonzero(pointer >= 0)
    steps = int(np.ceil(np.log2(max(int(valence.max(initial=1)), 2)))) + 1
    for _ in range(steps):
        if active.size == 0:
            break
        target = pointer[active]
        distance[active] += distance[target]
        pointer[active] = pointer[target]
        active = active[pointer[active] >= 0]
    # Corners still on a cycle belong to a second closed fan at the same vertex.
    refuse_if(np.unique(corner_verts[active]), "non_manifold_vertices",
              "vertices where separate fans of faces meet", "VERT")

    rank = valence[corner_verts] - 1 - distance
    ring = np.empty(k, dtype=np.int64)
    ring[offsets[corner_verts] + rank] = np.arange(k, dtype=np.int64)
    return VertexRings(ring, offsets, valence, is_boundary)


def unique_edges(triangles, n_vertices):
    """(E, 2) int64 undirected edges of (m, 3) triangles, ``[:,0] < [:,1]``, sorted."""
    a = triangles.ravel()
    b = np.roll(triangles, -1, axis=1).ravel()
    key = np.unique(np.minimum(a, b) * np.int64(n_vertices) + np.maximum(a, b))
    return np.stack([key // n_vertices, key % n_vertices], axis=1)
