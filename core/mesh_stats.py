# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""What a polygon mesh is: counts, components, boundary loops, genus, manifoldness.

Never raises for a mesh that is merely bad (non-manifold, mixed faces): the sidebar
panel and ``simplex_dual inspect`` describe such meshes instead of refusing them.
"""

import numpy as np

from .dual_topology import DualTopology
from .errors import MeshError
from .topology import check_polygons, half_edges, vertex_rings


def connected_components(n, edges):
    """Component label (n,) int64 of every vertex of a graph with (E, 2) edges, labels 0..c-1.

    Hook-and-jump union find, vectorised: each round hooks every edge's larger root under
    the smaller, then compresses paths; O(log n) rounds in practice.
    """
    parent = np.arange(n, dtype=np.int64)
    a, b = edges[:, 0].astype(np.int64), edges[:, 1].astype(np.int64)
    while True:
        ra, rb = parent[a], parent[b]
        differ = ra != rb
        if not differ.any():
            break
        lo, hi = np.minimum(ra[differ], rb[differ]), np.maximum(ra[differ], rb[differ])
        np.minimum.at(parent, hi, lo)
        while True:
            grand = parent[parent]
            if np.array_equal(grand, parent):
                break
            parent = grand
    return np.unique(parent, return_inverse=True)[1]


def mesh_statistics(n_vertices, corner_verts, face_offsets):
    """A dict describing the mesh (keys as in ``simplex_dual inspect``).

    vertices, edges, faces, kind ('triangulation' | 'simplex' | 'other'), why (reason when
    'other'), components, boundary_loops, genus (None unless a manifold), euler,
    non_manifold_edges, non_manifold_vertices, loose_vertices, and the index arrays
    ``problem_edges`` (k, 2) / ``problem_vertices`` (k,) for selection, and ``dual``:
    the :class:`DualTopology` of a simplex mesh (None otherwise), built to tell the kind.
    """
    stats = {"vertices": int(n_vertices), "faces": int(len(face_offsets) - 1)}
    try:
        cv, offsets = check_polygons(corner_verts, face_offsets, n_vertices)
        if len(offsets) == 1:
            raise MeshError("empty", "the mesh has no faces", (), "FACE")
    except MeshError as error:
        stats.update(kind="other", why=str(error), edges=0, components=0, boundary_loops=0, genus=None,
                     euler=None, non_manifold_edges=0, non_manifold_vertices=0,
                     loose_vertices=int(n_vertices) if error.kind == "empty" else 0,
                     problem_edges=np.zeros((0, 2), np.int64), problem_vertices=error.indices, dual=None)
        return stats
    he = half_edges(cv, offsets, n_vertices, require_manifold=False, with_edges=True)
    used = np.bincount(cv, minlength=n_vertices) > 0
    non_manifold = he.edge_face_count > 2
    paired = he.edge_face_count == 2
    twinned = np.zeros(he.edges.shape[0], dtype=bool)
    twinned[he.edge_of_corner[he.twin >= 0]] = True
    misoriented = paired & ~twinned
    problem_vertices = np.zeros(0, np.int64)
    if not (non_manifold.any() or misoriented.any()):
        try:
            vertex_rings(cv, he, n_vertices)
        except MeshError as error:
            problem_vertices = error.indices
    boundary = he.edges[he.edge_face_count == 1]
    labels = connected_components(n_vertices, he.edges)
    loop_labels = connected_components(n_vertices, boundary)
    components = np.unique(labels[used]).size
    loops = np.unique(loop_labels[np.unique(boundary)]).size if boundary.size else 0
    euler = int(used.sum() - he.edges.shape[0] + stats["faces"])
    manifold = not (non_manifold.any() or misoriented.any() or problem_vertices.size)
    sizes = np.diff(offsets)
    stats.update(
        edges=int(he.edges.shape[0]), components=int(components), boundary_loops=int(loops),
        euler=euler, genus=int((2 * components - loops - euler) // 2) if manifold else None,
        non_manifold_edges=int(non_manifold.sum()), non_manifold_vertices=int(problem_vertices.size),
        inconsistent_edges=int(misoriented.sum()), loose_vertices=int((~used).sum()),
        problem_edges=he.edges[non_manifold | misoriented], problem_vertices=problem_vertices, dual=None,
    )
    if not manifold:
        stats.update(kind="other", why="not a manifold with consistent orientation")
    elif (sizes == 3).all():
        stats.update(kind="triangulation", why="")
    else:
        try:
            stats.update(kind="simplex", why="", dual=DualTopology.from_simplex(cv, offsets, n_vertices))
        except MeshError as error:
            reason = "faces are not all triangles" if (sizes != 3).any() else ""
            stats.update(kind="other", why=f"{reason}; not a simplex mesh: {error}".lstrip("; "))
    return stats
