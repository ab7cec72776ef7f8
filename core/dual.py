"""Triangulation <-> simplex mesh, with dual vertices by tangent planes or center of mass.

    sm = to_simplex(V, F)                         # V (n, 3) float, F (m, 3) int
    tm = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face)
    assert (tm.triangles == F).all()              # when F has no loose vertices

Geometry and topology are separate: build a :class:`DualTopology` once and call
:func:`simplex_points` / :func:`triangulation_points` for each new geometry (the
paper's cycles TM1 -> SM1 -> TM2 -> … reuse one topology).
"""

from dataclasses import dataclass

import numpy as np

from .dual_topology import DualTopology
from .errors import MeshError, refuse_if
from .geometry import chunks, cross, gather, norm, vertex_normals
from .tangent_planes import DEFAULT_SHARPEN, DEFAULT_W, tangent_plane_points

TANGENT_PLANES = "tangent_planes"
CENTER_OF_MASS = "center_of_mass"
METHODS = (TANGENT_PLANES, CENTER_OF_MASS)


@dataclass(frozen=True)
class SimplexMesh:
    """A simplex mesh and its link to the triangulation it came from.

    points: (S, 3) float64; vertex i < T is the dual of triangle i, then boundary
    midpoints, then boundary corners (see :mod:`.dual_topology`).
    corner_verts, face_offsets: polygon faces (CSR); face j is the dual of vertex j.
    lead_face: (S,) int64, for triangle vertices the face the triangle starts with, else -1.
    source_vertex: (N,) input vertex of each face. dropped_vertices: loose inputs left out.
    """

    points: np.ndarray
    corner_verts: np.ndarray
    face_offsets: np.ndarray
    lead_face: np.ndarray
    source_vertex: np.ndarray
    dropped_vertices: int
    topology: DualTopology


@dataclass(frozen=True)
class Triangulation:
    """A triangulation and its link to the simplex mesh it came from.

    vertices: (N, 3) float64, vertex j is the dual of simplex face j.
    triangles: (T, 3) int64; source_vertex: (T,) the simplex vertex of each triangle.
    dropped_vertices: loose simplex vertices left out.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    source_vertex: np.ndarray
    dropped_vertices: int
    topology: DualTopology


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


def to_simplex(vertices, triangles, method=TANGENT_PLANES, w=DEFAULT_W, corner_edge=None, refine=0,
               tolerance=None):
    """Triangulation -> simplex mesh (paper section 3).

    vertices: (n, 3) float; triangles: (m, 3) int, counter-clockwise, manifold.
    corner_edge: optional (3m,) edge id of every corner, when the caller has them.
    refine: 0 (the paper's single pass) or at most this many iterations of
    :func:`.refine.refine_simplex`, making :func:`to_triangles` (default options) return the
    vertices; tolerance: stop once its RMS residual is this fraction of the diagonal.
    Raises :class:`MeshError` naming the problem and the offending elements.
    """
    check_method(method, w)
    F = np.asarray(triangles)
    V = np.asarray(vertices, dtype=np.float64)
    topology = DualTopology.from_triangles(F, n_vertices=V.shape[0] if V.ndim == 2 else None,
                                           corner_edge=corner_edge)
    V = check_points(V, int(F.max()) + 1, "vertices")
    V = V[topology.source_vertex] if topology.dropped_vertices else V
    P = simplex_points(V, topology, method, w)
    if refine:
        from .refine import refine_simplex  # refine builds on this module

        P = refine_simplex(V, topology, P0=P, iterations=refine, tolerance=tolerance, method=method, w=w)[0]
    lead = np.full(topology.n_simplex_vertices, -1, dtype=np.int64)
    lead[topology.triangle_vertex] = topology.lead_face
    return SimplexMesh(P, topology.face_corner_verts, topology.face_offsets, lead,
                       topology.source_vertex, topology.dropped_vertices, topology)


def to_triangles(points, corner_verts, face_offsets, lead_face=None,
                 method=TANGENT_PLANES, w=DEFAULT_W, sharpen=DEFAULT_SHARPEN, corner_edge=None, refine=0,
                 tolerance=None):
    """Simplex mesh -> triangulation (paper section 4).

    points: (S, 3) float; corner_verts (k,), face_offsets (f+1,) polygon faces.
    lead_face: optional (S,) from :func:`to_simplex`, to restore each triangle's first corner.
    corner_edge: optional (k,) edge id of every corner, when the caller has them.
    refine: 0 (the paper's single pass) or at most this many Gauss-Newton iterations of
    :func:`.refine.refine_triangulation`: the triangulation whose simplex mesh (this
    method and w) is closest to ``points`` in least squares; tolerance: stop once the RMS
    residual is this fraction of the diagonal. The triangles are the same either way.
    Raises :class:`MeshError` naming the problem and the offending elements.
    """
    check_method(method, w)
    P = np.asarray(points, dtype=np.float64)
    if P.ndim != 2:
        raise MeshError("bad_points", f"expected (n, 3) points, got shape {P.shape}")
    topology = DualTopology.from_simplex(corner_verts, face_offsets, P.shape[0], lead_face, corner_edge)
    used = np.zeros(P.shape[0], dtype=bool)
    used[topology.face_corner_verts] = True
    P = check_points(np.where(used[:, None], P, 0.0), P.shape[0], "points")
    V = triangulation_points(P, topology, method, w, sharpen)
    if refine:
        from .refine import refine_triangulation  # refine builds on this module

        V = refine_triangulation(P, topology, V0=V, iterations=refine, tolerance=tolerance, method=method, w=w,
                                 sharpen=sharpen)[0]
    return Triangulation(V, topology.triangles, topology.triangle_vertex,
                         topology.dropped_vertices, topology)
