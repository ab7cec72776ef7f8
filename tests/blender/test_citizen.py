# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The extension as a good Blender citizen: caches that follow objects (not names) and
survive nothing they should not, a sidebar whose redraws only look up, poll messages,
progress and cancellation of the long operators, and an Overlay that survives renames,
turns off and undoes."""

import importlib.util
import statistics as stats_lib
import time
import types

import numpy as np
import pytest
from helpers import ROOT

from simplex_dual.core.generators import icosphere

bpy = pytest.importorskip("bpy")

from scene_helpers import mesh_object, select_only  # noqa: E402  (after bpy is known to import)

BAD = (np.eye(3).tolist() + [[0, 0, 0], [0, -1, 0]], [(3, 0, 1), (0, 3, 2), (3, 0, 4)])  # an edge with 3 faces


def big_sphere(installed, level=7):
    """An icosphere (327,680 triangles at level 7) written through foreach_set, not from_pydata."""
    V, F = icosphere(level)
    mesh = installed.blender.mesh_data.new_mesh("Big", V, F.ravel().astype(np.int32), np.arange(0, F.size + 1, 3))
    obj = bpy.data.objects.new("Big", mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def fail_to_convert(obj):
    select_only(obj)
    with pytest.raises(RuntimeError):
        bpy.ops.object.to_simplex_mesh()


def conventions():
    """tests/core/test_conventions.py as a module (its spelling and Title Case rules)."""
    spec = importlib.util.spec_from_file_location("conventions", ROOT / "tests" / "core" / "test_conventions.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class Layout:
    """Stands in for a UILayout: takes every call and attribute, draws nothing."""

    def __getattr__(self, name):
        return lambda *args, **kwargs: Layout()


def draw_sidebar(installed):
    """Run the draw of the sidebar's panel and sub-panels as Blender would (those whose poll passes)."""
    for cls in installed.ui.panel.CLASSES:
        if not hasattr(cls, "poll") or cls.poll(bpy.context):
            cls.draw(types.SimpleNamespace(layout=Layout()), bpy.context)


# Caches: statistics and problems


def test_statistics_follow_changes_that_keep_the_counts(scene, installed):
    """A flipped face changes no element count; the old cache (keyed by name and counts) missed it."""
    statistics = installed.blender.statistics
    obj = mesh_object("Ball", *icosphere(2))
    bpy.context.view_layer.update()
    assert statistics.statistics_of(obj)["problem_edges"].size == 0 and statistics.is_cached(obj)
    obj.data.polygons[0].flip()
    obj.data.update()
    bpy.context.view_layer.update()
    assert not statistics.is_cached(obj)
    assert statistics.statistics_of(obj)["problem_edges"].size > 0


def test_a_modifier_change_is_no_reason_to_recompute(scene, installed):
    """The depsgraph reports the mesh as updated when a modifier changes; its topology did not."""
    statistics = installed.blender.statistics
    obj = mesh_object("Ball", *icosphere(2))
    modifier = obj.modifiers.new("Subdivision", "SUBSURF")
    bpy.context.view_layer.update()
    first = statistics.statistics_of(obj)
    modifier.levels = 2
    bpy.context.view_layer.update()
    assert not statistics.is_cached(obj)  # the counter moved on
    assert statistics.statistics_of(obj) is first  # but the statistics were not computed again


def test_caches_survive_a_rename(scene, installed):
    statistics, problems = installed.blender.statistics, installed.blender.problems
    obj = mesh_object("Bad", *BAD)
    fail_to_convert(obj)  # also the first depsgraph evaluation of the new object
    first = statistics.statistics_of(obj)
    obj.name = "Renamed"
    bpy.context.view_layer.update()
    assert statistics.is_cached(obj) and statistics.statistics_of(obj) is first
    assert problems.problem_of(obj) is not None
    assert bpy.ops.mesh.simplex_dual_select_problems() == {"FINISHED"}


def test_problems_outlive_edit_mode_but_not_a_topology_change(scene, installed):
    problems = installed.blender.problems
    obj = mesh_object("Bad", *BAD)
    fail_to_convert(obj)
    assert bpy.ops.mesh.simplex_dual_select_problems() == {"FINISHED"}  # enters Edit Mode
    bpy.ops.object.mode_set(mode="OBJECT")
    assert problems.problem_of(obj) is not None
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.mesh.delete(type="FACE")  # the remembered edges are gone
    bpy.ops.object.mode_set(mode="OBJECT")
    assert problems.problem_of(obj) is None


def test_file_new_leaves_nothing_stale(scene, installed):
    """After File > New a clean mesh of the same name is not reported with the old problems,
    and the handlers still run (Blender drops non-persistent handlers on load)."""
    statistics, problems = installed.blender.statistics, installed.blender.problems
    bad = mesh_object("M", *BAD)
    assert statistics.statistics_of(bad)["problem_edges"].size
    fail_to_convert(bad)
    bpy.ops.wm.read_homefile(use_empty=True)
    clean = mesh_object("M", *icosphere(2))
    select_only(clean)
    assert problems.problem_of(clean) is None
    assert statistics.statistics_of(clean)["problem_edges"].size == 0
    with pytest.raises(RuntimeError, match="Nothing to select"):
        bpy.ops.mesh.simplex_dual_select_problems()
    assert statistics.note_changes in bpy.app.handlers.depsgraph_update_post
    assert statistics.forget_on_load in bpy.app.handlers.load_post
    clean.data.polygons[0].flip()
    clean.data.update()
    bpy.context.view_layer.update()
    assert statistics.statistics_of(clean)["problem_edges"].size > 0


def test_sidebar_redraws_are_lookups(scene, installed):
    """327,680 triangles: the first draw after a change computes, the next ones look up (< 5 ms)."""
    statistics = installed.blender.statistics
    obj = big_sphere(installed)
    select_only(obj)
    bpy.context.view_layer.update()
    assert not statistics.is_cached(obj)
    start = time.perf_counter()
    draw_sidebar(installed)
    first = time.perf_counter() - start
    assert statistics.is_cached(obj)
    obj.location.x += 1  # a transform is no geometry change
    bpy.context.view_layer.update()
    times = []
    for _ in range(20):
        start = time.perf_counter()
        draw_sidebar(installed)
        times.append(time.perf_counter() - start)
    print(f"sidebar draw, 327,680 triangles: first {1000 * first:.0f} ms, "
          f"then median {1000 * stats_lib.median(times):.3f} ms")
    assert stats_lib.median(times) < 0.005 < first


# Poll messages


@pytest.mark.parametrize("idname", ["object.simplex_dual_round_trip", "object.simplex_dual_color_by",
                                    "object.simplex_dual_select_non_manifold"])
def test_grayed_out_operators_say_why(scene, idname):
    operator = getattr(bpy.ops.object, idname.split(".")[1])
    with pytest.raises(RuntimeError, match="No active object"):
        operator()
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    bpy.context.scene.collection.objects.link(camera)
    select_only(camera)
    with pytest.raises(RuntimeError, match="Camera, is not a mesh"):
        operator()
    select_only(mesh_object("Ball", *icosphere(1)))
    bpy.ops.object.mode_set(mode="SCULPT")  # Edit Mode is fine for the round trip and the selection
    with pytest.raises(RuntimeError, match="Switch to Object Mode"):
        operator()


def test_select_problems_and_overlay_say_why(scene):
    select_only(mesh_object("Ball", *icosphere(1)))
    with pytest.raises(RuntimeError, match="Nothing to select: no conversion of Ball"):
        bpy.ops.mesh.simplex_dual_select_problems()
    with pytest.raises(RuntimeError, match="Ball was not made by To Simplex Mesh"):
        bpy.ops.object.simplex_dual_overlay()


def test_registered_strings_are_us_english_and_labels_title_case(scene, installed):
    """What Blender shows, read from RNA: labels, property names, enum items, tooltips."""
    rules = conventions()
    labels, prose = [], []
    classes = installed.operators.CLASSES + installed.ui.panel.CLASSES + installed.ui.properties.CLASSES
    builtin = {prop.identifier for base in (bpy.types.Operator, bpy.types.PropertyGroup)
               for prop in base.bl_rna.properties}
    for cls in classes:
        rna = cls.bl_rna
        labels.append(getattr(cls, "bl_label", rna.name))
        prose.append(rna.description)
        if issubclass(cls, bpy.types.Panel):
            continue  # its properties are Blender's own (bl_idname, layout, …)
        for prop in rna.properties:
            if prop.identifier in builtin:
                continue
            labels.append(prop.name)
            prose.append(prop.description)
            for item in getattr(prop, "enum_items", ()):
                labels.append(item.name)
                prose.append(item.description)
    assert not [text for text in labels + prose if rules.BRITISH.search(text)]
    assert not [label for label in labels if label and not rules.is_title_case(label)]


# Progress and cancellation


@pytest.fixture
def progress_events(installed):
    events = []
    observers = installed.operators.options.progress_observers
    observers.append(lambda *event: events.append(event))
    yield events
    observers.clear()


def assert_progress(events):
    """begin, updates with fractions rising within [0, 1], end."""
    assert events[0][0] == "begin" and events[-1][0] == "end"
    fractions = [fraction for kind, fraction, _ in events if kind == "update"]
    assert len(fractions) >= 3 and fractions == sorted(fractions) and 0 <= fractions[0] and fractions[-1] <= 1


def test_round_trip_check_reports_progress(scene, progress_events):
    select_only(mesh_object("Ball", *icosphere(4)))
    assert bpy.ops.object.simplex_dual_round_trip() == {"FINISHED"}
    assert_progress(progress_events)
    assert any("Measuring distances" in text for _, _, text in progress_events)
    assert bpy.context.scene.simplex_dual.check_mean > 0


def test_color_by_distance_reports_progress(scene, progress_events):
    obj = mesh_object("Ball", *icosphere(5))  # 10,242 vertices: three chunks of nearest-point queries
    select_only(obj)
    assert bpy.ops.object.simplex_dual_color_by(field="DISTANCE") == {"FINISHED"}
    assert_progress(progress_events)
    assert sum("Measuring vertex distances" in text for _, _, text in progress_events) >= 3
    assert "Simplex Distance" in obj.data.color_attributes


def round_trip_job(installed, level=4, on_progress=None, obj=None):
    """The Round Trip Check's job on an icosphere (or on the mesh of ``obj``), default options."""
    if obj is None:
        V, F = icosphere(level)
        arrays = V, F.ravel().astype(np.int32), np.arange(0, F.size + 1, 3)
    else:
        mesh_data = installed.blender.mesh_data
        arrays = mesh_data.mesh_points(obj.data), *mesh_data.mesh_polygons(obj.data)
    w = bpy.context.scene.simplex_dual.w  # 1/6 as a float32, as the operator reads it
    work = installed.operators.inspect.round_trip_work(*arrays, "tangent_planes", w)
    return installed.operators.options.Job(work, on_progress)


def test_a_job_in_a_thread_gives_what_execute_gives(scene, installed):
    obj = mesh_object("Ball", *icosphere(4))
    select_only(obj)
    bpy.ops.object.simplex_dual_round_trip()
    job = round_trip_job(installed, obj=obj)
    job.start()
    job.wait(60)
    assert job.done and job.outcome()["mean"] * 100 == pytest.approx(bpy.context.scene.simplex_dual.check_mean, rel=1e-6)


def test_a_canceled_job_stops_at_its_next_report(installed):
    options = installed.operators.options
    reports = []

    def cancel_at_first_report(fraction, text):
        reports.append(text)
        job.cancel()

    job = round_trip_job(installed, on_progress=cancel_at_first_report)
    job.start()
    job.wait(60)
    with pytest.raises(options.JobCanceledError):
        job.outcome()
    assert len(reports) == 1  # nothing after the report that saw the cancel


def modal_stand_in(installed, job, finished, reports):
    """What JobOperator.invoke leaves on an operator, for driving its modal() as the window manager would
    (the bpy module has no event loop: an INVOKE_DEFAULT call runs execute)."""
    options = installed.operators.options
    op = types.SimpleNamespace(
        _job=job, _timer=None, bl_label="Round Trip Check", subject="Ball",
        _progress=options.Progress(bpy.context, "Round Trip Check", cancelable=True),
        report=lambda kind, message: reports.append((kind, message)),
        finish=lambda context, result: finished.append(result) or {"FINISHED"})
    op._stop = types.MethodType(options.JobOperator._stop, op)
    return op


def drive(installed, op, *event_types):
    modal = installed.operators.options.JobOperator.modal
    for event_type in event_types:
        state = modal(op, bpy.context, types.SimpleNamespace(type=event_type))
    while state == {"RUNNING_MODAL"}:
        time.sleep(0.01)
        state = modal(op, bpy.context, types.SimpleNamespace(type="TIMER"))
    return state


def test_modal_loop_finishes_and_blocks_clicks(scene, installed, progress_events):
    job, finished, reports = round_trip_job(installed), [], []
    job.start()
    op = modal_stand_in(installed, job, finished, reports)
    modal = installed.operators.options.JobOperator.modal
    assert modal(op, bpy.context, types.SimpleNamespace(type="LEFTMOUSE")) == {"RUNNING_MODAL"}
    assert modal(op, bpy.context, types.SimpleNamespace(type="MIDDLEMOUSE")) == {"PASS_THROUGH"}
    assert drive(installed, op, "TIMER") == {"FINISHED"}
    assert finished[0]["mean"] > 0 and progress_events[-1][0] == "end"


def test_esc_cancels_the_modal_loop_and_changes_nothing(scene, installed, progress_events):
    job, finished, reports = round_trip_job(installed, level=5), [], []
    job.start()
    op = modal_stand_in(installed, job, finished, reports)
    assert drive(installed, op, "ESC") == {"CANCELLED"}
    assert finished == [] and reports == [({"INFO"}, "Round Trip Check canceled: nothing was changed")]
    assert progress_events[-1][0] == "end"


# Overlay


def converted(name="Ball"):
    source = mesh_object(name, *icosphere(2))
    select_only(source)
    bpy.ops.object.to_simplex_mesh()
    return source, bpy.context.active_object


def test_overlay_survives_renames_and_turns_off(scene, installed):
    source, result = converted()
    result.location = (3, 0, 0)
    source.name, result.name = "Renamed Source", "Renamed Result"
    assert installed.blender.source_link.source_of(result) == source
    assert bpy.ops.object.simplex_dual_overlay() == {"FINISHED"}
    assert result.simplex_dual.overlay and result.show_wire
    assert tuple(result.location) == tuple(source.location)
    assert tuple(source.color) == pytest.approx(installed.operators.color.SOURCE_COLOR)
    assert bpy.ops.object.simplex_dual_overlay() == {"FINISHED"}  # the same button turns it off
    assert not result.simplex_dual.overlay and not result.show_wire
    assert tuple(result.location) == (3, 0, 0) and tuple(source.color) == (1, 1, 1, 1)


def test_overlay_undoes(scene):
    """As in test_operators: the bpy module pushes no undo step itself, so this pushes them."""
    converted()
    window = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=window):
        bpy.ops.ed.undo_push(message="before")
        bpy.ops.object.simplex_dual_overlay()
        bpy.ops.ed.undo_push(message="Overlay Original")
        assert bpy.data.objects["Ball Simplex"].simplex_dual.overlay
        bpy.ops.ed.undo()
    result = bpy.data.objects["Ball Simplex"]
    assert not result.simplex_dual.overlay and not result.show_wire
    assert result.simplex_dual.source == bpy.data.objects["Ball"]  # the link itself is undone with the rest


def test_overlay_says_when_the_source_is_gone(scene, installed):
    source, result = converted()
    bpy.data.objects.remove(source)
    assert installed.blender.source_link.source_of(result) is None
    select_only(result)
    with pytest.raises(RuntimeError, match="The source of Ball Simplex no longer exists"):
        bpy.ops.object.simplex_dual_overlay()
