"""Blender meshes <-> numpy arrays, with foreach_get / foreach_set only."""

import bpy
import numpy as np


def mesh_points(mesh):
    """(n, 3) float64 vertex positions."""
    co = np.empty(3 * len(mesh.vertices), dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def mesh_polygons(mesh):
    """(corner_verts (k,) int64, face_offsets (f+1,) int64) of a mesh's faces."""
    corner_verts = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", corner_verts)
    starts = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", starts)
    offsets = np.append(starts, len(mesh.loops)).astype(np.int64)
    return corner_verts.astype(np.int64), offsets


def new_mesh(name, points, corner_verts, face_offsets):
    """A new bpy mesh from (n, 3) points and polygon CSR; edges are derived by Blender."""
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(points.shape[0])
    mesh.loops.add(corner_verts.size)
    mesh.polygons.add(face_offsets.size - 1)
    mesh.vertices.foreach_set("co", np.ascontiguousarray(points, dtype=np.float32).ravel())
    mesh.loops.foreach_set("vertex_index", corner_verts.astype(np.int32))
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
    ``bmesh.ops.triangulate`` (beauty), which keeps vertex indices.
    """
    corner_verts, offsets = mesh_polygons(mesh)
    sizes = np.diff(offsets)
    if (sizes == 3).all():
        return corner_verts.reshape(-1, 3), 0
    import bmesh

    bm = bmesh.new()
    try:
        bm.from_mesh(mesh)
        bmesh.ops.triangulate(bm, faces=[f for f in bm.faces if len(f.verts) > 3],
                              quad_method="BEAUTY", ngon_method="BEAUTY")
        triangulated = bpy.data.meshes.new("simplex_dual_triangulated")
        try:
            bm.to_mesh(triangulated)
            cv, _ = mesh_polygons(triangulated)
        finally:
            bpy.data.meshes.remove(triangulated)
    finally:
        bm.free()
    return cv.reshape(-1, 3), int(np.count_nonzero(sizes != 3))


def object_mesh(obj, depsgraph, evaluated):
    """Context manager-free access to an object's mesh: returns (mesh, release callable)."""
    if not evaluated:
        return obj.data, lambda: None
    evaluated_object = obj.evaluated_get(depsgraph)
    return evaluated_object.to_mesh(), evaluated_object.to_mesh_clear
