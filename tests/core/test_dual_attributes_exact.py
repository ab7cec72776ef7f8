# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""core.dual_attributes pinned exactly on a mesh small enough to check by hand: two triangles
(an open square) and a loose vertex. Every element map of both directions, every helper rule,
the majority and vertex-group rules and the loose companions, value by value (checked against
the rules of the module docstring, not read off the code)."""

import dataclasses

import numpy as np
import pytest

from simplex_dual.core import dual_attributes as da
from simplex_dual.core.attributes import Attribute, PolygonMesh
from simplex_dual.core.generators import open_cap
from simplex_dual.core.topology import face_offsets_of_triangles

# vertex 2 is loose; triangles T0 = (0, 1, 3), T1 = (0, 3, 4) share the edge (3, 0)
POINTS = np.array([[0, 0, 0], [1, 0, 0], [9, 9, 9], [1, 1, 0], [0, 1, 0]], dtype=float)
TRIANGLES = np.array([[0, 1, 3], [0, 3, 4]])
EDGES = np.array([[0, 1], [1, 3], [3, 0], [3, 4], [4, 0]])


def square(**extra):
    """The mesh, each attribute naming its source element (POINT 10 v, FACE 100 (t + 1), CORNER 1000 + c,
    EDGE 50 + e), and ``extra`` attributes."""
    attributes = {"p": Attribute("POINT", "INT", np.arange(5, dtype=np.int32) * 10),
                  "f": Attribute("FACE", "INT", np.int32([100, 200])),
                  "c": Attribute("CORNER", "INT", np.arange(6, dtype=np.int32) + 1000),
                  "e": Attribute("EDGE", "INT", np.arange(5, dtype=np.int32) + 50), **extra}
    return PolygonMesh(POINTS, TRIANGLES.ravel(), face_offsets_of_triangles(2), EDGES, attributes)


def values(mesh, name):
    return np.asarray(mesh.attributes[name].values).tolist()


# Simplex points: 0, 1 the triangles; 2-5 the midpoints of the boundary edges (0,1), (1,3), (3,4),
# (4,0); 6-9 the corners of vertices 0, 1, 3, 4; 10 the loose point (vertex 2).
# Faces (vertices 0, 1, 3, 4): [corner, midpoint(e_out), triangles of the fan, midpoint(e_in)].
SIMPLEX_FACES = [[6, 2, 0, 1, 5], [7, 3, 0, 2], [8, 4, 1, 0, 3], [9, 5, 1, 4]]
SIMPLEX_EDGES = [[0, 2], [0, 3], [0, 1], [1, 4], [1, 5],                # the duals of edges 0-4, left triangle first
                 [6, 2], [2, 7], [7, 3], [3, 8], [8, 4], [4, 9], [9, 5], [5, 6]]  # corner-midpoint-corner


def test_to_simplex_maps_every_element_by_the_rules():
    dual = da.convert(square(), da.TO_SIMPLEX)
    mesh = dual.mesh
    faces = [mesh.corner_verts[a:b].tolist() for a, b in zip(mesh.face_offsets[:-1], mesh.face_offsets[1:])]
    assert faces == SIMPLEX_FACES and mesh.edges.tolist() == SIMPLEX_EDGES
    assert dual.corner_edge.tolist() == [5, 0, 2, 4, 12, 7, 1, 0, 6, 9, 3, 2, 1, 8, 11, 4, 3, 10]
    np.testing.assert_array_equal(mesh.points[10], POINTS[2])              # the loose vertex, where it was
    assert values(mesh, "p") == [0, 10, 30, 40]                            # POINT -> FACE
    assert values(mesh, "simplex:loose:p") == [0] * 10 + [20]              # ... and the loose point's value
    # FACE -> POINT: triangles, midpoints (their edge's triangle), corners (the fan's first triangle)
    assert values(mesh, "f") == [100, 200, 100, 100, 200, 200, 100, 100, 200, 200, 0]
    # CORNER -> CORNER: (face j, triangle i) <- (triangle i, vertex j); helpers: first or last triangle
    assert values(mesh, "c") == [1000, 1000, 1000, 1003, 1003, 1001, 1001, 1001, 1001,
                                 1004, 1004, 1004, 1002, 1002, 1005, 1005, 1005, 1005]
    assert values(mesh, "e") == [50, 51, 52, 53, 54, 50, 50, 51, 51, 53, 53, 54, 54]  # helper edges: their edge's
    assert values(mesh, da.ROLE) == [0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3]
    assert values(mesh, da.POINT_DUAL) == [0, 1, -1, -1, -1, -1, -1, -1, -1, -1, 2]
    assert values(mesh, da.FACE_DUAL) == [0, 1, 3, 4]
    assert values(mesh, da.LEAD_FACE)[2:] == [-1] * 9
    assert dual.notes == ["kept 1 loose vertices as loose points"]
    assert [dual.elements.size(d) for d in ("POINT", "EDGE", "FACE", "CORNER")] == [11, 13, 4, 18]


def test_domain_bound_names_majorities_and_vertex_groups():
    extra = {"material_index": Attribute("FACE", "INT", np.int32([2, 1])),
             "sharp_face": Attribute("FACE", "BOOLEAN", np.array([True, False])),
             "crease_vert": Attribute("POINT", "FLOAT", np.float32([0.5, 0.25, 0.75, 1, 0])),
             "Group": Attribute("POINT", "FLOAT", np.float32([0.0, 0.5, 0.25, 1.0, 0.75]))}
    dual = da.convert(square(**extra), da.TO_SIMPLEX, vertex_groups=["Group"])
    mesh = dual.mesh
    assert values(mesh, "material_index") == [1, 2, 1, 1]                  # ties go to the smaller value
    assert values(mesh, "sharp_face") == [False, True, False, False]
    assert values(mesh, "simplex:material_index") == [2, 1, 2, 2, 1, 1, 2, 2, 1, 1, 0]
    assert values(mesh, "simplex:sharp_face") == [True, False, True, True, False, False, True, True, False, False,
                                                  False]
    assert values(mesh, "simplex:crease_vert") == [0.5, 0.25, 1.0, 0.0] and "crease_vert" not in mesh.attributes
    assert values(mesh, "simplex:loose:simplex:crease_vert") == [0] * 10 + [0.75]
    assert values(mesh, "simplex:Group") == [0.0, 0.5, 1.0, 0.75]
    assert values(mesh, "simplex:loose:simplex:Group") == [0] * 10 + [0.25]
    # derived weights: triangle: its 3 vertices' mean; midpoint: its edge's 2; corner and loose point: the vertex's
    np.testing.assert_allclose(values(mesh, "Group"), [0.5, 1.75 / 3, 0.25, 0.75, 0.875, 0.375, 0.0, 0.5, 1.0,
                                                       0.75, 0.25], rtol=1e-6)
    assert (dual.vertex_groups, dual.stashed_groups) == (["Group"], ["Group"])
    back = da.convert(mesh, da.TO_TRIANGLES, corner_edge=dual.corner_edge, vertex_groups=dual.vertex_groups,
                      stashed_groups=dual.stashed_groups)
    for name, attribute in extra.items():
        assert back.mesh.attributes[name].domain == attribute.domain
        np.testing.assert_array_equal(back.mesh.attributes[name].values, attribute.values, err_msg=name)
    assert not any(name.startswith("simplex:") for name in back.mesh.attributes)
    assert (back.vertex_groups, back.stashed_groups) == (["Group"], [])


def test_to_triangles_restores_every_element_and_the_loose_vertex():
    dual = da.convert(square(), da.TO_SIMPLEX)
    back = da.convert(dual.mesh, da.TO_TRIANGLES, corner_edge=dual.corner_edge)
    mesh = back.mesh
    assert mesh.corner_verts.tolist() == TRIANGLES.ravel().tolist() and mesh.edges.tolist() == EDGES.tolist()
    np.testing.assert_array_equal(mesh.points[2], POINTS[2])
    assert values(mesh, "p") == [0, 10, 20, 30, 40] and values(mesh, "f") == [100, 200]
    assert values(mesh, "c") == list(range(1000, 1006)) and values(mesh, "e") == list(range(50, 55))
    assert values(mesh, da.POINT_DUAL) == [0, 1, 10, 2, 3] and values(mesh, da.FACE_DUAL) == [0, 1]
    el = back.elements
    assert el.face_source.tolist() == [0, 1] and el.loose_source.tolist() == [10]
    assert el.corner_source.tolist() == [2, 7, 12, 3, 11, 16]              # the simplex corners at p_0, p_1
    assert el.edge_source.tolist() == [0, 1, 2, 3, 4]                      # helper edges have one face: none
    assert back.notes == ["kept 1 loose vertices as loose points"]


def test_simplex_values_on_helpers_are_dropped_the_rest_kept_in_canonical_order():
    dual = da.convert(square(), da.TO_SIMPLEX)
    simplex = dual.mesh
    simplex.attributes = {"q": Attribute("POINT", "INT", np.arange(11, dtype=np.int32) * 7),
                          "k": Attribute("CORNER", "INT", np.arange(18, dtype=np.int32)),
                          "g": Attribute("FACE", "FLOAT", np.float32([0.5, 1.5, 2.5, 3.5])),
                          "d": Attribute("EDGE", "INT8", np.arange(13, dtype=np.int8))}
    back = da.convert(simplex, da.TO_TRIANGLES, corner_edge=dual.corner_edge)
    mesh = back.mesh
    assert values(mesh, "q") == [0, 7]                                     # triangle points only
    assert values(mesh, "k") == [2, 7, 12, 3, 11, 16]
    # no point_dual_index / face_dual_index recorded: canonical order, face duals then the loose vertex
    assert mesh.corner_verts.tolist() == [0, 1, 2, 0, 2, 3]
    np.testing.assert_array_equal(mesh.points[4], POINTS[2])
    assert values(mesh, "g") == [0.5, 1.5, 2.5, 3.5, 0.0]                  # the loose vertex: the default
    assert values(mesh, "d") == [0, 1, 2, 3, 4]
    assert "simplex:loose:q" not in simplex.attributes


@pytest.mark.parametrize("direction", [da.TO_SIMPLEX, da.TO_TRIANGLES])
def test_an_unknown_direction_is_refused(direction):
    mesh = square() if direction == da.TO_SIMPLEX else da.convert(square(), da.TO_SIMPLEX).mesh
    with pytest.raises(da.MeshError) as info:
        da.convert(mesh, direction.upper())
    assert info.value.kind == "bad_direction"
    assert str(info.value) == f"unknown direction {direction.upper()!r}; expected one of to_simplex, to_triangles"


def test_maps_are_the_same_without_the_topology_corner_table():
    """A DualTopology made elsewhere may not carry ``triangle_corners`` (from_simplex keeps it): the
    triangle corners' maps are then found from the faces alone, and must come out the same."""
    V, F = open_cap(2, 0.3)
    mesh = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)))
    for source in (square(), mesh):
        simplex = da.convert(source, da.TO_SIMPLEX)
        topology = da.convert(simplex.mesh, da.TO_TRIANGLES, corner_edge=simplex.corner_edge).elements.topology
        assert topology.triangle_corners is not None
        kept = da.dual_elements(topology, da.TO_TRIANGLES, None, simplex.mesh.edges, simplex.corner_edge)
        bare = dataclasses.replace(topology, triangle_corners=None)
        again = da.dual_elements(bare, da.TO_TRIANGLES, None, simplex.mesh.edges, simplex.corner_edge)
        for name in ("corner_source", "corner_edge", "edges", "point_source", "edge_source"):
            np.testing.assert_array_equal(getattr(again, name), getattr(kept, name), err_msg=name)
    assert kept.corner_source.size == 3 * len(F)


def test_the_way_back_has_every_corner_real_and_closed_meshes_too():
    from simplex_dual.core.generators import icosphere
    V, F = icosphere(1)
    closed = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)))
    for source in (square(), closed):
        simplex = da.convert(source, da.TO_SIMPLEX)
        back = da.convert(simplex.mesh, da.TO_TRIANGLES, corner_edge=simplex.corner_edge)
        assert back.elements.real_corners.tolist() == [True] * source.corner_verts.size
        np.testing.assert_array_equal(back.mesh.corner_verts, source.corner_verts)
        topology = back.elements.topology
        kept = da.dual_elements(topology, da.TO_TRIANGLES, None, simplex.mesh.edges, simplex.corner_edge)
        bare = da.dual_elements(dataclasses.replace(topology, triangle_corners=None), da.TO_TRIANGLES, None,
                                simplex.mesh.edges, simplex.corner_edge)
        for name in ("corner_source", "corner_edge", "edges", "edge_source"):
            np.testing.assert_array_equal(getattr(bare, name), getattr(kept, name), err_msg=name)


def test_missing_edges_are_refused_naming_the_faces():
    for edges, faces in ((np.zeros((0, 2), dtype=np.int64), "(2: 0, 1)"), (EDGES[[0, 1, 2, 3]], "(1: 1)")):
        mesh = PolygonMesh(POINTS, TRIANGLES.ravel(), face_offsets_of_triangles(2), edges)
        with pytest.raises(da.MeshError) as info:
            da.convert(mesh, da.TO_SIMPLEX)
        assert (info.value.kind, info.value.domain) == ("malformed", "FACE")
        assert str(info.value) == f"faces whose edges are missing from the edge list {faces}"


def test_a_name_and_its_stash_trade_places():
    """X beside simplex:X that is no derived value: the dual gets simplex:X's values as X and X's as simplex:X,
    even when X happens to equal what a rule would derive."""
    # foo is what a vertex group's rule would derive from simplex:foo (the mean of the faces around)
    swap = {"foo": Attribute("POINT", "FLOAT", np.float32([2, 1, 0, 2, 3])),
            "simplex:foo": Attribute("FACE", "FLOAT", np.float32([1, 3]))}
    mesh = da.convert(square(**swap), da.TO_SIMPLEX).mesh
    assert values(mesh, "foo") == [1, 3, 1, 1, 3, 3, 1, 1, 3, 3, 0]                # FACE -> POINT, by the rules
    assert values(mesh, "simplex:foo") == [2, 1, 2, 3]                              # POINT -> FACE
    simplex = da.convert(square(), da.TO_SIMPLEX).mesh
    faces = len(simplex.face_offsets) - 1
    simplex.attributes["bar"] = Attribute("FACE", "INT", np.int32([1, 1, 1, 2]))  # the majority rule's values
    simplex.attributes["simplex:bar"] = Attribute("POINT", "INT", np.int32([1, 2] + [0] * 9))
    back = da.convert(simplex, da.TO_TRIANGLES)
    assert faces == 4 and values(back.mesh, "bar") == [1, 2] and "simplex:bar" in back.mesh.attributes


def test_shape_keys_follow_the_method_w_and_refinement():
    from simplex_dual.core import DualTopology, simplex_points, triangulation_points
    from simplex_dual.core.refine import refine_simplex, refine_triangulation
    V, F = open_cap(2, 0.3)
    key = V + np.array([0.0, 0.0, 0.05]) * V[:, :1]
    mesh = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)))
    topology = DualTopology.from_triangles(F, len(V))
    for refine in (0, 2):
        simplex = da.convert(mesh, da.TO_SIMPLEX, w=0.3, shapes={"Key": key}, refine=refine)
        expected = (simplex_points(key, topology, w=0.3) if not refine
                    else refine_simplex(key, topology, iterations=refine, w=0.3)[0])
        np.testing.assert_allclose(simplex.shapes["Key"], expected, rtol=0, atol=1e-12)
        own = (simplex_points(V, topology, w=0.3) if not refine
               else refine_simplex(V, topology, iterations=refine, w=0.3)[0])
        np.testing.assert_allclose(simplex.mesh.points, own, rtol=0, atol=1e-12)   # the mesh's own positions too
        back = da.convert(simplex.mesh, da.TO_TRIANGLES, w=0.3, sharpen=0.4, corner_edge=simplex.corner_edge,
                          shapes={"Key": simplex.shapes["Key"]}, refine=refine)
        top = back.elements.topology
        P = simplex.shapes["Key"]
        expected = (triangulation_points(P, top, w=0.3, sharpen=0.4) if not refine
                    else refine_triangulation(P, top, iterations=refine, w=0.3, sharpen=0.4)[0])
        np.testing.assert_allclose(back.shapes["Key"], expected, rtol=0, atol=1e-12)


def test_a_vertex_group_zero_at_the_loose_vertex_needs_no_companion_and_comes_back():
    group = {"Group": Attribute("POINT", "FLOAT", np.float32([0.5, 0.25, 0.0, 1.0, 0.75]))}
    dual = da.convert(square(**group), da.TO_SIMPLEX, vertex_groups=["Group"])
    assert "simplex:loose:simplex:Group" not in dual.mesh.attributes
    back = da.convert(dual.mesh, da.TO_TRIANGLES, corner_edge=dual.corner_edge, vertex_groups=dual.vertex_groups,
                      stashed_groups=dual.stashed_groups)
    assert values(back.mesh, "Group") == [0.5, 0.25, 0.0, 1.0, 0.75]
    assert not any(name.startswith("simplex:") for name in back.mesh.attributes)   # the derived one was dropped


def test_a_vertex_group_of_a_simplex_mesh_gets_its_triangulation_weights_by_the_rule():
    """No stash: a triangulation vertex takes the mean of its face's triangle points (helpers
    left out), the loose vertex its loose point's weight; closed meshes average every corner."""
    dual = da.convert(square(), da.TO_SIMPLEX)
    simplex = dual.mesh
    simplex.attributes = {**simplex.attributes,
                          "G": Attribute("POINT", "FLOAT", np.float32([0.5, 0.25] + [9.0] * 8 + [0.75]))}
    back = da.convert(simplex, da.TO_TRIANGLES, corner_edge=dual.corner_edge, vertex_groups=["G"])
    np.testing.assert_allclose(values(back.mesh, "G"), [0.375, 0.5, 0.75, 0.375, 0.25], rtol=1e-7)
    assert values(back.mesh, "simplex:G") == [0.5, 0.25] and back.stashed_groups == ["G"]
    from simplex_dual.core.generators import icosphere
    V, F = icosphere(0)
    closed = da.convert(PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F))), da.TO_SIMPLEX)
    weights = np.arange(len(F), dtype=np.float32)
    closed.mesh.attributes = {**closed.mesh.attributes, "G": Attribute("POINT", "FLOAT", weights)}
    back = da.convert(closed.mesh, da.TO_TRIANGLES, corner_edge=closed.corner_edge, vertex_groups=["G"])
    mesh = closed.mesh
    expected = [weights[mesh.corner_verts[a:b]].mean() for a, b in zip(mesh.face_offsets[:-1], mesh.face_offsets[1:])]
    np.testing.assert_allclose(values(back.mesh, "G"), expected, rtol=1e-6)


def test_identity_maps_are_recognised_exactly():
    el = da.convert(square(), da.TO_SIMPLEX).elements

    def elements(faces, loose=0):
        return dataclasses.replace(el, face_source=np.asarray(faces), loose_points=np.arange(loose), _identity={})

    assert elements([0, 1, 2, 3]).is_identity("FACE", 4)
    assert elements([]).is_identity("FACE", 0)
    for faces, n, loose in (([0, 1, 2], 4, 0), ([0, 2, 1, 3], 4, 0), ([1, 2, 3, 4], 4, 0), ([0, 1, 2, 4], 4, 0),
                            ([0, 1, 3, 3], 4, 0), ([0, 1, 2, 3], 4, 1), ([0, 0, 1, 3], 4, 0)):
        assert not elements(faces, loose).is_identity("FACE", n), (faces, n, loose)
    assert not el.is_identity("FACE", 5) and el.is_identity("FACE", 5) is False       # cached: the same answer


def test_constant_values_shortcut_the_majority_exactly():
    assert da.constant_value(np.array([True, True])) is not None and da.constant_value(np.array([True, True]))
    assert da.constant_value(np.array([False, True])) is None
    assert da.constant_value(np.array([3, 3, 3])) == 3 and da.constant_value(np.array([3, 4])) is None
    assert da.constant_value(np.zeros(0)) is None and da.constant_value(np.zeros((2, 2))) is None
    assert da.constant_value(np.array([7])) == 7


def test_segment_majority_on_every_path_exactly():
    offsets = np.array([0, 3, 5, 9])
    assert da.segment_majority(np.zeros(0, np.int32), np.array([0])).tolist() == []
    assert da.segment_majority(np.int32([7]), np.array([0, 1])).tolist() == [7]
    assert da.segment_majority(np.int32([4, 4, 4, 4, 4, 4, 4, 4, 4]), offsets).tolist() == [4, 4, 4]
    two = np.int32([5, 9, 9, 5, 9, 5, 5, 9, 9])                   # two values far apart
    assert da.segment_majority(two, offsets).tolist() == [9, 5, 5]  # 2:1, tie, 2:2 tie -> smaller
    counted = np.array([True, True, False, True, True, True, True, True, False])
    assert da.segment_majority(two, offsets, counted).tolist() == [5, 5, 5]
    flags = two == 9
    assert da.segment_majority(flags, offsets, counted).tolist() == [False, False, False]
    assert da.segment_majority(flags, offsets).tolist() == [True, False, False]
    sparse = np.int32([0, 100, 100, 200, 200, 0, 100, 200, 200])   # few values, a wide range
    assert da.segment_majority(sparse, offsets).tolist() == [100, 200, 200]
    many = np.int32([3, 40, 40, 90, 70, 5, 5, 60, 60])            # many values (beyond FEW_VALUES), sorted path
    wide = np.concatenate([many, np.arange(1000, 1040, dtype=np.int32)])
    wide_offsets = np.array([0, 3, 5, 9, 49])
    assert da.segment_majority(wide, wide_offsets).tolist() == [40, 70, 5, 1000]
    keep = np.ones(wide.size, dtype=bool)
    keep[[1, 5]] = False                                           # drop a 40 and a 5
    assert da.segment_majority(wide, wide_offsets, keep).tolist() == [3, 70, 60, 1000]


def test_to_simplex_maps_are_the_same_without_the_topology_corner_positions():
    """A DualTopology not made by from_triangles may lack ``corner_position``: the maps are then
    found by comparing each triangle's corners with the face's vertex, and must come out the same."""
    from simplex_dual.core.generators import icosphere
    V, F = open_cap(2, 0.3)
    W, G = icosphere(1)
    sources = [(square(), EDGES), (PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F))), None),
               (PolygonMesh(W, G.ravel(), face_offsets_of_triangles(len(G))), None)]
    for source, edges in sources:
        elements = da.convert(source, da.TO_SIMPLEX).elements
        topology = elements.topology
        assert getattr(topology, "corner_position", None) is not None
        bare = dataclasses.replace(topology, corner_position=None)
        again = da.dual_elements(bare, da.TO_SIMPLEX, len(source.points), edges)
        for name in ("corner_source", "corner_edge", "edges", "point_source", "edge_source", "real_corners"):
            np.testing.assert_array_equal(getattr(again, name), getattr(elements, name), err_msg=name)
    el = da.convert(square(), da.TO_SIMPLEX).elements
    assert el.point_source[10] == -1 and el.point_gather[10] == 0 and el.loose_source.tolist() == [2]


def test_conversion_refusals_and_float32_positions():
    V, F = open_cap(2, 0.3)
    quads = PolygonMesh(POINTS[:4], np.arange(8) % 4, np.array([0, 3, 8]))
    with pytest.raises(da.MeshError) as info:
        da.convert(quads, da.TO_SIMPLEX)
    assert (info.value.kind, info.value.domain, str(info.value)) == (
        "not_triangles", "FACE", "faces that are not triangles (triangulate them first) (1: 1)")
    with pytest.raises(da.MeshError) as info:
        da.convert(square(), da.TO_SIMPLEX, shapes={"Key": POINTS[:4]})
    assert info.value.kind == "bad_points"
    with pytest.raises(da.MeshError) as info:
        da.convert(square(), da.TO_SIMPLEX, shapes={"Key": np.concatenate([POINTS, POINTS[:1]])})
    assert (info.value.kind, str(info.value)) == ("bad_points", "shape key 'Key' has 6 points, the mesh 5")
    single = PolygonMesh(V.astype(np.float32), F.ravel(), face_offsets_of_triangles(len(F)))
    assert da.convert(single, da.TO_SIMPLEX).mesh.points.dtype == np.float32     # Blender's own precision kept


def test_dual_elements_arguments_and_refusals():
    simplex = da.convert(square(), da.TO_SIMPLEX)
    topology = simplex.elements.topology
    with pytest.raises(da.MeshError) as info:
        da.dual_elements(topology, "sideways", 5)
    assert (info.value.kind, str(info.value)) == (
        "bad_direction", "unknown direction 'sideways'; expected one of to_simplex, to_triangles")
    last_loose = PolygonMesh(np.concatenate([POINTS, [[7.0, 7.0, 7.0]]]), TRIANGLES.ravel(), face_offsets_of_triangles(2))
    top = da.convert(last_loose, da.TO_SIMPLEX).elements.topology
    assert da.dual_elements(top, da.TO_SIMPLEX, 6).loose_source.tolist() == [2, 5]
    assert da.dual_elements(top, da.TO_SIMPLEX).loose_source.tolist() == [2]      # none given: up to the last used
    for corner_edge in (np.arange(5), np.array([0, 1, 2, 2, 3, 5])):
        with pytest.raises(da.MeshError) as info:
            da.dual_elements(topology, da.TO_SIMPLEX, 5, EDGES, corner_edge)
        assert (info.value.kind, info.value.domain, str(info.value)) == (
            "malformed", "EDGE", "expected 6 corner edge indices into 5 edges")
    for name in (da.POINT_DUAL, da.FACE_DUAL, da.ROLE, da.LEAD_FACE):
        assert simplex.mesh.attributes[name].values.dtype == np.int32, name
    back = da.convert(simplex.mesh, da.TO_TRIANGLES, corner_edge=simplex.corner_edge)
    for name in (da.POINT_DUAL, da.FACE_DUAL):
        assert back.mesh.attributes[name].values.dtype == np.int32, name


def test_corner_edges_are_matched_by_int64_keys_even_for_int32_input():
    """int32 vertex ids whose key ``low * n + high`` passes 2**31: still matched exactly; a corner
    whose edge is missing and sorts after every listed one is refused like any other."""
    n = 50_001
    corner_verts, offsets = np.int32([0, 49_999, 50_000]), np.array([0, 3])
    edges = np.int32([[50_000, 0], [0, 49_999], [49_999, 50_000]])
    assert da.corner_edges_from(corner_verts, offsets, edges, n).tolist() == [1, 2, 0]
    with pytest.raises(da.MeshError) as info:
        da.corner_edges_from(corner_verts, offsets, edges[:2], n)       # the largest key is the missing one
    assert str(info.value) == "faces whose edges are missing from the edge list (1: 0)"
    assert da.element_index_type(715_827_882) is np.int32              # 3 n < 2**31: corner arithmetic fits
    assert da.element_index_type(5, 715_827_883) is np.int64
    first, last = da.edge_corner_pair(np.int32([0, 2, 2, 1]), 4, np.int32)
    assert (first.tolist(), last.tolist()) == ([0, 3, 1, -1], [0, 3, 2, -1])
    assert first.dtype == last.dtype == np.int32


def test_two_valued_segments_are_recognised_exactly():
    assert da.distinct_count_is_two(np.int32([5, 9, 9, 5]), 5, 9)
    assert da.distinct_count_is_two(np.int32([3, 4]), 3, 4)
    assert not da.distinct_count_is_two(np.int32([5, 6, 9]), 5, 9)
    assert not da.distinct_count_is_two(np.int32([-1, 0, 2]), -1, 2)


@pytest.mark.parametrize("loose_edges", [1, 2])
def test_loose_edges_listed_first_are_dropped_both_ways(loose_edges):
    """Edges in no face, listed before the others: every edge index after them shifts, and both
    directions must map through the kept edges (the corner edges and EDGE values of the dual)."""
    loose = [[2, 1], [2, 0]][:loose_edges]
    source = square()
    source.edges = np.array(loose + EDGES.tolist())
    source.attributes["e"] = Attribute("EDGE", "INT", np.arange(5 + loose_edges, dtype=np.int32) + 50)
    dual = da.convert(source, da.TO_SIMPLEX)
    plain = da.convert(square(), da.TO_SIMPLEX)
    assert dual.mesh.edges.tolist() == SIMPLEX_EDGES
    assert dual.corner_edge.tolist() == plain.corner_edge.tolist()
    assert values(dual.mesh, "e") == [v + loose_edges for v in values(plain.mesh, "e")]
    assert dual.notes == ["kept 1 loose vertices as loose points", f"dropped {loose_edges} loose edges"]
    # the simplex mesh with loose edges (from its loose point 10) before its own
    simplex = plain.mesh
    simplex.edges = np.array([[10, 0], [10, 1]][:loose_edges] + SIMPLEX_EDGES)
    simplex.attributes = {name: a for name, a in simplex.attributes.items() if a.domain != "EDGE"}
    simplex.attributes["d"] = Attribute("EDGE", "INT", np.arange(13 + loose_edges, dtype=np.int32))
    back = da.convert(simplex, da.TO_TRIANGLES, corner_edge=plain.corner_edge + loose_edges)
    fresh = da.convert(square(), da.TO_SIMPLEX)   # plain.mesh's edges were just replaced: its own corner edges no longer fit
    reference = da.convert(fresh.mesh, da.TO_TRIANGLES, corner_edge=fresh.corner_edge)
    assert back.mesh.edges.tolist() == EDGES.tolist()
    assert back.corner_edge.tolist() == reference.corner_edge.tolist()
    assert values(back.mesh, "d") == [loose_edges + e for e in range(5)]
    assert back.notes == ["kept 1 loose vertices as loose points", f"dropped {loose_edges} loose edges"]


def test_recorded_vertex_order_is_used_only_when_it_is_a_permutation():
    simplex = da.convert(square(), da.TO_SIMPLEX).mesh
    elements = da.convert(simplex, da.TO_TRIANGLES).elements
    recorded = {name: simplex.attributes[name] for name in (da.FACE_DUAL, da.POINT_DUAL)}
    assert da.recorded_point_slots(recorded, elements).tolist() == [0, 1, 3, 4, 2]
    assert da.recorded_point_slots({da.FACE_DUAL: recorded[da.FACE_DUAL]}, elements) is None   # loose: no record
    for faces in ([-1, 1, 3, 4], [0, 0, 3, 4]):                         # negative, repeated
        bad = {**recorded, da.FACE_DUAL: Attribute("FACE", "INT", np.int32(faces))}
        assert da.recorded_point_slots(bad, elements) is None, faces
    del simplex.attributes[da.POINT_DUAL]
    assert da.convert(simplex, da.TO_TRIANGLES).mesh.corner_verts.tolist() == [0, 1, 2, 0, 2, 3]   # canonical


def test_identity_pairings_share_the_values_and_closed_loose_points_gather_at_zero():
    from simplex_dual.core.generators import icosphere
    V, F = icosphere(0)
    p = np.arange(12, dtype=np.int32)
    closed = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)), attributes={"p": Attribute("POINT", "INT", p)})
    simplex = da.convert(closed, da.TO_SIMPLEX)
    assert simplex.mesh.attributes["p"].values is p                   # POINT -> FACE, vertex j is face j
    g = np.arange(12, dtype=np.float32)
    simplex.mesh.attributes["g"] = Attribute("FACE", "FLOAT", g)
    back = da.convert(simplex.mesh, da.TO_TRIANGLES, corner_edge=simplex.corner_edge)
    assert back.mesh.attributes["g"].values is g                      # FACE -> POINT, face j is vertex j
    assert back.elements.real_corners.dtype == np.bool_
    loose = PolygonMesh(np.concatenate([V, [[5.0, 5.0, 5.0]]]), F.ravel(), face_offsets_of_triangles(len(F)))
    elements = da.convert(loose, da.TO_SIMPLEX).elements
    assert elements.point_source.tolist() == list(range(20)) + [-1]
    assert elements.point_gather.tolist() == list(range(20)) + [0]
    open_back = da.convert(da.convert(square(), da.TO_SIMPLEX).mesh, da.TO_TRIANGLES).elements
    assert open_back.real_corners.dtype == np.bool_


def test_a_majority_name_on_simplex_faces_gets_triangle_values_by_majority():
    """material_index on a simplex mesh's faces (no stash): the triangulation holds it exactly as
    simplex:material_index on its vertices, and its own is the majority of each triangle's three."""
    simplex = da.convert(square(), da.TO_SIMPLEX).mesh
    simplex.attributes["material_index"] = Attribute("FACE", "INT", np.int32([5, 7, 7, 5]))   # vertices 0, 1, 3, 4
    back = da.convert(simplex, da.TO_TRIANGLES).mesh
    assert values(back, "simplex:material_index") == [5, 7, 0, 7, 5]
    assert values(back, "material_index") == [7, 5]                    # (0, 1, 3): 5 7 7; (0, 3, 4): 5 7 5


def test_derived_weights_are_float64_means_rounded_once_and_edits_beyond_1e_6_count():
    weights = np.float32([0.1, 0.2, 0.0, 0.05, 1.0])
    dual = da.convert(square(Group=Attribute("POINT", "FLOAT", weights)), da.TO_SIMPLEX, vertex_groups=["Group"])
    mean = np.float32((np.float64(weights[0]) + np.float64(weights[1]) + np.float64(weights[3])) / 3)
    assert mean != (weights[0] + weights[1] + weights[3]) / np.float32(3)   # float32 sums round differently
    assert dual.mesh.attributes["Group"].values[0] == mean
    # triangle point 1 derives (0.1 + 0.05 + 1) / 3; 3e-6 more is an edit (the tolerance is 1e-6, absolute)
    simplex = dual.mesh
    edited = np.array(simplex.attributes["Group"].values)
    edited[1] += np.float32(3e-6)
    simplex.attributes = {**simplex.attributes, "Group": Attribute("POINT", "FLOAT", edited)}
    back = da.convert(simplex, da.TO_TRIANGLES, corner_edge=dual.corner_edge, vertex_groups=dual.vertex_groups,
                      stashed_groups=dual.stashed_groups)
    assert values(back.mesh, "Group") == weights.tolist()
    assert values(back.mesh, "simplex:Group") == edited[:2].tolist() and back.stashed_groups == ["Group"]


def test_taken_names_and_stashes_that_are_no_vertex_groups():
    taken = {"simplex:point_dual_index": Attribute("POINT", "INT", np.int32([1, 2, 0, 3, 4])),
             "simplex:A": Attribute("POINT", "FLOAT", np.float32([1, 2, 0, 3, 4])),   # a group's stash on points
             "simplex:B": Attribute("FACE", "INT", np.int32([1, 2]))}                 # an INT stash
    dual = da.convert(square(**taken), da.TO_SIMPLEX, stashed_groups=["A", "B"])
    assert dual.notes == ["attribute 'point_dual_index' left out (its name is taken)",
                          "kept 1 loose vertices as loose points"]
    assert values(dual.mesh, da.POINT_DUAL) == [0, 1, -1, -1, -1, -1, -1, -1, -1, -1, 2]
    assert (dual.mesh.attributes["A"].domain, dual.mesh.attributes["B"].domain) == ("FACE", "POINT")
    assert dual.vertex_groups == [] and dual.stashed_groups == []


def test_the_basis_key_is_the_meshs_own_positions_and_refinement_reaches_both_ways():
    from simplex_dual.core.dual import to_triangles
    from simplex_dual.core.dual_geometry import CENTER_OF_MASS
    from simplex_dual.core.refine import refine_simplex, refine_triangulation
    V, F = open_cap(2, 0.3)
    single = PolygonMesh(V.astype(np.float32), F.ravel(), face_offsets_of_triangles(len(F)))
    dual = da.convert(single, da.TO_SIMPLEX, shapes={"Basis": single.points})
    assert dual.shapes["Basis"].dtype == np.float32                    # not recomputed in float64
    np.testing.assert_array_equal(dual.shapes["Basis"], dual.mesh.points)
    mesh = PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F)))
    key = V + np.array([0.0, 0.0, 0.05]) * V[:, :1]
    simplex = da.convert(mesh, da.TO_SIMPLEX, method=CENTER_OF_MASS, shapes={"Key": key}, refine=1)
    topology = simplex.elements.topology
    np.testing.assert_allclose(simplex.shapes["Key"], refine_simplex(key, topology, iterations=1,
                                                                     method=CENTER_OF_MASS)[0], rtol=0, atol=1e-12)
    back = da.convert(simplex.mesh, da.TO_TRIANGLES, method=CENTER_OF_MASS, corner_edge=simplex.corner_edge,
                      shapes={"Key": simplex.shapes["Key"]}, refine=1)
    P = simplex.shapes["Key"]
    expected = refine_triangulation(P, back.elements.topology, iterations=1, method=CENTER_OF_MASS)[0]
    np.testing.assert_allclose(back.shapes["Key"], expected, rtol=0, atol=1e-12)
    own = to_triangles(simplex.mesh.points, simplex.mesh.corner_verts, simplex.mesh.face_offsets,
                       method=CENTER_OF_MASS, refine=1).vertices
    unrefined = to_triangles(simplex.mesh.points, simplex.mesh.corner_verts, simplex.mesh.face_offsets,
                             method=CENTER_OF_MASS).vertices
    np.testing.assert_allclose(back.mesh.points, own, rtol=0, atol=1e-12)
    assert np.abs(own - unrefined).max() > 1e-6                        # the refinement moved them
