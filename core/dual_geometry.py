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
from .geometry import chunks, cross, gather, norm, vertex_normals
from .tangent_planes import DEFAULT_SHARPEN, DEFAULT_W, tangent_plane_points

TANGENT_PLANES = "tangent_planes"
CENTER_OF_MASS = "center_of_mass"
METHODS = (TANGENT_PLANES, CENTER_OF_MASS)


def check_points(points, n_expected, what):
    """Return ``points`` as (n, 3) float64; refuses bad shapes and non-finite coordinates."""
    P = np.asarray(points, dtype=np.float64)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < n_expected:
        raise MeshError("bad_points", f"expected ({n_expected}, 3) {what} coordinates, got {P.shape}")
    refuse_if(~np.isfinite(P).all(axis=1), "non_finite", f"{what} with NaN or infinite coordinates")
    return P


def check_method(method, w):
    if method not in METHODS:
        raise MeshError("bad_method", f"unknown method {method!r}; expected one of {', '.join(METHODS)}")
    if not (np.isfinite(w) and w >= 0):
        raise MeshError("bad_w", f"w must be a finite number >= 0, got {w!r}")


def simplex_points(V, topology, method=TANGENT_PLANES, w=DEFAULT_W):
    """Positions (S, 3) of the simplex vertices dual to triangulation vertices V (N, 3)."""
    check_method(method, w)
    Vt = np.ascontiguousarray(V.T)
    P = np.empty((3, topology.n_simplex_vertices))
    P[:, topology.corner_vertex] = gather(Vt, topology.boundary_vertices)
    faces = ((topology.triangle_vertex, topology.triangles),
             (topology.midpoint_vertex, topology.boundary_edges))
    if method == CENTER_OF_MASS:
        for target, face in faces:
            P[:, target] = gather(Vt, face.T).mean(axis=1)
        return P.T
    normals, area = vertex_normals(Vt, topology.triangles, Vt.shape[1])
    for target, face in faces:
        if face.size:  # plane weights: the corners' incident areas (eq. 22)
            corners = np.ascontiguousarray(face.T)
            if target[-1] - target[0] == target.size - 1:  # ascending ids in one run: solve in place
                tangent_plane_points(Vt, normals, area, corners, w, out=P[:, target[0]:target[-1] + 1])
            else:
                P[:, target] = tangent_plane_points(Vt, normals, area, corners, w)
    return P.T


def simplex_normals_and_radii(Pt, topology):
    """Unit normal (3, S) and circle radius (S,) at simplex vertices, from their 3 neighbours.

    Pt: (3, S). Rows without neighbours (boundary corners) get a zero normal and radius 0.
    A near-degenerate neighbour triangle has a huge circumradius but an unreliable normal,
    so the radius is capped at the triangle's longest edge (eq. 23 weights by r^2).
    """
    rows = np.flatnonzero(topology.neighbours[:, 0] >= 0)
    ring = np.ascontiguousarray(topology.neighbours[rows].T)            # (3, s)
    normals = np.zeros_like(Pt)
    radii = np.zeros(Pt.shape[1])
    every = rows.size == Pt.shape[1]  # then blocks are slices, much cheaper to scatter into
    for block in chunks(rows.size):
        target = block if every else rows[block]
        p = np.take(Pt, ring[:, block], axis=1)                         # (3, 3 neighbours, b)
        a, b, c = p[:, 0], p[:, 1], p[:, 2]
        face_cross = cross(b - a, c - a)
        double_area = norm(face_cross)
        normals[:, target] = face_cross / np.where(double_area > 0, double_area, np.inf)
        ab, bc, ca = norm(b - a), norm(c - b), norm(a - c)
        with np.errstate(divide="ignore", invalid="ignore"):
            circle = ab * bc * ca / (2.0 * double_area)                # circumradius
        radii[target] = np.minimum(np.where(double_area > 0, circle, np.inf), np.maximum(np.maximum(ab, bc), ca))
    return normals, radii


def face_groups(topology, faces):
    """Split ``faces`` by size: [(faces of size L, (L, f_L) corner vertex ids), …]."""
    offsets = topology.face_offsets
    sizes = offsets[faces + 1] - offsets[faces]
    return [(faces[sizes == L],
             topology.face_corner_verts[offsets[faces[sizes == L]][None, :] + np.arange(L)[:, None]])
            for L in np.unique(sizes)]


def face_centroids(Pt, topology, groups=None):
    """(3, N) the centroid of every simplex face's vertices Pt (3, S); groups: face_groups of all faces."""
    centroid = np.empty((3, topology.n_vertices))
    for faces, corners in groups or face_groups(topology, np.arange(topology.n_vertices)):
        for block in chunks(faces.size):
            centroid[:, faces[block]] = np.take(Pt, corners[:, block], axis=1).mean(axis=1)
    return centroid


def triangle_sums(values, topology):
    """(3, S): at each triangle's simplex vertex the sum of ``values`` (3, N) over its 3 vertices, else 0."""
    corners = np.ascontiguousarray(topology.triangles.T)
    total = gather(values, corners[0]) + gather(values, corners[1]) + gather(values, corners[2])
    if topology.n_triangles == topology.n_simplex_vertices:  # no helpers: simplex vertex i is triangle i
        return total
    sums = np.zeros((3, topology.n_simplex_vertices))
    sums[:, topology.triangle_vertex] = total
    return sums


def neighbour_means(values, sums, faces, corners):
    """(3, f) mean of ``values`` (3, N) over the edge neighbours of each of f interior vertices.

    faces: (f,) the vertices; corners: (L, f) their simplex faces; sums: :func:`triangle_sums`.
    Around an interior vertex j of valence L each neighbour lies in exactly two of its L
    triangles, so the neighbours' mean is (sum over j's triangles of their sums - L x_j) / 2L:
    half the mean triangle sum less half x_j, with no edge list.
    """
    mean_sum = np.empty((3, faces.size))
    for block in chunks(faces.size):
        mean_sum[:, block] = np.take(sums, corners[:, block], axis=1).mean(axis=1)
    return 0.5 * (mean_sum - gather(values, faces))


def triangulation_points(P, topology, method=TANGENT_PLANES, w=DEFAULT_W, sharpen=DEFAULT_SHARPEN):
    """Positions (N, 3) of the triangulation vertices dual to simplex points P (S, 3).

    ``sharpen`` (tangent planes only) undoes the cycle's tangential smoothing, see
    :func:`.tangent_planes.tangential_sharpening`; 0 gives the paper's method.
    """
    check_method(method, w)
    Pt = np.ascontiguousarray(P.T)
    interior = topology.interior_vertices
    groups = face_groups(topology, interior)
    every_face = groups if interior.size == topology.n_vertices else None
    centroid = face_centroids(Pt, topology, every_face) if method == CENTER_OF_MASS or sharpen else None
    V = centroid if method == CENTER_OF_MASS else np.empty((3, topology.n_vertices))
    V[:, topology.boundary_vertices] = gather(Pt, topology.corner_vertex)  # borders stay where they are
    if method == CENTER_OF_MASS:
        return V.T
    normals, radii = simplex_normals_and_radii(Pt, topology)
    weights = radii ** 2                                                            # eq. 23
    sums = triangle_sums(centroid, topology) if sharpen else None
    for faces, corners in groups:
        means = neighbour_means(centroid, sums, faces, corners) if sharpen else None
        V[:, faces] = tangent_plane_points(Pt, normals, weights, corners, w, neighbour_means=means, sharpen=sharpen)
    return V.T
