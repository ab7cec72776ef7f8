# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The Geometry Nodes groups on the installed extension: equal to the core, live, saved, unique."""

import importlib
import types

import numpy as np
import pytest

from simplex_dual import core
from simplex_dual.blender.mesh_data import mesh_points, mesh_polygons, new_mesh
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components

bpy = pytest.importorskip("bpy")

from scene_helpers import select_only  # noqa: E402  (after bpy is known to import)

RELATIVE_TOLERANCE = 1e-5  # of the bounding-box diagonal, as the issue asks


def noisy_sphere():
    """Irregular enough that eq. 19's kappa hits both clamps and the weights matter."""
    V, F = icosphere(2)
    return V + np.random.default_rng(7).normal(scale=0.03, size=V.shape), F


MESHES = {"closed": lambda: icosphere(2), "open": open_cap, "two": two_components, "noisy": noisy_sphere,
          "tube": lambda: torus_grid(12, 6, closed_v=False)}


@pytest.fixture(scope="module")
def modules(installed):
    """The installed node_groups, operator and menu modules, registered unless the extension's
    own registration already did (the lead wires them into operators/ and ui/)."""
    name = installed.__name__
    node_groups = importlib.import_module(name + ".blender.node_groups")
    modifier = importlib.import_module(name + ".operators.modifier")
    node_menu = importlib.import_module(name + ".ui.node_menu")
    registered = []
    for cls in modifier.CLASSES:
        if not getattr(cls, "is_registered", False) and not hasattr(bpy.types, cls.__name__):
            bpy.utils.register_class(cls)
            registered.append(cls)
    menu_registered = not node_menu.NODE_MT_simplex_dual_add.is_registered
    if menu_registered:
        node_menu.register()
    yield node_groups, modifier, node_menu
    if menu_registered:
        node_menu.unregister()
    for cls in reversed(registered):
        bpy.utils.unregister_class(cls)


@pytest.fixture
def groups(scene, modules):
    return modules[0]


def mesh_object(name, V, faces_flat, offsets):
    obj = bpy.data.objects.new(name, new_mesh(name, np.asarray(V, float), np.asarray(faces_flat), np.asarray(offsets)))
    bpy.context.scene.collection.objects.link(obj)
    return obj


def triangle_object(name, V, F):
    F = np.asarray(F)
    return mesh_object(name, V, F.ravel(), np.arange(0, F.size + 1, 3))


def add_group_modifier(obj, tree, node_groups, **inputs):
    modifier = obj.modifiers.new(tree.name, "NODES")
    modifier.node_group = tree
    node_groups.set_modifier_inputs(modifier, **inputs)
    return modifier


def evaluated_arrays(obj):
    """(points (n, 3), corner_verts, face_offsets) of the evaluated object."""
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    try:
        return (mesh_points(mesh), *mesh_polygons(mesh))
    finally:
        evaluated.to_mesh_clear()


def diagonal(points):
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def helper_error(expected, actual):
    """Largest distance from each expected point to its nearest actual point (helpers by position)."""
    if len(expected) == 0:
        return 0.0
    return float(np.sqrt(((expected[:, None, :] - actual[None, :, :]) ** 2).sum(axis=2).min(axis=1)).max())


def assert_simplex_matches(points, triangles, actual_points, method="tangent_planes", w=core.DEFAULT_W):
    """Triangle duals by index, boundary helpers by position, within the tolerance."""
    expected = core.to_simplex(points, triangles, method, w)
    assert actual_points.shape == expected.points.shape
    T = len(triangles)
    scale = RELATIVE_TOLERANCE * diagonal(points)
    np.testing.assert_allclose(actual_points[:T], expected.points[:T], rtol=0, atol=scale)
    assert helper_error(expected.points[T:], actual_points[T:]) < scale
    assert helper_error(actual_points[T:], expected.points[T:]) < scale
    return expected


@pytest.mark.parametrize("method", ["TANGENT_PLANES", "CENTER_OF_MASS"])
@pytest.mark.parametrize("mesh", list(MESHES))
def test_simplex_group_equals_the_core(groups, mesh, method):
    V, F = MESHES[mesh]()
    obj = triangle_object("Source", V, F)
    add_group_modifier(obj, groups.ensure_group(groups.SIMPLEX_GROUP), groups, method=method)
    points, corner_verts, offsets = evaluated_arrays(obj)
    expected = assert_simplex_matches(mesh_points(obj.data), F, points, method.lower())
    assert len(offsets) - 1 == len(expected.face_offsets) - 1            # one face per triangulation vertex
    np.testing.assert_array_equal(np.diff(offsets), np.diff(expected.face_offsets))


def test_quads_are_triangulated_first(groups):
    """Blender's Triangulate node (Beauty) picks the operators' diagonals; on 5.0 its triangles come
    in another order, so the duals are matched by position."""
    bpy.ops.mesh.primitive_torus_add(major_segments=16, minor_segments=8)
    obj = bpy.context.active_object
    triangles = groups_triangulation(obj)
    add_group_modifier(obj, groups.ensure_group(groups.SIMPLEX_GROUP), groups)
    points = evaluated_arrays(obj)[0]
    expected = core.to_simplex(mesh_points(obj.data), triangles)
    assert points.shape == expected.points.shape
    scale = RELATIVE_TOLERANCE * diagonal(mesh_points(obj.data))
    assert helper_error(expected.points, points) < scale and helper_error(points, expected.points) < scale


def groups_triangulation(obj):
    from simplex_dual.blender.mesh_data import triangulated_polygons  # the operators' bmesh step

    triangles, split = triangulated_polygons(obj.data)
    assert split == len(obj.data.polygons)
    return triangles


@pytest.mark.parametrize("w", [0.0, 0.4])
def test_simplex_group_follows_w(groups, w):
    V, F = noisy_sphere()
    obj = triangle_object("Source", V, F)
    add_group_modifier(obj, groups.ensure_group(groups.SIMPLEX_GROUP), groups, w=w)
    assert_simplex_matches(mesh_points(obj.data), F, evaluated_arrays(obj)[0], w=w)


@pytest.mark.parametrize("method", ["TANGENT_PLANES", "CENTER_OF_MASS"])
@pytest.mark.parametrize("mesh", list(MESHES))
def test_triangles_group_equals_the_core(groups, mesh, method):
    V, F = MESHES[mesh]()
    simplex = core.to_simplex(V, F)
    obj = mesh_object("Simplex", simplex.points, simplex.corner_verts, simplex.face_offsets)
    add_group_modifier(obj, groups.ensure_group(groups.TRIANGLES_GROUP), groups, method=method)
    points, corner_verts, offsets = evaluated_arrays(obj)
    stored = mesh_points(obj.data)                                       # float32, as the node reads them
    expected = core.to_triangles(stored, simplex.corner_verts, simplex.face_offsets, method=method.lower())
    assert points.shape == expected.vertices.shape
    np.testing.assert_allclose(points, expected.vertices, rtol=0, atol=RELATIVE_TOLERANCE * diagonal(stored))
    # The same triangles, each possibly starting at another corner (the node has no lead face).
    np.testing.assert_array_equal(np.sort(corner_verts.reshape(-1, 3), axis=1), np.sort(expected.triangles, axis=1))


def test_blender_vertex_normals_are_eq_21(groups):
    """The simplex group uses Blender's vertex normals: they are the core's angle-weighted ones."""
    V, F = noisy_sphere()
    obj = triangle_object("Source", V, F)
    normals = np.empty(3 * len(V), dtype=np.float32)
    obj.data.vertex_normals.foreach_get("vector", normals)
    Vt = np.ascontiguousarray(mesh_points(obj.data).T)
    expected, _ = core.geometry.vertex_normals(Vt, F, len(V))
    # Blender's corner angles are float32 (about 1e-5 off here); area weights would be 100x further.
    np.testing.assert_allclose(normals.reshape(-1, 3), expected.T, atol=5e-5)
    by_area = core.geometry.normalize(np.stack([np.bincount(F.ravel(), weights=np.repeat(c, 3), minlength=len(V))
                                                for c in core.geometry.triangle_cross(Vt, F)]))
    assert np.abs(by_area - expected).max() > 5e-3


def test_keep_boundaries_off_drops_the_helpers_only(groups):
    V, F = open_cap()
    obj = triangle_object("Source", V, F)
    add_group_modifier(obj, groups.ensure_group(groups.SIMPLEX_GROUP), groups, keep_boundaries=False)
    points, _, offsets = evaluated_arrays(obj)
    expected = core.to_simplex(mesh_points(obj.data), F)
    interior = expected.topology.interior_vertices.size
    assert points.shape == (len(F), 3) and len(offsets) - 1 == interior
    np.testing.assert_allclose(points, expected.points[:len(F)], rtol=0, atol=RELATIVE_TOLERANCE * diagonal(V))


def simplex_attributes(mesh):
    names = ("point_dual_index", "simplex_role", "simplex_lead_face", "face_dual_index")
    out = {}
    for name in names:
        attribute = mesh.attributes[name]
        values = np.empty(len(attribute.data), dtype=np.int32)
        attribute.data.foreach_get("value", values)
        out[name] = (attribute.domain, values)
    return out


@pytest.mark.parametrize("mesh", ["closed", "open"])
def test_applied_modifier_has_the_operator_attributes(groups, mesh):
    V, F = MESHES[mesh]()
    obj = triangle_object("Source", V, F)
    select_only(obj)
    assert bpy.ops.object.to_simplex_mesh(use_evaluated=False) == {"FINISHED"}
    by_operator = simplex_attributes(bpy.context.active_object.data)
    modifier = add_group_modifier(obj, groups.ensure_group(groups.SIMPLEX_GROUP), groups)
    select_only(obj)
    assert bpy.ops.object.modifier_apply(modifier=modifier.name) == {"FINISHED"}
    applied = obj.data                                                 # an ordinary mesh now
    assert not obj.modifiers
    assert_simplex_matches(V.astype(np.float32).astype(float), F, mesh_points(applied))
    by_node = simplex_attributes(applied)
    T = len(F)
    for name, (domain, values) in by_operator.items():
        node_domain, node_values = by_node[name]
        assert node_domain == domain
        if domain == "FACE":
            np.testing.assert_array_equal(node_values, values)
        else:  # triangle duals by index, helpers (ordered differently) as a multiset
            np.testing.assert_array_equal(node_values[:T], values[:T])
            np.testing.assert_array_equal(np.sort(node_values[T:]), np.sort(values[T:]))
    # Going back with the operator, the lead faces restore the original triangles exactly.
    select_only(obj)
    assert bpy.ops.object.to_triangulation(use_evaluated=False) == {"FINISHED"}
    np.testing.assert_array_equal(mesh_polygons(bpy.context.active_object.data)[0], F.ravel())


def test_stays_live_under_shape_keys_and_edits(groups):
    """Evaluated result == a fresh object.to_simplex_mesh of the deformed mesh, every triangle dual."""
    V, F = icosphere(2)
    obj = triangle_object("Live", V, F)
    obj.shape_key_add(name="Basis")
    bulge = obj.shape_key_add(name="Bulge")
    bulged = V * (1.0 + 0.3 * np.abs(V[:, 2:3]))
    bulge.data.foreach_set("co", bulged.astype(np.float32).ravel())
    modifier = add_group_modifier(obj, groups.ensure_group(groups.SIMPLEX_GROUP), groups)

    def check():
        live = evaluated_arrays(obj)[0]
        modifier.show_viewport = False                    # the deformed mesh itself, as a new object
        deformed = bpy.data.meshes.new_from_object(obj.evaluated_get(bpy.context.evaluated_depsgraph_get()))
        modifier.show_viewport = True
        copy = bpy.data.objects.new("Deformed", deformed)
        bpy.context.scene.collection.objects.link(copy)
        select_only(copy)
        assert bpy.ops.object.to_simplex_mesh() == {"FINISHED"}
        fresh = bpy.context.active_object
        expected = mesh_points(fresh.data)
        bpy.data.objects.remove(fresh)
        bpy.data.objects.remove(copy)
        np.testing.assert_allclose(live[:len(F)], expected[:len(F)], rtol=0,
                                   atol=RELATIVE_TOLERANCE * diagonal(expected))
        return live

    bulge.value = 0.0
    before = check()
    bulge.value = 0.8
    after = check()
    assert np.abs(after - before).max() > 0.01                          # it did follow the shape key
    obj.data.shape_keys.key_blocks["Basis"].data[0].co = (0.0, 0.5, 1.6)  # an edit (shape keys override .co)
    obj.data.update()
    moved = check()
    assert np.abs(moved - after).max() > 0.01


def our_groups(node_groups):
    return sorted((tree.get(node_groups.KIND_PROPERTY), tree.name) for tree in bpy.data.node_groups
                  if tree.get(node_groups.KIND_PROPERTY))


def test_no_duplicates_on_second_registration(groups, modules):
    first = groups.ensure_node_groups()
    made = our_groups(groups)
    assert len(made) == len(groups.GROUPS) and len({kind for kind, _ in made}) == len(groups.GROUPS)
    node_menu = modules[2]
    node_menu.register()                                               # a second time: no effect
    menu = node_menu.add_menu()
    assert menu.draw._draw_funcs.count(node_menu.draw_add_menu_entry) == 1
    node_menu.unregister()
    node_menu.register()
    assert groups.ensure_node_groups() == first
    assert groups.refresh_node_groups() == 0
    assert our_groups(groups) == made
    first[0].name = "Renamed by the artist"                            # found by its property, not name
    assert groups.ensure_group(groups.SIMPLEX_GROUP) == first[0] and len(our_groups(groups)) == len(made)


def test_operator_adds_the_modifier_to_every_selected_mesh(groups, modules):
    V, F = icosphere(1)
    a, b = triangle_object("A", V, F), triangle_object("B", V, F)
    for other in bpy.context.selected_objects:
        other.select_set(False)
    assert not bpy.ops.object.simplex_dual_add_modifier.poll()          # nothing selected
    a.select_set(True)
    b.select_set(True)
    bpy.context.view_layer.objects.active = a
    assert bpy.ops.object.simplex_dual_add_modifier(direction="TO_SIMPLEX", w=0.3) == {"FINISHED"}
    assert bpy.ops.object.simplex_dual_add_modifier(direction="TO_SIMPLEX") == {"FINISHED"}
    for obj in (a, b):
        assert [m.node_group.get(groups.KIND_PROPERTY) for m in obj.modifiers] == [groups.SIMPLEX_GROUP] * 2
    keys = groups.interface_inputs(a.modifiers[0].node_group)
    assert a.modifiers[0][keys["Smoothness"]] == pytest.approx(0.3)
    assert len([t for t in bpy.data.node_groups if t.get(groups.KIND_PROPERTY) == groups.SIMPLEX_GROUP]) == 1


def test_groups_survive_save_and_reload(groups, tmp_path):
    V, F = open_cap()
    obj = triangle_object("Saved", V, F)
    add_group_modifier(obj, groups.ensure_group(groups.SIMPLEX_GROUP), groups, w=0.25)
    simplex = core.to_simplex(V, F)
    other = mesh_object("SavedSimplex", simplex.points, simplex.corner_verts, simplex.face_offsets)
    add_group_modifier(other, groups.ensure_group(groups.TRIANGLES_GROUP), groups)
    before = (evaluated_arrays(obj)[0], evaluated_arrays(other)[0])
    made = our_groups(groups)
    path = tmp_path / "saved.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.read_homefile(use_empty=True)
    assert our_groups(groups) == []
    bpy.ops.wm.open_mainfile(filepath=str(path))
    assert our_groups(groups) == made
    obj, other = bpy.data.objects["Saved"], bpy.data.objects["SavedSimplex"]
    assert obj.modifiers[0].node_group == groups.find_group(groups.SIMPLEX_GROUP)
    np.testing.assert_array_equal(evaluated_arrays(obj)[0], before[0])
    np.testing.assert_array_equal(evaluated_arrays(other)[0], before[1])
    groups.ensure_node_groups()
    assert our_groups(groups) == made                                  # reused, not duplicated


def test_stale_group_is_rebuilt_in_place(groups):
    V, F = icosphere(1)
    obj = triangle_object("Stale", V, F)
    tree = groups.ensure_group(groups.SIMPLEX_GROUP)
    modifier = add_group_modifier(obj, tree, groups, w=0.3)
    expected = evaluated_arrays(obj)[0]
    keys = groups.interface_inputs(tree)
    tree[groups.STAMP_PROPERTY] = "0:an older version"
    tree.nodes.new("GeometryNodeDualMesh")
    assert groups.refresh_node_groups() == 1
    assert groups.find_group(groups.SIMPLEX_GROUP) == tree and modifier.node_group == tree
    assert groups.interface_inputs(tree) == keys and modifier[keys["Smoothness"]] == pytest.approx(0.3)
    obj.data.update()
    np.testing.assert_array_equal(evaluated_arrays(obj)[0], expected)


def test_add_menu_lists_both_groups(groups, modules):
    node_menu = modules[2]
    menu = node_menu.add_menu()
    assert menu is not None and node_menu.draw_add_menu_entry in getattr(menu.draw, "_draw_funcs", [])

    class Layout:  # records what the menu draws (no window in these tests)
        operator_context = None

        def __init__(self):
            self.entries = []

        def operator(self, idname, text="", icon=""):
            properties = types.SimpleNamespace()
            self.entries.append((idname, text, properties))
            return properties

    drawn = types.SimpleNamespace(layout=Layout())
    node_menu.NODE_MT_simplex_dual_add.draw(drawn, bpy.context)
    assert [(idname, text, p.group) for idname, text, p in drawn.layout.entries] == [
        ("node.simplex_dual_add_group", name, name) for name in groups.GROUP_NAMES]
    assert not bpy.ops.node.simplex_dual_add_group.poll()              # no node editor here
    hidden = [name for name in groups.GROUPS if name not in groups.GROUP_NAMES]
    assert all(name.startswith(".") for name in hidden)                # inner groups stay out of the menu


def test_add_group_entry_adds_a_group_node(groups, modules):
    """What the Add-menu entry does in a Geometry Nodes editor (faked here: no window in tests)."""
    operator = modules[1].NODE_OT_simplex_dual_add_group
    tree = bpy.data.node_groups.new("Artist's tree", "GeometryNodeTree")
    context = types.SimpleNamespace(space_data=types.SimpleNamespace(edit_tree=tree, cursor_location=(40.0, 20.0)))
    for name in groups.GROUP_NAMES:
        caller = types.SimpleNamespace(group=name, report=lambda *args: None)
        assert operator.execute(caller, context) == {"FINISHED"}
        assert tree.nodes.active.node_tree == groups.find_group(name)
    assert [n.node_tree.get(groups.KIND_PROPERTY) for n in tree.nodes] == list(groups.GROUP_NAMES)


@pytest.mark.parametrize("mesh", ["open", "two"])
def test_both_groups_stacked_equal_the_core_round_trip(groups, mesh):
    """Simplex Dual then Simplex Dual to Triangles in one modifier stack: the core's round trip."""
    V, F = MESHES[mesh]()
    obj = triangle_object("Stacked", V, F)
    add_group_modifier(obj, groups.ensure_group(groups.SIMPLEX_GROUP), groups)
    add_group_modifier(obj, groups.ensure_group(groups.TRIANGLES_GROUP), groups)
    points, corner_verts, _ = evaluated_arrays(obj)
    simplex = core.to_simplex(mesh_points(obj.data), F)
    expected = core.to_triangles(simplex.points, simplex.corner_verts, simplex.face_offsets, simplex.lead_face)
    np.testing.assert_allclose(points, expected.vertices, rtol=0, atol=RELATIVE_TOLERANCE * diagonal(V))
    np.testing.assert_array_equal(np.sort(corner_verts.reshape(-1, 3), axis=1), np.sort(F, axis=1))
