# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The one conversion path, bpy mesh in -> bpy mesh out, shared by operators and CLI.

Everything the source carries crosses the dual and comes back: every attribute by the pairing
and naming rules of :mod:`..core.dual_attributes`, vertex groups, shape keys (each through
the same method on the same topology), UV and color flags (see :mod:`.attributes` for what
Blender keeps where). The result's edges are written from numpy, so EDGE attributes land on
known edges. A mesh custom property (:data:`.attributes.RECORD`) keeps what the way back needs:

    stashed_vertex_groups   groups whose exact weights are the mesh's ``simplex:<name>`` FACE attributes
    active_color, default_color   the source's active and default color attributes

Materials: the simplex faces get ``material_index`` (and ``sharp_face``) by majority of their
triangles, so the simplex mesh renders with the source's material slots (which the operator
copies); the exact per-triangle values ride along as ``simplex:material_index`` on the points.
"""

from dataclasses import dataclass, field

import numpy as np

from ..core import MeshError
from ..core.attributes import Attribute, PolygonMesh
from ..core.dual_attributes import (  # noqa: F401
    ANGLE,
    FACE_DUAL,
    LEAD_FACE,
    METRIC,
    POINT_DUAL,
    RADIUS,
    ROLE,
    TO_SIMPLEX,
    TO_TRIANGLES,
    convert,
)
from .attributes import (
    RECORD,
    color_flags,
    mesh_record,
    read_attributes,
    read_shape_keys,
    read_vertex_groups,
    set_color_flags,
    set_uv_flags,
    uv_flags,
    write_attributes,
    write_shape_keys,
    write_vertex_groups,
)
from .mesh_data import mesh_corner_edges, mesh_edges, mesh_points, mesh_polygons, new_mesh, triangulated_mesh

# The precisions a conversion computes in: Blender holds positions in float32, and the core
# computes in the precision of the positions it is given. float32 (the operators) halves the
# bytes of every gather and elementwise pass (0.7-0.85x the core's time at 327,680 triangles) and
# moves no point by more than 1e-6 of the bounding-box diagonal beyond the float32 rounding of
# the float64 result itself (ulp(|x|), which storing it in Blender costs anyway; tests/core/test_float32_path.py);
# float64 (the default: the batch command, whose results docs/results.md prints) is the
# reference. Refinement computes in float64 either way (its exact Jacobian).
PRECISIONS = (np.float32, np.float64)
OPERATOR_DTYPE = np.float32   # the operators' (Convert, Update from Source: the same result for the same mesh)
# The operators run independent stages on a second thread (their latency: 0.81x each way at
# 327,680 triangles on two cores); the batch command does not (it runs files side by side, and
# keeps its memory bound): core.dual_attributes.convert's ``parallel``.
OPERATOR_OPTIONS = {"dtype": OPERATOR_DTYPE, "parallel": True}

CUSTOM_NORMALS_WARNING = ("custom split normals are not kept (they belong to the old geometry); "
                          "the result is shaded by its own sharp edges and flat faces")


@dataclass
class Conversion:
    """A converted mesh and what the user should be told about it (warnings: what could not be kept)."""

    mesh: object
    notes: list = field(default_factory=list)
    warnings: list = field(default_factory=list)


@dataclass
class SourceMesh:
    """A bpy mesh read for conversion: arrays, attributes and what Blender keeps beside them."""

    polygon_mesh: PolygonMesh
    corner_edge: np.ndarray
    vertex_groups: list
    stashed_groups: list
    shape_keys: object
    uv_flags: tuple
    color_flags: tuple
    record: dict
    warnings: list


def check_not_empty(mesh):
    if len(mesh.vertices) == 0 or len(mesh.polygons) == 0:
        raise MeshError("empty", "the mesh has no faces")


def read_checked_points(mesh, dtype=np.float64):
    check_not_empty(mesh)
    return mesh_points(mesh, dtype)


def read_source(mesh, topology_mesh=None, dtype=np.float64):
    """Read ``mesh`` for conversion; its faces, edges and attributes from ``topology_mesh`` when
    given (the triangulated copy: same vertices), vertex groups and shape keys from ``mesh``.
    ``dtype``: of the positions, the precision the core computes in (see :data:`PRECISIONS`)."""
    topology_mesh = mesh if topology_mesh is None else topology_mesh
    points = read_checked_points(mesh, dtype)
    # int32 indices, as Blender holds them: the core takes them without widening (issue 12's
    # 2-million-triangle peak: 961 -> 861 MiB with them, benchmarks/large_file.py)
    corner_verts, offsets = mesh_polygons(topology_mesh, np.int32)
    attributes, skipped = read_attributes(topology_mesh, leave_out=(ANGLE, METRIC, RADIUS, ROLE))  # recomputed
    warnings = [f"attribute {name!r} is not kept (its data type cannot cross)" for name in skipped]
    groups = read_vertex_groups(mesh)
    for name, weights in groups.items():
        attributes[name] = Attribute("POINT", "FLOAT", weights)
    shape_keys, warning = read_shape_keys(mesh)
    if warning:
        warnings.append(warning)
    if "custom_normal" in mesh.attributes or getattr(mesh, "has_custom_normals", False):
        warnings.append(CUSTOM_NORMALS_WARNING)
    record = mesh_record(mesh)
    polygon_mesh = PolygonMesh(points, corner_verts, offsets, mesh_edges(topology_mesh, np.int32), attributes)
    return SourceMesh(polygon_mesh, mesh_corner_edges(topology_mesh, np.int32), list(groups),
                      list(record.get("stashed_vertex_groups", [])), shape_keys, uv_flags(mesh),
                      color_flags(mesh), record, warnings)


def convert_source(source, direction, method, w, refine=0, parallel=False):
    """The core conversion of a :class:`SourceMesh` (a :class:`..core.dual_attributes.DualMesh`)."""
    return convert(source.polygon_mesh, direction, method, w, corner_edge=source.corner_edge,
                   vertex_groups=source.vertex_groups, stashed_groups=source.stashed_groups,
                   shapes=None if source.shape_keys is None else source.shape_keys.co, refine=refine,
                   parallel=parallel)


def release_scratch(dual, source):
    """Drop what :func:`build_result` does not read: the element maps and topology of ``dual``,
    the source's arrays. Measured on benchmarks/large_file.py (2 million triangles): they are
    about 400 MiB still held while Blender allocates the result, the process's peak."""
    dual.elements = None
    source.polygon_mesh = None
    source.corner_edge = None


def build_result(name, dual, source):
    """The bpy mesh of a DualMesh, with its attributes, vertex groups, shape keys and flags; returns (mesh, warnings)."""
    polygons = dual.mesh
    result = new_mesh(name, polygons.points, polygons.corner_verts, polygons.face_offsets, polygons.edges,
                      dual.corner_edge)
    try:
        warnings = write_attributes(result, polygons.attributes)
        warnings += write_vertex_groups(result, dual.vertex_groups)
        write_shape_keys(result, source.shape_keys, dual.shapes)
        set_uv_flags(result, *source.uv_flags)
        active, default = source.color_flags
        # the record names the flags of the mesh the source came from: the way back restores them
        colors = {attribute.name for attribute in result.color_attributes}
        recorded_active, recorded_default = source.record.get("active_color", ""), source.record.get("default_color", "")
        set_color_flags(result, recorded_active if recorded_active in colors else active,
                        recorded_default if recorded_default in colors else default)
        record = {"active_color": active, "default_color": default}
        if dual.stashed_groups:
            record["stashed_vertex_groups"] = list(dual.stashed_groups)
        result[RECORD] = record
    except BaseException:
        from .mesh_data import remove_mesh

        remove_mesh(result)
        raise
    return result, warnings


def simplex_from_mesh(mesh, name, method, w, refine=0, dtype=np.float64, parallel=False):
    """Triangulation (quads and n-gons are triangulated first) -> new simplex mesh.

    ``refine``: iterations of the refined inverse (core.refine; 0: the paper's single pass).
    ``dtype``: np.float64 (default: the batch command and the paper's results) or np.float32
    (the operators): see :data:`PRECISIONS`. ``parallel``: independent stages on a second thread
    (the operators; the same result, see :func:`..core.dual_attributes.convert`).
    """
    check_not_empty(mesh)
    with triangulated_mesh(mesh) as (triangles, split):
        source = read_source(mesh, triangles, dtype)
    dual = convert_source(source, TO_SIMPLEX, method, w, refine, parallel)
    release_scratch(dual, source)
    result, warnings = build_result(name, dual, source)
    notes = [f"triangulated {split} non-triangle faces first"] if split else []
    return Conversion(result, notes + dual.notes, source.warnings + warnings)


def triangles_from_mesh(mesh, name, method, w, refine=0, dtype=np.float64, parallel=False):
    """Simplex mesh -> new triangulation. A mesh of triangles is refused as such. ``refine``, ``dtype``,
    ``parallel`` as above."""
    source = read_source(mesh, dtype=dtype)
    try:
        dual = convert_source(source, TO_TRIANGLES, method, w, refine, parallel)
    except MeshError as error:
        if (np.diff(source.polygon_mesh.face_offsets) == 3).all() and error.kind == "not_3_connected":
            raise MeshError("is_triangulation",
                            "the mesh is a triangulation, not a simplex mesh (convert it to a simplex mesh instead)") \
                from None
        raise
    release_scratch(dual, source)
    result, warnings = build_result(name, dual, source)
    return Conversion(result, dual.notes, source.warnings + warnings)


CONVERTERS = {TO_SIMPLEX: simplex_from_mesh, TO_TRIANGLES: triangles_from_mesh}
