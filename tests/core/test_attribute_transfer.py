# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Attributes across the dual (core/dual_attributes.py): index maps, exact round trips of every
domain and data type, the naming rules, loose vertices. Pure numpy."""

import numpy as np
import pytest

from simplex_dual.core import DualTopology, simplex_points, triangulation_points
from simplex_dual.core import dual_attributes as da
from simplex_dual.core.attributes import DATA_TYPES, Attribute, PolygonMesh, default_values
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components
from simplex_dual.core.topology import corner_cycles, face_offsets_of_triangles, half_edges


def with_loose(V, F, count, seed=0):
    """(V, F) with ``count`` loose vertices spread through the numbering."""
    rng = np.random.default_rng(seed)
    n = len(V) + count
    loose = rng.choice(n, count, replace=False)
    is_loose = np.zeros(n, dtype=bool)
    is_loose[loose] = True
    kept = np.flatnonzero(~is_loose)
    V2 = np.zeros((n, 3))
    V2[kept] = V
    V2[loose] = rng.standard_normal((count, 3))
    return V2, kept[F]


def shuffled_edges(F, n, seed=0):
    """A triangulation's edges in a random order and orientation, as Blender may store them,
    and the edge of every corner (``.edge_verts``, ``.corner_edge``)."""
    rng = np.random.default_rng(seed)
    he = half_edges(F.ravel(), face_offsets_of_triangles(len(F)), n, with_edges=True)
    order = rng.permutation(len(he.edges))
    edges = he.edges[order]
    flip = rng.random(len(edges)) < 0.5
    edges[flip] = edges[flip][:, ::-1]
    return edges, np.argsort(order)[he.edge_of_corner]


def random_attributes(mesh, seed=0):
    """One attribute per domain and data type, random values."""
    rng = np.random.default_rng(seed)
    attributes = {}
    for domain in ("POINT", "EDGE", "FACE", "CORNER"):
        n = mesh.domain_size(domain)
        for data_type, (dtype, shape) in DATA_TYPES.items():
            if dtype == np.bool_:
                values = rng.random((n, *shape)) < 0.5
            elif np.issubdtype(dtype, np.integer):
                info = np.iinfo(dtype)
                values = rng.integers(max(info.min, -1000), min(info.max, 1000), (n, *shape)).astype(dtype)
            else:
                values = rng.standard_normal((n, *shape)).astype(dtype)
            attributes[f"{domain.lower()}_{data_type.lower()}"] = Attribute(domain, data_type, values)
    return attributes


MESHES = {
    "closed": lambda: icosphere(2),
    "open": lambda: open_cap(),
    "two": lambda: two_components(),
    "tube": lambda: torus_grid(10, 6, closed_v=False),
    "loose": lambda: with_loose(*open_cap(2, 0.3), 4),
    "closed_loose": lambda: with_loose(*icosphere(1), 3, seed=2),
}


def rich_mesh(name, seed=0):
    """A PolygonMesh of MESHES[name] with shuffled edges, every attribute kind and a vertex group."""
    V, F = MESHES[name]()
    edges, corner_edge = shuffled_edges(F, len(V), seed)
    mesh = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)), edges)
    rng = np.random.default_rng(seed + 1)
    mesh.attributes = random_attributes(mesh, seed)
    mesh.attributes["material_index"] = Attribute("FACE", "INT", rng.integers(0, 3, len(F)).astype(np.int32))
    mesh.attributes["sharp_face"] = Attribute("FACE", "BOOLEAN", rng.random(len(F)) < 0.5)
    mesh.attributes["crease_vert"] = Attribute("POINT", "FLOAT", rng.random(len(V)).astype(np.float32))
    mesh.attributes["Group"] = Attribute("POINT", "FLOAT", np.where(rng.random(len(V)) < 0.3, 0, rng.random(len(V)))
                                         .astype(np.float32))
    return mesh, corner_edge


def there(mesh, corner_edge, **kw):
    return da.convert(mesh, da.TO_SIMPLEX, corner_edge=corner_edge, vertex_groups=["Group"], **kw)


def back(dual, **kw):
    return da.convert(dual.mesh, dual.elements.direction == da.TO_SIMPLEX and da.TO_TRIANGLES or da.TO_SIMPLEX,
                      corner_edge=dual.corner_edge, vertex_groups=dual.vertex_groups,
                      stashed_groups=dual.stashed_groups, shapes=dual.shapes or None, **kw)


def assert_same_attributes(got, expected, ignore=da.CONVERSION_ATTRIBUTES):
    names = [n for n in expected if n not in ignore]
    assert sorted(n for n in got if n not in ignore) == sorted(names)
    for name in names:
        a, b = got[name], expected[name]
        assert (a.domain, a.data_type) == (b.domain, b.data_type), name
        assert a.values.dtype == b.values.dtype, name
        np.testing.assert_array_equal(a.values, b.values, err_msg=name)


# --- the index maps -------------------------------------------------------------------------

def faces_of_corners(offsets):
    return np.repeat(np.arange(offsets.size - 1), np.diff(offsets))


def assert_edges_consistent(cv, offsets, edges, corner_edge):
    """What Blender's mesh.validate() checks of edges: each corner's edge joins it to the next
    corner, edges are unique, every edge is used."""
    _, next_corner, _ = corner_cycles(offsets)
    e = edges[corner_edge]
    a, b = cv, cv[next_corner]
    assert ((e[:, 0] == a) & (e[:, 1] == b) | (e[:, 0] == b) & (e[:, 1] == a)).all()
    assert len(np.unique(np.sort(edges, axis=1), axis=0)) == len(edges)
    assert (np.bincount(corner_edge, minlength=len(edges)) > 0).all()


@pytest.mark.parametrize("name", MESHES)
def test_simplex_pairing(name):
    mesh, corner_edge = rich_mesh(name)
    dual = there(mesh, corner_edge)
    el, topology = dual.elements, dual.elements.topology
    T = topology.n_triangles
    F = mesh.corner_verts.reshape(-1, 3)
    dual_face_of_corner = faces_of_corners(el.face_offsets)
    # corner (face j, point i) <- corner (triangle i, vertex j)
    real = el.real_corners
    assert (el.corner_source[real] // 3 == el.corner_verts[real]).all()
    assert (mesh.corner_verts[el.corner_source] == el.face_source[dual_face_of_corner]).all()  # all at vertex j
    # points: triangle i <- i; a midpoint <- the triangle of its edge; loose points <- their vertex
    np.testing.assert_array_equal(el.point_source[:T], np.arange(T))
    mids = topology.midpoint_vertex
    edge_vertices = topology.source_vertex[topology.boundary_edges]
    assert (np.sort(F[el.point_source[mids]], axis=1)[:, None, :] == edge_vertices[:, :, None]).any(axis=2).all()
    np.testing.assert_array_equal(dual.mesh.points[el.loose_points], mesh.points[el.loose_source])
    # edges: the dual of edge (a, b) joins the triangles (or the midpoint) on either side, left one first
    kept = el.edge_source[:len(el.edge_source) - 2 * mids.size]
    for (p, q), (a, b) in zip(el.edges[:kept.size][::7], mesh.edges[kept][::7]):
        assert p < T or q < T
        for point, (u, v) in ((p, (a, b)), (q, (b, a))):
            if point < T:  # the triangle where the edge runs u -> v
                row = list(F[point])
                assert u in row and row[(row.index(u) + 1) % 3] == v
    assert_edges_consistent(el.corner_verts, el.face_offsets, el.edges, el.corner_edge)
    assert el.dropped_edges == 0


@pytest.mark.parametrize("name", MESHES)
def test_triangulation_pairing(name):
    mesh, corner_edge = rich_mesh(name)
    simplex = there(mesh, corner_edge)
    dual = back(simplex)
    el = dual.elements
    cv = simplex.mesh.corner_verts
    simplex_face_of_corner = faces_of_corners(simplex.mesh.face_offsets)
    # corner (triangle i, vertex j) <- corner (face j, point p_i)
    triangle_of_corner = np.repeat(np.arange(len(el.face_source)), 3)
    assert (cv[el.corner_source] == el.face_source[triangle_of_corner]).all()
    # vertices back in the original order: vertex v is the face recorded for v
    np.testing.assert_array_equal(simplex_face_of_corner[el.corner_source], el.point_source[el.corner_verts])
    np.testing.assert_array_equal(el.corner_verts, mesh.corner_verts)
    assert_edges_consistent(el.corner_verts, el.face_offsets, el.edges, el.corner_edge)


def test_helper_rules():
    mesh, corner_edge = rich_mesh("open")
    dual = there(mesh, corner_edge)
    el, topology = dual.elements, dual.elements.topology
    offsets = el.face_offsets
    start, end = offsets[topology.boundary_vertices], offsets[topology.boundary_vertices + 1]
    # corner points take their fan's first triangle, helper corners their neighbours' source corners
    np.testing.assert_array_equal(el.point_source[topology.corner_vertex], el.corner_verts[start + 2])
    np.testing.assert_array_equal(el.corner_source[start], el.corner_source[start + 2])
    np.testing.assert_array_equal(el.corner_source[start + 1], el.corner_source[start + 2])
    np.testing.assert_array_equal(el.corner_source[end - 1], el.corner_source[end - 2])
    assert not el.real_corners[start].any() and el.real_corners[start + 2].all()
    # helper edges (corner - midpoint) take the values of their boundary edge
    B = topology.midpoint_vertex.size
    helper = el.edges[-2 * B:]
    source = mesh.edges[el.edge_source[-2 * B:]]
    corner_vertex_of = dict(zip(topology.corner_vertex.tolist(), topology.source_vertex[topology.boundary_vertices].tolist()))
    for (p, q), (a, b) in zip(helper, source):
        corner = corner_vertex_of.get(int(p), corner_vertex_of.get(int(q)))
        assert corner in (a, b)
    values = dual.mesh.attributes["edge_float"].values[-2 * B:]
    np.testing.assert_array_equal(values, mesh.attributes["edge_float"].values[el.edge_source[-2 * B:]])


# --- exact round trips ----------------------------------------------------------------------

@pytest.mark.parametrize("name", MESHES)
def test_triangulation_round_trip_is_exact(name):
    mesh, corner_edge = rich_mesh(name)
    shapes = {"Basis": mesh.points, "Key": mesh.points * 1.1 + 0.2}
    simplex = there(mesh, corner_edge, shapes=shapes)
    result = back(simplex)
    out = result.mesh
    np.testing.assert_array_equal(out.corner_verts, mesh.corner_verts)
    np.testing.assert_array_equal(out.face_offsets, mesh.face_offsets)
    np.testing.assert_array_equal(out.edges, mesh.edges)             # same order, same orientation
    assert_same_attributes(out.attributes, mesh.attributes)        # nothing lost, nothing accumulated
    assert result.vertex_groups == ["Group"] and result.stashed_groups == []
    assert sorted(out.attributes) == sorted([*mesh.attributes, da.POINT_DUAL, da.FACE_DUAL])
    # geometry within the method's round-trip error; loose vertices exactly where they were
    loose = simplex.elements.loose_source
    np.testing.assert_array_equal(out.points[loose], mesh.points[loose])
    assert np.abs(out.points - mesh.points).max() < 0.05
    topology = simplex.elements.topology
    key = shapes["Key"]
    expected = key.copy()
    expected[topology.source_vertex] = triangulation_points(simplex_points(key[topology.source_vertex], topology),
                                                            result.elements.topology)
    np.testing.assert_allclose(result.shapes["Key"], expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", MESHES)
def test_simplex_round_trip_is_exact_with_edits(name):
    """simplex -> triangulation -> simplex, after painting the simplex mesh: derived values
    that were edited (material_index, a vertex group) come back too; helper points of an
    edited group follow the helper rule (their triangle's weight)."""
    mesh, corner_edge = rich_mesh(name)
    simplex = there(mesh, corner_edge)
    rng = np.random.default_rng(7)
    attributes = simplex.mesh.attributes
    F_count = len(simplex.mesh.face_offsets) - 1
    attributes["material_index"] = Attribute("FACE", "INT", rng.integers(0, 4, F_count).astype(np.int32))
    weights = attributes["Group"].values.copy()
    weights[::5] = 0.25
    attributes["Group"] = Attribute("POINT", "FLOAT", weights)
    attributes["face_note"] = Attribute("FACE", "INT8", rng.integers(-5, 5, F_count).astype(np.int8))
    triangles = back(simplex)
    again = back(triangles)
    np.testing.assert_array_equal(again.mesh.corner_verts, simplex.mesh.corner_verts)
    np.testing.assert_array_equal(again.mesh.edges, simplex.mesh.edges)
    np.testing.assert_array_equal(again.corner_edge, simplex.corner_edge)
    helpers = np.zeros(len(weights), dtype=bool)
    topology = simplex.elements.topology
    helpers[topology.midpoint_vertex] = helpers[topology.corner_vertex] = True
    got = again.mesh.attributes["Group"].values
    np.testing.assert_array_equal(got[~helpers], weights[~helpers])
    np.testing.assert_array_equal(got[helpers], weights[simplex.elements.point_source[helpers]])
    assert_same_attributes(again.mesh.attributes, attributes, ignore=(*da.CONVERSION_ATTRIBUTES, "Group"))
    assert again.vertex_groups == simplex.vertex_groups == ["Group"]
    assert again.stashed_groups == simplex.stashed_groups == ["Group"]
    # and the triangulation between them still holds the original values
    for name_ in ("material_index", "Group", "crease_vert"):
        np.testing.assert_array_equal(triangles.mesh.attributes[name_].values, mesh.attributes[name_].values)


def test_unedited_round_trips_add_no_names():
    mesh, corner_edge = rich_mesh("loose")
    simplex = there(mesh, corner_edge)
    names = set(simplex.mesh.attributes)
    current = simplex
    for _ in range(4):
        current = back(back(current))
        assert set(current.mesh.attributes) == names


# --- the naming rules -----------------------------------------------------------------------

def test_domain_bound_names_are_stashed_and_derived():
    mesh, corner_edge = rich_mesh("open")
    simplex = there(mesh, corner_edge)
    attributes, el = simplex.mesh.attributes, simplex.elements
    stash = attributes["simplex:material_index"]
    assert stash.domain == "POINT" and stash.data_type == "INT"
    np.testing.assert_array_equal(stash.values[:el.topology.n_triangles], mesh.attributes["material_index"].values)
    derived = attributes["material_index"]
    assert derived.domain == "FACE"
    # the derived value is the majority of the face's triangles, ties to the smaller
    source = mesh.attributes["material_index"].values
    for j in range(0, len(el.face_offsets) - 1, 5):
        corners = slice(el.face_offsets[j], el.face_offsets[j + 1])
        triangles = el.corner_verts[corners][el.real_corners[corners]]
        counts = np.bincount(source[triangles])
        assert derived.values[j] == np.flatnonzero(counts == counts.max())[0]
    assert attributes["simplex:sharp_face"].domain == "POINT" and attributes["sharp_face"].domain == "FACE"
    assert attributes["simplex:crease_vert"].domain == "FACE" and "crease_vert" not in attributes
    assert attributes["simplex:Group"].domain == "FACE" and attributes["Group"].domain == "POINT"
    assert simplex.vertex_groups == ["Group"] and simplex.stashed_groups == ["Group"]
    np.testing.assert_array_equal(attributes["simplex:Group"].values, mesh.attributes["Group"].values[el.face_source])
    # derived weights: a triangle's point the mean of its three vertices
    T = el.topology.n_triangles
    expected = mesh.attributes["Group"].values.astype(np.float64)[mesh.corner_verts.reshape(-1, 3)].mean(axis=1)
    np.testing.assert_allclose(attributes["Group"].values[:T], expected, rtol=1e-6)
    # other names keep theirs on the paired domain
    assert attributes["point_float"].domain == "FACE" and attributes["corner_float2"].domain == "CORNER"
    assert attributes["edge_int8"].domain == "EDGE" and attributes["face_quaternion"].domain == "POINT"


def test_loose_values_ride_in_a_companion_only_when_needed():
    V, F = with_loose(*icosphere(1), 2)
    mesh = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)))
    weights = np.arange(len(V), dtype=np.float32)
    loose = da.loose_of(len(V), F.ravel())
    zero_at_loose = weights.copy()
    zero_at_loose[loose] = 0
    mesh.attributes = {"w": Attribute("POINT", "FLOAT", weights), "z": Attribute("POINT", "FLOAT", zero_at_loose),
                       "q": Attribute("FACE", "QUATERNION", np.tile([1, 0, 0, 0], (len(F), 1)).astype(np.float32))}
    simplex = da.convert(mesh, da.TO_SIMPLEX)
    attributes = simplex.mesh.attributes
    assert "simplex:loose:w" in attributes and "simplex:loose:z" not in attributes
    np.testing.assert_array_equal(attributes["simplex:loose:w"].values[simplex.elements.loose_points], weights[loose])
    # a FACE attribute gives the loose points the type's default: the identity quaternion
    np.testing.assert_array_equal(attributes["q"].values[simplex.elements.loose_points],
                                  default_values("QUATERNION", loose.size))
    assert (attributes[da.ROLE].values[simplex.elements.loose_points] == da.ROLE_LOOSE).all()
    result = back(simplex)
    assert_same_attributes(result.mesh.attributes, mesh.attributes)


def test_without_edges_the_core_chooses_them():
    """A file without edges (PLY): POINT and FACE attributes cross, the dual gets an edge list."""
    V, F = open_cap(2, 0.3)
    mesh = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)))
    mesh.attributes = {"p": Attribute("POINT", "INT", np.arange(len(V), dtype=np.int32)),
                       "f": Attribute("FACE", "FLOAT_COLOR", np.random.default_rng(0).random((len(F), 4))
                                      .astype(np.float32))}
    simplex = da.convert(mesh, da.TO_SIMPLEX)
    el = simplex.elements
    assert_edges_consistent(el.corner_verts, el.face_offsets, el.edges, el.corner_edge)
    result = da.convert(simplex.mesh, da.TO_TRIANGLES)          # no corner_edge: matched by a sort
    assert_same_attributes(result.mesh.attributes, mesh.attributes)
    with pytest.raises(da.MeshError, match="edge"):
        da.convert(PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)), edges=np.zeros((0, 2), int)),
                   da.TO_SIMPLEX)


def test_loose_edges_are_dropped_with_a_note():
    V, F = icosphere(1)
    edges, corner_edge = shuffled_edges(F, len(V))
    edges = np.concatenate([edges, [[0, 3]]])                 # a wire edge between two far vertices
    mesh = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)), edges,
                       {"e": Attribute("EDGE", "INT", np.arange(len(edges), dtype=np.int32))})
    simplex = da.convert(mesh, da.TO_SIMPLEX, corner_edge=corner_edge)
    assert any("1 loose edges" in note for note in simplex.notes)
    np.testing.assert_array_equal(simplex.mesh.attributes["e"].values, np.arange(len(edges) - 1))


def test_refusals():
    V, F = icosphere(1)
    quads = PolygonMesh(V, np.arange(8) % len(V), np.array([0, 4, 8]))
    with pytest.raises(da.MeshError) as info:
        da.convert(quads, da.TO_SIMPLEX)
    assert info.value.kind == "not_triangles"
    bad = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)),
                      attributes={"x": Attribute("POINT", "FLOAT", np.zeros(3, np.float32))})
    with pytest.raises(da.MeshError, match="'x'"):
        da.convert(bad, da.TO_SIMPLEX)
    with pytest.raises(da.MeshError, match="shape key"):
        da.convert(PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F))), da.TO_SIMPLEX,
                   shapes={"Key": np.full_like(V, np.nan)})


@pytest.mark.parametrize("dtype, choices", [(np.int32, [0, 1, 2, 3, 4]), (np.int8, [-3, 0, 2]), (np.bool_, [0, 1]),
                                            (np.int32, [2, 9])], ids=["int", "int8", "bool", "two_far_values"])
def test_segment_majority(dtype, choices):
    rng = np.random.default_rng(3)
    sizes = rng.integers(3, 9, 200)
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    values = rng.choice(np.array(choices), offsets[-1]).astype(dtype)
    counted = rng.random(offsets[-1]) < 0.8
    counted[offsets[:-1]] = True                                 # every segment keeps one
    for mask in (None, counted):
        got = da.segment_majority(values, offsets, mask)
        for i in range(sizes.size):
            segment = values[offsets[i]:offsets[i + 1]].astype(np.int64)
            if mask is not None:
                segment = segment[mask[offsets[i]:offsets[i + 1]]]
            distinct, counts = np.unique(segment, return_counts=True)
            assert got[i] == distinct[np.flatnonzero(counts == counts.max())[0]]
    many = rng.integers(0, 1000, offsets[-1]).astype(np.int32)  # beyond FEW_VALUES: the sorting path
    sorted_path = da.segment_majority(many, offsets)
    for i in range(0, sizes.size, 9):
        counts = np.bincount(many[offsets[i]:offsets[i + 1]])
        assert sorted_path[i] == np.flatnonzero(counts == counts.max())[0]


def test_shapes_use_the_same_topology():
    V, F = open_cap(2, 0.3)
    mesh = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)))
    key = V + np.array([0, 0, 0.3]) * V[:, 2:] ** 2
    simplex = da.convert(mesh, da.TO_SIMPLEX, shapes={"Basis": V, "Key": key}, method="center_of_mass")
    topology = DualTopology.from_triangles(F)
    np.testing.assert_allclose(simplex.shapes["Key"], simplex_points(key, topology, "center_of_mass"))
    np.testing.assert_allclose(simplex.shapes["Basis"], simplex.mesh.points)


@pytest.mark.parametrize("name", ["closed", "loose"])
def test_topology_corner_table_gives_the_same_maps(name):
    """If DualTopology keeps ``triangle_corners`` (the simplex corner of every triangle corner,
    which its constructors find anyway), the maps use it and come out the same."""
    import dataclasses

    @dataclasses.dataclass(frozen=True)
    class WithCorners(DualTopology):
        triangle_corners: np.ndarray = None

    def with_corners(topology, table):
        fields = {f.name: getattr(topology, f.name) for f in dataclasses.fields(DualTopology)
                  if f.name != "triangle_corners"}
        return WithCorners(**fields, triangle_corners=table.reshape(-1, 3))

    mesh, corner_edge = rich_mesh(name)
    plain = da.dual_elements(there(mesh, corner_edge).elements.topology, da.TO_SIMPLEX, len(mesh.points),
                             mesh.edges, corner_edge)
    table = np.empty(3 * plain.topology.n_triangles, dtype=np.int64)
    table[plain.corner_source[plain.real_corners]] = np.flatnonzero(plain.real_corners)
    fast = da.dual_elements(with_corners(plain.topology, table), da.TO_SIMPLEX, len(mesh.points),
                            mesh.edges, corner_edge)
    for field in ("corner_source", "corner_edge", "edges", "point_source"):
        np.testing.assert_array_equal(getattr(fast, field), getattr(plain, field), err_msg=field)
    simplex = there(mesh, corner_edge)
    back_plain = back(simplex).elements
    fast = da.dual_elements(with_corners(back_plain.topology, back_plain.corner_source), da.TO_TRIANGLES,
                            None, simplex.mesh.edges, simplex.corner_edge)
    for field in ("corner_source", "corner_edge", "edges"):
        np.testing.assert_array_equal(getattr(fast, field), getattr(da.triangle_elements(
            back_plain.topology, simplex.mesh.edges, simplex.corner_edge), field), err_msg=field)


@pytest.mark.parametrize("name", ["closed", "closed_loose"])
def test_closed_maps_agree_with_the_general_pass(name):
    """A closed mesh whose edges all have two faces takes the one-scatter maps (both directions);
    the same mesh with one loose edge appended takes the general pass (corner pairs, cycles):
    both give the same maps, the loose edge only dropped (a plausible bug: the left and right
    triangle of an edge swapped, or corner edges shifted the wrong way round a face)."""
    def unjoined_pair(edges, corner_verts):
        """Two used vertices no edge joins: the edge between them is in no face, a loose edge."""
        joined = set(edges[edges[:, 0] == corner_verts[0], 1]) | set(edges[edges[:, 1] == corner_verts[0], 0])
        other = next(v for v in corner_verts if v != corner_verts[0] and v not in joined)
        return [[corner_verts[0], other]]

    mesh, corner_edge = rich_mesh(name)
    fast = there(mesh, corner_edge)
    with_loose_edge = PolygonMesh(mesh.points, mesh.corner_verts, mesh.face_offsets,
                                  np.concatenate([mesh.edges, unjoined_pair(mesh.edges, mesh.corner_verts)]))
    general = da.convert(with_loose_edge, da.TO_SIMPLEX, corner_edge=corner_edge)
    assert general.elements.dropped_edges == 1 and fast.elements.dropped_edges == 0
    for field in ("corner_verts", "edges", "corner_edge", "corner_source", "point_source", "edge_source"):
        np.testing.assert_array_equal(getattr(fast.elements, field), getattr(general.elements, field), err_msg=field)
    simplex = fast.mesh
    fast_back = da.convert(simplex, da.TO_TRIANGLES, corner_edge=fast.corner_edge)
    loose_edge = PolygonMesh(simplex.points, simplex.corner_verts, simplex.face_offsets,
                             np.concatenate([simplex.edges, unjoined_pair(simplex.edges, simplex.corner_verts)]),
                             {k: v for k, v in simplex.attributes.items() if v.domain != "EDGE"})
    general_back = da.convert(loose_edge, da.TO_TRIANGLES, corner_edge=fast.corner_edge)
    assert general_back.elements.dropped_edges == 1 and fast_back.elements.dropped_edges == 0
    for field in ("corner_verts", "edges", "corner_edge", "corner_source", "point_source", "edge_source"):
        np.testing.assert_array_equal(getattr(fast_back.elements, field), getattr(general_back.elements, field),
                                      err_msg=field)
    assert_edges_consistent(fast_back.elements.corner_verts, fast_back.elements.face_offsets,
                            fast_back.elements.edges, fast_back.elements.corner_edge)


@pytest.mark.parametrize("values", [np.ones(40, dtype=bool), np.zeros(40, dtype=bool),
                                    np.full(40, 7, dtype=np.int32), np.arange(40, dtype=np.int32) % 3 == 0,
                                    np.arange(40, dtype=np.int32) % 5])
def test_gathered_majority_is_the_majority_of_the_gather(values):
    """The shortcut for constant values (no gather) gives what the gather and count give."""
    rng = np.random.default_rng(3)
    index = rng.integers(0, values.size, 120)
    offsets = np.concatenate([[0], np.sort(rng.choice(np.arange(1, 120), 29, replace=False)), [120]])
    expected = da.segment_majority(np.take(values, index), offsets)
    got = da.gathered_majority(values, index, offsets)
    assert got.dtype == expected.dtype
    np.testing.assert_array_equal(got, expected)


def test_constant_domain_bound_values_round_trip_and_stay_derived():
    """All-flat shading and one material (the usual case, the shortcut): the simplex mesh's own
    values are the constant, the exact ones ride as ``simplex:X``, and the way back restores them
    and drops the derived names again (no accumulation)."""
    V, F = icosphere(2)
    mesh = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)), attributes={
        "sharp_face": Attribute("FACE", "BOOLEAN", np.ones(len(F), dtype=bool)),
        "material_index": Attribute("FACE", "INT", np.full(len(F), 2, dtype=np.int32))})
    simplex = da.convert(mesh, da.TO_SIMPLEX)
    faces = simplex.mesh.domain_size("FACE")
    np.testing.assert_array_equal(simplex.mesh.attributes["sharp_face"].values, np.ones(faces, dtype=bool))
    np.testing.assert_array_equal(simplex.mesh.attributes["material_index"].values, np.full(faces, 2))
    again = back(simplex)
    assert_same_attributes(again.mesh.attributes, mesh.attributes)


@pytest.mark.parametrize("corruption", ["two corners swapped", "an edge listed twice", "an edge reversed",
                                        "two corners swapped beside a loose edge"])
def test_closed_way_back_refuses_corner_edges_that_disagree_with_the_faces(corruption):
    """The closed simplex path reads the caller's edges and corner edges nowhere but in the maps:
    a table that does not join each corner to the next is refused, not turned into edges no face
    has. An edge listed the other way round is the same edge: accepted, same result."""
    V, F = icosphere(2)
    forward = da.convert(PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F))), da.TO_SIMPLEX)
    simplex, corner_edge = forward.mesh, np.asarray(forward.corner_edge)
    reference = da.convert(simplex, da.TO_TRIANGLES, corner_edge=corner_edge)
    edges = np.array(simplex.edges)
    if corruption.startswith("two corners swapped"):
        corner_edge = corner_edge.copy()
        corner_edge[[0, 5]] = corner_edge[[5, 0]]
        if corruption.endswith("loose edge"):   # the general maps (not every edge has two corners)
            edges = np.concatenate([edges, [[0, 7]]])
    elif corruption == "an edge listed twice":
        edges[5] = edges[9]               # edge 5's corners now name an edge that is not theirs
    else:
        edges[5] = edges[5, ::-1]
    changed = PolygonMesh(simplex.points, simplex.corner_verts, simplex.face_offsets, edges,
                          {k: v for k, v in simplex.attributes.items() if v.domain != "EDGE"})
    if corruption == "an edge reversed":
        back = da.convert(changed, da.TO_TRIANGLES, corner_edge=corner_edge)
        for field in ("corner_verts", "corner_edge"):
            np.testing.assert_array_equal(getattr(back.elements, field), getattr(reference.elements, field))
        flipped = np.flatnonzero((back.elements.edges != reference.elements.edges).any(axis=1))
        assert flipped.tolist() == [5]    # the dual edge follows its edge's direction, nothing else moves
        np.testing.assert_array_equal(back.elements.edges[5], reference.elements.edges[5, ::-1])
        return
    with pytest.raises(da.MeshError, match="faces whose corner edges disagree with the corners' vertices") as info:
        da.convert(changed, da.TO_TRIANGLES, corner_edge=corner_edge)
    assert info.value.domain == "FACE" and len(info.value.indices) > 0
