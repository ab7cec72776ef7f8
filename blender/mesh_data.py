# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Blender meshes <-> numpy arrays, with foreach_get / foreach_set (and Blender's own face offsets array,
:func:`blender_face_offsets`)."""

import contextlib
import ctypes

import bpy
import numpy as np

from ..core import mesh_statistics


def mesh_points(mesh, dtype=np.float64):
    """(n, 3) vertex positions, float64 by default; ``dtype=np.float32`` gives Blender's own values
    without the widening copy (the conversions compute in float32 then, see :func:`..core.to_simplex`)."""
    co = np.empty(3 * len(mesh.vertices), dtype=np.float32)
    if co.size:  # an empty mesh has no position attribute at all
        mesh.attributes["position"].data.foreach_get("vector", co)
    return co.reshape(-1, 3).astype(dtype, copy=False)


def mesh_polygons(mesh, dtype=np.int64):
    """(corner_verts (k,), face_offsets (f+1,)) of a mesh's faces, int64 by default.

    ``dtype=np.int32``: Blender's own arrays without the widening copy (the conversions:
    the core takes int32 indices, and at 2 million triangles the copies were 70 MiB of the
    peak). Through the generic attribute API (a copy, ~200x faster than ``loops.foreach_get``);
    a mesh with 3 corners per face needs no offsets read at all.
    """
    k, f = len(mesh.loops), len(mesh.polygons)
    corner_verts = np.empty(k, dtype=np.int32)
    if k:
        mesh.attributes[".corner_vert"].data.foreach_get("value", corner_verts)
    if k == 3 * f:
        return corner_verts.astype(dtype, copy=False), np.arange(0, k + 1, 3, dtype=dtype)
    offsets = blender_face_offsets(mesh)
    if offsets is not None:
        return corner_verts.astype(dtype, copy=False), offsets.astype(dtype)   # a copy: Blender's own memory
    starts = np.empty(f, dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", starts)
    return corner_verts.astype(dtype, copy=False), np.append(starts, k).astype(dtype, copy=False)


_FACE_OFFSETS_LAYOUT = []   # [verdict] once probed: whether blender_face_offsets may be used in this Blender


def blender_face_offsets(mesh):
    """Blender's own face offsets of ``mesh`` as a writable (f+1,) int32 numpy view, or None.

    ``polygons.foreach_get`` / ``foreach_set("loop_start")`` go through RNA one face at a time
    (68 ns per face: 14-16 ms of the 327,680 triangles written by To Triangulation, 7 ms of the
    simplex mesh's faces, measured), while since Blender 4.0 the offsets are one int array that
    each ``MeshPolygon`` points into (``as_pointer``; asking for it makes the array the mesh's
    own, as any RNA write does). The layout is probed once per session on a small mesh of our
    own, written through the view and read back through RNA; a mesh whose faces are not 4
    bytes apart or whose last offset is not its corner count is refused too. None: use RNA.
    The view is valid until the mesh's faces change; copy what is read, write only new meshes.
    """
    f = len(mesh.polygons)
    if f < 2 or not face_offsets_layout_known():
        return None
    first = mesh.polygons[0].as_pointer()
    if mesh.polygons[1].as_pointer() - first != 4:
        return None
    view = int32_view(first, f + 1)
    return view if view[f] == len(mesh.loops) else None


def int32_view(address, count):
    """A writable numpy view of ``count`` int32 at ``address`` (memory Blender owns)."""
    return np.ctypeslib.as_array((ctypes.c_int32 * count).from_address(address))


def face_offsets_layout_known():
    """Whether Blender holds face offsets as :func:`blender_face_offsets` reads them (probed once).

    The probe adds and removes a mesh of its own, which Blender refuses in some contexts (a
    panel's ``draw``): then the answer is no for now, and the probe runs again on the next call.
    """
    if not _FACE_OFFSETS_LAYOUT:
        try:
            verdict = probe_face_offsets()
        except Exception:     # e.g. "writing to ID classes in this context is not allowed"
            return False
        _FACE_OFFSETS_LAYOUT.append(verdict)
    return _FACE_OFFSETS_LAYOUT[0]


def probe_face_offsets():
    """Write two faces' offsets through the view of a new 2-face mesh and read them back through RNA."""
    probe = bpy.data.meshes.new("simplex_dual_probe")
    try:
        probe.vertices.add(4)
        probe.loops.add(7)
        probe.polygons.add(2)
        first = probe.polygons[0].as_pointer()
        if probe.polygons[1].as_pointer() - first != 4:
            return False
        view = int32_view(first, 3)
        if view[2] != 7:
            return False
        view[:2] = (0, 3)
        starts, totals = np.empty(2, np.int32), np.empty(2, np.int32)
        probe.polygons.foreach_get("loop_start", starts)
        probe.polygons.foreach_get("loop_total", totals)
        return starts.tolist() == [0, 3] and totals.tolist() == [3, 4]
    finally:
        bpy.data.meshes.remove(probe)


def mesh_corner_edges(mesh, dtype=np.int64):
    """(k,) edge index of every face corner (Blender's ``.corner_edge``), or None if absent; ``dtype`` as above."""
    attribute = mesh.attributes.get(".corner_edge")
    if attribute is None or len(attribute.data) != len(mesh.loops):
        return None
    corner_edges = np.empty(len(mesh.loops), dtype=np.int32)
    attribute.data.foreach_get("value", corner_edges)
    return corner_edges.astype(dtype, copy=False)


def mesh_edges(mesh, dtype=np.int64):
    """(e, 2) vertex pairs of a mesh's edges, in its own order (Blender's ``.edge_verts``); ``dtype`` as above."""
    edges = np.empty(2 * len(mesh.edges), dtype=np.int32)
    if edges.size:
        mesh.attributes[".edge_verts"].data.foreach_get("value", edges)
    return edges.reshape(-1, 2).astype(dtype, copy=False)


def interleaved_float32(points):
    """(3n,) float32 x0 y0 z0 x1 ... of (n, 3) points, as ``foreach_set("vector")`` takes them.

    The core's points are often a transposed (3, n) block; copied column by column into the
    (n, 3) layout this is 0.35-0.75x the time of ``np.ascontiguousarray`` (1.0 against 1.3-2.9
    ms at 327,680 points, measured), which walks the transposed strides element by element.
    """
    points = np.asarray(points)
    if points.dtype == np.float32 and points.flags.c_contiguous:
        return points.ravel()
    out = np.empty((points.shape[0], 3), dtype=np.float32)
    for k in range(3):
        out[:, k] = points[:, k]
    return out.ravel()


def new_mesh(name, points, corner_verts, face_offsets, edges=None, corner_edge=None):
    """A new bpy mesh from (n, 3) points and polygon CSR.

    With ``edges`` (e, 2) and ``corner_edge`` (k,) (the edge of every corner, corner -> next
    corner) the edges are written as given, so that edge attributes land on known edges, and
    ``mesh.validate()`` finds nothing to fix; it is also 5x faster than having Blender derive
    them (10 ms instead of 54 at 327k triangles). Without them Blender derives the edges.
    """
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(points.shape[0])
    mesh.loops.add(corner_verts.size)
    mesh.polygons.add(face_offsets.size - 1)
    if points.size:
        mesh.attributes["position"].data.foreach_set("vector", interleaved_float32(points))
    if corner_verts.size:
        mesh.attributes[".corner_vert"].data.foreach_set("value", np.asarray(corner_verts, dtype=np.int32))
    offsets = blender_face_offsets(mesh) if face_offsets.size > 1 else None
    if offsets is not None:
        offsets[:-1] = face_offsets[:-1]
    else:
        mesh.polygons.foreach_set("loop_start", np.asarray(face_offsets[:-1], dtype=np.int32))  # int32 given: no copy
    if edges is None:
        mesh.update(calc_edges=True)
        return mesh
    mesh.edges.add(len(edges))
    if len(edges):
        mesh.attributes[".edge_verts"].data.foreach_set("value", np.ascontiguousarray(edges, dtype=np.int32).ravel())
    if corner_verts.size:
        mesh.attributes[".corner_edge"].data.foreach_set("value", np.asarray(corner_edge, dtype=np.int32))
    mesh.update()
    return mesh


_ATTRIBUTE_TYPES = {  # (dtype kind, columns) -> (Blender type, foreach key)
    ("f", 1): ("FLOAT", "value"), ("i", 1): ("INT", "value"),
    ("f", 3): ("FLOAT_VECTOR", "vector"), ("f", 4): ("FLOAT_COLOR", "color"),
}


def set_attribute(mesh, name, domain, values):
    """Create or replace attribute ``name`` on ``domain`` ('POINT', 'FACE', …) from (n,) or (n, d)."""
    values = np.asarray(values)
    columns = 1 if values.ndim == 1 else values.shape[1]
    kind = "i" if np.issubdtype(values.dtype, np.integer) else "f"
    data_type, key = _ATTRIBUTE_TYPES[(kind, columns)]
    old = mesh.attributes.get(name)
    if old is not None:
        mesh.attributes.remove(old)
    attribute = mesh.attributes.new(name, data_type, domain)
    flat = values.astype(np.int32 if kind == "i" else np.float32).ravel()
    attribute.data.foreach_set(key, flat)
    return attribute


def get_attribute(mesh, name):
    """An attribute's values as (n,) or (n, d) numpy array, or None when absent."""
    attribute = mesh.attributes.get(name)
    if attribute is None:
        return None
    for (kind, columns), (data_type, key) in _ATTRIBUTE_TYPES.items():
        if data_type == attribute.data_type:
            values = np.empty(len(attribute.data) * columns,
                              dtype=np.int32 if kind == "i" else np.float32)
            attribute.data.foreach_get(key, values)
            return values if columns == 1 else values.reshape(-1, columns)
    return None


def triangulated_polygons(mesh):
    """(F (m, 3) int64, number of faces that were split) for any polygon mesh (see :func:`triangulated_mesh`)."""
    with triangulated_mesh(mesh) as (triangles, split):
        return mesh_polygons(triangles)[0].reshape(-1, 3), split


@contextlib.contextmanager
def triangulated_mesh(mesh):
    """Yield (a mesh of triangles, number of faces that were split): ``mesh`` itself when it has
    only triangles, else a temporary copy (removed after) split by ``bmesh.ops.triangulate``.

    The copy keeps the vertex indices and every attribute (bmesh copies face and corner
    values onto the triangles; new diagonal edges get defaults); vertex groups and shape keys
    are read from the original. Beauty split, except where beauty puts a diagonal on an edge
    the mesh already has (Suzanne has such a pair of quads around a valence-2 vertex): those
    quads are split along their other diagonal.
    """
    if len(mesh.loops) == 3 * len(mesh.polygons):
        # every face has at least 3 corners, so these are all triangles: nothing to read (the
        # corners read as int64 to find that out cost 3-4 ms at 327,680 triangles, measured)
        yield mesh, 0
        return
    corner_verts, offsets = mesh_polygons(mesh)
    sizes = np.diff(offsets)
    split = int(np.count_nonzero(sizes != 3))
    triangles = bmesh_triangulated(mesh, {})
    try:
        F = mesh_polygons(triangles)[0].reshape(-1, 3)
        stats = mesh_statistics(len(mesh.vertices), F.ravel(), np.arange(0, F.size + 1, 3))
        if stats["non_manifold_edges"]:
            bad = {tuple(e) for e in stats["problem_edges"].tolist()}
            fixed_quads = {}
            for face in np.flatnonzero(sizes == 4):
                q = corner_verts[offsets[face]:offsets[face] + 4].tolist()
                if tuple(sorted((q[1], q[3]))) in bad:
                    fixed_quads[int(face)] = "FIXED"            # split 0-2 instead of 1-3
                elif tuple(sorted((q[0], q[2]))) in bad:
                    fixed_quads[int(face)] = "ALTERNATE"  # split 1-3 instead of 0-2
            if fixed_quads:
                remove_mesh(triangles)
                triangles = bmesh_triangulated(mesh, fixed_quads)
        yield triangles, split
    finally:
        remove_mesh(triangles)


def remove_mesh(mesh):
    """Remove a temporary mesh and the shape keys it may own (Blender may free them with it, or not)."""
    key_name = None if mesh.shape_keys is None else mesh.shape_keys.name
    bpy.data.meshes.remove(mesh)
    key = None if key_name is None else bpy.data.shape_keys.get(key_name)
    if key is not None and key.users == 0:
        bpy.data.batch_remove([key])


def bmesh_triangulate(mesh, quad_methods):
    """Triangles (m, 3) of ``mesh`` by bmesh: beauty, except faces given in ``quad_methods`` {index: method}."""
    triangulated = bmesh_triangulated(mesh, quad_methods)
    try:
        cv, _ = mesh_polygons(triangulated)
    finally:
        remove_mesh(triangulated)
    return cv.reshape(-1, 3)


def bmesh_triangulated(mesh, quad_methods):
    """A new mesh: ``mesh`` split into triangles by bmesh (see :func:`bmesh_triangulate`)."""
    import bmesh

    bm = bmesh.new()
    try:
        bm.from_mesh(mesh)
        bm.faces.ensure_lookup_table()
        groups = {}
        for face in bm.faces:
            if len(face.verts) > 3:
                groups.setdefault(quad_methods.get(face.index, "BEAUTY"), []).append(face)
        for method, faces in groups.items():
            bmesh.ops.triangulate(bm, faces=faces, quad_method=method, ngon_method="BEAUTY")
        triangulated = bpy.data.meshes.new("simplex_dual_triangulated")
        bm.to_mesh(triangulated)
    finally:
        bm.free()
    return triangulated


def has_active_modifiers(obj):
    """Whether any modifier of ``obj`` is enabled in the viewport (so evaluating changes the mesh)."""
    return any(modifier.show_viewport for modifier in obj.modifiers)


def object_mesh(obj, depsgraph, evaluated):
    """Context manager-free access to an object's mesh: returns (mesh, release callable).

    With ``evaluated`` the mesh with modifiers applied; an object without enabled modifiers
    gives its own mesh (the same geometry, except that the evaluated one holds the shape-key
    mix instead of the basis: the original keeps its shape keys convertible).
    """
    if not evaluated or not has_active_modifiers(obj):
        return obj.data, lambda: None
    evaluated_object = obj.evaluated_get(depsgraph)
    return evaluated_object.to_mesh(), evaluated_object.to_mesh_clear


def set_point_colors(mesh, name, rgba):
    """Store (n, 4) linear RGBA as the FLOAT_COLOR point attribute ``name`` (replacing one of that
    name) and make it the active color attribute; returns the attribute."""
    old = mesh.color_attributes.get(name)
    if old is not None:
        mesh.color_attributes.remove(old)
    attribute = mesh.color_attributes.new(name, "FLOAT_COLOR", "POINT")
    attribute.data.foreach_set("color", np.ascontiguousarray(rgba, dtype=np.float32).ravel())
    mesh.color_attributes.active_color = attribute
    return attribute
