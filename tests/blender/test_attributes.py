# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Nothing lost: every attribute, vertex group, material, shading flag and shape key crosses the
dual and comes back exact, through the two operators of the installed extension."""

import numpy as np
import pytest

from simplex_dual.core.generators import icosphere, open_cap

bpy = pytest.importorskip("bpy")

from scene_helpers import select_only  # noqa: E402  (after bpy is known to import)

DOMAIN_SIZE = {"POINT": "vertices", "EDGE": "edges", "FACE": "polygons", "CORNER": "loops"}
CUSTOM = [  # (name, domain, data type): custom attributes on all four domains, every data type
    ("point_float", "POINT", "FLOAT"), ("point_quaternion", "POINT", "QUATERNION"),
    ("point_int2", "POINT", "INT32_2D"), ("Paint", "POINT", "FLOAT_COLOR"),
    ("edge_weight", "EDGE", "FLOAT"), ("edge_small", "EDGE", "INT8"), ("edge_vector", "EDGE", "FLOAT_VECTOR"),
    ("face_id", "FACE", "INT"), ("face_flag", "FACE", "BOOLEAN"), ("face_matrix", "FACE", "FLOAT4X4"),
    ("face_short2", "FACE", "INT16_2D"),
    ("corner_vector", "CORNER", "FLOAT_VECTOR"), ("Corner Paint", "CORNER", "BYTE_COLOR"),
    ("point_float2", "POINT", "FLOAT2"),
]
# Every data type this Blender has (INT16_2D came in 4.3; the manifest claims 4.2).
BLENDER_TYPES = {item.identifier for item in bpy.types.Attribute.bl_rna.properties["data_type"].enum_items}
CUSTOM = [(name, domain, data_type) for name, domain, data_type in CUSTOM if data_type in BLENDER_TYPES]


def random_values(installed, data_type, n, rng):
    dtype, shape = installed.core.attributes.DATA_TYPES[data_type]
    if dtype == np.bool_:
        return rng.random((n, *shape)) < 0.5
    if np.issubdtype(dtype, np.integer):
        return rng.integers(-100 if dtype != np.uint8 else 0, 100 if dtype != np.uint8 else 256,
                            (n, *shape)).astype(dtype)
    return rng.standard_normal((n, *shape)).astype(dtype)


def rich_object(installed, name, V, F, loose=0, seed=0):
    """A mesh object with UV maps and seams, vertex groups, two materials, mixed shading, creases,
    custom attributes on every domain, color attributes and a shape key."""
    rng = np.random.default_rng(seed)
    V = np.concatenate([V, rng.standard_normal((loose, 3))]) if loose else V
    if loose:  # loose vertices in the middle of the numbering, not only at the end
        order = rng.permutation(len(V))
        inverse = np.argsort(order)
        V, F = V[order], inverse[F]
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(v) for v in V], [], [tuple(int(i) for i in f) for f in F])
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    write = installed.blender.attributes.write_attributes
    Attribute = installed.core.attributes.Attribute
    n = {domain: len(getattr(mesh, collection)) for domain, collection in DOMAIN_SIZE.items()}
    write(mesh, {"UVMap": Attribute("CORNER", "FLOAT2", rng.random((n["CORNER"], 2)).astype(np.float32)),
                 "Second UV": Attribute("CORNER", "FLOAT2", rng.random((n["CORNER"], 2)).astype(np.float32))})
    mesh.uv_layers.active = mesh.uv_layers["Second UV"]
    mesh.uv_layers["UVMap"].active_render = True
    if hasattr(mesh.uv_layers["UVMap"], "pin_ensure"):
        mesh.uv_layers["UVMap"].pin_ensure()
    else:  # Blender 4.2 has no pin_ensure; the pin layer is a plain attribute there
        mesh.attributes.new(".pn.UVMap", "BOOLEAN", "CORNER")
    mesh.attributes[".pn.UVMap"].data.foreach_set("value", rng.random(n["CORNER"]) < 0.2)
    mesh.edges.foreach_set("use_seam", rng.random(n["EDGE"]) < 0.2)
    mesh.edges.foreach_set("use_edge_sharp", rng.random(n["EDGE"]) < 0.1)
    mesh.polygons.foreach_set("use_smooth", rng.random(n["FACE"]) < 0.5)
    for material in ("Red", "Blue"):
        mesh.materials.append(bpy.data.materials.get(material) or bpy.data.materials.new(material))
    mesh.polygons.foreach_set("material_index", rng.integers(0, 2, n["FACE"]).astype(np.int32))
    write(mesh, {"crease_edge": Attribute("EDGE", "FLOAT", rng.random(n["EDGE"]).astype(np.float32)),
                 "crease_vert": Attribute("POINT", "FLOAT", rng.random(n["POINT"]).astype(np.float32))})
    write(mesh, {name_: Attribute(domain, data_type, random_values(installed, data_type, n[domain], rng))
                 for name_, domain, data_type in CUSTOM})
    mesh.color_attributes.active_color_name = "Paint"
    mesh.color_attributes.default_color_name = "Corner Paint"
    for group_name in ("Weights", "Other"):
        group = obj.vertex_groups.new(name=group_name)
        weights = np.where(rng.random(n["POINT"]) < 0.3, 0.0, rng.random(n["POINT"]))
        for value in np.unique(weights[weights > 0]):
            group.add(np.flatnonzero(weights == value).tolist(), float(value), "REPLACE")
    obj.shape_key_add(name="Basis", from_mix=False)
    key = obj.shape_key_add(name="Bulge", from_mix=False)
    co = np.empty(3 * n["POINT"], dtype=np.float32)
    key.data.foreach_get("co", co)
    key.data.foreach_set("co", co * 1.2)
    key.slider_min, key.slider_max, key.value, key.vertex_group = -0.5, 2.0, 0.3, "Weights"
    return obj


def weights_of(obj):
    """{group name: (n,) weights} read vertex by vertex (an independent check of the bulk reader)."""
    weights = {group.name: np.zeros(len(obj.data.vertices), dtype=np.float32) for group in obj.vertex_groups}
    names = [group.name for group in obj.vertex_groups]
    for vertex in obj.data.vertices:
        for element in vertex.groups:
            weights[names[element.group]][vertex.index] = element.weight
    return weights


def shape_keys_of(mesh):
    blocks = mesh.shape_keys.key_blocks
    info = [(b.name, b.relative_key.name, round(b.value, 6), b.slider_min, b.slider_max, b.vertex_group)
            for b in blocks]
    co = {}
    for b in blocks:
        values = np.empty(3 * len(b.data), dtype=np.float32)
        b.data.foreach_get("co", values)
        co[b.name] = values.reshape(-1, 3)
    return info, co


def to_simplex_and_back(obj):
    select_only(obj)
    assert bpy.ops.object.to_simplex_mesh() == {"FINISHED"}
    simplex = bpy.context.active_object
    assert bpy.ops.object.to_triangulation() == {"FINISHED"}
    return simplex, bpy.context.active_object


@pytest.mark.parametrize("case", ["closed", "open", "loose"])
def test_everything_goes_there_and_back_exactly(scene, installed, case):
    V, F = icosphere(2) if case == "closed" else open_cap(2, 0.3)
    source = rich_object(installed, "Rich", V, F, loose=3 if case == "loose" else 0)
    read = installed.blender.attributes.read_attributes
    before, skipped = read(source.data)
    seam = "uv_seam" if bpy.app.version >= (5, 0) else ".uv_seam"   # Blender's own name for the seams
    assert not skipped and {"UVMap", seam, "sharp_edge", "sharp_face", "material_index", ".pn.UVMap"} <= set(before)
    groups_before, keys_before = weights_of(source), shape_keys_of(source.data)

    simplex, back = to_simplex_and_back(source)

    # the simplex mesh carries each, on its dual domain
    carried, _ = read(simplex.data)
    assert not simplex.data.validate(verbose=False)
    assert {layer.name for layer in simplex.data.uv_layers} >= {"UVMap", "Second UV"}
    assert carried["UVMap"].domain == "CORNER" and carried[seam].domain == "EDGE"
    assert carried["simplex:material_index"].domain == "POINT" and carried["material_index"].domain == "FACE"
    assert set(np.unique(carried["material_index"].values)) == {0, 1}            # both materials render
    assert carried["simplex:sharp_face"].domain == "POINT" and carried["sharp_face"].domain == "FACE"
    assert carried["simplex:Weights"].domain == "FACE" and carried["simplex:crease_vert"].domain == "FACE"
    for name, domain, _ in CUSTOM:
        assert carried[name].domain == installed.core.dual_attributes.PAIRED_DOMAIN[domain], name
    assert [g.name for g in simplex.vertex_groups] == ["Weights", "Other"]        # derived: the simplex can be rigged
    assert [b.name for b in simplex.data.shape_keys.key_blocks] == ["Basis", "Bulge"]
    assert len(simplex.data.materials) == 2

    # the way back restores everything, exactly, in the original element order
    assert not back.data.validate(verbose=False)
    after, _ = read(back.data)
    assert set(after) - set(before) == {"point_dual_index", "face_dual_index"}   # nothing accumulates
    for name, attribute in before.items():
        got = after[name]
        assert (got.domain, got.data_type) == (attribute.domain, attribute.data_type), name
        np.testing.assert_array_equal(got.values, attribute.values, err_msg=name)
    edges = lambda o: installed.blender.mesh_data.mesh_edges(o.data)  # noqa: E731
    np.testing.assert_array_equal(edges(back), edges(source))
    groups_after = weights_of(back)
    assert list(groups_after) == list(groups_before)
    for name in groups_before:
        np.testing.assert_array_equal(groups_after[name], groups_before[name], err_msg=name)
    assert {layer.name: (layer.active, layer.active_render) for layer in back.data.uv_layers} == \
        {layer.name: (layer.active, layer.active_render) for layer in source.data.uv_layers}
    colors = installed.blender.attributes.color_flags
    assert colors(back.data) == colors(source.data) == ("Paint", "Corner Paint")
    assert [m.name for m in back.data.materials] == ["Red", "Blue"]

    # the shape key within the method's own round-trip error: the core's round trip of its positions
    info, co = shape_keys_of(back.data)
    assert info == keys_before[0]
    core = installed.core
    topology = core.DualTopology.from_triangles(F if case != "loose" else
                                                installed.blender.mesh_data.mesh_polygons(source.data)[0].reshape(-1, 3),
                                                n_vertices=len(source.data.vertices))
    for name, original in keys_before[1].items():
        original = original.astype(np.float64)
        expected = original.copy()
        expected[topology.source_vertex] = core.triangulation_points(
            core.simplex_points(original[topology.source_vertex], topology), topology)
        np.testing.assert_allclose(co[name], expected, atol=1e-5, err_msg=name)
        assert np.abs(co[name] - original).max() < 0.05


def test_simplex_edits_come_back_on_the_simplex_side(scene, installed):
    """simplex -> triangulation -> simplex: values painted on the simplex mesh survive."""
    source = rich_object(installed, "Rich", *open_cap(2, 0.3))
    select_only(source)
    bpy.ops.object.to_simplex_mesh()
    simplex = bpy.context.active_object
    mesh = simplex.data
    Attribute = installed.core.attributes.Attribute
    rng = np.random.default_rng(5)
    role = np.empty(len(mesh.vertices), dtype=np.int32)
    mesh.attributes["simplex_role"].data.foreach_get("value", role)
    # a point attribute painted on the triangle duals (helpers follow the rule: the value of their triangle)
    paint = rng.random(len(mesh.vertices)).astype(np.float32)
    installed.blender.attributes.write_attributes(mesh, {
        "simplex_paint": Attribute("POINT", "FLOAT", paint),
        "face_tag": Attribute("FACE", "INT", rng.integers(0, 9, len(mesh.polygons)).astype(np.int32))})
    mesh.polygons.foreach_set("material_index", rng.integers(0, 2, len(mesh.polygons)).astype(np.int32))
    before, _ = installed.blender.attributes.read_attributes(mesh)
    select_only(simplex)
    assert bpy.ops.object.to_triangulation() == {"FINISHED"}
    assert bpy.ops.object.to_simplex_mesh() == {"FINISHED"}
    again = bpy.context.active_object
    after, _ = installed.blender.attributes.read_attributes(again.data)
    assert set(after) == set(before)
    np.testing.assert_array_equal(after["face_tag"].values, before["face_tag"].values)
    np.testing.assert_array_equal(after["material_index"].values, before["material_index"].values)
    triangles = role == 0
    np.testing.assert_array_equal(after["simplex_paint"].values[triangles], paint[triangles])
    np.testing.assert_array_equal(installed.blender.mesh_data.mesh_edges(again.data),
                                  installed.blender.mesh_data.mesh_edges(mesh))


def test_custom_normals_are_reported(scene, installed):
    V, F = icosphere(1)
    mesh = bpy.data.meshes.new("Normals")
    mesh.from_pydata([tuple(v) for v in V], [], [tuple(int(i) for i in f) for f in F])
    mesh.normals_split_custom_set_from_vertices([tuple(v) for v in V])
    conversion = installed.blender.conversion.simplex_from_mesh(mesh, "out", "tangent_planes", 1 / 6)
    assert any("custom split normals" in w for w in conversion.warnings)
    assert "custom_normal" not in conversion.mesh.attributes


def test_attribute_summary_lists_what_a_mesh_carries(scene, installed):
    source = rich_object(installed, "Rich", *icosphere(1))
    rows = installed.blender.attributes.attribute_summary(source.data, source)
    kinds = {name: (domain, data_type, kind) for name, domain, data_type, kind in rows}
    assert kinds["UVMap"] == ("CORNER", "FLOAT2", "uv map")
    assert kinds["Paint"] == ("POINT", "FLOAT_COLOR", "color")
    assert kinds["Weights"] == ("POINT", "FLOAT", "vertex group")
    assert kinds["Bulge"] == ("POINT", "FLOAT_VECTOR", "shape key")
    assert kinds["face_id"] == ("FACE", "INT", "attribute")
    assert "position" not in kinds and ".corner_vert" not in kinds
