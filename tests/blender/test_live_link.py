# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The live link: a result converted again from its edited source equals a fresh conversion of
that source (Update from Source, and Auto Update through its handler and timer), after renames
too, and changing a result never triggers an update (no feedback loop)."""

import numpy as np
import pytest

from simplex_dual.core.generators import icosphere

bpy = pytest.importorskip("bpy")

from scene_helpers import mesh_object, positions, select_only  # noqa: E402  (after bpy is known to import)

BAD = (np.eye(3).tolist() + [[0, 0, 0], [0, -1, 0]], [(3, 0, 1), (0, 3, 2), (3, 0, 4)])  # an edge with 3 faces


@pytest.fixture
def live(scene, installed):
    """The installed ui.live module, with Update from Source registered.

    Until the lead adds ``update.CLASSES`` to ``operators/__init__.py`` this registers the
    operator for the test (and removes it after); once wired, it does nothing.
    """
    cls = installed.operators.update.OBJECT_OT_simplex_dual_update
    registered_here = not hasattr(bpy.types, cls.__name__)
    if registered_here:
        bpy.utils.register_class(cls)
    installed.ui.live.forget_pending()
    yield installed.ui.live
    installed.ui.live.forget_pending()
    if registered_here:
        bpy.utils.unregister_class(cls)


def attribute_names(mesh):
    return sorted((a.name, a.domain, a.data_type) for a in mesh.attributes)


def convert(source, idname="to_simplex_mesh", **options):
    select_only(source)
    assert getattr(bpy.ops.object, idname)(**options) == {"FINISHED"}
    return bpy.context.active_object


def edit_vertices(obj, seed=0):
    """Move every vertex of ``obj`` a little (Object Mode, as a script or a sculpt stroke would)."""
    co = positions(obj.data).astype(np.float64)
    co *= 1 + 0.2 * np.random.default_rng(seed).random((len(co), 1))
    obj.data.attributes["position"].data.foreach_set("vector", co.astype(np.float32).ravel())
    obj.data.update()


def assert_same_mesh(a, b):
    assert np.array_equal(positions(a), positions(b))  # exactly: the same conversion of the same mesh
    assert attribute_names(a) == attribute_names(b)
    assert (len(a.edges), len(a.polygons)) == (len(b.edges), len(b.polygons))


def fresh_conversion(source, idname="to_simplex_mesh", **options):
    return convert(source, idname, **options)


@pytest.mark.parametrize("options", [{}, {"method": "CENTER_OF_MASS"}, {"refine": 2, "w": 0.1}])
def test_update_equals_a_fresh_conversion_of_the_edited_source(live, options):
    source = mesh_object("Ball", *icosphere(2))
    result = convert(source, **options)
    before = positions(result.data).copy()
    result.location = (3, 0, 0)
    material = bpy.data.materials.new("Paint")
    result.data.materials.append(material)
    result.modifiers.new("Bevel", "BEVEL")
    old_mesh_name = result.data.name
    edit_vertices(source)
    select_only(result)
    assert bpy.ops.object.simplex_dual_update() == {"FINISHED"}
    assert not np.array_equal(positions(result.data), before)
    assert tuple(result.location) == (3, 0, 0) and list(result.data.materials) == [material]
    assert [m.name for m in result.modifiers] == ["Bevel"]
    assert result.data.name == old_mesh_name and old_mesh_name + ".001" not in bpy.data.meshes
    assert_same_mesh(result.data, fresh_conversion(source, **options).data)


def test_update_of_a_triangulation_and_after_renames(live):
    simplex = convert(mesh_object("Ball", *icosphere(2)))
    simplex.name = "Simplex Source"
    triangles = convert(simplex, "to_triangulation")
    edit_vertices(simplex, seed=1)
    simplex.name, triangles.name = "Renamed Source", "Renamed Result"
    select_only(triangles)
    assert bpy.ops.object.simplex_dual_update() == {"FINISHED"}
    assert_same_mesh(triangles.data, fresh_conversion(simplex, "to_triangulation").data)


def test_update_is_undoable(live):
    source = mesh_object("Ball", *icosphere(2))
    result = convert(source)
    before = positions(result.data).copy()
    edit_vertices(source)
    select_only(result)
    window = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=window):
        bpy.ops.ed.undo_push(message="edited")
        bpy.ops.object.simplex_dual_update()
        bpy.ops.ed.undo_push(message="Update from Source")
        bpy.ops.ed.undo()
    assert np.array_equal(positions(bpy.data.objects["Ball Simplex"].data), before)


def test_update_says_why_not(live):
    source = mesh_object("Ball", *icosphere(1))
    select_only(source)
    with pytest.raises(RuntimeError, match="Ball was not made by To Simplex Mesh"):
        bpy.ops.object.simplex_dual_update()
    result = convert(source)
    bpy.data.objects.remove(source)
    select_only(result)
    with pytest.raises(RuntimeError, match="The source of Ball Simplex no longer exists"):
        bpy.ops.object.simplex_dual_update()


def test_a_source_that_no_longer_converts_leaves_the_result(live, installed):
    source = mesh_object("Ball", *icosphere(1))
    result = convert(source)
    before, mesh_name = positions(result.data).copy(), result.data.name
    bad = mesh_object("Bad", *BAD)
    source.data = bad.data  # now an edge with three faces
    select_only(result)
    with pytest.raises(RuntimeError, match="Could not update from Ball"):
        bpy.ops.object.simplex_dual_update()
    assert np.array_equal(positions(result.data), before) and result.data.name == mesh_name
    assert installed.blender.problems.problem_of(source) is not None  # Select Problems shows where


# Auto Update


def settle():
    """Let the depsgraph evaluate and its update handlers run (what every redraw does)."""
    bpy.context.view_layer.update()


def test_auto_update_follows_the_source(live):
    source = mesh_object("Ball", *icosphere(2))
    result = convert(source, method="CENTER_OF_MASS")
    result.simplex_dual.auto_update = True  # schedules one update at once
    live.run_pending_updates()
    settle()
    edit_vertices(source)
    settle()
    assert live._pending == {result.session_uid}
    assert bpy.app.timers.is_registered(live.run_pending_updates)
    edit_vertices(source, seed=2)  # a second change while pending: still one update, one timer
    settle()
    assert live._pending == {result.session_uid}
    live.run_pending_updates()  # what the timer does 0.3 s later
    assert not live._pending
    assert_same_mesh(result.data, fresh_conversion(source, method="CENTER_OF_MASS").data)


def test_changing_the_result_triggers_nothing(live):
    source = mesh_object("Ball", *icosphere(2))
    result = convert(source)
    result.simplex_dual.auto_update = True
    live.run_pending_updates()  # the update that turning it on schedules
    settle()  # the result's own new mesh: a geometry update of a result, ignored
    assert not live._pending
    edit_vertices(result)
    settle()
    assert not live._pending
    result.location = (1, 2, 3)
    settle()
    assert not live._pending


def test_auto_update_skips_sources_in_edit_mode_and_off_results(live):
    source = mesh_object("Ball", *icosphere(2))
    other = mesh_object("Other", *icosphere(1))
    result, off = convert(source), convert(other)
    result.simplex_dual.auto_update = True
    live.run_pending_updates()
    select_only(source)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.transform.resize(value=(2, 2, 2))
    settle()
    assert not live._pending  # stale mesh data while editing
    bpy.ops.object.mode_set(mode="OBJECT")  # leaving Edit Mode writes the mesh: now it follows
    settle()
    assert live._pending == {result.session_uid}
    edit_vertices(other)
    settle()
    assert live._pending == {result.session_uid}  # Auto Update is off on Other's result
    live.run_pending_updates()
    assert_same_mesh(result.data, fresh_conversion(source).data)
    assert off.simplex_dual.auto_update is False


def test_a_result_is_never_a_trigger_even_for_a_result_of_it(live):
    """Results are ignored as triggers (no loop can form even through hand-set pointers), so
    a result of a result follows only when updated by hand."""
    simplex = convert(mesh_object("Ball", *icosphere(2)))
    triangles = convert(simplex, "to_triangulation")
    simplex.simplex_dual.auto_update = triangles.simplex_dual.auto_update = True
    live.run_pending_updates()
    settle()
    edit_vertices(simplex)
    settle()
    assert not live._pending


class RecordingLayout:
    """Stands in for a UILayout: records the operators and properties drawn, draws nothing."""

    def __init__(self, drawn=None):
        self.drawn = [] if drawn is None else drawn

    def operator(self, idname, **_):
        self.drawn.append(idname)
        return type("Properties", (), {})()

    def prop(self, owner, name, **_):
        self.drawn.append(name)

    def __getattr__(self, name):
        return lambda *args, **kwargs: RecordingLayout(self.drawn)


def drawn_in_conversion_panel(installed):
    layout = RecordingLayout()
    installed.ui.panel.VIEW3D_PT_simplex_dual_conversion.draw(type("Panel", (), {"layout": layout})(), bpy.context)
    return layout.drawn


def test_the_conversion_panel_offers_update_for_live_results_only(live, installed):
    source = mesh_object("Ball", *icosphere(1))
    select_only(source)
    assert "object.simplex_dual_update" not in drawn_in_conversion_panel(installed)
    convert(source)
    drawn = drawn_in_conversion_panel(installed)
    assert "object.simplex_dual_update" in drawn and "auto_update" in drawn
    bpy.data.objects.remove(source)
    assert "object.simplex_dual_update" not in drawn_in_conversion_panel(installed)


def test_update_keeps_shape_keys_and_vertex_groups_like_a_fresh_conversion(live):
    source = mesh_object("Ball", *icosphere(2))
    group = source.vertex_groups.new(name="Top")
    group.add([i for i, v in enumerate(source.data.vertices) if v.co.z > 0], 1.0, "REPLACE")
    source.shape_key_add(name="Basis")
    raised = source.shape_key_add(name="Raised")
    raised.data[0].co.z += 0.5
    result = convert(source)
    raised.data[1].co.z += 0.5  # an edit of a shape key alone
    source.data.update()
    select_only(result)
    assert bpy.ops.object.simplex_dual_update() == {"FINISHED"}
    fresh = fresh_conversion(source)
    assert_same_mesh(result.data, fresh.data)
    assert [g.name for g in result.vertex_groups] == [g.name for g in fresh.vertex_groups] == ["Top"]
    keys = [[k.name for k in obj.data.shape_keys.key_blocks] for obj in (result, fresh)]
    assert keys[0] == keys[1] == ["Basis", "Raised"]
    co = [np.array([p.co for p in obj.data.shape_keys.key_blocks["Raised"].data]) for obj in (result, fresh)]
    assert np.array_equal(co[0], co[1])
    assert len(bpy.data.shape_keys) == 3  # the source's, the result's, the fresh one's: the old key is gone


@pytest.mark.parametrize("use_evaluated", [True, False])
def test_update_applies_the_modifiers_when_the_conversion_did(live, installed, use_evaluated):
    source = mesh_object("Ball", *icosphere(2))
    source.modifiers.new("Displace", "DISPLACE").strength = 0.5
    result = convert(source, use_evaluated=use_evaluated)
    source.modifiers["Displace"].strength = 1.0  # no geometry of the source's own changes
    installed.operators.update.update_result(result)  # the context's depsgraph
    radius = float(np.linalg.norm(positions(result.data), axis=1).mean())
    assert radius == pytest.approx(1.5 if use_evaluated else 1.0, abs=0.03)
    assert_same_mesh(result.data, fresh_conversion(source, use_evaluated=use_evaluated).data)
