"""Blender meshes <-> numpy arrays, with foreach_get / foreach_set only."""

import bpy
import numpy as np

from ..core import mesh_statistics


def mesh_points(mesh):
    """(n, 3) float64 vertex positions."""
    co = np.empty(3 * len(mesh.vertices), dtype=np.float32)
    if co.size:  # an empty mesh has no position attribute at all
        mesh.attributes["position"].data.foreach_get("vector", co)
    return co.reshape(-1, 3).astype(np.float64)


def mesh_polygons(mesh):
    """(corner_verts (k,) int64, face_offsets (f+1,) int64) of a mesh's faces.

    Through the generic attribute API (a copy, ~200x faster than ``loops.foreach_get``);
    a mesh with 3 corners per face needs no offsets read at all.
    """
    k, f = len(mesh.loops), len(mesh.polygons)
    corner_verts = np.empty(k, dtype=np.int32)
    if k:
        mesh.attributes[".corner_vert"].data.foreach_get("value", corner_verts)
    if k == 3 * f:
        return corner_verts.astype(np.int64), np.arange(0, k + 1, 3, dtype=np.int64)
    starts = np.empty(f, dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", starts)
    return corner_verts.astype(np.int64), np.append(starts, k).astype(np.int64)


def mesh_corner_edges(mesh):
    """(k,) int64 edge index of every face corner (Blender's ``.corner_edge``), or None if absent."""
    attribute = mesh.attributes.get(".corner_edge")
    if attribute is None or len(attribute.data) != len(mesh.loops):
        return None
    corner_edges = np.empty(len(mesh.loops), dtype=np.int32)
    attribute.data.foreach_get("value", corner_edges)
    return corner_edges.astype(np.int64)


def new_mesh(name, points, corner_verts, face_offsets):
    """A new bpy mesh from (n, 3) points and polygon CSR; edges are derived by Blender."""
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(points.shape[0])
    mesh.loops.add(corner_verts.size)
    mesh.polygons.add(face_offsets.size - 1)
    if points.size:
        mesh.attributes["position"].data.foreach_set("vector", np.ascontiguousarray(points, dtype=np.float32).ravel())
    if corner_verts.size:
        mesh.attributes[".corner_vert"].data.foreach_set("value", corner_verts.astype(np.int32))
    mesh.polygons.foreach_set("loop_start", face_offsets[:-1].astype(np.int32))
    mesh.update(calc_edges=True)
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
    """(F (m, 3) int64, number of faces that were split) for any polygon mesh.

    Triangles are returned as they are; quads and n-gons are split with
    ``bmesh.ops.triangulate`` (beauty), which keeps vertex indices. Where beauty puts
    a diagonal on an edge the mesh already has (Suzanne has such a pair of quads
    around a valence-2 vertex), those quads are split along their other diagonal.
    """
    corner_verts, offsets = mesh_polygons(mesh)
    sizes = np.diff(offsets)
    split = int(np.count_nonzero(sizes != 3))
    if split == 0:
        return corner_verts.reshape(-1, 3), 0
    F = bmesh_triangulate(mesh, {})
    n = len(mesh.vertices)
    stats = mesh_statistics(n, F.ravel(), np.arange(0, F.size + 1, 3))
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
            F = bmesh_triangulate(mesh, fixed_quads)
    return F, split


def bmesh_triangulate(mesh, quad_methods):
    """Triangles of ``mesh`` by bmesh: beauty, except faces given in ``quad_methods`` {index: method}."""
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
        try:
            bm.to_mesh(triangulated)
            cv, _ = mesh_polygons(triangulated)
        finally:
            bpy.data.meshes.remove(triangulated)
    finally:
        bm.free()
    return cv.reshape(-1, 3)


def object_mesh(obj, depsgraph, evaluated):
    """Context manager-free access to an object's mesh: returns (mesh, release callable)."""
    if not evaluated:
        return obj.data, lambda: None
    evaluated_object = obj.evaluated_get(depsgraph)
    return evaluated_object.to_mesh(), evaluated_object.to_mesh_clear
