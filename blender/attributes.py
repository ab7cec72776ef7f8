# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Everything a Blender mesh carries <-> arrays: attributes, vertex groups, shape keys, flags.

Attributes are read with one ``foreach_get`` per attribute into ``{name: Attribute}``
(:mod:`..core.attributes`) and written with one ``foreach_set`` each.

Carried: every generic attribute of every domain and data type (FLOAT, INT, INT8, BOOLEAN,
FLOAT2, INT16_2D, INT32_2D, FLOAT_VECTOR, FLOAT_COLOR, BYTE_COLOR, QUATERNION, FLOAT4X4),
which includes Blender's meaningful built-ins: UV maps (every CORNER FLOAT2 attribute is
one), ``material_index``, ``sharp_face`` (flat shading), ``sharp_edge``, ``uv_seam``
(``.uv_seam`` before Blender 5.0), ``crease_vert``, ``crease_edge``, bevel weights, and of the
internal (dot-named) ones only the UV pin layers ``.pn.<uv map>`` and ``.uv_seam``.

Not carried: ``position`` (the geometry), the topology (``.edge_verts``, ``.corner_vert``,
``.corner_edge``), selection and visibility (``.select_*``, ``.hide_*``, ``.uv_select_*``,
``.vs.*``, ``.es.*``), sculpt face sets and masks (``.sculpt_*``), STRING attributes, and
custom split normals (``custom_normal``): they are directions on the old mesh's corners and
mean nothing on the dual's geometry, so the result takes Blender's normals from its own
flat/smooth shading and sharp edges (the operators report this as a warning).

Beside the attributes: vertex groups (POINT FLOAT weights; read through a temporary Geometry
Nodes evaluation, written with ``geometry.attribute_convert``, both whole arrays; a vertex
with weight 0 is not a member of the group), shape keys (``points.foreach_get("co")`` per key),
the active and render UV maps, and the active and default color attributes.
"""

import contextlib

import bpy
import numpy as np

from ..core.attributes import DATA_TYPES, Attribute
from .mesh_data import interleaved_float32

FOREACH_KEY = {  # Blender data type -> the foreach property holding its values
    "FLOAT": "value", "INT": "value", "INT8": "value", "BOOLEAN": "value", "FLOAT2": "vector",
    "INT16_2D": "value", "INT32_2D": "value", "FLOAT_VECTOR": "vector", "FLOAT_COLOR": "color",
    "BYTE_COLOR": "color_srgb", "QUATERNION": "value", "FLOAT4X4": "value",
}
NOT_CARRIED = ("position", ".edge_verts", ".corner_vert", ".corner_edge", "custom_normal")
CARRIED_INTERNAL = (".pn.", ".uv_seam")   # dot-named attributes that carry meaning: UV pins, seams before 5.0
RECORD = "simplex_dual"                    # mesh custom property: what the way back needs
GROUP_COPY = "simplex_dual_vertex_group_"  # names of the temporary attributes vertex groups are read into


def is_carried(name):
    """Whether the attribute called ``name`` is one a conversion carries (see the module docstring)."""
    if name in NOT_CARRIED:
        return False
    return not name.startswith(".") or name.startswith(CARRIED_INTERNAL)


def read_values(attribute, size):
    """(size, *element shape) values of a bpy attribute, in the core's dtype (one foreach_get)."""
    dtype, shape = DATA_TYPES[attribute.data_type]
    width = int(np.prod(shape, dtype=np.int64))
    if attribute.data_type == "BYTE_COLOR":   # bytes as sRGB floats k / 255: exact both ways
        buffer = np.empty(size * width, dtype=np.float32)
        attribute.data.foreach_get("color_srgb", buffer)
        return np.rint(buffer * 255).astype(np.uint8).reshape(size, *shape)
    buffer = np.empty(size * width, dtype=dtype)
    if size:
        attribute.data.foreach_get(FOREACH_KEY[attribute.data_type], buffer)
    return buffer.reshape(size, *shape)


def domain_sizes(mesh):
    return {"POINT": len(mesh.vertices), "EDGE": len(mesh.edges), "FACE": len(mesh.polygons),
            "CORNER": len(mesh.loops)}


def read_attributes(mesh, leave_out=()):
    """({name: Attribute} of every carried attribute, [names skipped for their data type]).

    In the mesh's attribute order; ``leave_out``: names not to read. Vertex groups are not
    attributes here (see :func:`read_vertex_groups`).
    """
    sizes = domain_sizes(mesh)
    attributes, skipped = {}, []
    for attribute in mesh.attributes:
        name = attribute.name
        if not is_carried(name) or name in leave_out:
            continue
        if attribute.data_type not in FOREACH_KEY or attribute.domain not in sizes:
            skipped.append(name)
            continue
        attributes[name] = Attribute(attribute.domain, attribute.data_type,
                                     read_values(attribute, sizes[attribute.domain]))
    return attributes, skipped


def write_attributes(mesh, attributes):
    """Create every attribute of ``{name: Attribute}`` on ``mesh``; returns notes for those Blender refused.

    UV maps (CORNER FLOAT2) first, so that their pin layers (``.pn.<uv map>``) find them.
    """
    notes = []
    ordered = sorted(attributes.items(), key=lambda item: item[0].startswith(".pn."))
    for name, attribute in ordered:
        existing = mesh.attributes.get(name)
        if existing is not None and (existing.domain, existing.data_type) != (attribute.domain, attribute.data_type):
            mesh.attributes.remove(existing)
            existing = None
        target = existing
        if target is None:
            try:
                target = mesh.attributes.new(name, attribute.data_type, attribute.domain)
            except (RuntimeError, TypeError, ValueError):
                target = None
        if target is None or target.name != name:
            if target is not None:
                mesh.attributes.remove(target)
            notes.append(f"attribute {name!r} could not be created on {attribute.domain}")
            continue
        values = np.asarray(attribute.values)
        if values.shape[0] == 0:
            continue
        if attribute.data_type == "BYTE_COLOR":
            target.data.foreach_set("color_srgb", (values.astype(np.float32) / 255).ravel())
        else:
            target.data.foreach_set(FOREACH_KEY[attribute.data_type], np.ascontiguousarray(values).ravel())
    return notes


@contextlib.contextmanager
def main_mesh(mesh):
    """Yield ``mesh``, or a cheap copy of it in ``bpy.data`` when it is an evaluated mesh
    (``to_mesh()``; objects only take meshes of the main database). The copy shares its arrays."""
    if bpy.data.meshes.get(mesh.name) != mesh:
        copy = mesh.copy()
        try:
            yield copy
        finally:
            from .mesh_data import remove_mesh

            remove_mesh(copy)
    else:
        yield mesh


@contextlib.contextmanager
def temporary_object(mesh):
    """Yield an object of ``mesh`` linked nowhere (vertex groups and shape keys need one); removed after."""
    obj = bpy.data.objects.new("simplex_dual_temporary", mesh)
    try:
        yield obj
    finally:
        bpy.data.objects.remove(obj)


def vertex_group_names(mesh):
    """Names of the mesh's vertex groups, in order (Blender keeps them on the mesh)."""
    with main_mesh(mesh) as main, temporary_object(main) as obj:
        return [group.name for group in obj.vertex_groups]


def copy_groups_tree(names):
    """A Geometry Nodes tree storing vertex group k as the POINT FLOAT attribute GROUP_COPY + k."""
    tree = bpy.data.node_groups.new("simplex_dual_read_vertex_groups", "GeometryNodeTree")
    tree.interface.new_socket("Geometry", in_out="INPUT", socket_type="NodeSocketGeometry")
    tree.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    group_input, group_output = tree.nodes.new("NodeGroupInput"), tree.nodes.new("NodeGroupOutput")
    geometry = group_input.outputs[0]
    for k, name in enumerate(names):
        read = tree.nodes.new("GeometryNodeInputNamedAttribute")
        read.data_type = "FLOAT"
        read.inputs["Name"].default_value = name
        store = tree.nodes.new("GeometryNodeStoreNamedAttribute")
        store.data_type, store.domain = "FLOAT", "POINT"
        store.inputs["Name"].default_value = f"{GROUP_COPY}{k}"
        tree.links.new(geometry, store.inputs["Geometry"])
        tree.links.new(read.outputs["Attribute"], store.inputs["Value"])
        geometry = store.outputs["Geometry"]
    tree.links.new(geometry, group_output.inputs[0])
    return tree


def read_vertex_groups(mesh):
    """{name: (n,) float32 weights} of the mesh's vertex groups, in order (0 where not a member).

    Blender's Python API has no bulk read of vertex weights, but Geometry Nodes sees vertex
    groups as attributes: a temporary object in a temporary scene gets a modifier that copies
    each group into a plain attribute, read back with one foreach_get per group (8 ms for
    3 groups on 163,842 vertices, against 0.22 s for a Python loop over the vertices).
    """
    n = len(mesh.vertices)
    with main_mesh(mesh) as main, temporary_object(main) as obj:
        names = [group.name for group in obj.vertex_groups]
        if not names or n == 0:
            return {name: np.zeros(n, dtype=np.float32) for name in names}
        tree = copy_groups_tree(names)
        scene = bpy.data.scenes.new("simplex_dual_read_vertex_groups")
        try:
            scene.collection.objects.link(obj)
            modifier = obj.modifiers.new("simplex_dual_read_vertex_groups", "NODES")
            modifier.node_group = tree
            with bpy.context.temp_override(scene=scene, view_layer=scene.view_layers[0]):
                depsgraph = bpy.context.evaluated_depsgraph_get()
            evaluated = obj.evaluated_get(depsgraph).data
            weights = {}
            for k, name in enumerate(names):
                weights[name] = read_values(evaluated.attributes[f"{GROUP_COPY}{k}"], n)
            return weights
        finally:
            bpy.data.scenes.remove(scene)
            bpy.data.node_groups.remove(tree)


def write_vertex_groups(mesh, names):
    """Turn the POINT FLOAT attributes ``names`` of ``mesh`` into vertex groups, in that order.

    ``geometry.attribute_convert`` moves a whole attribute into a new group of the same name
    (vertices of weight 0 are not added); the attribute is gone after. Returns notes.
    """
    notes = []
    names = [name for name in names if name in mesh.attributes]
    if not names:
        return notes
    with temporary_object(mesh) as obj, bpy.context.temp_override(object=obj, active_object=obj):
        for name in names:
            mesh.attributes.active = mesh.attributes[name]
            try:
                result = bpy.ops.geometry.attribute_convert(mode="VERTEX_GROUP")
            except RuntimeError:
                result = None
            if result != {"FINISHED"}:
                notes.append(f"vertex group {name!r} could not be created (kept as an attribute)")
    return notes


class ShapeKeys:
    """A mesh's shape keys: ``blocks`` [{name, relative_key, value, …}] in order, ``co`` {name: (n, 3)}."""

    BLOCK_FIELDS = ("value", "slider_min", "slider_max", "vertex_group", "interpolation", "mute", "lock_shape")

    def __init__(self, blocks, co, use_relative=True, eval_time=0.0):
        self.blocks, self.co, self.use_relative, self.eval_time = blocks, co, use_relative, eval_time


def read_shape_keys(mesh):
    """(:class:`ShapeKeys` or None, warning or None).

    Keys of an evaluated mesh (modifiers applied) are not kept, as Blender's own Apply
    Modifier refuses meshes with shape keys: their positions are not those of the result.
    """
    key = mesh.shape_keys
    if key is None or len(key.key_blocks) == 0:
        return None, None
    n = len(mesh.vertices)
    if key.is_evaluated or any(len(block.data) != n for block in key.key_blocks):
        return None, "shape keys are not kept when modifiers are applied (turn off Apply Modifiers to keep them)"
    blocks, co = [], {}
    for block in key.key_blocks:
        info = {"name": block.name, "relative_key": block.relative_key.name}
        info.update((name, getattr(block, name)) for name in ShapeKeys.BLOCK_FIELDS if hasattr(block, name))
        blocks.append(info)
        positions = np.empty(3 * n, dtype=np.float32)
        # ``points`` (Blender 4.1+) reads the key's positions as one array: 0.25 ms instead of 10 ms
        # through ``data`` (element by element) at 163,842 vertices, measured
        block.points.foreach_get("co", positions)
        co[block.name] = positions.reshape(n, 3).astype(np.float64)
    return ShapeKeys(blocks, co, key.use_relative, key.eval_time), None


def write_shape_keys(mesh, shape_keys, co):
    """Add ``shape_keys`` (as read) to ``mesh`` with positions ``co`` {name: (n, 3)}: names, order,
    relative keys, values, ranges, vertex groups and flags kept; the first key is the basis."""
    if shape_keys is None:
        return
    with temporary_object(mesh) as obj:
        blocks = {}
        for info in shape_keys.blocks:
            block = obj.shape_key_add(name=info["name"], from_mix=False)
            block.points.foreach_set("co", interleaved_float32(co[info["name"]]))   # as in read_shape_keys
            blocks[info["name"]] = block
    for info in shape_keys.blocks:
        block = blocks[info["name"]]
        if info["relative_key"] in blocks:
            block.relative_key = blocks[info["relative_key"]]
        for name in ("slider_min", "slider_max", "value", "vertex_group", "interpolation", "mute", "lock_shape"):
            if name in info and hasattr(block, name):
                setattr(block, name, info[name])
    mesh.shape_keys.use_relative = shape_keys.use_relative
    mesh.shape_keys.eval_time = shape_keys.eval_time


def color_flags(mesh):
    """(active color attribute name, default (render) color attribute name), '' where none."""
    colors = mesh.color_attributes
    names = [attribute.name for attribute in colors]

    def named(attribute_name, index_name):
        name = getattr(colors, attribute_name, None)          # Blender 3.5+
        if name is None:
            index = getattr(colors, index_name, -1)
            name = names[index] if 0 <= index < len(names) else ""
        return name or ""

    return named("active_color_name", "active_color_index"), named("default_color_name", "render_color_index")


def set_color_flags(mesh, active, default):
    """Make ``active`` / ``default`` the active and default color attributes where they are color attributes."""
    colors = mesh.color_attributes
    names = [attribute.name for attribute in colors]
    for name, attribute_name, index_name in ((active, "active_color_name", "active_color_index"),
                                             (default, "default_color_name", "render_color_index")):
        if name and name in names:
            if hasattr(colors, attribute_name):
                setattr(colors, attribute_name, name)
            else:
                setattr(colors, index_name, names.index(name))


def uv_flags(mesh):
    """(active UV map name, render UV map name), '' where none."""
    active = mesh.uv_layers.active
    render = next((layer.name for layer in mesh.uv_layers if layer.active_render), "")
    return (active.name if active is not None else ""), render


def set_uv_flags(mesh, active, render):
    if active in mesh.uv_layers:
        mesh.uv_layers.active = mesh.uv_layers[active]
    if render in mesh.uv_layers:
        mesh.uv_layers[render].active_render = True


def mesh_record(mesh):
    """The mesh's :data:`RECORD` property as a dict (empty when absent)."""
    record = mesh.get(RECORD)
    return record.to_dict() if hasattr(record, "to_dict") else dict(record or {})


def attribute_summary(mesh, obj=None):
    """What a mesh carries, for the sidebar and ``inspect``: [(name, domain, data_type, kind)], in order.

    obj: the object using ``mesh``, to list its vertex groups without a temporary object
    (pass it from a panel's ``draw``, where blend data cannot be changed).

    kind: "uv map", "color", "vertex group", "shape key", "conversion" (written by a
    conversion: indices and simplex quantities), "stash" (``simplex:`` values kept for the way
    back), "custom normals (not carried)", "attribute". Positions, topology, selection and
    visibility are left out.
    """
    from ..core.dual_attributes import CONVERSION_ATTRIBUTES, STASH

    uv_names = {layer.name for layer in mesh.uv_layers}
    colors = {attribute.name for attribute in mesh.color_attributes}
    rows = []
    for attribute in mesh.attributes:
        name = attribute.name
        if not is_carried(name) and name != "custom_normal":
            continue
        kind = ("uv map" if name in uv_names else "color" if name in colors else
                "custom normals (not carried)" if name == "custom_normal" else
                "conversion" if name in CONVERSION_ATTRIBUTES else "stash" if name.startswith(STASH) else "attribute")
        rows.append((name, attribute.domain, attribute.data_type, kind))
    groups = [group.name for group in obj.vertex_groups] if obj is not None else vertex_group_names(mesh)
    rows += [(name, "POINT", "FLOAT", "vertex group") for name in groups]
    if mesh.shape_keys is not None:
        rows += [(block.name, "POINT", "FLOAT_VECTOR", "shape key") for block in mesh.shape_keys.key_blocks]
    return rows
