# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The installed extension, driven through bpy.ops with a clean scene per test."""

import numpy as np
import pytest

from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components

bpy = pytest.importorskip("bpy")

from scene_helpers import mesh_object, select_only  # noqa: E402  (after bpy is known to import)


def faces_of(obj):
    cv = np.empty(len(obj.data.loops), dtype=np.int32)
    obj.data.loops.foreach_get("vertex_index", cv)
    return cv


def points_of(obj):
    co = np.empty(3 * len(obj.data.vertices), dtype=np.float32)
    obj.data.vertices.foreach_get("co", co)
    return co.reshape(-1, 3)


def attribute(obj, name):
    a = obj.data.attributes[name]
    key = "vector" if a.data_type == "FLOAT_VECTOR" else "value"
    out = np.empty(len(a.data) * (3 if key == "vector" else 1), dtype=np.float32 if "FLOAT" in a.data_type else np.int32)
    a.data.foreach_get(key, out)
    return out, a.domain


def scene_state():
    return sorted((o.name, o.type, len(o.data.vertices) if o.type == "MESH" else 0) for o in bpy.data.objects), \
        len(bpy.data.meshes)


@pytest.mark.parametrize("method", ["TANGENT_PLANES", "CENTER_OF_MASS"])
@pytest.mark.parametrize("mesh", [icosphere(2), open_cap(), two_components()], ids=["closed", "open", "two"])
def test_both_operators_round_trip_the_triangles(scene, mesh, method):
    V, F = mesh
    source = mesh_object("Source", V, F)
    select_only(source)
    assert bpy.ops.object.to_simplex_mesh(method=method) == {"FINISHED"}
    simplex = bpy.context.active_object
    assert simplex.name == "Source Simplex" and simplex is not source and source.name in bpy.data.objects
    assert len(simplex.data.polygons) == len(V)
    assert simplex["simplex_dual_source"] == "Source" and simplex["simplex_dual_method"] == method.lower()
    assert simplex.users_collection == source.users_collection
    assert bpy.ops.object.to_triangulation(method=method) == {"FINISHED"}
    back = bpy.context.active_object
    np.testing.assert_array_equal(faces_of(back), F.ravel())
    assert np.isfinite(points_of(back)).all()


def test_result_keeps_transform_and_materials(scene):
    source = mesh_object("Ball", *icosphere(1))
    source.location = (1, 2, 3)
    material = bpy.data.materials.new("Red")
    source.data.materials.append(material)
    select_only(source)
    bpy.ops.object.to_simplex_mesh()
    result = bpy.context.active_object
    assert tuple(result.location) == (1, 2, 3) and result.data.materials[0] == material
    assert result.select_get() and not source.select_get()


def test_replace_original_when_asked(scene):
    source = mesh_object("Ball", *icosphere(1))
    select_only(source)
    bpy.ops.object.to_simplex_mesh(keep_original=False)
    assert [o.name for o in bpy.data.objects] == ["Ball"]
    assert len(bpy.data.objects["Ball"].data.polygons) == len(icosphere(1)[0])


def test_simplex_attributes(scene):
    V, F = open_cap()
    select_only(mesh_object("Cap", V, F))
    bpy.ops.object.to_simplex_mesh()
    simplex = bpy.context.active_object
    angle, domain = attribute(simplex, "simplex_angle")
    assert domain == "POINT" and np.isfinite(angle).all() and np.abs(angle).max() < np.pi
    metric, _ = attribute(simplex, "simplex_metric")
    role, _ = attribute(simplex, "simplex_role")
    interior = role.reshape(-1) == 0
    np.testing.assert_allclose(metric.reshape(-1, 3)[interior].sum(axis=1), 1.0, atol=1e-5)
    radius, _ = attribute(simplex, "simplex_radius")
    assert (radius[interior] > 0).all()
    dual, domain = attribute(simplex, "point_dual_index")
    np.testing.assert_array_equal(dual[:len(F)], np.arange(len(F)))
    assert (dual[len(F):] == -1).all()
    face_dual, domain = attribute(simplex, "face_dual_index")
    assert domain == "FACE"
    np.testing.assert_array_equal(face_dual, np.arange(len(V)))


def test_quads_are_triangulated_first_and_reported(scene):
    bpy.ops.mesh.primitive_monkey_add()
    monkey = bpy.context.active_object
    n_vertices = len(monkey.data.vertices)
    assert bpy.ops.object.to_simplex_mesh() == {"FINISHED"}
    assert len(bpy.context.active_object.data.polygons) == n_vertices


@pytest.mark.parametrize("case", ["non_manifold", "empty", "nan", "triangles_to_triangulation"])
def test_refusals_change_nothing(scene, case):
    if case == "non_manifold":
        obj = mesh_object("Bad", np.eye(3).tolist() + [[0, 0, 0], [0, -1, 0]], [(3, 0, 1), (0, 3, 2), (3, 0, 4)])
        operator = bpy.ops.object.to_simplex_mesh
    elif case == "empty":
        obj = mesh_object("Empty", np.zeros((0, 3)), [])
        operator = bpy.ops.object.to_simplex_mesh
    elif case == "nan":
        V, F = icosphere(1)
        V[2] = np.nan
        obj = mesh_object("Nan", V, F)
        operator = bpy.ops.object.to_simplex_mesh
    else:
        obj = mesh_object("Tri", *icosphere(1))
        operator = bpy.ops.object.to_triangulation
    select_only(obj)
    before = scene_state()
    with pytest.raises(RuntimeError) as info:
        operator()
    assert info.value.args[0].count("\n") <= 1 and obj.name in info.value.args[0]
    assert scene_state() == before


def test_refused_elements_can_be_selected(scene, installed):
    obj = mesh_object("Bad", np.eye(3).tolist() + [[0, 0, 0], [0, -1, 0]], [(3, 0, 1), (0, 3, 2), (3, 0, 4)])
    select_only(obj)
    with pytest.raises(RuntimeError):
        bpy.ops.object.to_simplex_mesh()
    assert bpy.ops.mesh.simplex_dual_select_problems() == {"FINISHED"}
    assert bpy.context.mode == "EDIT_MESH"
    bpy.ops.object.mode_set(mode="OBJECT")
    selected = np.empty(len(obj.data.edges), dtype=bool)
    obj.data.edges.foreach_get("select", selected)
    pairs = np.array([tuple(sorted(e.vertices)) for e in obj.data.edges])
    assert [tuple(p) for p in pairs[selected]] == [(0, 3)]


def test_undo_restores_the_scene(scene):
    """The bpy module pushes no undo step by itself (not even for Blender's own operators),
    so this pushes the steps the window manager would push around an UNDO operator."""
    assert "UNDO" in bpy.types.OBJECT_OT_to_simplex_mesh.bl_options
    obj = mesh_object("Ball", *icosphere(1))
    select_only(obj)
    window = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=window):
        bpy.ops.ed.undo_push(message="before")
        bpy.ops.object.to_simplex_mesh()
        bpy.ops.ed.undo_push(message="To Simplex Mesh")
        assert "Ball Simplex" in bpy.data.objects
        bpy.ops.ed.undo()
    assert "Ball Simplex" not in bpy.data.objects and "Ball" in bpy.data.objects


@pytest.mark.parametrize("mesh, expected", [
    (icosphere(2), dict(kind="triangulation", genus=0, boundary_loops=0, components=1, euler=2)),
    (torus_grid(12, 7), dict(kind="triangulation", genus=1, boundary_loops=0, components=1, euler=0)),
    (torus_grid(12, 7, closed_v=False), dict(kind="triangulation", genus=0, boundary_loops=2, euler=0)),
    (two_components(), dict(components=2, genus=1)),
], ids=["sphere", "torus", "tube", "two"])
def test_panel_figures(scene, installed, mesh, expected):
    obj = mesh_object("M", *mesh)
    stats = installed.blender.statistics.statistics_of(obj)
    assert {k: stats[k] for k in expected} == expected
    select_only(obj)
    bpy.ops.object.to_simplex_mesh()
    dual = installed.blender.statistics.statistics_of(bpy.context.active_object)
    assert dual["kind"] == "simplex" and dual["genus"] == stats["genus"]


def test_round_trip_check_reports_small_distances(scene):
    select_only(mesh_object("Ball", *icosphere(3)))
    settings = bpy.context.scene.simplex_dual
    settings.method = "TANGENT_PLANES"
    assert bpy.ops.object.simplex_dual_round_trip() == {"FINISHED"}
    tangent = settings.check_mean
    settings.method = "CENTER_OF_MASS"
    bpy.ops.object.simplex_dual_round_trip()
    assert settings.check_object == "Ball" and 0 < tangent < settings.check_mean / 10


def test_register_unregister_register(scene, installed):
    import addon_utils

    module = installed.__name__
    addon_utils.disable(module, default_set=True)
    assert not hasattr(bpy.types, "OBJECT_OT_to_simplex_mesh")
    addon_utils.enable(module, default_set=True)
    assert hasattr(bpy.types, "OBJECT_OT_to_simplex_mesh")
    select_only(mesh_object("Ball", *icosphere(1)))
    assert bpy.ops.object.to_simplex_mesh() == {"FINISHED"}


@pytest.mark.parametrize("mesh", [icosphere(3), open_cap()], ids=["closed", "open"])
def test_operators_agree_with_the_float64_conversion_within_1e6_of_the_diagonal(scene, installed, mesh):
    """The operators convert in Blender's float32 (blender/conversion.py OPERATOR_DTYPE), the batch
    command in float64: as stored, the two results differ by at most 1e-6 of the diagonal plus
    one float32 step of the coordinates (the rounding both go through), both ways."""
    conversion = installed.blender.conversion
    V, F = mesh
    V = V + 0.01 * np.random.default_rng(3).standard_normal(V.shape)
    source = mesh_object("Noisy", V, F)
    scale = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    assert conversion.read_source(source.data, dtype=np.float32).polygon_mesh.points.dtype == np.float32
    assert conversion.read_source(source.data).polygon_mesh.points.dtype == np.float64

    def assert_close(fast_object, exact_mesh):
        fast, exact = points_of(fast_object).astype(np.float64), points_of_mesh(exact_mesh)
        assert fast.shape == exact.shape
        assert (np.abs(fast - exact) <= 1e-6 * scale + np.spacing(np.abs(exact).astype(np.float32))).all()

    select_only(source)
    assert bpy.ops.object.to_simplex_mesh() == {"FINISHED"}
    simplex = bpy.context.active_object
    exact_simplex = conversion.simplex_from_mesh(source.data, "exact", "tangent_planes", 1 / 6).mesh
    assert_close(simplex, exact_simplex)
    assert bpy.ops.object.to_triangulation() == {"FINISHED"}
    back = bpy.context.active_object
    assert_close(back, conversion.triangles_from_mesh(simplex.data, "exact back", "tangent_planes", 1 / 6).mesh)
    np.testing.assert_array_equal(faces_of(back), F.ravel())


def points_of_mesh(mesh):
    co = np.empty(3 * len(mesh.vertices), dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def test_new_mesh_writes_transposed_and_float64_points_as_given(scene, installed):
    """new_mesh takes the core's points as they come: a transposed (3, n) block (the simplex points),
    float64 or float32, contiguous or not; the stored positions are the same float32 values each
    way (a plausible bug: the columns of a transposed block written in the wrong order)."""
    mesh_data = installed.blender.mesh_data
    V, F = icosphere(2)
    block = np.ascontiguousarray(V.T)                     # (3, n): the layout of the core's points
    cv, offsets = F.ravel(), np.arange(0, F.size + 1, 3)
    expected = V.astype(np.float32)
    for points in (block.T, block.T.astype(np.float32), expected, V, V[::-1][::-1]):
        np.testing.assert_array_equal(mesh_data.interleaved_float32(points), expected.ravel())
        mesh = mesh_data.new_mesh("Written", points, cv, offsets)
        try:
            np.testing.assert_array_equal(points_of_mesh(mesh).astype(np.float32), expected)
        finally:
            bpy.data.meshes.remove(mesh)
    contiguous = expected.copy()
    assert np.shares_memory(mesh_data.interleaved_float32(contiguous), contiguous)   # no copy needed: none made
