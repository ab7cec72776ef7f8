"""The one conversion path, bpy mesh in -> bpy mesh out, shared by operators and CLI."""

from dataclasses import dataclass, field

import numpy as np

from ..core import MeshError, simplex_geometry, to_simplex, to_triangles
from .mesh_data import (get_attribute, mesh_corner_edges, mesh_points, mesh_polygons, new_mesh, set_attribute,
                        triangulated_polygons)

TO_SIMPLEX = "to_simplex"
TO_TRIANGLES = "to_triangles"

# Attribute names are part of the file contract (PLY keeps them).
LEAD_FACE = "simplex_lead_face"
POINT_DUAL = "point_dual_index"   # simplex vertex -> its triangle (-1: helper); triangulation vertex -> its face
FACE_DUAL = "face_dual_index"     # simplex face -> its triangulation vertex; triangle -> its simplex vertex
ROLE = "simplex_role"            # 0 triangle dual, 1 boundary midpoint, 2 boundary corner
ANGLE = "simplex_angle"
METRIC = "simplex_metric"
RADIUS = "simplex_radius"


@dataclass
class Conversion:
    """A converted mesh and what the user should be told about it."""

    mesh: object
    notes: list = field(default_factory=list)


def read_checked_points(mesh):
    points = mesh_points(mesh)
    if points.shape[0] == 0 or len(mesh.polygons) == 0:
        raise MeshError("empty", "the mesh has no faces")
    return points


def simplex_from_mesh(mesh, name, method, w):
    """Triangulation (quads and n-gons are triangulated first) -> new simplex mesh."""
    points = read_checked_points(mesh)
    triangles, split = triangulated_polygons(mesh)
    corner_edge = None if split else mesh_corner_edges(mesh)  # Blender's edges spare the core a sort
    sm = to_simplex(points, triangles, method, w, corner_edge=corner_edge)
    result = new_mesh(name, sm.points, sm.corner_verts, sm.face_offsets)
    write_simplex_attributes(result, sm)
    notes = []
    if split:
        notes.append(f"triangulated {split} non-triangle faces first")
    if sm.dropped_vertices:
        notes.append(f"dropped {sm.dropped_vertices} loose vertices")
    return Conversion(result, notes)


def write_simplex_attributes(mesh, sm):
    topology = sm.topology
    role = np.zeros(topology.n_simplex_vertices, dtype=np.int32)
    role[topology.midpoint_vertex] = 1
    role[topology.corner_vertex] = 2
    dual = np.full(topology.n_simplex_vertices, -1, dtype=np.int32)
    dual[topology.triangle_vertex] = np.arange(topology.n_triangles)
    geometry = simplex_geometry(sm.points, topology.neighbours)
    set_attribute(mesh, LEAD_FACE, "POINT", sm.lead_face.astype(np.int32))
    set_attribute(mesh, POINT_DUAL, "POINT", dual)
    set_attribute(mesh, ROLE, "POINT", role)
    set_attribute(mesh, ANGLE, "POINT", np.nan_to_num(geometry.angle))
    set_attribute(mesh, METRIC, "POINT", np.nan_to_num(geometry.metric))
    set_attribute(mesh, RADIUS, "POINT", np.nan_to_num(geometry.radius))
    set_attribute(mesh, FACE_DUAL, "FACE", sm.source_vertex.astype(np.int32))


def triangles_from_mesh(mesh, name, method, w):
    """Simplex mesh -> new triangulation. A mesh of triangles is refused as such."""
    points = read_checked_points(mesh)
    corner_verts, offsets = mesh_polygons(mesh)
    lead = get_attribute(mesh, LEAD_FACE)
    try:
        tm = to_triangles(points, corner_verts, offsets, None if lead is None else lead.astype(np.int64),
                          method, w, corner_edge=mesh_corner_edges(mesh))
    except MeshError as error:
        if (np.diff(offsets) == 3).all() and error.kind == "not_3_connected":
            raise MeshError("is_triangulation",
                            "the mesh is a triangulation, not a simplex mesh (convert it to a simplex mesh instead)")
        raise
    result = new_mesh(name, tm.vertices, tm.triangles.ravel(), np.arange(0, tm.triangles.size + 1, 3))
    set_attribute(result, FACE_DUAL, "FACE", tm.source_vertex.astype(np.int32))
    set_attribute(result, POINT_DUAL, "POINT", np.arange(tm.vertices.shape[0], dtype=np.int32))
    notes = [f"dropped {tm.dropped_vertices} loose vertices"] if tm.dropped_vertices else []
    return Conversion(result, notes)


CONVERTERS = {TO_SIMPLEX: simplex_from_mesh, TO_TRIANGLES: triangles_from_mesh}
