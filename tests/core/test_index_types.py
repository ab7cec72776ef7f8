# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""int32 index arrays through the core (issue 12: Blender's readers give int32) and the arithmetic
triangle cycles of the half-edge pass: the same results as int64 input and materialised cycles."""

import numpy as np
import pytest

from simplex_dual.core import DualTopology, face_offsets_of_triangles, to_simplex, to_triangles
from simplex_dual.core.attributes import Attribute, PolygonMesh
from simplex_dual.core.dual_attributes import TO_SIMPLEX, TO_TRIANGLES, convert, element_index_type
from simplex_dual.core.errors import MeshError
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components
from simplex_dual.core.topology import (
    check_polygons,
    corner_cycles,
    corner_step,
    half_edges,
    next_in_faces,
    sorted_edges,
    twins_from_corner_edges,
)

MESHES = {"sphere": icosphere(2), "open": open_cap(3), "torus": torus_grid(12, 7), "two": two_components()}


def brute_twins(corner_verts, face_offsets):
    """Twin of every half-edge by a dict of directed edges (-1: no opposite half-edge)."""
    _, next_corner, _ = corner_cycles(face_offsets)
    directed = {(a, b): c for c, (a, b) in enumerate(zip(corner_verts.tolist(), corner_verts[next_corner].tolist()))}
    return np.array([directed.get((b, a), -1) for (a, b) in directed], dtype=np.int64)


def simplex_polygons():
    sm = to_simplex(*icosphere(1))
    return sm.corner_verts, sm.face_offsets


@pytest.mark.parametrize("name", sorted(MESHES))
def test_triangle_half_edges_build_no_cycles_and_give_them_on_demand(name):
    V, F = MESHES[name]
    offsets = face_offsets_of_triangles(len(F))
    he = half_edges(F.ravel(), offsets, len(V))
    assert he.all_triangles and he._cycles is None        # nothing (k,) beyond the twins was built
    np.testing.assert_array_equal(he.twin, brute_twins(F.ravel(), offsets))
    for got, expected in zip((he.face_of_corner, he.next_corner, he.prev_corner), corner_cycles(offsets)):
        np.testing.assert_array_equal(got, expected)


def test_polygon_half_edges_keep_the_cycles_they_built():
    cv, offsets = simplex_polygons()
    he = half_edges(cv, offsets, int(cv.max()) + 1)
    assert not he.all_triangles and he._cycles is not None
    np.testing.assert_array_equal(he.twin, brute_twins(cv, offsets))
    np.testing.assert_array_equal(he.prev_corner, corner_cycles(offsets)[2])


@pytest.mark.parametrize("polygons", ["triangles", "simplex"])
def test_next_in_faces_and_corner_step_are_the_cycle_gathers(polygons):
    if polygons == "triangles":
        F = icosphere(1)[1]
        cv, offsets = F.ravel(), face_offsets_of_triangles(len(F))
    else:
        cv, offsets = simplex_polygons()
    _, next_corner, prev_corner = corner_cycles(offsets)
    values = np.arange(cv.size) * 7 + 3                    # distinct values: a wrong column shows
    np.testing.assert_array_equal(next_in_faces(values, offsets), values[next_corner])
    np.testing.assert_array_equal(next_in_faces(values, offsets, step=-1), values[prev_corner])
    corners = np.array([0, 1, 2, cv.size - 1, cv.size // 2])
    np.testing.assert_array_equal(corner_step(corners, offsets), next_corner[corners])
    np.testing.assert_array_equal(corner_step(corners, offsets, step=-1), prev_corner[corners])


def test_closed_pairing_shortcut_refuses_what_the_general_pass_refuses():
    """Flipping one triangle of a closed sphere breaks the key pairs: the general pass must see it."""
    V, F = icosphere(1)
    F = F.copy()
    F[5] = F[5, ::-1]
    with pytest.raises(MeshError) as error:
        half_edges(F.ravel(), face_offsets_of_triangles(len(F)), len(V))
    assert error.value.kind == "inconsistent_orientation"
    he = half_edges(F.ravel(), face_offsets_of_triangles(len(F)), len(V), require_manifold=False)
    assert (he.twin[15:18] == -1).all() and (he.twin >= 0).sum() == he.twin.size - 6   # its 3 edges unpaired


def test_corner_edge_twins_find_an_edge_of_three_corners():
    """Every corner its edge's first or last: the shortcut's condition; a third corner breaks it."""
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    cv = F.ravel()
    _, edge_of_corner = sorted_edges(cv, face_offsets_of_triangles(3), 5)
    dst = cv[corner_cycles(face_offsets_of_triangles(3))[1]]
    with pytest.raises(MeshError) as error:
        twins_from_corner_edges(cv, dst, edge_of_corner.astype(np.int32))
    assert error.value.kind == "non_manifold_edges"
    np.testing.assert_array_equal(error.value.indices, [[0, 1]])


def test_check_polygons_keeps_int32_only_when_asked():
    cv, offsets = np.array([0, 1, 2, 2, 1, 3], np.int32), np.array([0, 3, 6], np.int32)
    kept, kept_offsets = check_polygons(cv, offsets, 4, widen=False)
    assert kept.dtype == kept_offsets.dtype == np.int32 and np.shares_memory(kept, cv)
    widened, _ = check_polygons(cv, offsets, 4)
    assert widened.dtype == np.int64
    assert check_polygons(cv.astype(np.uint16), offsets, 4, widen=False)[0].dtype == np.int64


@pytest.mark.parametrize("name", sorted(MESHES))
def test_int32_input_gives_the_int64_results(name):
    V, F = MESHES[name]
    sm64, sm32 = to_simplex(V, F), to_simplex(V, F.astype(np.int32))
    np.testing.assert_array_equal(sm32.points, sm64.points)
    np.testing.assert_array_equal(sm32.corner_verts, sm64.corner_verts)
    np.testing.assert_array_equal(sm32.topology.neighbours, sm64.topology.neighbours)
    tm64 = to_triangles(sm64.points, sm64.corner_verts, sm64.face_offsets, sm64.lead_face)
    tm32 = to_triangles(sm64.points, sm64.corner_verts.astype(np.int32), sm64.face_offsets.astype(np.int32),
                        sm64.lead_face)
    np.testing.assert_array_equal(tm32.vertices, tm64.vertices)
    np.testing.assert_array_equal(tm32.triangles, tm64.triangles)


@pytest.mark.parametrize("name", ["open", "sphere"])
def test_int32_source_arrays_convert_to_the_same_mesh_without_widening(name):
    """A Blender-like source (int32 faces, edges in their own order, corner edges): the maps are
    int32, and every array and attribute of the result equals the int64 source's."""
    V, F = MESHES[name]
    rng = np.random.default_rng(3)
    offsets = face_offsets_of_triangles(len(F))
    edges, edge_of_corner = sorted_edges(F.ravel(), offsets, len(V))
    order = rng.permutation(len(edges))
    edges, corner_edge = edges[order], np.argsort(order)[edge_of_corner]
    attributes = {"e": Attribute("EDGE", "FLOAT", rng.random(len(edges)).astype(np.float32)),
                  "c": Attribute("CORNER", "INT", np.arange(F.size, dtype=np.int32))}
    results = []
    for dtype in (np.int64, np.int32):
        mesh = PolygonMesh(V, F.ravel().astype(dtype), offsets.astype(dtype), edges.astype(dtype), attributes)
        results.append(convert(mesh, TO_SIMPLEX, corner_edge=corner_edge.astype(dtype)))
    wide, narrow = results
    elements = narrow.elements
    for array in (elements.edges, elements.corner_edge, elements.corner_source, elements.point_source,
                  elements.edge_source):
        assert array.dtype == np.int32
    for field in ("corner_verts", "face_offsets", "edges"):
        np.testing.assert_array_equal(getattr(narrow.mesh, field), getattr(wide.mesh, field))
    np.testing.assert_array_equal(narrow.corner_edge, wide.corner_edge)
    assert narrow.mesh.attributes.keys() == wide.mesh.attributes.keys()
    for key, attribute in wide.mesh.attributes.items():
        assert narrow.mesh.attributes[key].values.dtype == attribute.values.dtype, key
        np.testing.assert_array_equal(narrow.mesh.attributes[key].values, attribute.values, err_msg=key)
    back = convert(narrow.mesh, TO_TRIANGLES, corner_edge=narrow.corner_edge)
    np.testing.assert_array_equal(back.mesh.corner_verts, F.ravel())
    source_value = {tuple(sorted(e)): v for e, v in zip(edges.tolist(), attributes["e"].values.tolist())}
    back_values = [source_value[tuple(sorted(e))] for e in back.mesh.edges.tolist()]
    np.testing.assert_array_equal(back.mesh.attributes["e"].values, back_values)   # each edge kept its value


def test_element_maps_widen_past_int32():
    assert element_index_type(1000, 2 ** 30 // 3) == np.int32
    assert element_index_type(1000, 2 ** 31 // 3 + 1) == np.int64   # 3 x count must fit (corner arithmetic)


def test_topology_point_ids_are_int32_and_loose_renumbering_still_exact():
    V, F = icosphere(1)
    Vl = np.concatenate([V[:5], [[9.0, 9, 9]], V[5:]])       # a loose vertex at index 5
    Fl = np.where(F >= 5, F + 1, F).astype(np.int32)
    topology = DualTopology.from_triangles(Fl, len(Vl))
    assert topology.face_corner_verts.dtype == topology.neighbours.dtype == np.int32
    assert topology.dropped_vertices == 1
    np.testing.assert_array_equal(topology.source_vertex[topology.triangles], Fl)


def test_int32_edges_without_corner_edges_match_past_int32_keys():
    """Edge keys lo * n + hi pass 2**31 for n > 46,341 vertices: int32 inputs must not wrap."""
    n = 100_000
    F = np.array([[0, 1, n - 1], [1, 0, n - 2]], dtype=np.int32)
    V = np.zeros((n, 3))
    V[[0, 1, n - 1, n - 2]] = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0]]
    edges = np.array([[n - 2, 0], [1, n - 1], [0, 1], [n - 1, 0], [1, n - 2]], dtype=np.int32)
    result = convert(PolygonMesh(V, F.ravel(), np.array([0, 3, 6], np.int32), edges, {}), TO_SIMPLEX)
    expected = convert(PolygonMesh(V, F.ravel().astype(np.int64), np.array([0, 3, 6]), edges.astype(np.int64), {}),
                       TO_SIMPLEX)
    np.testing.assert_array_equal(result.corner_edge, expected.corner_edge)
    np.testing.assert_array_equal(result.elements.edge_source, expected.elements.edge_source)


@pytest.mark.parametrize("name", sorted(MESHES))
def test_corner_edge_twins_and_rings_are_int32_and_equal_the_sorted_pairing(name):
    """Twins paired from corner edges are int32 (first + last corner fits), and the ring walk runs
    in their type: the same twins and rings as the int64 sort pairing (a plausible bug: an int32
    sum that wraps, or a ring written in the wrong type's slots)."""
    from simplex_dual.core.topology import vertex_rings

    V, F = MESHES[name]
    cv = F.ravel().astype(np.int32)
    offsets = face_offsets_of_triangles(F.shape[0])
    _, edge_of_corner = sorted_edges(cv, offsets, V.shape[0])
    from_edges = half_edges(cv, offsets, V.shape[0], corner_edge=edge_of_corner.astype(np.int32))
    sorted_pairing = half_edges(cv.astype(np.int64), offsets, V.shape[0])
    assert from_edges.twin.dtype == np.int32 and sorted_pairing.twin.dtype == np.int64
    np.testing.assert_array_equal(from_edges.twin, sorted_pairing.twin)
    np.testing.assert_array_equal(from_edges.twin, brute_twins(cv, offsets))
    rings32, rings64 = vertex_rings(cv, from_edges, V.shape[0]), vertex_rings(cv, sorted_pairing, V.shape[0])
    assert rings32.ring.dtype == np.int32 and rings64.ring.dtype == np.int64
    for field in ("ring", "offsets", "valence", "is_boundary"):
        np.testing.assert_array_equal(getattr(rings32, field), getattr(rings64, field))
