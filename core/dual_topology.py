# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The connectivity shared by a triangulation and its dual simplex mesh.

Index correspondence (always):
    simplex vertex ``triangle_vertex[i]`` <-> triangle ``i``
    simplex face ``j``                   <-> triangulation vertex ``j``

Boundary convention ("keep boundaries", as Blender's Dual Mesh node): an open
triangulation's simplex mesh gets two kinds of helper vertices, numbered after the
triangle vertices:

* a *midpoint* for every boundary edge ``(a, b)``, neighbour of that edge's triangle
  and of the corners of ``a`` and ``b`` (3 neighbours, like every simplex vertex);
* a *corner* for every boundary vertex ``v``, sitting on ``v`` itself (2 neighbours).

The face of boundary vertex ``v`` is ``[corner(v), midpoint(e_out), t_1 … t_k,
midpoint(e_in)]``; its boundary edges alternate corner–midpoint. A simplex mesh whose
boundary does not follow this pattern is refused (``not_3_connected``). Going back,
a boundary triangulation vertex is its corner's position, so borders survive any
number of round trips exactly; helpers never become triangles.

A triangle's corner order is not a function of simplex topology, so
``lead_face[i]`` remembers which face triangle ``i`` starts with; without it the
triangle starts at its smallest face index.
"""

from dataclasses import dataclass

import numpy as np

from .errors import MeshError, refuse_if
from .topology import (
    check_polygons,
    check_repeated_vertices,
    check_vertex_indices,
    corner_step,
    face_offsets_of_triangles,
    half_edges,
    index_array,
    next_in_faces,
    vertex_rings,
)

ROTATIONS = np.array([[0, 1, 2], [1, 2, 0], [2, 0, 1]])  # row k: the corners of a triangle starting at k


@dataclass(frozen=True)
class DualTopology:
    """Both meshes of a dual pair (T triangles, N triangulation vertices, S simplex vertices).

    Index arrays are int64, except (to save memory at the conversions' peak; numpy indexes with
    either): :meth:`from_triangles` keeps int32 triangles as given (no copy) and writes the
    simplex point ids ``face_corner_verts`` and ``neighbours`` in int32 (below 2**31 / 3 points);
    :meth:`from_simplex` keeps int32 ``face_corner_verts`` as given, and then writes
    ``neighbours`` in int32 too (always on the closed shortcut, on the general pass when the mesh
    is closed). Arithmetic on them that can pass 2**31 must widen first.

    triangles: (T, 3), counter-clockwise, into the N triangulation vertices.
    face_corner_verts, face_offsets: the N simplex faces (CSR, counter-clockwise).
    triangle_vertex: (T,) simplex vertex of each triangle.
    boundary_edges: (B, 2) directed as in their triangle; midpoint_vertex: (B,) simplex ids.
    boundary_vertices: (C,) triangulation vertex ids; corner_vertex: (C,) simplex ids.
    neighbours: (S, 3) simplex vertex neighbours, counter-clockwise; for the simplex vertex
        of triangle (v0, v1, v2) the neighbours across edges v0v1, v1v2, v2v0; for a
        midpoint (triangle, corner(a), corner(b)); -1 rows for corners and loose vertices.
    n_simplex_vertices: S. lead_face: (T,) the face each triangle starts with.
    source_vertex: (N,) index of each triangulation vertex in the caller's input.
    dropped_vertices: loose input vertices (in no face) left out.
    triangle_corners: (T, 3) int64 or None, the simplex corner (in face triangles[i, k], at
        point triangle_vertex[i]) of triangle corner (i, k). :meth:`from_simplex` finds it on
        the way and keeps it (the maps of :mod:`.dual_attributes` then skip 26 ms of 327,680
        triangles); :meth:`from_triangles` does not: there it would save 4 ms for 30 MiB more
        at the peak of ``to_simplex`` on 1.3 million triangles (measured), and None derives it.
    corner_position: (K,) int8 or None, for every simplex corner (face j, point i) at a triangle
        point which corner of triangle i vertex j is (0, 1, 2; helper corners 0). Kept by
        :meth:`from_triangles` (K bytes), None from :meth:`from_simplex` (then derived if needed).
    """

    triangles: np.ndarray
    face_corner_verts: np.ndarray
    face_offsets: np.ndarray
    triangle_vertex: np.ndarray
    boundary_edges: np.ndarray
    midpoint_vertex: np.ndarray
    boundary_vertices: np.ndarray
    corner_vertex: np.ndarray
    neighbours: np.ndarray
    n_simplex_vertices: int
    source_vertex: np.ndarray
    dropped_vertices: int
    triangle_corners: np.ndarray = None
    corner_position: np.ndarray = None

    @property
    def n_triangles(self):
        return self.triangles.shape[0]

    @property
    def n_vertices(self):
        return self.face_offsets.size - 1

    @property
    def lead_face(self):
        return self.triangles[:, 0]

    @property
    def interior_vertices(self):
        """(N - C,) triangulation vertices not on a boundary, ascending."""
        mask = np.ones(self.n_vertices, dtype=bool)
        mask[self.boundary_vertices] = False
        return np.flatnonzero(mask)

    @classmethod
    def from_triangles(cls, triangles, n_vertices=None, corner_edge=None):
        """Validate a triangulation (m, 3) and build its dual.

        ``corner_edge`` (3m,) optional: each corner's edge id, when known (Blender's
        ``.corner_edge``), spares the sort that finds the edges; see :func:`.half_edges`.

        Refuses with :class:`MeshError` (indices in the caller's numbering): bad indices,
        triangles repeating a vertex, non-manifold edges or vertices, inconsistent
        orientation. Loose vertices are dropped; the rest keep their order.
        """
        F = np.asarray(triangles)
        if F.ndim != 2 or F.shape[1] != 3 or F.shape[0] == 0 or not np.issubdtype(F.dtype, np.integer):
            raise MeshError("not_triangles", "expected a non-empty (m, 3) integer triangle array",
                            (), "FACE")
        m = F.shape[0]
        n = int(F.max()) + 1 if n_vertices is None else int(n_vertices)
        offsets = face_offsets_of_triangles(m)
        # int32 stays int32 (index_array); the offsets are our own (no face size to check). A triangle
        # repeats a vertex exactly when one of its corners has the vertex of the next one: one
        # contiguous compare with the next vertices the twins need anyway (not three strided ones).
        corner_verts = index_array(F.ravel())
        check_vertex_indices(corner_verts, offsets, n)
        next_vertices = next_in_faces(corner_verts, offsets)
        repeats = corner_verts == next_vertices
        if repeats.any():
            refuse_if(repeats.reshape(m, 3).any(axis=1), "degenerate_faces", "faces that use the same vertex twice",
                      "FACE")
        del repeats
        if corner_edge is None:   # the sort builds its keys in place of the next vertices: its own copy
            del next_vertices     # (not held as well: a (3m,) array more at its peak)
            next_vertices = None
        he = half_edges(corner_verts, offsets, n, corner_edge=corner_edge, next_vertices=next_vertices)
        del next_vertices
        rings = vertex_rings(corner_verts, he, n)

        used = rings.valence > 0
        source_vertex = np.flatnonzero(used)
        N = source_vertex.size
        ring = rings.ring  # grouped by vertex; loose vertices own no slots
        if N == n:
            cv, valence, is_boundary, ring_offsets = corner_verts, rings.valence, rings.is_boundary, rings.offsets
        else:  # renumber without the loose vertices
            cv = (np.cumsum(used) - 1)[corner_verts]
            valence, is_boundary = rings.valence[used], rings.is_boundary[used]
            ring_offsets = np.concatenate([[0], np.cumsum(valence)])

        boundary_vertices = np.flatnonzero(is_boundary)
        C = boundary_vertices.size
        # a manifold has as many boundary edges as boundary vertices: none without a boundary vertex
        # (no pass over the (3m,) twins then)
        boundary_corners = np.flatnonzero(he.twin < 0) if C else np.zeros(0, dtype=np.int64)
        B = boundary_corners.size
        closed = B == 0
        midpoint_vertex = m + np.arange(B, dtype=np.int64)
        corner_vertex = m + B + np.arange(C, dtype=np.int64)
        S = m + B + C
        # Simplex point ids (faces, neighbours) in int32 below 2**31 / 3 points (so 3 x an id fits too):
        # 46 MiB less held through the conversion at 2 million triangles (its peak, measured in
        # benchmarks/large_file.py).
        point_type = np.int32 if 3 * S < 2 ** 31 else np.int64
        # ring holds triangle corners 3t + k: the face lists t, corner_position keeps k (int8, k bytes),
        # which the TO_SIMPLEX element maps need (two (K,) gathers and compares there: 7.5 ms at
        # 327,680 triangles, against 1 ms here).
        if closed:  # every face is just its ring of triangles, every neighbour a triangle
            face_offsets = ring_offsets
            faces = np.floor_divide(ring, 3, out=np.empty(ring.size, point_type), casting="unsafe")
            corner_position = np.subtract(ring, faces * point_type(3), out=np.empty(ring.size, np.int8),
                                          casting="unsafe")
            neighbours = np.floor_divide(he.twin, 3, out=np.empty(3 * m, point_type), casting="unsafe").reshape(m, 3)
            boundary_edges = np.empty((0, 2), dtype=np.int64)
        else:  # a boundary ring is framed by its corner and two midpoints
            midpoint_of_corner = np.full(3 * m, -1, dtype=np.int64)
            midpoint_of_corner[boundary_corners] = midpoint_vertex
            corner_of_vertex = np.full(N, -1, dtype=np.int64)
            corner_of_vertex[boundary_vertices] = corner_vertex
            face_offsets = np.concatenate([[0], np.cumsum(valence + 3 * is_boundary)])
            faces = np.empty(face_offsets[-1], dtype=point_type)
            vertex_of_slot = np.repeat(np.arange(N, dtype=np.int64), valence)
            slot_in_ring = np.arange(ring.size, dtype=np.int64) - ring_offsets[vertex_of_slot]
            shift = np.where(is_boundary, 2, 0)
            slots = face_offsets[vertex_of_slot] + shift[vertex_of_slot] + slot_in_ring
            faces[slots] = ring // 3
            corner_position = np.zeros(faces.size, dtype=np.int8)     # helper corners: 0
            corner_position[slots] = ring % 3
            bstart = face_offsets[boundary_vertices]
            first_corner = ring[ring_offsets[boundary_vertices]]
            last_corner = ring[ring_offsets[boundary_vertices + 1] - 1]
            faces[bstart] = corner_vertex
            faces[bstart + 1] = midpoint_of_corner[first_corner]
            faces[face_offsets[boundary_vertices + 1] - 1] = midpoint_of_corner[corner_step(last_corner, offsets, he, -1)]

            neighbours = np.full((S, 3), -1, dtype=point_type)
            neighbours[:m] = np.where(he.twin >= 0, he.twin // 3, midpoint_of_corner).reshape(m, 3)
            neighbours[m:m + B, 0] = boundary_corners // 3
            neighbours[m:m + B, 1] = corner_of_vertex[cv[boundary_corners]]
            after_boundary = corner_step(boundary_corners, offsets, he)   # the next corner in its triangle
            neighbours[m:m + B, 2] = corner_of_vertex[cv[after_boundary]]
            boundary_edges = np.stack([cv[boundary_corners], cv[after_boundary]], 1).astype(np.int64)

        return cls(
            triangles=cv.reshape(m, 3),
            face_corner_verts=faces,
            face_offsets=face_offsets,
            triangle_vertex=np.arange(m, dtype=np.int64),
            boundary_edges=boundary_edges,
            midpoint_vertex=midpoint_vertex,
            boundary_vertices=boundary_vertices,
            corner_vertex=corner_vertex,
            neighbours=neighbours,
            n_simplex_vertices=S,
            source_vertex=source_vertex,
            dropped_vertices=int(n - N),
            corner_position=corner_position,
        )

    @classmethod
    def from_simplex(cls, corner_verts, face_offsets, n_points, lead_face=None, corner_edge=None):
        """Validate a simplex mesh (polygon CSR over ``n_points`` vertices) and build its dual.

        Every vertex must have 3 neighbours, except the boundary corners of the
        convention above; ``lead_face`` (n_points,) optional, entries that are not one
        of the vertex's faces are ignored; ``corner_edge`` as in :meth:`from_triangles`, read
        only where twins are needed: a closed mesh (every point in 3 faces) is built by
        :func:`closed_trivalent_topology`, which needs none (and so does not check them).
        Loose points are left out (counted).
        Refuses with :class:`MeshError`: everything :meth:`from_triangles` refuses, plus
        ``not_3_connected`` and ``bad_boundary``.
        """
        # int32 stays int32; vertices repeated in a face are caught by the closed shortcut's own test
        # (a point's three faces distinct), else checked below: 2.5 of check_polygons' 3.5 ms at
        # 327,680 points (measured)
        cv, offsets = check_polygons(corner_verts, face_offsets, int(n_points), widen=False, repeats=False)
        S = int(n_points)
        N = offsets.size - 1
        if N == 0:
            raise MeshError("empty", "the simplex mesh has no faces", (), "FACE")
        closed = closed_trivalent_topology(cv, offsets, S, lead_face)
        if closed is not None:
            return closed
        check_repeated_vertices(cv, offsets)
        return cls.from_general_simplex(cv, offsets, S, lead_face, corner_edge)

    @classmethod
    def from_general_simplex(cls, cv, offsets, S, lead_face=None, corner_edge=None):
        """:meth:`from_simplex` by half-edges and vertex rings: any simplex mesh (boundaries, loose
        points), and the refusals with their precise kinds. ``cv``, ``offsets`` checked polygons."""
        N = offsets.size - 1
        he = half_edges(cv, offsets, S, corner_edge=corner_edge)
        rings = vertex_rings(cv, he, S)
        valence, is_boundary = rings.valence, rings.is_boundary
        is_interior = (valence == 3) & ~is_boundary
        is_midpoint = (valence == 2) & is_boundary
        is_corner = (valence == 1) & is_boundary
        refuse_if((valence > 0) & ~(is_interior | is_midpoint | is_corner), "not_3_connected",
                  "vertices without exactly 3 neighbours (simplex meshes need 3, "
                  "boundary corners 2)", "VERT")
        bc = np.flatnonzero(he.twin < 0)
        u, v = cv[bc], cv[he.next_corner[bc]]
        alternate = is_corner[u] != is_corner[v]
        refuse_if(np.unique(np.concatenate([u[~alternate], v[~alternate]])), "bad_boundary",
                  "boundary vertices that do not alternate corner and midpoint", "VERT")
        if bc.size:  # a closed mesh has no boundary corners
            corners_per_face = np.bincount(he.face_of_corner[is_corner[cv]], minlength=N)
            refuse_if(corners_per_face > 1, "bad_boundary",
                      "faces with more than one boundary corner", "FACE")

        def ring_of(vertices, size):
            start = rings.offsets[vertices]
            return rings.ring[start[:, None] + np.arange(size)]

        triangle_vertex = np.flatnonzero(is_interior)
        T = triangle_vertex.size
        if T == 0:
            raise MeshError("empty", "the simplex mesh has no vertex with 3 faces", (), "VERT")
        closed = T == S  # every vertex a triangle's: rings are 3 corners each, in vertex order
        tri_corners = rings.ring.reshape(S, 3) if closed else ring_of(triangle_vertex, 3)  # (T, 3) ccw
        ring_faces = np.take(he.face_of_corner, tri_corners)   # (T, 3): the faces around each point, ccw
        f0, f1, f2 = ring_faces[:, 0], ring_faces[:, 1], ring_faces[:, 2]
        lead = np.where(f2 < np.minimum(f0, f1), 2, (f1 < f0).astype(np.int64))  # the smallest face (all distinct)
        if lead_face is not None:
            wanted = np.asarray(lead_face, dtype=np.int64).ravel()
            if wanted.size == S:
                wanted = wanted[triangle_vertex]
                lead = np.where(f0 == wanted, 0, np.where(f1 == wanted, 1, np.where(f2 == wanted, 2, lead)))
        # Each row rotated to start at its lead: column j is old column (lead + j) % 3 (ROTATIONS[lead]),
        # gathered through one flat (T, 3) index, row-local so cache-friendly: 4x faster than the six
        # nested np.where passes it replaces (4 ms instead of 18 at 327,680 triangles, measured).
        rotation = np.take(ROTATIONS, lead, axis=0)
        rotation += np.arange(0, 3 * T, 3)[:, None]
        tri_corners = np.take(tri_corners, rotation)
        triangles = np.take(ring_faces, rotation)
        del rotation, ring_faces, f0, f1, f2

        # The point across edge k of triangle i: the vertex before p_i in face triangles[i, k]. The
        # half-edge entering corner c_k is the twin of the one leaving c_(k+1) (c_(k+1) follows c_k
        # around p_i), so that vertex is the one after c_(k+1) in its face: one random gather of
        # cv[next_corner] (built in corner order) instead of two through prev_corner.
        following = np.take(next_in_faces(cv, offsets), tri_corners)
        across = np.empty_like(following)
        across[:, :2] = following[:, 1:]
        across[:, 2] = following[:, 0]
        del following
        if closed:
            neighbours = across
        else:
            neighbours = np.full((S, 3), -1, dtype=np.int64)
            for k in range(3):  # one column at a time: row-wise fancy assignment is several times slower
                neighbours[triangle_vertex, k] = across[:, k]
        midpoint_vertex = np.flatnonzero(is_midpoint)
        mid_ring = ring_of(midpoint_vertex, 2)  # (B, 2): chain of its two faces
        neighbours[midpoint_vertex, 0] = cv[he.next_corner[mid_ring[:, 1]]]
        neighbours[midpoint_vertex, 1] = cv[he.prev_corner[mid_ring[:, 1]]]
        neighbours[midpoint_vertex, 2] = cv[he.next_corner[mid_ring[:, 0]]]

        corner_vertex_all = np.flatnonzero(is_corner)
        face_of_corner_vertex = he.face_of_corner[rings.ring[rings.offsets[corner_vertex_all]]]
        order = np.argsort(face_of_corner_vertex)
        boundary_vertices = face_of_corner_vertex[order]
        corner_vertex = corner_vertex_all[order]
        face_of_helper = np.full(S, -1, dtype=np.int64)
        face_of_helper[corner_vertex] = boundary_vertices
        boundary_edges = face_of_helper[neighbours[midpoint_vertex, 1:]]

        return cls(
            triangles=triangles,
            face_corner_verts=cv,
            face_offsets=offsets,
            triangle_vertex=triangle_vertex,
            boundary_edges=boundary_edges.reshape(-1, 2),
            midpoint_vertex=midpoint_vertex,
            boundary_vertices=boundary_vertices,
            corner_vertex=corner_vertex,
            neighbours=neighbours,
            n_simplex_vertices=S,
            source_vertex=np.arange(N, dtype=np.int64),
            dropped_vertices=int(np.count_nonzero(valence == 0)),
            triangle_corners=tri_corners,
        )


# Row 3 * backward + r: a point's three corners, stored (first, middle, last) in corner order, in
# counter-clockwise order starting at stored corner r; backward 0 is the ring first -> middle ->
# last, backward 1 the ring first -> last -> middle.
RING_ORDERS = np.array([[0, 1, 2], [1, 2, 0], [2, 0, 1], [0, 2, 1], [1, 0, 2], [2, 1, 0]])


def closed_trivalent_topology(cv, offsets, S, lead_face=None):
    """:meth:`DualTopology.from_simplex` of a closed simplex mesh (every point in exactly 3 faces:
    no boundary, no loose point), or None when the mesh is not one (then the general pass
    decides, and refuses what it must). ``cv``, ``offsets``: polygons checked by
    :func:`.check_polygons` except for repeated vertices, which this checks its own way.

    Fixed-width (3, S) tables instead of half-edges and ring walks (about 0.5x the time of
    :meth:`DualTopology.from_general_simplex` at 327,680 points, measured). A point's corners
    are found in corner order by three scatters, the last, then the last of the others, then the
    one left: every point gets one in each exactly when each has 3 corners (given 3S corners).
    Corners in corner order are in ascending faces; strictly ascending for every point exactly
    when no face uses a point twice. The first is then in the smallest face: the default lead.
    Corner c' follows c counter-clockwise around their point when the vertex after c' in its
    face is the vertex before c (the edge entering c, reversed, leaves c'). When the three
    corners of every point chain so, each edge p -> u is used exactly once each way (the
    vertices before and after a corner differ: faces repeat no point), so the mesh is a
    closed, consistently oriented manifold with one fan per point: everything the half-edge
    pass and the ring walk check.
    """
    K = cv.size
    if K != 3 * S:
        return None
    # Tables are (3, S), one contiguous row per stored corner (first, middle, last): the ascending,
    # orientation and lead-face tests run on contiguous rows, and two (k,) gathers of the vertices
    # before and after the corners beat one (k, 2) gather of both built with strided writes
    # (together 0.87x the time of the (S, 3) tables, measured at 327,680 points).
    # Scatters keep the last write: the last corner of each point, then the last of the others (the
    # middle), then the one left (the first): one (k,) scatter and two (S,) ones instead of a second,
    # reversed (k,) scatter for the first corners (0.97x the time, measured). Their indices in intp:
    # numpy scatters through int32 indices converting them piecewise (0.97x with one conversion).
    index_type = np.int32 if K < 2 ** 31 else np.int64
    stored = np.empty((3, S), dtype=np.int64)        # each point's corners in corner order
    first, middle, last = stored
    vertex = cv.astype(np.intp)
    last.fill(-1)
    last[vertex] = np.arange(K, dtype=np.int64)
    if not (last >= 0).all():                        # a point in no face
        return None
    left = np.ones(K, dtype=bool)                    # corners not yet assigned
    left[last] = False
    others = np.flatnonzero(left)                    # 2S corners
    middle.fill(-1)
    middle[np.take(vertex, others)] = others
    del others
    if not (middle >= 0).all():                      # a point with 1 corner
        return None
    left[middle] = False
    others = np.flatnonzero(left)                    # S corners
    del left
    first.fill(-1)
    first[np.take(vertex, others)] = others
    del others, vertex
    if not (first >= 0).all():                       # a point with 2 corners (so another has 4 or more)
        return None
    N = offsets.size - 1
    # int32 faces below 2**31 (widened once at the end: 0.94x the time, measured)
    faces = np.take(np.repeat(np.arange(N, dtype=index_type), np.diff(offsets)), stored)   # (3, S) ascending
    # strictly ascending exactly when no face uses a point twice (the check check_polygons skipped)
    if not ((faces[0] < faces[1]) & (faces[1] < faces[2])).all():
        return None
    before = np.take(next_in_faces(cv, offsets, step=-1), stored)    # (3, S) the vertex before each corner
    after = np.take(next_in_faces(cv, offsets), stored)              # and after it
    forward = after[1] == before[0]
    forward &= after[2] == before[1]
    forward &= after[0] == before[2]
    backward = after[2] == before[0]
    backward &= after[1] == before[2]
    backward &= after[0] == before[1]
    if not (forward | backward).all():               # not a closed manifold: the general pass says why
        return None
    del backward, after
    # the row of RING_ORDERS: the lead's stored corner (0, the smallest face, by default), plus 3
    # when the ring runs backward; in int8 (S bytes a pass, not 8 S: 0.24x the time, measured)
    start = np.invert(forward).view(np.int8)
    start *= 3
    del forward
    if lead_face is not None:
        wanted = np.asarray(lead_face, dtype=np.int64).ravel()
        if wanted.size == S:                         # faces are distinct: at most one matches
            start += (faces[1] == wanted).view(np.int8)
            at_last = (faces[2] == wanted).view(np.int8)
            at_last *= 2
            start += at_last
            del at_last
    # (S, 3) flat indices into the (3, S) tables: stored row RING_ORDERS[start] of column i
    order = np.take(RING_ORDERS * S, start, axis=0)
    del start
    order.T[...] += np.arange(S)
    triangle_corners = np.take(stored, order)
    triangles = np.take(faces, order).astype(np.int64)
    # the point across edge k of triangle (f_k, f_k+1, f_k+2) is the vertex before p in face f_k
    neighbours = np.take(before, order)
    del stored, faces, before, order
    empty = np.zeros(0, dtype=np.int64)
    return DualTopology(
        triangles=triangles,
        face_corner_verts=cv,
        face_offsets=offsets,
        triangle_vertex=np.arange(S, dtype=np.int64),
        boundary_edges=np.zeros((0, 2), dtype=np.int64),
        midpoint_vertex=empty,
        boundary_vertices=empty.copy(),
        corner_vertex=empty.copy(),
        neighbours=neighbours,
        n_simplex_vertices=S,
        source_vertex=np.arange(N, dtype=np.int64),
        dropped_vertices=0,
        triangle_corners=triangle_corners,
    )
