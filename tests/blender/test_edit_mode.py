# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Conversions and inspection from Edit Mode, as Blender's own tools work: the mesh as it is
being edited (not the stale mesh data), the user left editing the source (as Mesh ▸ Separate
does), and Select Non-Manifold through Blender's own operator where it selects the same."""

import numpy as np
import pytest

from simplex_dual.core.generators import icosphere

bpy = pytest.importorskip("bpy")

from scene_helpers import mesh_object, positions, select_only  # noqa: E402  (after bpy is known to import)

BOWTIE = ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0), (0, -1, 0), (0, 0, -1)],  # two closed
          [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3), (0, 5, 4), (0, 4, 6), (0, 6, 5), (4, 5, 6)])  # tetrahedra, one vertex
FLIPPED = ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], [(0, 1, 2), (0, 1, 3), (0, 3, 2), (1, 2, 3)])  # face 0 flipped
THREE_FACES = ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1)], [(0, 1, 2), (1, 0, 3), (0, 1, 4)])


def edit(obj):
    """Enter Edit Mode on ``obj`` and scale it by 2 there (the mesh data does not see it yet)."""
    select_only(obj)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.transform.resize(value=(2, 2, 2))


def radius(obj):
    return float(np.linalg.norm(positions(obj.data), axis=1).mean())


@pytest.mark.parametrize("idname, source_of", [("to_simplex_mesh", lambda: mesh_object("Ball", *icosphere(2))),
                                               ("to_triangulation", None)])
def test_conversions_from_edit_mode_see_the_edit_and_stay_in_edit_mode(scene, idname, source_of):
    if source_of is None:  # a simplex mesh to convert back: made in Object Mode first
        select_only(mesh_object("Ball", *icosphere(2)))
        bpy.ops.object.to_simplex_mesh()
        source = bpy.context.active_object
    else:
        source = source_of()
    edit(source)
    assert getattr(bpy.ops.object, idname)() == {"FINISHED"}
    assert bpy.context.mode == "EDIT_MESH" and bpy.context.active_object == source and source.mode == "EDIT"
    (result,) = [o for o in bpy.context.selected_objects if o != source]
    assert result.mode == "OBJECT" and result.simplex_dual.source == source
    # the scaled edit mesh was converted: twice the size of the mesh data before the edit
    assert radius(result) > 1.8


def test_replace_original_from_edit_mode_leaves_edit_mode(scene):
    source = mesh_object("Ball", *icosphere(2))
    edit(source)
    assert bpy.ops.object.to_simplex_mesh(keep_original=False) == {"FINISHED"}
    assert bpy.context.mode == "OBJECT"
    result = bpy.context.active_object
    assert result.name == "Ball" and len(result.data.polygons) == 162 and radius(result) > 1.8


def test_conversion_in_other_modes_says_why(scene):
    select_only(mesh_object("Ball", *icosphere(1)))
    bpy.ops.object.mode_set(mode="SCULPT")
    with pytest.raises(RuntimeError, match="Switch to Object Mode or mesh Edit Mode"):
        bpy.ops.object.to_simplex_mesh()
    bpy.ops.object.mode_set(mode="OBJECT")
    for obj in bpy.context.selected_objects:
        obj.select_set(False)
    with pytest.raises(RuntimeError, match="Select the mesh objects to convert"):
        bpy.ops.object.to_simplex_mesh()


def blender_selection(obj, mode, **options):
    """Vertices and edges (vertex pairs) Blender's own Select Non-Manifold selects on ``obj``."""
    select_only(obj)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_mode(type=mode)
    bpy.ops.mesh.select_all(action="DESELECT")
    bpy.ops.mesh.select_non_manifold(**options)
    bpy.ops.object.mode_set(mode="OBJECT")
    return selection(obj)


def selection(obj):
    mesh = obj.data
    return ({v.index for v in mesh.vertices if v.select},
            {tuple(sorted(e.vertices)) for e in mesh.edges if e.select})


@pytest.mark.parametrize("shape, expected", [
    (BOWTIE, ({0}, set())),  # one vertex where two fans meet
    (FLIPPED, ({0, 1, 2}, {(0, 1), (0, 2), (1, 2)})),  # the flipped face's edges
    (THREE_FACES, ({0, 1}, {(0, 1)})),  # the edge with three faces (not the open boundary)
])
def test_select_non_manifold_from_edit_mode_is_blenders_selection(scene, installed, shape, expected):
    obj = mesh_object("Shape", *shape)
    select_only(obj)
    bpy.ops.object.mode_set(mode="EDIT")
    assert bpy.ops.object.simplex_dual_select_non_manifold() == {"FINISHED"}
    assert bpy.context.mode == "EDIT_MESH"
    bpy.ops.object.mode_set(mode="OBJECT")
    ours = selection(obj)
    assert ours == expected
    # what our statistics name, and what Blender's operator selects with the options we pass
    stats = installed.blender.statistics.statistics_of(obj)
    named = {tuple(sorted(e)) for e in stats["problem_edges"].tolist()}
    assert named == expected[1] or set(stats["problem_vertices"].tolist()) == expected[0]
    options = installed.operators.inspect.BLENDER_NON_MANIFOLD
    mode = "EDGE" if expected[1] else "VERT"
    assert blender_selection(obj, mode, use_verts=mode == "VERT", **options) == expected
    # with its default options Blender also selects the open boundary: why they are not ours
    if shape is THREE_FACES:
        assert len(blender_selection(obj, "EDGE")[1]) == 7


def test_select_non_manifold_sees_edits_not_yet_in_the_mesh(scene):
    obj = mesh_object("Ball", *icosphere(1))
    select_only(obj)
    bpy.ops.object.mode_set(mode="EDIT")
    assert bpy.ops.object.simplex_dual_select_non_manifold() == {"CANCELLED"}  # nothing to select
    assert bpy.context.mode == "EDIT_MESH"
    bpy.ops.mesh.select_all(action="DESELECT")
    bpy.ops.object.mode_set(mode="OBJECT")
    obj.data.polygons[0].select = True
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.flip_normals()  # an inconsistently oriented face, only in the edit mesh so far
    assert bpy.ops.object.simplex_dual_select_non_manifold() == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    assert len(selection(obj)[1]) == 3


def test_round_trip_check_from_edit_mode(scene):
    obj = mesh_object("Ball", *icosphere(2))
    edit(obj)
    assert bpy.ops.object.simplex_dual_round_trip() == {"FINISHED"}
    settings = bpy.context.scene.simplex_dual
    assert settings.check_object == "Ball" and 0 < settings.check_mean < 1
    assert bpy.context.mode == "EDIT_MESH"


def test_edit_mode_conversion_with_modifiers_applied_and_both_objects_edited(scene):
    """Multi-object Edit Mode converts every mesh being edited; Apply Modifiers reads the edited,
    evaluated mesh as Edit Mode shows it (a Displace modifier without a texture moves every vertex
    (1 - mid level) * strength = 0.25 along its normal, when shown in Edit Mode)."""
    ball, other = mesh_object("Ball", *icosphere(2)), mesh_object("Other", *icosphere(1))
    displace = ball.modifiers.new("Displace", "DISPLACE")
    displace.strength, displace.show_in_editmode = 0.5, True
    select_only(ball, other)
    bpy.ops.object.mode_set(mode="EDIT")
    assert set(bpy.context.objects_in_mode) == {ball, other}
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.transform.resize(value=(2, 2, 2))
    assert bpy.ops.object.to_simplex_mesh() == {"FINISHED"}
    results = {o.simplex_dual.source.name: o for o in bpy.context.selected_objects if o not in (ball, other)}
    assert set(results) == {"Ball", "Other"}
    assert radius(results["Ball"]) == pytest.approx(2.25, abs=0.02)  # scaled by 2 in Edit Mode, displaced
    assert radius(results["Other"]) == pytest.approx(2.0, abs=0.05)


def test_update_from_a_source_in_edit_mode_reads_the_edit(scene, installed):
    cls = installed.operators.update.OBJECT_OT_simplex_dual_update
    registered_here = not hasattr(bpy.types, cls.__name__)
    if registered_here:  # until operators/__init__.py registers update.CLASSES
        bpy.utils.register_class(cls)
    try:
        source = mesh_object("Ball", *icosphere(2))
        select_only(source)
        bpy.ops.object.to_simplex_mesh()
        result = bpy.context.active_object
        edit(source)
        installed.operators.update.update_result(result)
        assert radius(result) > 1.8 and source.mode == "EDIT"
    finally:
        if registered_here:
            bpy.utils.unregister_class(cls)
