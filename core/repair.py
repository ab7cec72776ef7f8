# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""Explicit repair of a polygon mesh, so that a scan with a few bad elements can be converted.

    repaired, notes = repair(mesh)        # PolygonMesh -> (PolygonMesh, ["removed 2 duplicate faces …", …])

Never run by default: the readers refuse what this removes, and the command line runs
it only with ``--repair``. Steps, in this order, each vectorised:

1. **Degenerate faces** (fewer than 3 corners, or a vertex used twice) are removed.
2. **Duplicate faces** (the vertex set of an earlier face, in any rotation or
   orientation) are removed; the first face of each set stays.
3. **Orientation** is made consistent in every orientable component: a union-find with
   parity over the faces joined by an edge of exactly two faces decides which faces to
   reverse; the orientation of the majority of a component's faces is kept. A
   non-orientable component is left as it is (and still refused by the conversion).
4. **Non-manifold vertices** are split, one copy per fan: the corners around a vertex
   joined through edges of exactly two faces form a fan, and every fan but the first
   gets its own vertex. Edges of more than two faces join nothing, so their faces come
   apart there (the edge is opened into boundaries) unless they meet again elsewhere.
5. **Loose vertices** (in no face) are dropped.

New element order (what "output element i is the dual of input element i" refers to
after a repair):

* faces: the input faces in input order, less the removed ones; a reversed face keeps
  its first corner and lists the others backwards (``[a, b, c, d]`` -> ``[a, d, c, b]``);
* vertices: the input vertices some kept face uses, in input order, then the copies
  made by splitting, ordered by the vertex they copy and then by the fan's first corner;
  a copy has its original's position and POINT attribute values;
* corners follow their faces. POINT, FACE and CORNER attributes follow their elements;
  EDGE attributes and explicit edges are dropped (the edges change), with a note.

Each note is one line saying what a step changed, naming the first input elements;
steps that changed nothing say nothing.
"""

import numpy as np

from .attributes import Attribute, PolygonMesh
from .mesh_files import degenerate_faces, duplicate_faces
from .mesh_stats import connected_components
from .topology import corner_cycles, half_edges

NOT_REPAIRED = "left "  # how the notes on what no repair can change begin (a non-orientable component)


def not_repaired(notes):
    """The notes of :func:`repair` on what it left as it was (a non-orientable component)."""
    return [note for note in notes if note.startswith(NOT_REPAIRED)]


def first_few(indices, noun, limit=5):
    """'face 3' or 'faces 3, 7, …': the first few of ``indices`` after a singular or plural noun."""
    shown = ", ".join(str(int(i)) for i in indices[:limit]) + (", …" if len(indices) > limit else "")
    plural = noun[:-2] + "ices" if noun.endswith("ex") else noun + "s"
    return f"{noun if len(indices) == 1 else plural} {shown}"


def count_of(count, singular, plural=None):
    return f"{count} {singular if count == 1 else plural or singular + 's'}"


def repair(mesh):
    """(repaired PolygonMesh, list of one-line notes) of ``mesh``; see the module docstring.

    ``mesh`` must have finite points and face indices in range (the readers ensure it).
    A mesh with nothing to repair comes back as it is, with no notes; one whose only
    problem no repair can change (a non-orientable component) comes back as it is, with
    that note (:func:`not_repaired`).
    """
    notes = []
    points = np.asarray(mesh.points, dtype=np.float64)
    cv = np.asarray(mesh.corner_verts, dtype=np.int64)
    offsets = np.asarray(mesh.face_offsets, dtype=np.int64)
    attributes = {name: a for name, a in mesh.attributes.items() if a.domain != "EDGE"}

    # 1-2: degenerate and duplicate faces.
    degenerate = degenerate_faces(cv, offsets)
    keep = np.ones(len(offsets) - 1, dtype=bool)
    keep[degenerate] = False
    if degenerate.size:
        notes.append(f"removed {count_of(degenerate.size, 'degenerate face')} "
                     f"(fewer than 3 corners or a vertex used twice: {first_few(degenerate, 'face')})")
    candidates = np.flatnonzero(keep)
    pairs = duplicate_faces(*select_faces(cv, offsets, candidates))
    if len(pairs):
        pairs = candidates[pairs]
        keep[pairs[:, 1]] = False
        shown = ", ".join(f"{b} repeats {a}" for a, b in pairs[:5]) + (", …" if len(pairs) > 5 else "")
        notes.append(f"removed {count_of(len(pairs), 'duplicate face')} ({'face' if len(pairs) == 1 else 'faces'} "
                     f"{shown})")
    faces = np.flatnonzero(keep)
    if faces.size < keep.size:
        cv, offsets, attributes = keep_faces(cv, offsets, faces, attributes)

    if offsets.size > 1:
        # 3: orientation.
        flip, orient_notes = orientation_flips(cv, offsets, faces)
        notes += orient_notes
        if flip.any():
            cv, attributes = reverse_faces(cv, offsets, flip, attributes)
        # 4: one vertex per fan.
        crowded_before = crowded_edges(cv, offsets)
        source, cv = split_fans(cv, offsets, len(points))
        if source.size > len(points):
            copies = source[len(points):]
            split = np.unique(copies)
            notes.append(f"split {count_of(split.size, 'non-manifold vertex', 'non-manifold vertices')} into "
                         f"{split.size + copies.size}, one per fan of faces ({first_few(split, 'vertex')})")
            points = points[source]
            attributes = {name: Attribute(a.domain, a.data_type, a.values[source]) if a.domain == "POINT" else a
                          for name, a in attributes.items()}
            opened = crowded_before - crowded_edges(cv, offsets)
            if opened:
                notes.append(f"opened {count_of(opened, 'edge')} shared by more than two faces into boundaries")

    # 5: loose vertices.
    used = np.zeros(len(points), dtype=bool)
    used[cv] = True
    if not used.all():
        loose = np.flatnonzero(~used)
        notes.append(f"dropped {count_of(loose.size, 'loose vertex', 'loose vertices')} "
                     f"(in no face: {first_few(loose, 'vertex')})")
        cv = (np.cumsum(used) - 1)[cv]
        points = points[used]
        attributes = {name: Attribute(a.domain, a.data_type, a.values[used]) if a.domain == "POINT" else a
                      for name, a in attributes.items()}
    if len(not_repaired(notes)) == len(notes):  # nothing changed: not even the EDGE attributes go
        return PolygonMesh(mesh.points, mesh.corner_verts, mesh.face_offsets, mesh.edges, dict(mesh.attributes)), notes
    dropped = [name for name, a in mesh.attributes.items() if a.domain == "EDGE"]
    if dropped:
        notes.append(f"dropped the EDGE attributes {', '.join(dropped)} (the edges change)")
    return PolygonMesh(points, cv, offsets, None, attributes), notes


def crowded_edges(cv, offsets):
    """Number of edges shared by more than two faces."""
    he = half_edges(cv, offsets, int(cv.max()) + 1, require_manifold=False, with_edges=True)
    return int(np.count_nonzero(he.edge_face_count > 2))


def select_faces(cv, offsets, faces):
    """(corner_verts, offsets) of the listed faces (ascending), in that order."""
    sizes = np.diff(offsets)[faces]
    new_offsets = np.zeros(faces.size + 1, dtype=np.int64)
    np.cumsum(sizes, out=new_offsets[1:])
    corners = np.repeat(offsets[faces] - new_offsets[:-1], sizes) + np.arange(int(new_offsets[-1]))
    return cv[corners], new_offsets


def keep_faces(cv, offsets, faces, attributes):
    """Faces ``faces`` (ascending) only, their FACE and CORNER attributes with them."""
    sizes = np.diff(offsets)[faces]
    new_offsets = np.zeros(faces.size + 1, dtype=np.int64)
    np.cumsum(sizes, out=new_offsets[1:])
    corners = np.repeat(offsets[faces] - new_offsets[:-1], sizes) + np.arange(int(new_offsets[-1]))
    kept = {}
    for name, a in attributes.items():
        values = a.values[faces] if a.domain == "FACE" else a.values[corners] if a.domain == "CORNER" else a.values
        kept[name] = Attribute(a.domain, a.data_type, values)
    return cv[corners], new_offsets, kept


def face_pairs(cv, offsets):
    """Faces joined by an edge of exactly two faces: (face a, face b, same direction (bool)), each (p,).

    Also returns the half-edges (HalfEdges with edges) for the fan step.
    """
    he = half_edges(cv, offsets, int(cv.max()) + 1 if cv.size else 0, require_manifold=False, with_edges=True)
    order = np.argsort(he.edge_of_corner, kind="stable")
    counts = he.edge_face_count
    first = np.concatenate([[0], np.cumsum(counts)[:-1]])
    two = np.flatnonzero(counts == 2)
    a, b = order[first[two]], order[first[two] + 1]
    same_direction = cv[a] == cv[b]
    return a, b, same_direction, he


def orientation_flips(cv, offsets, input_faces):
    """(flip (f,) bool, notes): the faces to reverse so that each orientable component agrees.

    Union-find with parity, vectorised like :func:`.mesh_stats.connected_components`:
    every round hooks each root under the smallest root it is joined to, with the parity
    (reverse or not relative to that root) the joining edge asks for, then compresses
    paths, carrying parities. Faces joined by an edge they traverse in the same direction
    need opposite parities; faces of an edge traversed both ways, equal parities.
    """
    f = len(offsets) - 1
    a, b, same_direction, he = face_pairs(cv, offsets)
    fa, fb = he.face_of_corner[a], he.face_of_corner[b]
    relation = same_direction.astype(np.int8)                           # parity(fa) ^ parity(fb) wanted
    parent = np.arange(f, dtype=np.int64)
    parity = np.zeros(f, dtype=np.int8)                                 # relative to parent
    while True:
        while True:                                                      # compress: parent -> root
            grand = parent[parent]
            if np.array_equal(grand, parent):
                break
            parity ^= parity[parent]
            parent = grand
        ra, rb = parent[fa], parent[fb]
        differ = np.flatnonzero(ra != rb)
        if differ.size == 0:
            break
        lo, hi = np.minimum(ra[differ], rb[differ]), np.maximum(ra[differ], rb[differ])
        wanted = relation[differ] ^ parity[fa[differ]] ^ parity[fb[differ]]  # parity between the two roots
        order = np.lexsort((lo, hi))
        hi, lo, wanted = hi[order], lo[order], wanted[order]
        first = np.concatenate([[True], hi[1:] != hi[:-1]])              # each root's smallest partner
        parent[hi[first]] = lo[first]
        parity[hi[first]] = wanted[first]
    root = parent
    broken = (parity[fa] ^ parity[fb]) != relation
    labels, root_index = np.unique(root, return_inverse=True)
    non_orientable = np.zeros(labels.size, dtype=bool)
    non_orientable[root_index[fa[broken]]] = True
    flipped = np.bincount(root_index, weights=parity, minlength=labels.size)
    size = np.bincount(root_index, minlength=labels.size)
    invert = flipped * 2 > size                                         # keep the majority's orientation
    flip = (parity.astype(bool) ^ invert[root_index]) & ~non_orientable[root_index]
    notes = []
    if flip.any():
        reversed_faces = input_faces[flip]
        components = np.unique(root_index[flip]).size
        notes.append(f"reversed {count_of(int(flip.sum()), 'face')} to orient "
                     f"{count_of(components, 'component')} consistently ({first_few(reversed_faces, 'face')})")
    if non_orientable.any():
        faces = input_faces[non_orientable[root_index]]
        notes.append(f"{NOT_REPAIRED}{count_of(int(non_orientable.sum()), 'non-orientable component')} as "
                     f"{'it is' if non_orientable.sum() == 1 else 'they are'} ({first_few(faces, 'face')})")
    return flip, notes


def reverse_faces(cv, offsets, flip, attributes):
    """Reverse the flagged faces, keeping each one's first corner; CORNER attributes follow."""
    _, next_corner, prev_corner = corner_cycles(offsets)
    sizes = np.diff(offsets)
    face_of_corner = np.repeat(np.arange(sizes.size), sizes)
    corner = np.arange(cv.size)
    start = offsets[face_of_corner]
    rank = corner - start
    # corner at rank r of a reversed face takes the corner at rank (L - r) % L
    source = np.where(flip[face_of_corner], start + (sizes[face_of_corner] - rank) % sizes[face_of_corner], corner)
    turned = {name: Attribute(a.domain, a.data_type, a.values[source]) if a.domain == "CORNER" else a
              for name, a in attributes.items()}
    return cv[source], turned


def split_fans(cv, offsets, n_vertices):
    """(source vertex of every vertex after the split (n',), new corner_verts): one vertex per fan.

    Vertices 0..n-1 stay; copies come after them, by (vertex, first corner of the fan).
    """
    a, b, same_direction, he = face_pairs(cv, offsets)
    next_a, next_b = he.next_corner[a], he.next_corner[b]
    # The corners of a and b at the same vertex belong to one fan.
    joined = np.concatenate([np.stack([a, np.where(same_direction, b, next_b)], axis=1),
                             np.stack([next_a, np.where(same_direction, next_b, b)], axis=1)])
    fan = connected_components(cv.size, joined)        # labels ascend with each fan's first corner
    _, first_corner = np.unique(fan, return_index=True)
    fan_vertex = cv[first_corner]
    order = np.lexsort((first_corner, fan_vertex))
    sorted_vertex = fan_vertex[order]
    extra = order[np.concatenate([[False], sorted_vertex[1:] == sorted_vertex[:-1]])]
    new_id = fan_vertex.copy()
    new_id[extra] = n_vertices + np.arange(extra.size)
    return np.concatenate([np.arange(n_vertices), fan_vertex[extra]]), new_id[fan]
