# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Geometry on a fixed topology: where the vertices of either mesh of a dual pair go.

:func:`simplex_points` (paper section 3, eqs. 6-22) and :func:`triangulation_points`
(section 4, eq. 23 and the tangential sharpening) place the vertices of one mesh from the
other's positions on a :class:`.DualTopology`; :mod:`.dual` builds the topology and wraps
them into the two conversions, and :mod:`.refine` inverts them.
"""

import numpy as np

from .errors import MeshError, refuse_if
from .geometry import chunks, cross, gather, global_frame, norm, vertex_normals, working_frame
from .tangent_planes import DEFAULT_SHARPEN, DEFAULT_W, tangent_plane_points

TANGENT_PLANES = "tangent_planes"
CENTER_OF_MASS = "center_of_mass"
METHODS = (TANGENT_PLANES, CENTER_OF_MASS)


def check_points(points, n_expected, what, keep_float32=False):
    """Return ``points`` as (n, 3) float64 (or float32 ones as they are, with ``keep_float32``);
    refuses bad shapes and non-finite coordinates."""
    P = np.asarray(points)
    P = P if keep_float32 and P.dtype == np.float32 else P.astype(np.float64, copy=False)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < n_expected:
        raise MeshError("bad_points", f"expected ({n_expected}, 3) {what} coordinates, got {P.shape}")
    finite = np.isfinite(P)
    if not finite.all():  # the rows only when some coordinate is bad: (n, 3) row reductions are slow
        refuse_if(~finite.all(axis=1), "non_finite", f"{what} with NaN or infinite coordinates")
    return P


def check_method(method, w):
    if method not in METHODS:
        raise MeshError("bad_method", f"unknown method {method!r}; expected one of {', '.join(METHODS)}")
    if not (np.isfinite(w) and w >= 0):
        raise MeshError("bad_w", f"w must be a finite number >= 0, got {w!r}")


def plane_inputs(V, triangles):
    """(origin, scale, Vt, normals, area): what :func:`simplex_points` solves tangent planes from,
    for vertices V (N, 3) every one of which is a corner of the validated ``triangles`` (m, 3):
    :func:`.geometry.working_frame` and :func:`.geometry.vertex_normals`. Computed on its own, it
    can run beside the topology (:func:`.dual_attributes.convert` with ``parallel``)."""
    origin, scale, Vt = working_frame(np.asarray(V))
    return (origin, scale, Vt, *vertex_normals(Vt, triangles, Vt.shape[1]))


def simplex_points(V, topology, method=TANGENT_PLANES, w=DEFAULT_W, planes=None):
    """Positions (S, 3) of the simplex vertices dual to triangulation vertices V (N, 3).

    float32 V (Blender's positions) is computed in float32 around the mesh's center, scaled to
    unit size (:func:`.geometry.local_frame`), and gives float32; anything else gives float64.
    Boundary corners are exact copies of their vertices either way. planes: :func:`plane_inputs`
    of V and ``topology.triangles`` when the caller has them (tangent planes only).
    """
    check_method(method, w)
    V = np.asarray(V)
    origin, scale, Vt = working_frame(V) if planes is None else planes[:3]
    P = np.empty((3, topology.n_simplex_vertices), Vt.dtype)
    P[:, topology.corner_vertex] = gather(Vt, topology.boundary_vertices)
    faces = ((topology.triangle_vertex, topology.triangles),
             (topology.midpoint_vertex, topology.boundary_edges))
    if method == CENTER_OF_MASS:
        for target, face in faces:
            P[:, target] = gather(Vt, face.T).mean(axis=1)
    else:
        normals, area = vertex_normals(Vt, topology.triangles, Vt.shape[1]) if planes is None else planes[3:]
        for target, face in faces:
            if face.size:  # plane weights: the corners' incident areas (eq. 22)
                corners = np.ascontiguousarray(face.T)
                if target[-1] - target[0] == target.size - 1:  # ascending ids in one run: solve in place
                    tangent_plane_points(Vt, normals, area, corners, w, out=P[:, target[0]:target[-1] + 1])
                else:
                    P[:, target] = tangent_plane_points(Vt, normals, area, corners, w)
    if origin is not None:
        global_frame(P, origin, scale)
        P[:, topology.corner_vertex] = V[topology.boundary_vertices].T  # exact, not (v - o) + o
    return P.T


def simplex_normals_and_radii(Pt, topology):
    """Unit normal (3, S) and circle radius (S,) at simplex vertices, from their 3 neighbours.

    Pt: (3, S). Rows without neighbours (boundary corners) get a zero normal and radius 0.
    A near-degenerate neighbour triangle has a huge circumradius but an unreliable normal,
    so the radius is capped at the triangle's longest edge (eq. 23 weights by r^2).
    """
    S = Pt.shape[1]
    # a triangle's point for every simplex point (closed, no loose ones): every row has neighbours
    rows = np.arange(S) if topology.n_triangles == S else np.flatnonzero(topology.neighbours[:, 0] >= 0)
    every = rows.size == S  # then blocks are slices, much cheaper to scatter into
    # every row: the table's transposed view, its blocks made contiguous by np.take (no (3, S) copy)
    ring = topology.neighbours.T if every else np.ascontiguousarray(topology.neighbours[rows].T)   # (3, s)
    normals = np.empty_like(Pt) if every else np.zeros_like(Pt)   # every row written: nothing to clear
    radii = np.empty(Pt.shape[1], Pt.dtype) if every else np.zeros(Pt.shape[1], Pt.dtype)
    for block in chunks(rows.size):
        target = block if every else rows[block]
        p = np.take(Pt, ring[:, block], axis=1)                         # (3, 3 neighbours, b)
        a, b, c = p[:, 0], p[:, 1], p[:, 2]
        edge_ab, edge_ac = b - a, c - a                                 # once: also the lengths' (|a - c| = |c - a|)
        face_cross = cross(edge_ab, edge_ac)
        double_area = norm(face_cross)
        normals[:, target] = face_cross / np.where(double_area > 0, double_area, np.inf)
        ab, bc, ca = norm(edge_ab), norm(c - b), norm(edge_ac)
        with np.errstate(divide="ignore", invalid="ignore"):
            circle = ab * bc * ca / (2.0 * double_area)                # circumradius
        radii[target] = np.minimum(np.where(double_area > 0, circle, np.inf), np.maximum(np.maximum(ab, bc), ca))
    return normals, radii


def face_run(faces):
    """``faces`` (f,) as a slice when they are consecutive ids (all faces of one size, an icosphere's
    hexagons after its 12 pentagons), else as they are: through a slice the per-face results are
    plain copies and views (a (3, f) fancy scatter took 1.5 ms at 163,830 faces, a slice copy 0.15,
    measured)."""
    f = faces.size
    if f and faces[-1] - faces[0] == f - 1 and (np.diff(faces) == 1).all():
        return slice(int(faces[0]), int(faces[-1]) + 1)
    return faces


def face_groups(topology, faces):
    """Split ``faces`` by size: [(faces of size L, (L, f_L) intp corner vertex ids), …] (ascending L)."""
    return polygon_groups(topology.face_corner_verts, topology.face_offsets, faces)


def polygon_groups(cv, offsets, faces):
    """:func:`face_groups` of the polygons (cv (k,), offsets (f+1,)), validated."""
    every = faces.size == offsets.size - 1 and bool((faces == np.arange(faces.size)).all())   # all, in order
    sizes = np.diff(offsets) if every else offsets[faces + 1] - offsets[faces]
    groups = []
    # the sizes present by a count, not a sort (np.unique: 3 ms at 163,842 faces)
    for L in np.flatnonzero(np.bincount(sizes)):
        members = faces[sizes == L]
        f = members.size
        # intp: the tables index gathers, and np.take converts other index types on every call
        corners = np.empty((L, f), dtype=np.intp)
        if members.size == faces.size and every:   # one size: the corner table's columns, no index built
            corners[:] = cv.reshape(-1, L).T
        elif isinstance(face_run(members), slice):
            # a run of consecutive faces: their corners in one block, one pass over it instead of L
            # gathers at stride L each reading all of it (0.6x face_groups' time there, measured)
            start = offsets[members[0]]
            corners[:] = cv[start:start + L * f].reshape(f, L).T
        else:   # row by row: (f,) gathers at stride L, nearly sequential
            index = offsets[members].astype(np.intp)
            for i in range(L):
                corners[i] = np.take(cv, index, mode="clip")   # in range: no checked copy
                index += 1
        groups.append((members, corners))
    return groups


def face_centroids(Pt, topology, groups=None):
    """(3, N) the centroid of every simplex face's vertices Pt (3, S); groups: face_groups of all faces."""
    centroid = np.empty((3, topology.n_vertices), Pt.dtype)
    for faces, corners in groups or face_groups(topology, np.arange(topology.n_vertices)):
        run = face_run(faces)
        for block in chunks(faces.size):   # a run: slices, no scatter
            where = slice(run.start + block.start, run.start + block.stop) if isinstance(run, slice) else faces[block]
            centroid[:, where] = np.take(Pt, corners[:, block], axis=1).mean(axis=1)
    return centroid


def triangle_sums(values, topology):
    """(3, S): at each triangle's simplex vertex the sum of ``values`` (3, N) over its 3 vertices, else 0."""
    corners = np.ascontiguousarray(topology.triangles.T)
    total = gather(values, corners[0]) + gather(values, corners[1]) + gather(values, corners[2])
    if topology.n_triangles == topology.n_simplex_vertices:  # no helpers: simplex vertex i is triangle i
        return total
    sums = np.zeros((3, topology.n_simplex_vertices), total.dtype)
    sums[:, topology.triangle_vertex] = total
    return sums


def neighbour_means(values, sums, faces, corners):
    """(3, f) mean of ``values`` (3, N) over the edge neighbours of each of f interior vertices.

    faces: (f,) the vertices, or the slice of them (:func:`face_run`); corners: (L, f) their
    simplex faces; sums: :func:`triangle_sums`.
    Around an interior vertex j of valence L each neighbour lies in exactly two of its L
    triangles, so the neighbours' mean is (sum over j's triangles of their sums - L x_j) / 2L:
    half the mean triangle sum less half x_j, with no edge list.
    """
    f = corners.shape[1]
    mean_sum = np.empty((3, f), sums.dtype)
    for block in chunks(f):
        mean_sum[:, block] = np.take(sums, corners[:, block], axis=1).mean(axis=1)
    return 0.5 * (mean_sum - (values[:, faces] if isinstance(faces, slice) else gather(values, faces)))


def closed_face_inputs(P, corner_verts, face_offsets):
    """What :func:`triangulation_points` gathers from the faces alone on its float32 path (closed,
    sharpened tangent planes: the operators'): (origin, scale, Pt, groups, corner positions,
    centroids), for float32 points P (S, 3) of validated polygons over them with no boundary.
    Computed on its own, it can run beside the topology (:func:`.dual_attributes.convert` with
    ``parallel``): then on input not yet validated, so None unless the faces are well-formed
    (offsets from 0 to the corner count, at least 3 corners each, ids in range): nothing is
    sized from unchecked numbers."""
    P, cv, offsets = np.asarray(P), np.asarray(corner_verts), np.asarray(face_offsets)
    if (P.dtype != np.float32 or P.ndim != 2 or offsets.ndim != 1 or offsets.size < 2 or offsets[0] != 0
            or offsets[-1] != cv.size or cv.size == 0 or np.diff(offsets).min() < 3
            or cv.min() < 0 or cv.max() >= P.shape[0]):
        return None
    origin, scale, Pt = working_frame(P)
    groups = polygon_groups(cv, offsets, np.arange(len(offsets) - 1))
    corner_positions = [gather(Pt, corners) for _, corners in groups]      # (3, L, f) each
    centroid = np.empty((3, len(face_offsets) - 1), Pt.dtype)
    for (faces, _), positions in zip(groups, corner_positions):
        centroid[:, face_run(faces)] = positions.mean(axis=1)          # as face_centroids: the same sums
    return origin, scale, Pt, groups, corner_positions, centroid


def triangulation_points(P, topology, method=TANGENT_PLANES, w=DEFAULT_W, sharpen=DEFAULT_SHARPEN, face_inputs=None):
    """Positions (N, 3) of the triangulation vertices dual to simplex points P (S, 3).

    ``sharpen`` (tangent planes only) undoes the cycle's tangential smoothing, see
    :func:`.tangent_planes.tangential_sharpening`; 0 gives the paper's method.
    Precision as :func:`simplex_points`: float32 P is computed in float32 around its center,
    scaled to unit size, and gives float32; boundary vertices are exact copies of their corners.
    face_inputs: :func:`closed_face_inputs` of P and the topology's faces when the caller has them
    (used only where they apply: float32, closed, sharpened tangent planes).
    """
    check_method(method, w)
    P = np.asarray(P)
    interior = topology.interior_vertices
    closed = interior.size == topology.n_vertices
    # float32, closed, sharpened tangent planes (the operators' path): the corner positions are
    # gathered once for the centroids and kept for the solve, 0.97x the time at 327,680 points
    # (their gather was 2.9 ms) for 3 x 4 bytes per corner (47 MiB at 1.3 million points, under
    # the float64 path's peak, where it would be twice that and is not done)
    keep_corners = P.dtype == np.float32 and closed and method != CENTER_OF_MASS and sharpen
    if keep_corners:
        origin, scale, Pt, groups, corner_positions, centroid = (
            closed_face_inputs(P, topology.face_corner_verts, topology.face_offsets) if face_inputs is None
            else face_inputs)
    else:
        origin, scale, Pt = working_frame(P)
        groups = face_groups(topology, interior)
        corner_positions = [None] * len(groups)
        every_face = groups if closed else None
        centroid = face_centroids(Pt, topology, every_face) if method == CENTER_OF_MASS or sharpen else None
    targets = [face_run(members) for members, _ in groups]   # a run of faces: slices, no scatter
    V = centroid if method == CENTER_OF_MASS else np.empty((3, topology.n_vertices), Pt.dtype)
    V[:, topology.boundary_vertices] = gather(Pt, topology.corner_vertex)  # borders stay where they are
    if method != CENTER_OF_MASS:
        normals, radii = simplex_normals_and_radii(Pt, topology)
        weights = radii ** 2                                                            # eq. 23
        sums = triangle_sums(centroid, topology) if sharpen else None
        for (faces, corners), positions, target in zip(groups, corner_positions, targets):
            means = neighbour_means(centroid, sums, target, corners) if sharpen else None
            solved = tangent_plane_points(Pt, normals, weights, corners, w, neighbour_means=means, sharpen=sharpen,
                                          corner_positions=positions,
                                          out=V[:, target] if isinstance(target, slice) else None)
            if not isinstance(target, slice):
                V[:, faces] = solved
    if origin is not None:
        global_frame(V, origin, scale)
        V[:, topology.boundary_vertices] = P[topology.corner_vertex].T  # exact, not (p - o) + o
    return V.T
