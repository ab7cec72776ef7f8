# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Attributes across the dual, exactly: the index maps of one conversion, one gather per attribute.

The dual pairs elements one to one (T triangles, N triangulation vertices):

    triangulation vertex j          <-> simplex face j              POINT  <-> FACE
    triangle i                      <-> simplex vertex i            FACE   <-> POINT
    edge e                          <-> its dual edge               EDGE   <-> EDGE
    corner (triangle i, vertex j)   <-> corner (face j, vertex i)   CORNER <-> CORNER

:func:`dual_elements` writes, for every element of the dual, the element of the source it
takes its values from (:class:`DualElements`); :func:`transfer` moves an attribute with one
gather, ``values[index]``, never interpolating. :func:`convert` is a whole conversion of a
:class:`.PolygonMesh` with its attributes, vertex groups and shapes: what a file holds and
what the Blender layer reads, in numpy only.

Helpers (an open triangulation's simplex mesh, see :mod:`.dual_topology`) have no source
element and take values by these rules:

    midpoint of boundary edge e           the values of e's triangle
    corner of boundary vertex v           the values of the first triangle of v's fan (the one
                                          after the corner, counter-clockwise, in face v)
    helper edges corner(a)-midpoint(e)    the values of e
    and midpoint(e)-corner(b)
    helper corners of face v              at corner(v) and midpoint(e_out): v's corner in the
                                          first triangle; at midpoint(e_in): in the last one

Going back, helpers disappear and so do their values: simplex -> triangulation -> simplex
restores every value that follows these rules (every simplex mesh made here does); other
helper values come back by the rules.

Loose vertices (in no face) survive as loose points of the dual, after the helpers, at the
same positions and in their order; loose simplex points become loose triangulation vertices.
A POINT attribute ``X`` has no place for their values on the dual's faces, so when those
values are not all the default the dual gets a companion POINT attribute
``simplex:loose:X'`` (``X'`` the name X has on the dual) holding them at its loose points;
the way back reads it. ``point_dual_index`` of a loose point is the loose source point it
stands for.

Names that must not change domain (:data:`DOMAIN_BOUND`: Blender's ``material_index``,
``sharp_face``, ``crease_vert``, ``bevel_weight_vert``; and vertex groups, which only exist
on points) are carried exactly as ``simplex:X`` on the paired domain, and the dual gets its
own ``X`` derived by a rule: for :data:`MAJORITY` names the value most of the face's paired
faces hold (ties to the smaller value; a simplex face looks at its triangles, a triangle at
its three vertices' faces), for vertex groups the mean weight of the point's source vertices
(triangle: its 3 vertices, midpoint: the edge's 2, corner and loose point: its vertex; a
triangulation vertex: the mean over its face's triangle points). A source holding
``simplex:X`` gets ``X`` back from it exactly; its own ``X`` is dropped while it still is what
the rule derives from ``simplex:X``, and carried too (as ``simplex:X``) once edited, so each
side keeps the other's exact values: round trips restore names and never accumulate them.
``simplex:`` is a reserved prefix.

Element order: the dual's order is canonical (simplex points: triangle duals, midpoints,
corners, loose points; edges: the duals of the source's edges in its order, then the helper
edges; triangulation vertices: face duals, then loose vertices). Going back to triangles the
vertices are put where the source's ``face_dual_index`` and (for loose points)
``point_dual_index`` say when those form a permutation, so triangulation -> simplex ->
triangulation restores the original order, loose vertices included; simplex -> triangulation
-> simplex restores it for simplex meshes in canonical order (all made here), others come
back renumbered canonically, values following their elements. The dual of edge (a, b) runs
from the triangle where it runs a -> b to the other one (or the midpoint), and back, so edge
orientations survive too. Loose edges (in no face) have no dual and are dropped with a note.
"""

import os
import threading
from dataclasses import dataclass, field

import numpy as np

from .attributes import Attribute, PolygonMesh, checked_attribute, default_values
from .dual import (
    TANGENT_PLANES,
    check_method,
    check_points,
    simplex_points,
    simplex_topology,
    to_simplex,
    to_triangles,
    triangulation_points,
    triangulation_topology,
)
from .dual_geometry import closed_face_inputs, plane_inputs
from .dual_topology import DualTopology
from .errors import MeshError, refuse_if
from .simplex_geometry import simplex_attribute_values
from .tangent_planes import DEFAULT_SHARPEN, DEFAULT_W
from .topology import corner_cycles, corner_step, face_offsets_of_triangles, index_array, next_in_faces, sorted_edges

TO_SIMPLEX = "to_simplex"
TO_TRIANGLES = "to_triangles"
DIRECTIONS = (TO_SIMPLEX, TO_TRIANGLES)
PAIRED_DOMAIN = {"POINT": "FACE", "FACE": "POINT", "EDGE": "EDGE", "CORNER": "CORNER"}

# The conversion's own attributes (part of the file contract: PLY keeps them).
LEAD_FACE = "simplex_lead_face"   # simplex point -> the face its triangle starts with (-1: not a triangle)
POINT_DUAL = "point_dual_index"   # point -> its dual source element: triangle, face, or loose point (-1: helper)
FACE_DUAL = "face_dual_index"     # face -> the source point it is dual to
ROLE = "simplex_role"             # simplex points: ROLE_TRIANGLE, ROLE_MIDPOINT, ROLE_CORNER, ROLE_LOOSE
ANGLE = "simplex_angle"
METRIC = "simplex_metric"
RADIUS = "simplex_radius"
CONVERSION_ATTRIBUTES = (LEAD_FACE, POINT_DUAL, FACE_DUAL, ROLE, ANGLE, METRIC, RADIUS)
ROLE_TRIANGLE, ROLE_MIDPOINT, ROLE_CORNER, ROLE_LOOSE = 0, 1, 2, 3

STASH = "simplex:"
LOOSE = "simplex:loose:"
DOMAIN_BOUND = {"material_index": "FACE", "sharp_face": "FACE", "crease_vert": "POINT", "bevel_weight_vert": "POINT"}
MAJORITY = ("material_index", "sharp_face")
FEW_VALUES = 32  # a majority counts (segment, value) pairs up to this many distinct values, else sorts


@dataclass(frozen=True)
class DualElements:
    """The dual mesh's connectivity and, per domain, the source element of each of its elements.

    P dual points, F dual faces, K dual corners, E dual edges; L loose points.
    corner_verts (K,), face_offsets (F+1,): the dual's polygons (CSR, counter-clockwise).
    edges (E, 2), corner_edge (K,): its edges and the edge of every corner (the half-edge from
        the corner to the next one), as Blender's ``.edge_verts`` and ``.corner_edge``.
    point_source (P,): source FACE of every dual point, -1 at loose points.
    face_source (F,): source POINT of every dual face.
    edge_source (E,): source EDGE of every dual edge. corner_source (K,): source CORNER.
    loose_points (L,): the dual's loose points; loose_source (L,): the source point of each.
    real_corners (K,) bool: corners with a source of their own (False: helper corners).
    dropped_edges: source edges in no face (no dual). topology: the :class:`.DualTopology`.
    Index arrays: int32 in the TO_SIMPLEX maps when the counts allow (:func:`element_index_type`;
    Blender stores int32, and int64 maps held 200 MiB at 2 million triangles), else int64.
    """

    direction: str
    corner_verts: np.ndarray
    face_offsets: np.ndarray
    edges: np.ndarray
    corner_edge: np.ndarray
    point_source: np.ndarray
    face_source: np.ndarray
    edge_source: np.ndarray
    corner_source: np.ndarray
    loose_points: np.ndarray
    loose_source: np.ndarray
    real_corners: np.ndarray
    dropped_edges: int
    topology: DualTopology
    point_gather: np.ndarray = field(repr=False, default=None)  # point_source with loose points at 0
    _identity: dict = field(repr=False, default_factory=dict, compare=False)  # domain -> index is arange(n)

    @property
    def n_points(self):
        return self.point_source.size

    def size(self, domain):
        """Number of dual elements on ``domain``."""
        return {"POINT": self.point_source.size, "EDGE": self.edge_source.size,
                "FACE": self.face_source.size, "CORNER": self.corner_source.size}[domain]

    def source(self, domain):
        """(n,) source index of every dual element of ``domain`` (dual points: loose ones at 0)."""
        return {"POINT": self.point_gather, "EDGE": self.edge_source,
                "FACE": self.face_source, "CORNER": self.corner_source}[domain]

    def is_identity(self, domain, n_source):
        """Whether dual element k of ``domain`` is source element k, for all n_source of them
        (often so: faces of a closed simplex mesh, vertices back from it); then values need no gather."""
        key = (domain, n_source)
        if key not in self._identity:
            index = self.source(domain)
            self._identity[key] = bool(index.size == n_source and not self.loose_points.size
                                       and (index.size == 0 or (index[0] == 0 and index[-1] == n_source - 1
                                                                and (np.diff(index) == 1).all())))
        return self._identity[key]


def loose_of(n_points, used_points):
    """(L,) ascending points of ``range(n_points)`` not in ``used_points``."""
    used = np.zeros(n_points, dtype=bool)
    used[used_points] = True
    return np.flatnonzero(~used)


def corner_edges_from(corner_verts, face_offsets, edges, n_points):
    """(k,) the index in ``edges`` (e, 2) of every corner's edge (corner -> next corner).

    Refuses (``malformed``, FACE) faces whose edges are missing from the list.
    """
    face_of_corner, next_corner, _ = corner_cycles(face_offsets)
    a, b = corner_verts, corner_verts[next_corner]
    n = int(n_points)
    edge_key = np.minimum(edges[:, 0], edges[:, 1], dtype=np.int64) * n + np.maximum(edges[:, 0], edges[:, 1])
    order = np.argsort(edge_key)
    corner_key = np.minimum(a, b, dtype=np.int64) * n + np.maximum(a, b)   # int64 keys whatever the input's type
    if edge_key.size == 0:
        refuse_if(np.unique(face_of_corner), "malformed", "faces whose edges are missing from the edge list", "FACE")
    sorted_key = edge_key[order]
    at = np.minimum(np.searchsorted(sorted_key, corner_key), edge_key.size - 1)
    refuse_if(np.unique(face_of_corner[sorted_key[at] != corner_key]), "malformed",
              "faces whose edges are missing from the edge list", "FACE")
    return order[at]


def edge_corner_pair(corner_edge, n_edges, index_type=np.int64):
    """(first, last) corner of every edge (n_edges,), equal for one-corner edges, -1 where none.

    ``index_type``: their dtype (np.int32 when the corners are fewer than 2**31)."""
    k = corner_edge.size
    corners = np.arange(k, dtype=index_type)
    last = np.full(n_edges, -1, dtype=index_type)
    last[corner_edge] = corners                      # the last write wins: the largest corner
    first = np.full(n_edges, -1, dtype=index_type)
    first[corner_edge[::-1]] = corners[::-1]         # the smallest corner
    return first, last


def source_edges_and_corner_edge(corner_verts, face_offsets, n_points, edges, corner_edge):
    """The source's edges (e, 2) and corner edges (k,): given, matched, or the core's own (sorted).

    Given int32 arrays stay int32 (no copy: 23 MiB each at 2 million triangles)."""
    if edges is None:   # the core's own: as half_edges(..., with_edges=True) numbers them, at a third of the memory
        return sorted_edges(corner_verts, face_offsets, n_points)
    edges = index_array(edges).reshape(-1, 2)
    if corner_edge is None:
        corner_edge = corner_edges_from(corner_verts, face_offsets, edges, n_points)
    corner_edge = index_array(corner_edge)
    if corner_edge.shape != corner_verts.shape or (corner_edge.size and (
            corner_edge.min() < 0 or corner_edge.max() >= len(edges))):
        raise MeshError("malformed", f"expected {corner_verts.size} corner edge indices into {len(edges)} edges",
                        (), "EDGE")
    return edges, corner_edge


def corner_edge_ends(edges, corner_edge):
    """(k, 2) ``edges[corner_edge]``: the two vertices of every corner's edge.

    int32 rows (Blender's) are gathered whole, each viewed as one int64: one random gather of 8
    bytes instead of two of 4 and no contiguous copies of the columns (0.4x the time at 983,040
    corners, measured; np.take, 0.7x fancy indexing's time even with its int32 index widened).
    """
    edges = np.asarray(edges)
    if edges.dtype.itemsize == 4 and edges.flags.c_contiguous and edges.ndim == 2 and edges.shape[1] == 2:
        return np.take(edges.view(np.int64).ravel(), corner_edge).view(edges.dtype).reshape(-1, 2)
    ends = np.empty((corner_edge.size, 2), edges.dtype)
    ends[:, 0] = np.take(edges[:, 0], corner_edge)
    ends[:, 1] = np.take(edges[:, 1], corner_edge)
    return ends


def check_corner_edges(corner_verts, face_offsets, edges, corner_edge, ends=None, forward=None):
    """Refuse (MeshError naming the faces) corner edges that do not join each corner's vertex to the next one's.

    corner_verts (k,), face_offsets (f+1,); edges (e, 2); corner_edge (k,) into them, in range;
    ends: (k, 2) :func:`corner_edge_ends` and forward: (k,) ``ends[:, 0] == corner_verts`` when
    the caller has them (then not computed again).
    """
    ends = corner_edge_ends(edges, corner_edge) if ends is None else ends
    start, end = ends[:, 0], ends[:, 1]
    forward = start == corner_verts if forward is None else forward
    wide = np.result_type(ends.dtype, corner_verts.dtype)
    # {start, end} = {vertex, next vertex} exactly when start is one of them and the sums agree (the
    # other is then the other one; sums that wrap around the integer type still decide it: the wrap
    # is a bijection, in one type for both): four passes after the start's test, not seven. The
    # next vertex is the next entry but at each face's last corner: shifted views for all corners,
    # then those again with their face's first vertex (no (k,) table of next vertices built).
    last, first = face_offsets[1:] - 1, face_offsets[:-1]
    joins = forward.copy()
    joins[:-1] |= start[:-1] == corner_verts[1:]
    joins[last] = forward[last] | (start[last] == corner_verts[first])
    pair_sum = np.empty(corner_verts.size, dtype=wide)
    np.add(corner_verts[:-1], corner_verts[1:], out=pair_sum[:-1], dtype=wide)
    pair_sum[last] = np.add(corner_verts[last], corner_verts[first], dtype=wide)
    joins &= np.add(start, end, dtype=wide) == pair_sum
    if not joins.all():
        bad = np.flatnonzero(~joins)
        faces = np.unique(np.searchsorted(face_offsets, bad, side="right") - 1)
        refuse_if(faces, "malformed", "faces whose corner edges disagree with the corners' vertices", "FACE")


def element_index_type(*sizes):
    """np.int32 when every index of the maps (counts ``sizes``, times 3 for corner arithmetic)
    fits in it, else np.int64: int32 maps halve what a conversion holds (about 100 MiB at 2
    million triangles, measured) and Blender takes int32 anyway."""
    return np.int32 if 3 * max(int(n) for n in sizes) < 2 ** 31 else np.int64


def simplex_elements(topology, n_source_points, source_edges=None, source_corner_edge=None):
    """:class:`DualElements` of triangulation -> simplex mesh.

    topology: from :meth:`.DualTopology.from_triangles` on (T, 3) triangles over
    ``n_source_points`` vertices (the caller's numbering; corner 3i+k is corner k of triangle i).
    source_edges (e, 2) and source_corner_edge (3T,): the triangulation's edges and the edge
    of every corner (Blender's ``.edge_verts`` and ``.corner_edge``); when None the core
    uses its own sorted edge list (then the source has no EDGE attributes).
    The maps are int32 when the counts allow (:func:`element_index_type`), else int64.
    Gathers with int32 indices use fancy indexing: ``np.take`` first widens them to int64 (a
    (k,) copy, 46 MiB at 6 million corners), fancy indexing does not, at the same speed.
    """
    tri, caller = topology.triangles, topology.source_vertex
    T, N, S = topology.n_triangles, topology.n_vertices, topology.n_simplex_vertices
    B = topology.midpoint_vertex.size
    offsets, dual_cv = topology.face_offsets, topology.face_corner_verts
    K = dual_cv.size
    # no loose vertices: the source numbering is the topology's (caller is arange), no (3T,) copy
    cv_caller = tri.ravel() if not topology.dropped_vertices else np.take(caller, tri.ravel())
    triangle_offsets = face_offsets_of_triangles(T)   # the source's faces, as CSR
    source_edges, corner_edge = source_edges_and_corner_edge(
        cv_caller, triangle_offsets, n_source_points, source_edges, source_corner_edge)
    E_source = len(source_edges)
    index_type = element_index_type(K, S + n_source_points, E_source + 2 * B)

    loose_source = loose_of(n_source_points, caller) if topology.dropped_vertices else np.empty(0, np.int64)
    L = loose_source.size
    loose_points = S + np.arange(L, dtype=np.int64)

    # corners: simplex corner (face j, point i) <- source corner of vertex j in triangle i
    closed = B == 0
    real = np.ones(K, dtype=bool) if closed else dual_cv < T          # triangle_vertex is arange(T) here
    t = dual_cv if closed else np.where(real, dual_cv, 0)
    known = getattr(topology, "triangle_corners", None)   # (T, 3) simplex corner of every triangle corner
    if known is not None:
        corner_source = np.zeros(K, dtype=index_type)
        corner_source[np.asarray(known).ravel()] = np.arange(3 * T, dtype=index_type)
    else:
        position = getattr(topology, "corner_position", None)         # j is corner 0, 1 or 2 of t
        if position is None:  # a topology not from from_triangles: compare t's corners with j
            face_of_slot = np.repeat(np.arange(N, dtype=index_type), np.diff(offsets))
            position = (tri[:, 1][t] == face_of_slot).view(np.int8)
            position += (tri[:, 2][t] == face_of_slot).view(np.int8) * np.int8(2)
            del face_of_slot                                             # int8 and early frees: the peak
        # 3 t in one pass into a new array (t may be dual_cv itself), in the maps' type (3 t fits in it)
        corner_source = np.multiply(t, 3, out=np.empty(K, index_type), dtype=index_type, casting="unsafe")
        corner_source += position
        del position
    # the edge of simplex corner (t_s at j) is the edge entering j in t_s (shared with t_(s+1)):
    # the source's corner edges shifted by one corner within each triangle (a sequential copy),
    # gathered once. 0.6x the time of building the previous corners (a masked add) and
    # gathering through them (3.6 against 5.7 ms at 327,680 triangles, measured).
    entering_edge = next_in_faces(corner_edge, triangle_offsets, step=-1)[corner_source]
    del t
    bv = topology.boundary_vertices
    start, end = offsets[bv], offsets[bv + 1]
    if not closed:  # face v = [corner(v), midpoint(e_out), t_1 ... t_k, midpoint(e_in)]
        corner_source[start] = corner_source[start + 1] = corner_source[start + 2]
        corner_source[end - 1] = corner_source[end - 2]

    # points: triangle i <- triangle i; midpoint <- its edge's triangle; corner <- first triangle of the fan
    point_source = np.full(S + L, -1, dtype=index_type)
    point_source[:T] = np.arange(T, dtype=index_type)
    point_source[topology.midpoint_vertex] = topology.neighbours[topology.midpoint_vertex, 0]
    point_source[topology.corner_vertex] = dual_cv[start + 2]

    # edges: the dual of every source edge with faces, in the source's order, then the helper edges
    if closed and 2 * E_source == 3 * T:
        # Closed, and as many edges as corner pairs: every edge has exactly two corners, one
        # running as the edge is stored (its triangle is the dual edge's first point), one
        # against it. One gather and one scatter of the corners' triangles into the flat
        # edge table (0.55x the corner-pair scatters and masked copies below: 5.4 against 9.7
        # ms at 327,680 triangles, measured). Zero-filled so that an edge table that
        # disagrees with the corners (two corners on one side) leaves valid indices.
        backward = np.ascontiguousarray(source_edges[:, 0])[corner_edge] != cv_caller   # int32: no widened copy
        del cv_caller
        slot = np.add(corner_edge, corner_edge, dtype=index_type)
        slot += backward
        del backward
        edges = np.zeros((E_source, 2), dtype=index_type)
        edges.ravel()[slot] = np.arange(K, dtype=index_type) // index_type(3)
        del slot
        return DualElements(
            direction=TO_SIMPLEX, corner_verts=dual_cv, face_offsets=offsets, edges=edges,
            corner_edge=entering_edge.astype(index_type, copy=False), point_source=point_source,
            face_source=caller, edge_source=np.arange(E_source, dtype=index_type), corner_source=corner_source,
            loose_points=loose_points, loose_source=loose_source, real_corners=real, dropped_edges=0,
            topology=topology, point_gather=np.maximum(point_source, 0) if L else point_source)
    first, last = edge_corner_pair(corner_edge, E_source, index_type)
    every_edge = E_source == 0 or first.min() >= 0   # no loose edges: the kept edges are all, in order
    kept = np.arange(E_source, dtype=index_type) if every_edge else np.flatnonzero(first >= 0).astype(index_type)
    E_kept = kept.size
    if every_edge:
        dual_of_edge = kept
    else:
        dual_of_edge = np.full(E_source, -1, dtype=index_type)
        dual_of_edge[kept] = np.arange(E_kept, dtype=index_type)
    a_corner, b_corner = (first, last) if every_edge else (first[kept], last[kept])
    # the boundary corner of midpoint r is 3 t_r + (position of boundary_edges[r, 0] in t_r)
    mid_triangle = topology.neighbours[topology.midpoint_vertex, 0]
    boundary_corner = 3 * mid_triangle + np.argmax(tri[mid_triangle] == topology.boundary_edges[:, :1], axis=1)
    rank = np.full(3 * T if B else 0, -1, dtype=index_type)
    rank[boundary_corner] = np.arange(B, dtype=index_type)
    # (left, right): the triangle where the edge runs as stored (a -> b), then the other one
    a_is_left = cv_caller[a_corner] == (source_edges[:, 0] if every_edge else source_edges[kept, 0])
    edges = np.empty((E_kept + 2 * B, 2), dtype=index_type)   # the duals of the kept edges, then the helper edges
    left, right = edges[:E_kept, 0], edges[:E_kept, 1]       # views: filled in place, no (E,) temporaries
    np.copyto(left, b_corner)
    np.copyto(left, a_corner, where=a_is_left)
    left //= 3
    np.copyto(right, a_corner)
    np.copyto(right, b_corner, where=a_is_left)
    right //= 3
    del cv_caller
    on_boundary = np.flatnonzero(a_corner == b_corner)
    if on_boundary.size:
        c = a_corner[on_boundary]
        midpoint = T + rank[c]
        forward = a_is_left[on_boundary]
        left[on_boundary] = np.where(forward, c // 3, midpoint)
        right[on_boundary] = np.where(forward, midpoint, c // 3)
    corner_of_vertex = np.full(N, -1, dtype=index_type)
    corner_of_vertex[bv] = topology.corner_vertex
    helper_edges = edges[E_kept:]                            # in face a: corner(a) -> m; in face b: m -> corner(b)
    midpoints = T + np.arange(B, dtype=index_type)
    helper_edges[0::2, 0] = corner_of_vertex[topology.boundary_edges[:, 0]]
    helper_edges[0::2, 1] = midpoints
    helper_edges[1::2, 0] = midpoints
    helper_edges[1::2, 1] = corner_of_vertex[topology.boundary_edges[:, 1]]
    del a_is_left, left, right, first, last, a_corner, b_corner
    edge_source = kept if not B else np.concatenate([kept, np.repeat(corner_edge[boundary_corner], 2).astype(index_type)])

    dual_corner_edge = entering_edge if E_kept == E_source else dual_of_edge[entering_edge]
    dual_corner_edge = dual_corner_edge.astype(index_type, copy=False)
    del entering_edge
    if not closed:
        c_first, c_last = corner_source[start + 2], corner_source[end - 2]
        dual_corner_edge[start] = E_kept + 2 * rank[c_first]                    # corner(v) -> midpoint(e_out)
        dual_corner_edge[start + 1] = dual_of_edge[corner_edge[c_first]]          # midpoint(e_out) -> t_1
        entering = corner_step(c_last, triangle_offsets, step=-1)                 # the corner before c_last
        dual_corner_edge[end - 1] = E_kept + 2 * rank[entering] + 1               # midpoint(e_in) -> corner(v)

    return DualElements(
        direction=TO_SIMPLEX, corner_verts=dual_cv, face_offsets=offsets, edges=edges,
        corner_edge=dual_corner_edge, point_source=point_source, face_source=caller,
        edge_source=edge_source, corner_source=corner_source, loose_points=loose_points,
        loose_source=loose_source, real_corners=real, dropped_edges=int(E_source - E_kept),
        topology=topology, point_gather=np.maximum(point_source, 0) if L else point_source)  # -1 only at loose


def simplex_corners_of_triangles(topology, face_of_corner):
    """(3T,) the simplex corner (face triangles[i, k], point triangle_vertex[i]) of every triangle corner.

    A triangle's point has exactly three corners: the smallest and largest by scatters, the
    middle one from their sum (a bincount), then each is matched to its face.
    """
    cv, S = topology.face_corner_verts, topology.n_simplex_vertices
    corners = np.arange(cv.size, dtype=np.int64)
    low = np.zeros(S, dtype=np.int64)
    low[cv[::-1]] = corners[::-1]
    high = np.zeros(S, dtype=np.int64)
    high[cv] = corners
    middle = np.bincount(cv, weights=corners, minlength=S).astype(np.int64)  # exact below 2**53
    middle -= low
    middle -= high
    p = topology.triangle_vertex
    candidates = [np.take(low, p), np.take(middle, p), np.take(high, p)]
    faces = [np.take(face_of_corner, c) for c in candidates[:2]]
    tri = topology.triangles
    corner_source = np.empty((topology.n_triangles, 3), dtype=np.int64)
    for k in range(3):
        wanted = tri[:, k]
        corner_source[:, k] = np.where(faces[0] == wanted, candidates[0],
                                       np.where(faces[1] == wanted, candidates[1], candidates[2]))
    return corner_source.ravel()


def triangle_elements(topology, source_edges=None, source_corner_edge=None):
    """:class:`DualElements` of simplex mesh -> triangulation, in canonical vertex order.

    topology: from :meth:`.DualTopology.from_simplex`. source_edges (e, 2),
    source_corner_edge (k,): the simplex mesh's edges and corner edges (or None: the core's own).
    """
    T, N, S = topology.n_triangles, topology.n_vertices, topology.n_simplex_vertices
    cv, offsets = topology.face_corner_verts, topology.face_offsets
    source_edges, corner_edge = source_edges_and_corner_edge(cv, offsets, S, source_edges, source_corner_edge)
    loose_source = loose_of(S, cv) if topology.dropped_vertices else np.empty(0, np.int64)
    L = loose_source.size
    E_source = len(source_edges)
    # The caller's corner edges are checked: a closed simplex topology never reads them
    # (DualTopology.from_simplex's shortcut), and a wrong table would give Blender edges that no
    # face has. The closed maps check them on the edge ends they gather anyway.
    check = source_corner_edge is not None
    if topology.midpoint_vertex.size == 0 and 2 * E_source == cv.size:
        return closed_triangle_elements(topology, source_edges, corner_edge, loose_source, check=check)
    if check:
        check_corner_edges(cv, offsets, source_edges, corner_edge)
    face_of_corner, _, previous_corner = corner_cycles(offsets)

    # corners: triangulation corner (i, k) <- the simplex corner of point p_i in face triangles[i, k]
    known = getattr(topology, "triangle_corners", None)   # what from_simplex found, when it keeps it
    if known is not None:
        corner_source = np.asarray(known, dtype=np.int64).ravel()
    else:
        corner_source = simplex_corners_of_triangles(topology, face_of_corner)


    # edges: every simplex edge between two faces, in the simplex order (helper edges have one face)
    first, last = edge_corner_pair(corner_edge, E_source)
    kept = np.flatnonzero(first != last)   # two corners; one is a helper edge, none a loose edge
    dual_of_edge = np.full(E_source, -1, dtype=np.int64)
    dual_of_edge[kept] = np.arange(kept.size)
    a_corner, b_corner = np.take(first, kept), np.take(last, kept)
    a_runs_back = np.take(cv, a_corner) == np.take(source_edges[:, 1], kept)  # edge (p, q): the face where it runs q -> p first
    edges = np.empty((kept.size, 2), dtype=np.int64)
    edges[:, 0] = np.take(face_of_corner, np.where(a_runs_back, a_corner, b_corner))
    edges[:, 1] = np.take(face_of_corner, np.where(a_runs_back, b_corner, a_corner))
    # the edge of triangulation corner (i, k) is the simplex edge entering p_i in face triangles[i, k];
    # gathered in corner order first (nearly sequential), then once at random
    entering_edge = np.take(corner_edge, previous_corner)
    if kept.size and kept[-1] != kept.size - 1:   # edges with two faces are not simply the first ones
        entering_edge = np.take(dual_of_edge, entering_edge)
    dual_corner_edge = np.take(entering_edge, corner_source)

    point_source = np.concatenate([np.arange(N, dtype=np.int64), np.full(L, -1, dtype=np.int64)])
    return DualElements(
        direction=TO_TRIANGLES, corner_verts=topology.triangles.ravel(), face_offsets=face_offsets_of_triangles(T),
        edges=edges, corner_edge=dual_corner_edge, point_source=point_source,
        face_source=topology.triangle_vertex, edge_source=kept, corner_source=corner_source,
        loose_points=N + np.arange(L, dtype=np.int64), loose_source=loose_source,
        real_corners=np.ones(3 * T, dtype=bool), dropped_edges=int(np.count_nonzero(first < 0)),
        topology=topology, point_gather=np.maximum(point_source, 0))


def closed_triangle_elements(topology, source_edges, corner_edge, loose_source, check=False):
    """:func:`triangle_elements` of a closed simplex mesh whose every edge has two faces (no
    helper, no loose edge: twice as many corners as edges), by whole-array passes that need no
    corner cycles: 0.45x the general path's time (15-17 against 35-37 ms at 327,680 triangles, paired).
    ``check``: refuse corner edges that disagree with the corners (:func:`check_corner_edges`, on
    the edge ends gathered here anyway).

    An edge (p, q) has one corner running p -> q (its face is the dual edge's second vertex) and
    one running q -> p (the first): one gather of the edges' ends and one scatter of the corners'
    faces into the flat edge table, instead of the corner-pair scatters and two gathers through
    them. The edge entering a corner of point p in face f_k is the one leaving p in the next face
    of p's ring, f_(k+1) (the edge across triangle edge k): the corner edges gathered at the
    triangle corners, shifted by one column, instead of a (k,) shift within faces and a gather.
    """
    T, N = topology.n_triangles, topology.n_vertices
    cv, offsets = topology.face_corner_verts, topology.face_offsets
    E = len(source_edges)
    known = topology.triangle_corners
    ends = corner_edge_ends(source_edges, corner_edge)
    forward = ends[:, 0] == cv
    if check:
        check_corner_edges(cv, offsets, source_edges, corner_edge, ends=ends, forward=forward)
    del ends
    # int64 slots: a scatter through an int32 index takes 1.7x the time (measured)
    slot = np.add(corner_edge, corner_edge, dtype=np.int64)
    slot += forward
    del forward
    face_of_corner = np.repeat(np.arange(N, dtype=np.int32 if N < 2 ** 31 else np.int64), np.diff(offsets))
    # The 2E corners fill the 2E slots, each once. Every corner's edge joins its vertex to the next
    # (checked, or matched so by corner_edges_from or sorted_edges), and the mesh's E vertex pairs
    # are distinct (every point has 3 distinct neighbours: a face repeating no point, topology
    # checked), so each of the E edge ids names one pair: both corners of a pair name the same id,
    # one running each way. (A flag scatter checking it never fired in 20,000 corrupted tables.)
    # Zero-filled all the same (1 ms): should that reasoning ever fail, every index stays valid.
    edges = np.zeros((E, 2), dtype=np.int64)
    edges.ravel()[slot] = face_of_corner
    del slot
    if known is None:
        corner_source = simplex_corners_of_triangles(topology, face_of_corner.astype(np.int64))
        entering_edge = next_in_faces(corner_edge, offsets, step=-1)   # two sequential copies, no corner cycles
        dual_corner_edge = entering_edge[corner_source]
        del entering_edge
    else:
        # each edge's two corners name it (checked above): the edge entering corner k is the one
        # leaving the point's corner k + 1
        corner_source = np.asarray(known, dtype=np.int64).ravel()
        leaving = corner_edge[corner_source].reshape(T, 3)
        dual_corner_edge = np.empty_like(leaving)
        dual_corner_edge[:, :2] = leaving[:, 1:]
        dual_corner_edge[:, 2] = leaving[:, 0]
        dual_corner_edge = dual_corner_edge.ravel()
        del leaving
    del face_of_corner
    L = loose_source.size
    point_source = np.concatenate([np.arange(N, dtype=np.int64), np.full(L, -1, dtype=np.int64)])
    return DualElements(
        direction=TO_TRIANGLES, corner_verts=topology.triangles.ravel(), face_offsets=face_offsets_of_triangles(T),
        edges=edges, corner_edge=dual_corner_edge, point_source=point_source,
        face_source=topology.triangle_vertex, edge_source=np.arange(E, dtype=np.int64), corner_source=corner_source,
        loose_points=N + np.arange(L, dtype=np.int64), loose_source=loose_source,
        real_corners=np.ones(3 * T, dtype=bool), dropped_edges=0,
        topology=topology, point_gather=np.maximum(point_source, 0))


def reordered_points(elements, slot):
    """``elements`` with dual point k moved to ``slot[k]`` (slot: (P,) a permutation)."""
    inverse = np.empty_like(slot)
    inverse[slot] = np.arange(slot.size)
    point_source = elements.point_source[inverse]
    return DualElements(
        direction=elements.direction, corner_verts=np.take(slot, elements.corner_verts),
        face_offsets=elements.face_offsets, edges=np.take(slot, elements.edges), corner_edge=elements.corner_edge,
        point_source=point_source,
        face_source=elements.face_source, edge_source=elements.edge_source, corner_source=elements.corner_source,
        loose_points=slot[elements.loose_points], loose_source=elements.loose_source,
        real_corners=elements.real_corners, dropped_edges=elements.dropped_edges, topology=elements.topology,
        point_gather=np.maximum(point_source, 0))


def recorded_point_slots(attributes, elements):
    """(P,) where each canonical triangulation vertex goes, from the simplex mesh's records, or None.

    Face j goes to ``face_dual_index[j]``, loose point p to ``point_dual_index[p]``, when these
    form a permutation of the P vertices (else None: the canonical order stays).
    """
    N, L = elements.topology.n_vertices, elements.loose_source.size
    record = attributes.get(FACE_DUAL)
    if record is None or record.domain != "FACE" or len(record.values) != N:
        return None
    wanted = np.asarray(record.values, dtype=np.int64).ravel()
    if L:
        loose_record = attributes.get(POINT_DUAL)
        if loose_record is None or loose_record.domain != "POINT":
            return None
        wanted = np.concatenate([wanted, np.asarray(loose_record.values, dtype=np.int64).ravel()[elements.loose_source]])
    P = N + L
    if wanted.size != P or np.array_equal(wanted, np.arange(P)):   # the canonical order (the usual case): no count
        return None
    if wanted.min() < 0 or wanted.max() >= P or (np.bincount(wanted, minlength=P) != 1).any():
        return None
    return wanted


def dual_elements(topology, direction, n_source_points=None, source_edges=None, source_corner_edge=None):
    """:class:`DualElements` of one conversion (canonical order); see :func:`simplex_elements`."""
    if direction == TO_SIMPLEX:
        n = topology.source_vertex.max() + 1 if n_source_points is None else n_source_points
        return simplex_elements(topology, int(n), source_edges, source_corner_edge)
    if direction == TO_TRIANGLES:
        return triangle_elements(topology, source_edges, source_corner_edge)
    raise MeshError("bad_direction", f"unknown direction {direction!r}; expected one of {', '.join(DIRECTIONS)}")


def transfer(attribute, elements, loose_values=None):
    """The dual of one :class:`.Attribute`: its values gathered onto the paired domain.

    loose_values: for a FACE attribute, (L, ...) values of the dual's loose points (the
    source's companion), else the default of the type. Where the pairing is the identity the
    dual shares the source's array (treat values as read-only).
    """
    domain = PAIRED_DOMAIN[attribute.domain]
    if domain != "POINT" or not elements.loose_points.size:
        if elements.is_identity(domain, len(attribute.values)):
            return Attribute(domain, attribute.data_type, attribute.values)   # the same elements, in order
    values = np.take(attribute.values, elements.source(domain), axis=0)   # ~10x faster than fancy indexing on rows
    if domain == "POINT" and elements.loose_points.size:
        values[elements.loose_points] = (default_values(attribute.data_type, elements.loose_points.size)
                                         if loose_values is None else loose_values)
    return Attribute(domain, attribute.data_type, values)


def loose_companion(attribute, elements):
    """For a POINT attribute, the dual's ``simplex:loose:`` companion, or None when its loose values are defaults."""
    if attribute.domain != "POINT" or elements.loose_source.size == 0:
        return None
    loose = np.take(attribute.values, elements.loose_source, axis=0)
    if (loose == default_values(attribute.data_type, loose.shape[0])).all():
        return None
    values = default_values(attribute.data_type, elements.n_points)
    values[elements.loose_points] = loose
    return Attribute("POINT", attribute.data_type, values)


def distinct_count_is_two(numbers, low, high):
    """Whether ``numbers`` hold only ``low`` and ``high`` (given their min and max)."""
    return high - low == 1 or not ((numbers != low) & (numbers != high)).any()


def segment_majority(values, offsets, counted=None):
    """(f,) for each segment ``offsets[i]:offsets[i+1]`` of ``values`` (k,) the most frequent value.

    Ties go to the smaller value; ``counted`` (k,) bool leaves elements out (each segment must
    keep one). Up to :data:`FEW_VALUES` distinct values one ``bincount`` of (segment, value)
    keys does it (a few ms for a million values); beyond that a sort.
    """
    values = np.asarray(values)
    flag = values.dtype == np.bool_
    numbers = values.view(np.int8) if flag else values
    f = offsets.size - 1
    if numbers.size == 0:
        return values[:0]
    low, high = int(numbers.min()), int(numbers.max())
    if low == high:
        return np.full(f, numbers[0], dtype=numbers.dtype).view(values.dtype)
    if flag or distinct_count_is_two(numbers, low, high):   # two values (flags, two materials): one count
        hits = numbers == high
        total = np.diff(offsets)
        if counted is not None:
            hits &= counted
            total = np.add.reduceat(counted, offsets[:-1], dtype=np.int64)
        more_high = 2 * np.add.reduceat(hits, offsets[:-1], dtype=np.int64) > total   # ties: the smaller
        return np.where(more_high, high, low).astype(numbers.dtype).view(values.dtype)
    if high - low < FEW_VALUES:
        rank, present = numbers - low, None           # dense small range: the value is its own rank
        width = high - low + 1
    else:
        present = np.unique(numbers)
        rank, width = np.searchsorted(present, numbers), present.size
    if width <= FEW_VALUES:
        segment = np.repeat(np.arange(f, dtype=np.int64), np.diff(offsets))
        key = segment * width + rank
        if counted is not None:
            key = key[counted]
        counts = np.bincount(key, minlength=f * width).reshape(f, width)
        best = counts.argmax(axis=1)                 # the first maximum: the smaller value
        chosen = best + low if present is None else present[best]
        return chosen.astype(numbers.dtype).view(values.dtype)
    segment = np.repeat(np.arange(f), np.diff(offsets))
    keep = np.ones(numbers.size, dtype=bool) if counted is None else counted
    order = np.lexsort((numbers[keep], segment[keep]))
    seg, num = segment[keep][order], numbers[keep][order]
    new_run = np.concatenate([[True], (seg[1:] != seg[:-1]) | (num[1:] != num[:-1])])
    run_start = np.flatnonzero(new_run)
    run_length = np.diff(np.append(run_start, seg.size))
    run_segment = seg[run_start]
    most = np.zeros(f, dtype=np.int64)
    np.maximum.at(most, run_segment, run_length)
    winners = np.flatnonzero(run_length == most[run_segment])
    _, first = np.unique(run_segment[winners], return_index=True)   # runs are sorted by value: the smaller wins
    best = np.empty(f, dtype=numbers.dtype)
    best[run_segment[winners[first]]] = num[run_start[winners[first]]]
    return best.view(values.dtype)


def constant_value(values):
    """``values[0]`` when all of (n,) ``values`` are equal (n > 0), else None: a majority of
    them is that value whatever the segments, with no (k,) gather (the usual ``sharp_face``, all
    flat or all smooth: 0.2 instead of 2.5 ms at 983,040 corners, measured)."""
    values = np.asarray(values)
    if values.ndim != 1 or values.size == 0:
        return None
    numbers = values.view(np.int8) if values.dtype == np.bool_ else values
    return values[0] if numbers.min() == numbers.max() else None


def gathered_majority(values, index, offsets, counted=None):
    """:func:`segment_majority` of ``values[index]`` (index (k,) into (n,) values), gathering only
    when the values are not all one (see :func:`constant_value`)."""
    same = constant_value(values)
    if same is not None:
        return np.full(offsets.size - 1, same, dtype=np.asarray(values).dtype)
    return segment_majority(np.take(values, index, mode="clip"), offsets, counted)


def face_majority(attribute, elements):
    """The dual's own FACE value of a :data:`MAJORITY` attribute given on the source's faces."""
    if elements.direction == TO_SIMPLEX:   # a real corner's point is its triangle; helpers are not counted
        closed = elements.topology.midpoint_vertex.size == 0
        member_faces, counted = elements.corner_verts, None if closed else elements.real_corners
    else:
        member_faces, counted = elements.topology.triangles.ravel(), None
    values = gathered_majority(attribute.values, member_faces, elements.face_offsets, counted)
    return Attribute("FACE", attribute.data_type, values)


def point_mean_weights(weights, elements):
    """(P,) float32 derived vertex-group weights of the dual points from source point weights (n,).

    A simplex point takes the mean of its triangle's vertices (a midpoint: its edge's two, a
    corner: its vertex); a triangulation vertex the mean of its face's triangle points (not
    the helpers); a loose point the weight of its loose source point.
    """
    w = np.asarray(weights, dtype=np.float64)
    topology = elements.topology
    if elements.direction == TO_SIMPLEX:
        caller = topology.source_vertex
        out = np.empty(elements.n_points)
        # (a + b + c) / 3 by columns is .mean(axis=1) to the bit (numpy reduces 3 elements left to
        # right), 0.4x its time; and with no loose vertices the caller's numbering is the topology's
        corners = np.take(w, np.take(caller, topology.triangles)) if topology.dropped_vertices else w[topology.triangles]
        out[:topology.n_triangles] = corners[:, 0] + corners[:, 1]
        out[:topology.n_triangles] += corners[:, 2]
        out[:topology.n_triangles] /= 3
        del corners
        out[topology.midpoint_vertex] = w[caller[topology.boundary_edges]].mean(axis=1)
        out[topology.corner_vertex] = w[caller[topology.boundary_vertices]]
    else:
        offsets, cv = topology.face_offsets, topology.face_corner_verts
        if topology.midpoint_vertex.size == 0:   # closed: every corner is at a triangle point, all counted
            face_mean = np.add.reduceat(w[cv], offsets[:-1]) / np.diff(offsets)
        else:
            is_triangle = np.zeros(topology.n_simplex_vertices, dtype=bool)
            is_triangle[topology.triangle_vertex] = True
            counted = is_triangle[cv]
            total = np.add.reduceat(np.where(counted, w[cv], 0.0), offsets[:-1])
            face_mean = total / np.add.reduceat(counted.astype(np.int64), offsets[:-1])
        out = face_mean[elements.point_gather]
    out[elements.loose_points] = w[elements.loose_source]
    return out.astype(np.float32)


def source_polygons(elements):
    """(corner_verts, face_offsets, counted (k,) bool or None) of the source, in its own numbering;
    counted: corners at triangle points (a simplex source), the corners a derived value looks at."""
    topology = elements.topology
    if elements.direction == TO_SIMPLEX:
        cv = topology.source_vertex[topology.triangles].ravel()
        return cv, face_offsets_of_triangles(topology.n_triangles), None
    if topology.midpoint_vertex.size == 0:        # closed: every corner is at a triangle point
        return topology.face_corner_verts, topology.face_offsets, None
    is_triangle = np.zeros(topology.n_simplex_vertices, dtype=bool)
    is_triangle[topology.triangle_vertex] = True
    return topology.face_corner_verts, topology.face_offsets, is_triangle[topology.face_corner_verts]


def still_derived(name, attribute, stash, elements, loose_stash=None, is_group=False):
    """Whether the source's ``attribute`` is what the rules derive from its ``stash`` (``simplex:name``).

    True: it was made by a conversion and left alone, so it is dropped (the dual gets the exact
    values from the stash). False: edited since, or not derivable: it is carried as well.
    """
    cv, offsets, counted = source_polygons(elements)
    values = np.asarray(stash.values)
    if is_group and attribute.domain == "POINT" and stash.domain == "FACE" and stash.data_type == "FLOAT":
        # either way a point's derived weight is the mean over the faces around it (see point_mean_weights)
        # every corner weighted by its face's value: repeated face by face (sequential), the same
        # array as a gather through the corners' faces at a third of the time
        sums = np.bincount(cv, weights=np.repeat(values.astype(np.float64), np.diff(offsets)),
                           minlength=len(attribute.values))
        counts = np.bincount(cv, minlength=len(attribute.values))
        expected = np.divide(sums, counts, out=np.zeros_like(sums), where=counts > 0)
        if elements.loose_source.size:
            expected[elements.loose_source] = 0.0 if loose_stash is None else \
                np.asarray(loose_stash.values, dtype=np.float64)[elements.loose_source]
        return bool(np.allclose(np.asarray(attribute.values, dtype=np.float64), expected, rtol=0, atol=1e-6))
    if name in MAJORITY and attribute.domain == "FACE" and stash.domain == "POINT" \
            and stash.data_type == attribute.data_type:
        expected = gathered_majority(values, cv, offsets, counted)
        return bool(np.array_equal(expected, np.asarray(attribute.values)))
    return False


@dataclass
class CarriedAttributes:
    """What :func:`carry_attributes` gives the dual: attributes in order, vertex groups, notes."""

    attributes: dict
    vertex_groups: list
    stashed_groups: list
    notes: list


def carry_attributes(attributes, elements, vertex_groups=(), stashed_groups=()):
    """Every source attribute on the dual, by the naming rules of this module.

    attributes: {name: Attribute} of the source (the conversion's own are skipped).
    vertex_groups: names of POINT FLOAT attributes that are the source's vertex groups.
    stashed_groups: groups whose exact weights the source holds as ``simplex:<name>`` FACE
    attributes (the dual's groups of those names come from them).

    Source ``X`` with ``simplex:X``: ``simplex:X`` becomes ``X`` on the dual; ``X`` itself is
    dropped when it is still what the rules derive from ``simplex:X``, else (edited, or not
    derivable) carried as ``simplex:X``: each side keeps the other's exact values.
    Source ``X`` alone: ``simplex:X`` on the dual when X is domain-bound (plus the dual's own
    derived ``X``), else ``X``.
    """
    groups, stashed = set(vertex_groups), set(stashed_groups)
    carried, notes, derived = {}, [], []
    exact_groups, result_stashed, derived_groups = [], [], []

    def put(name, attribute):
        if name in carried or name in CONVERSION_ATTRIBUTES:
            notes.append(f"attribute {name!r} left out (its name is taken)")
        else:
            carried[name] = attribute

    for name, attribute in attributes.items():
        if name in CONVERSION_ATTRIBUTES or name.startswith(LOOSE):
            continue
        is_group = name in groups
        stash = None if name.startswith(STASH) else attributes.get(STASH + name)
        if stash is not None and (not is_group or name in stashed) and still_derived(
                name, attribute, stash, elements, attributes.get(LOOSE + STASH + name), is_group):
            continue
        companion = attributes.get(LOOSE + name)
        loose_values = None
        if attribute.domain == "FACE" and companion is not None and companion.data_type == attribute.data_type:
            loose_values = np.take(companion.values, elements.loose_source, axis=0)
        dual = transfer(attribute, elements, loose_values)
        if name.startswith(STASH):
            dual_name = name[len(STASH):]
            if dual_name in stashed and dual.domain == "POINT" and dual.data_type == "FLOAT":
                exact_groups.append(dual_name)
        elif stash is not None:                       # an edited derived value, or a user X beside simplex:X
            dual_name = STASH + name
            if is_group:
                result_stashed.append(name)
        elif is_group:
            dual_name = STASH + name
            result_stashed.append(name)
            derived_groups.append(name)
            derived.append((name, Attribute("POINT", "FLOAT", point_mean_weights(attribute.values, elements))))
        elif DOMAIN_BOUND.get(name, dual.domain) != dual.domain:
            dual_name = STASH + name
            if name in MAJORITY and attribute.domain == "FACE":
                derived.append((name, face_majority(attribute, elements)))
        else:
            dual_name = name
        put(dual_name, dual)
        extra = loose_companion(attribute, elements)
        if extra is not None:
            put(LOOSE + dual_name, extra)
    for name, attribute in derived:
        put(name, attribute)
    exact = [g for g in stashed_groups if g in exact_groups]        # in the order the source recorded
    return CarriedAttributes(carried, exact + [g for g in derived_groups if g in carried], result_stashed, notes)


@dataclass
class DualMesh:
    """One conversion's result: the dual :class:`.PolygonMesh` and what it carries.

    mesh: points (P, 3), polygons, edges (E, 2) and attributes ({name: Attribute}).
    corner_edge: (K,) edge of every corner. vertex_groups: names of mesh attributes (POINT
    FLOAT) that are vertex groups, in order. stashed_groups: groups whose exact weights are
    the mesh's ``simplex:<name>`` FACE attributes (record them with the mesh; the way back
    needs them). shapes: {name: (P, 3) float64}. notes: sentences for the user.
    """

    mesh: PolygonMesh
    corner_edge: np.ndarray
    vertex_groups: list
    stashed_groups: list
    shapes: dict
    elements: DualElements
    notes: list


def conversion_attributes(elements, points=None, simplex_values=None):
    """The conversion's own attributes of the dual (:data:`CONVERSION_ATTRIBUTES`); simplex_values:
    :func:`.simplex_geometry.simplex_attribute_values` of ``points`` when the caller has them."""
    topology, P = elements.topology, elements.n_points
    point_dual = elements.point_source.astype(np.int32)
    point_dual[elements.loose_points] = elements.loose_source
    if elements.direction == TO_TRIANGLES:
        return {FACE_DUAL: Attribute("FACE", "INT", topology.triangle_vertex.astype(np.int32)),
                POINT_DUAL: Attribute("POINT", "INT", point_dual)}
    T, S = topology.n_triangles, topology.n_simplex_vertices
    point_dual[T:S] = -1
    role = np.full(P, ROLE_TRIANGLE, dtype=np.int32)
    role[topology.midpoint_vertex] = ROLE_MIDPOINT
    role[topology.corner_vertex] = ROLE_CORNER
    role[elements.loose_points] = ROLE_LOOSE
    lead = np.full(P, -1, dtype=np.int32)
    lead[:T] = topology.lead_face
    angle, metric, radius = (simplex_attribute_values(points[:S], topology.neighbours, P) if simplex_values is None
                             else simplex_values)  # float32, 0 where none
    return {LEAD_FACE: Attribute("POINT", "INT", lead), POINT_DUAL: Attribute("POINT", "INT", point_dual),
            ROLE: Attribute("POINT", "INT", role), ANGLE: Attribute("POINT", "FLOAT", angle),
            METRIC: Attribute("POINT", "FLOAT_VECTOR", metric),
            RADIUS: Attribute("POINT", "FLOAT", radius),
            FACE_DUAL: Attribute("FACE", "INT", topology.source_vertex.astype(np.int32))}


def second_core():
    """Whether this process may run on more than one core (then :func:`in_background` uses a thread)."""
    cores = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else range(os.cpu_count() or 1)
    return len(cores) > 1


def in_background(function, *args, parallel=True, optional=False):
    """``function(*args)`` on a second thread; returns a callable that waits for its result (and
    raises what it raised). Without ``parallel`` or a second core, the call is made when the
    result is asked for.

    For independent numpy work beside a conversion's own: the element maps beside the points,
    the tangent planes' inputs beside the topology. Their big gathers and scatters release the
    GIL, so the two overlap on two cores (0.68x the operators' time at 327,680 triangles with
    the rest of issue 13, measured; Blender's Dual Mesh node uses every core too). The caller asks
    for the result after its own work, so its own errors come first, as when the two run one
    after the other; the results are the same either way (they share no writes).
    ``optional``: a head start on input the caller has not validated yet; numpy's warnings are
    silenced there and an error gives None (the caller then computes it itself).
    """
    def call():
        if not optional:
            return function(*args)
        try:
            with np.errstate(all="ignore"):
                return function(*args)
        except Exception:    # the caller's own validation says what is wrong, in its own order
            return None

    if not (parallel and second_core()):
        return call
    outcome = {}

    def run():
        try:
            outcome["value"] = call()
        except BaseException as error:   # handed to the caller, raised there
            outcome["error"] = error

    thread = threading.Thread(target=run, name="simplex_dual conversion", daemon=True)
    thread.start()

    def result():
        thread.join()
        if "error" in outcome:
            raise outcome["error"]
        return outcome["value"]
    return result


def shape_simplex_points(V, topology, method, w, refine):
    """A shape key's simplex positions: the conversion's own pass, refined as the mesh is."""
    if not refine:
        return simplex_points(V, topology, method, w)
    from .refine import refine_simplex

    return refine_simplex(V, topology, iterations=refine, method=method, w=w)[0]


def shape_triangulation_points(P, topology, method, w, sharpen, refine):
    """A shape key's triangulation positions: the conversion's own pass, refined as the mesh is."""
    if not refine:
        return triangulation_points(P, topology, method, w, sharpen)
    from .refine import refine_triangulation

    return refine_triangulation(P, topology, iterations=refine, method=method, w=w, sharpen=sharpen)[0]


def convert(mesh, direction, method=TANGENT_PLANES, w=DEFAULT_W, sharpen=DEFAULT_SHARPEN, corner_edge=None,
            vertex_groups=(), stashed_groups=(), shapes=None, refine=0, parallel=False):
    """Convert a :class:`.PolygonMesh` with everything it carries; returns a :class:`DualMesh`.

    direction: TO_SIMPLEX (every face a triangle) or TO_TRIANGLES. corner_edge: (k,) the edge
    of every corner when ``mesh.edges`` is given (else matched by a sort). vertex_groups,
    stashed_groups: see :func:`carry_attributes`. shapes: {name: (n, 3)} more positions of the
    same vertices (shape keys); each goes through the same method on the same topology, and
    the same ``refine`` iterations (:mod:`.refine`; 0 is the paper's single pass).
    parallel: run independent stages on a second thread (:func:`in_background`; the same result):
    the tangent planes' inputs beside the topology, the element maps beside the points, the
    simplex quantities beside the attribute carry. The operators' latency; off by default: the
    batch command converts files side by side instead, and the overlap holds two stages' scratch
    at once (2 million triangles: 990 instead of 881 MiB, over issue 12's 1 GB, benchmarks/large_file.py).
    Raises :class:`.MeshError` naming the problem and the offending elements.
    """
    points = np.asarray(mesh.points)
    if points.dtype != np.float32:  # float32 (Blender's own positions) is computed in float32, see core.dual
        points = points.astype(np.float64, copy=False)
    slot = None
    attributes = {name: checked_attribute(name, a, mesh.domain_size(a.domain)) for name, a in mesh.attributes.items()}
    n = points.shape[0]
    if direction == TO_SIMPLEX:
        sizes = np.diff(np.asarray(mesh.face_offsets))
        refuse_if(sizes != 3, "not_triangles", "faces that are not triangles (triangulate them first)", "FACE")
        triangles = index_array(mesh.corner_verts).reshape(-1, 3)   # int32 stays int32: no (k,) copy
        check_method(method, w)
        # The tangent planes' normals need the triangles only: computed beside the topology
        # (which validates them first: an error of this work is raised only if the topology
        # passes), then the element maps, which need the topology only, beside the points.
        planes = (in_background(plane_inputs, points, triangles, parallel=parallel, optional=True)
                  if parallel and method == TANGENT_PLANES and not refine else None)
        topology = simplex_topology(points, triangles, corner_edge)
        maps = in_background(dual_elements, topology, TO_SIMPLEX, n, mesh.edges, corner_edge, parallel=parallel)
        sm = to_simplex(points, triangles, method, w, corner_edge=corner_edge, refine=refine, topology=topology,
                        planes=None if planes is None or topology.dropped_vertices else planes())
        elements = maps()
        # the simplex angle, metric and radius need the points only: beside the shapes and the carry
        simplex_values = in_background(simplex_attribute_values, sm.points, topology.neighbours, elements.n_points,
                                       parallel=parallel)
        positions = (np.concatenate([sm.points, points[elements.loose_source]]) if elements.loose_source.size
                     else sm.points)   # no loose points: no copy (46 MiB at 2 million triangles)
        simplex_positions = sm.points   # (S, 3), a transposed (3, S) block: its rows need no copy
    elif direction == TO_TRIANGLES:
        simplex_positions = simplex_values = None
        lead = attributes.get(LEAD_FACE)
        lead = None if lead is None or lead.domain != "POINT" else np.asarray(lead.values, dtype=np.int64)
        check_method(method, w)
        topology = maps = face_inputs = None
        if points.ndim == 2:   # (else to_triangles refuses the points before any topology)
            # what the faces alone give the solve (closed_face_inputs) beside the topology, then the
            # element maps beside the points
            if parallel and method == TANGENT_PLANES and sharpen and not refine and points.dtype == np.float32:
                face_inputs = in_background(closed_face_inputs, points, mesh.corner_verts, mesh.face_offsets,
                                            parallel=parallel, optional=True)
            topology = triangulation_topology(points, mesh.corner_verts, mesh.face_offsets, lead, corner_edge)
            maps = in_background(dual_elements, topology, TO_TRIANGLES, n, mesh.edges, corner_edge,
                                 parallel=parallel)
        tm = to_triangles(points, mesh.corner_verts, mesh.face_offsets, lead, method, w, sharpen, corner_edge,
                          refine=refine, topology=topology,
                          face_inputs=None if face_inputs is None or topology.dropped_vertices else face_inputs())
        elements = maps()   # (points.ndim != 2 was refused by to_triangles: maps is set here)
        positions = (np.concatenate([tm.vertices, points[elements.loose_source]]) if elements.loose_source.size
                     else tm.vertices)   # no loose points: no copy
        slot = recorded_point_slots(attributes, elements)
        if slot is not None:
            elements = reordered_points(elements, slot)
            positions = np.take(positions, np.argsort(slot), axis=0)
    else:
        raise MeshError("bad_direction", f"unknown direction {direction!r}; expected one of {', '.join(DIRECTIONS)}")
    topology = elements.topology

    dual_shapes = {}
    for name, co in (shapes or {}).items():
        if np.array_equal(co, points):        # the basis key, as a rule: the mesh's own positions
            dual_shapes[name] = positions
            continue
        co = check_points(co, n, f"shape key {name!r}")
        if co.shape[0] != n:
            raise MeshError("bad_points", f"shape key {name!r} has {co.shape[0]} points, the mesh {n}")
        if direction == TO_SIMPLEX:
            dual = shape_simplex_points(np.take(co, topology.source_vertex, axis=0), topology, method, w, refine)
            dual_shapes[name] = np.concatenate([dual, co[elements.loose_source]])
        else:
            co = co.copy()
            co[elements.loose_source] = 0.0
            dual = np.concatenate([shape_triangulation_points(co, topology, method, w, sharpen, refine),
                                   np.asarray(shapes[name], dtype=np.float64)[elements.loose_source]])
            dual_shapes[name] = dual if slot is None else np.take(dual, np.argsort(slot), axis=0)

    carried = carry_attributes(attributes, elements, vertex_groups, stashed_groups)
    own = conversion_attributes(elements, positions if simplex_positions is None else simplex_positions,
                                None if simplex_values is None else simplex_values())
    dual_attributes = dict(own)
    dual_attributes.update((k, v) for k, v in carried.attributes.items() if k not in own)
    notes = list(carried.notes)
    if elements.loose_source.size:
        notes.append(f"kept {elements.loose_source.size} loose vertices as loose points")
    if elements.dropped_edges:
        notes.append(f"dropped {elements.dropped_edges} loose edges")
    result = PolygonMesh(positions, elements.corner_verts, elements.face_offsets, elements.edges, dual_attributes)
    return DualMesh(result, elements.corner_edge, carried.vertex_groups, carried.stashed_groups, dual_shapes,
                    elements, notes)
