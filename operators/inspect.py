# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Inspection operators: select non-manifold elements, the round-trip check.

Both work from Object Mode and from mesh Edit Mode, as Blender's own inspection does; in Edit
Mode they read the mesh as it is being edited (the edit mesh is flushed to the mesh first).
"""

import bpy

from ..blender.mesh_data import mesh_points, mesh_polygons
from ..blender.nearest import surface_distance
from ..blender.problems import remember_indices
from ..blender.statistics import statistics_of
from ..core import round_trip_of_arrays
from ..core.measurement import CHECK_SAMPLES
from .convert import current_mesh
from .options import CORE_METHOD, ActiveMeshInObjectOrEditMode, JobOperator

# Blender's Select Non-Manifold with these options selects what our statistics name (checked
# in tests/blender/test_edit_mode.py): edges with more than two faces (multi face), edges between
# faces of opposite orientation (non contiguous), and in vertex mode the vertices where separate
# fans of faces meet (a bowtie). Boundaries are not problems for the dual (open meshes convert),
# and loose edges are outside the statistics (they have no faces), so both are left out.
BLENDER_NON_MANIFOLD = dict(extend=False, use_boundary=False, use_wire=False, use_multi_face=True,
                            use_non_contiguous=True)


class OBJECT_OT_simplex_dual_select_non_manifold(ActiveMeshInObjectOrEditMode, bpy.types.Operator):
    """Select the non-manifold or inconsistently oriented elements of the active mesh in Edit Mode"""

    bl_idname = "object.simplex_dual_select_non_manifold"
    bl_label = "Select Non-Manifold"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        obj = context.active_object
        editing = obj.mode == "EDIT"
        if editing:  # the statistics read the mesh data: leaving Edit Mode writes it (and comes back below)
            bpy.ops.object.mode_set(mode="OBJECT")
        stats = statistics_of(obj)
        if stats["problem_edges"].size:
            domain, indices, what = "EDGE", stats["problem_edges"], "non-manifold or inconsistently oriented edges"
        elif stats["problem_vertices"].size:
            domain, indices, what = "VERT", stats["problem_vertices"], "non-manifold vertices"
        else:
            if editing:
                bpy.ops.object.mode_set(mode="EDIT")
            self.report({"INFO"}, f"{obj.name} has no non-manifold elements")
            return {"CANCELLED"}
        bpy.ops.object.mode_set(mode="EDIT")
        bpy.ops.mesh.select_mode(type=domain)
        bpy.ops.mesh.select_all(action="DESELECT")
        bpy.ops.mesh.select_non_manifold(use_verts=domain == "VERT", **BLENDER_NON_MANIFOLD)
        selected = obj.data.total_edge_sel if domain == "EDGE" else obj.data.total_vert_sel
        if selected == len(indices):
            self.report({"INFO"}, f"Selected {selected}: {what}")
            return {"FINISHED"}
        # Blender's rules differ on this mesh (never seen in the tests): select our own elements.
        remember_indices(obj, domain, indices, what)
        return bpy.ops.mesh.simplex_dual_select_problems()


def round_trip_work(points, corner_verts, face_offsets, method, w):
    """The work of the round-trip check on arrays (a :class:`.options.Job`'s ``work``):
    returns the summary of :func:`..blender.nearest.surface_distance` (ratios of the bounding-box
    diagonal) from the mesh to its round trip, reporting progress as the samples are measured.

    Metro's samples as the batch ``compare`` takes them, of which every vertex sample, every
    sample of the elements that could hold the max, and about
    :data:`..core.measurement.CHECK_SAMPLES` of the other edge and face samples are measured
    (each weighing what it stands for): 1.0-1.2 s instead of 2.4-2.7 s at 327,680 triangles, max
    equal and mean / RMS within 0.4 % of the full measurement (benchmarks/round_trip_check.py).
    The conversions stay in float64: in Blender's float32 a round trip that moves the
    surface by less than float32's rounding (an icosphere by tangent planes: mean 7.5e-9 of
    the diagonal) would be measured as that rounding (+33 % on the mean), for 0.07 s.
    """

    def work(report):
        report(0.0, "Converting to the dual mesh and back")
        original, back = round_trip_of_arrays(points, corner_verts, face_offsets, method, w)
        report(0.1, "Sampling the surface")

        def measured(done, total):
            report(0.1 + 0.9 * done / max(total, 1), f"Measuring distances, {done:,} of {total:,} samples")

        return surface_distance(original, back, progress=measured, measured=CHECK_SAMPLES)

    return work


class OBJECT_OT_simplex_dual_round_trip(ActiveMeshInObjectOrEditMode, JobOperator, bpy.types.Operator):
    """Convert the active mesh to its dual and back and measure how far its surface moved (Esc cancels)"""

    bl_idname = "object.simplex_dual_round_trip"
    bl_label = "Round Trip Check"

    def prepare(self, context):
        obj = context.active_object
        settings = context.scene.simplex_dual
        self.subject, self.checked = obj.name, obj
        mesh, release = current_mesh(obj, None, False)  # in Edit Mode a copy of the edit mesh
        try:
            points, corner_verts, offsets = mesh_points(mesh), *mesh_polygons(mesh)
        finally:
            release()
        return round_trip_work(points, corner_verts, offsets, CORE_METHOD[settings.method], settings.w)

    def finish(self, context, summary):
        settings = context.scene.simplex_dual
        settings.check_target = self.checked
        settings.check_object = self.subject
        settings.check_max, settings.check_mean, settings.check_rms = (
            100 * summary["max"], 100 * summary["mean"], 100 * summary["rms"])
        settings.check_samples = summary["samples"]
        self.report({"INFO"}, f"{self.subject}: max {settings.check_max:.3g} %, mean {settings.check_mean:.3g} %, "
                              f"RMS {settings.check_rms:.3g} % of the bounding-box diagonal")
        return {"FINISHED"}


CLASSES = (OBJECT_OT_simplex_dual_select_non_manifold, OBJECT_OT_simplex_dual_round_trip)
