# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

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

from .dual_geometry import (  # noqa: F401  (re-exported: the conversions' building blocks)
    CENTER_OF_MASS,
    METHODS,
    TANGENT_PLANES,
    check_method,
    check_points,
    face_centroids,
    face_groups,
    neighbour_means,
    simplex_normals_and_radii,
    simplex_points,
    triangle_sums,
    triangulation_points,
)
from .dual_topology import DualTopology
from .errors import MeshError
from .refine import refine_simplex, refine_triangulation
from .tangent_planes import DEFAULT_SHARPEN, DEFAULT_W


@dataclass(frozen=True)
class SimplexMesh:
    """A simplex mesh and its link to the triangulation it came from.

    points: (S, 3) float64 (float32 from float32 vertices, unrefined); vertex i < T is the dual
    of triangle i, then boundary midpoints, then boundary corners (see :mod:`.dual_topology`).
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

    vertices: (N, 3) float64 (float32 from float32 points, unrefined), vertex j is the dual of
    simplex face j.
    triangles: (T, 3) int64; source_vertex: (T,) the simplex vertex of each triangle.
    dropped_vertices: loose simplex vertices left out.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    source_vertex: np.ndarray
    dropped_vertices: int
    topology: DualTopology


def to_simplex(vertices, triangles, method=TANGENT_PLANES, w=DEFAULT_W, corner_edge=None, refine=0,
               tolerance=None, topology=None, planes=None):
    """Triangulation -> simplex mesh (paper section 3).

    vertices: (n, 3) float; triangles: (m, 3) int, counter-clockwise, manifold. float32 vertices
    (Blender's) are computed in float32, within 1e-6 of the bounding-box diagonal of the
    float64 result plus that result's own float32 rounding (ulp(|x|): what storing it in Blender
    costs anyway; tests/core/test_float32_path.py), unless ``refine`` asks for float64.
    corner_edge: optional (3m,) edge id of every corner, when the caller has them.
    refine: 0 (the paper's single pass) or at most this many iterations of
    :func:`.refine.refine_simplex`, making :func:`to_triangles` (default options) return the
    vertices; tolerance: stop once its RMS residual is this fraction of the diagonal.
    topology: :func:`simplex_topology` of these arguments when the caller has it already;
    planes: :func:`.dual_geometry.plane_inputs` of these vertices and triangles likewise (used
    only where they apply: tangent planes, no refinement, no loose vertex).
    Raises :class:`MeshError` naming the problem and the offending elements.
    """
    check_method(method, w)
    F = np.asarray(triangles)
    V = np.asarray(vertices)
    topology = simplex_topology(V, F, corner_edge) if topology is None else topology
    # float32 vertices are solved in float32 (see simplex_points), except when refined: the
    # refinement's exact Jacobian is float64 (core.refine).
    V = check_points(V, int(F.max()) + 1, "vertices", keep_float32=not refine)
    V = V[topology.source_vertex] if topology.dropped_vertices else V
    if refine or topology.dropped_vertices or method != TANGENT_PLANES or planes is None or planes[2].dtype != V.dtype:
        planes = None     # (loose vertices move the frame; refinement computes in float64)
    P = simplex_points(V, topology, method, w, planes)
    if refine:
        P = refine_simplex(V, topology, P0=P, iterations=refine, tolerance=tolerance, method=method, w=w)[0]
    lead = np.full(topology.n_simplex_vertices, -1, dtype=np.int64)
    lead[topology.triangle_vertex] = topology.lead_face
    return SimplexMesh(P, topology.face_corner_verts, topology.face_offsets, lead,
                       topology.source_vertex, topology.dropped_vertices, topology)


def simplex_topology(vertices, triangles, corner_edge=None):
    """The :class:`.DualTopology` that :func:`to_simplex` builds for these arguments (validated)."""
    V = np.asarray(vertices)
    return DualTopology.from_triangles(np.asarray(triangles), n_vertices=V.shape[0] if V.ndim == 2 else None,
                                       corner_edge=corner_edge)


def triangulation_topology(points, corner_verts, face_offsets, lead_face=None, corner_edge=None):
    """The :class:`.DualTopology` that :func:`to_triangles` builds for these arguments (validated)."""
    return DualTopology.from_simplex(corner_verts, face_offsets, np.asarray(points).shape[0], lead_face, corner_edge)


def to_triangles(points, corner_verts, face_offsets, lead_face=None,
                 method=TANGENT_PLANES, w=DEFAULT_W, sharpen=DEFAULT_SHARPEN, corner_edge=None, refine=0,
                 tolerance=None, topology=None, face_inputs=None):
    """Simplex mesh -> triangulation (paper section 4).

    points: (S, 3) float (float32 computed in float32, as in :func:`to_simplex`); corner_verts (k,),
    face_offsets (f+1,) polygon faces.
    lead_face: optional (S,) from :func:`to_simplex`, to restore each triangle's first corner.
    corner_edge: optional (k,) edge id of every corner, when the caller has them (a closed simplex
    mesh needs no twins: then they are not read, see :meth:`.DualTopology.from_simplex`).
    refine: 0 (the paper's single pass) or at most this many Gauss-Newton iterations of
    :func:`.refine.refine_triangulation`: the triangulation whose simplex mesh (this
    method and w) is closest to ``points`` in least squares; tolerance: stop once the RMS
    residual is this fraction of the diagonal. The triangles are the same either way.
    topology: :func:`triangulation_topology` of these arguments when the caller has it already;
    face_inputs: :func:`.dual_geometry.closed_face_inputs` of these points and faces likewise
    (used only where they apply: float32, no loose point, no refinement).
    Raises :class:`MeshError` naming the problem and the offending elements.
    """
    check_method(method, w)
    P = np.asarray(points)
    P = P if P.dtype == np.float32 and not refine else P.astype(np.float64, copy=False)  # as in to_simplex
    if P.ndim != 2:
        raise MeshError("bad_points", f"expected (n, 3) points, got shape {P.shape}")
    if topology is None:
        topology = triangulation_topology(P, corner_verts, face_offsets, lead_face, corner_edge)
    if topology.dropped_vertices:  # loose points may hold anything: zero them (none: no (S, 3) copy)
        used = np.zeros(P.shape[0], dtype=bool)   # (the topology counts them: no (k,) scatter otherwise)
        used[topology.face_corner_verts] = True
        P = np.where(used[:, None], P, 0.0)
    P = check_points(P, P.shape[0], "points", keep_float32=True)
    if refine or topology.dropped_vertices or face_inputs is None or face_inputs[2].dtype != P.dtype:
        face_inputs = None     # (loose points are zeroed first; refinement computes in float64)
    V = triangulation_points(P, topology, method, w, sharpen, face_inputs)
    if refine:
        V = refine_triangulation(P, topology, V0=V, iterations=refine, tolerance=tolerance, method=method, w=w,
                                 sharpen=sharpen)[0]
    return Triangulation(V, topology.triangles, topology.triangle_vertex,
                         topology.dropped_vertices, topology)
