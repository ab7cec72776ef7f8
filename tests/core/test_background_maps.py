# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The element maps built beside the points (core.dual_attributes.in_background): the same
conversions as one after the other, and the same errors first."""

import numpy as np
import pytest

from simplex_dual.core import dual_attributes
from simplex_dual.core.attributes import Attribute, PolygonMesh
from simplex_dual.core.dual_attributes import TO_SIMPLEX, TO_TRIANGLES, convert, in_background
from simplex_dual.core.errors import MeshError
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components
from simplex_dual.core.topology import face_offsets_of_triangles, sorted_edges

MESHES = {"sphere": icosphere(3), "open": open_cap(4), "torus": torus_grid(16, 9), "two": two_components()}


def triangle_mesh(name, dtype=np.float32):
    V, F = MESHES[name]
    cv = F.ravel().astype(np.int32)
    offsets = face_offsets_of_triangles(F.shape[0])
    edges, corner_edge = sorted_edges(cv, offsets, V.shape[0])
    rng = np.random.default_rng(2)
    attributes = {"weight": Attribute("POINT", "FLOAT", rng.random(V.shape[0]).astype(np.float32)),
                  "UVMap": Attribute("CORNER", "FLOAT2", rng.random((cv.size, 2)).astype(np.float32))}
    return PolygonMesh(V.astype(dtype), cv, offsets, edges.astype(np.int32), attributes), corner_edge.astype(np.int32)


def simplex_mesh(name, dtype=np.float32):
    mesh, corner_edge = triangle_mesh(name, dtype)
    dual = convert(mesh, TO_SIMPLEX, corner_edge=corner_edge)
    return dual.mesh, dual.corner_edge


def assert_same_dual(a, b):
    for field in ("points", "corner_verts", "face_offsets", "edges"):
        left, right = np.asarray(getattr(a.mesh, field)), np.asarray(getattr(b.mesh, field))
        assert left.dtype == right.dtype
        np.testing.assert_array_equal(left, right)
    np.testing.assert_array_equal(a.corner_edge, b.corner_edge)
    assert a.mesh.attributes.keys() == b.mesh.attributes.keys()
    for name, attribute in a.mesh.attributes.items():
        np.testing.assert_array_equal(attribute.values, b.mesh.attributes[name].values)


def one_core(monkeypatch):
    monkeypatch.setattr(dual_attributes, "second_core", lambda: False)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("name", sorted(MESHES))
def test_maps_beside_the_points_give_the_sequential_conversion(name, dtype, monkeypatch):
    monkeypatch.setattr(dual_attributes, "second_core", lambda: True)
    forward_mesh, forward_edges = triangle_mesh(name, dtype)
    back_mesh, back_edges = simplex_mesh(name, dtype)
    threaded = [convert(forward_mesh, TO_SIMPLEX, corner_edge=forward_edges, parallel=True),
                convert(back_mesh, TO_TRIANGLES, corner_edge=back_edges, parallel=True)]
    sequential = [convert(forward_mesh, TO_SIMPLEX, corner_edge=forward_edges),
                  convert(back_mesh, TO_TRIANGLES, corner_edge=back_edges)]
    one_core(monkeypatch)
    one_core_asked = [convert(forward_mesh, TO_SIMPLEX, corner_edge=forward_edges, parallel=True),
                      convert(back_mesh, TO_TRIANGLES, corner_edge=back_edges, parallel=True)]
    for a, b, c in zip(threaded, sequential, one_core_asked):
        assert_same_dual(a, b)
        assert_same_dual(c, b)


def test_the_background_error_is_raised_by_the_result(monkeypatch):
    """Wrong corner edges are refused by the maps (the background work): the same MeshError,
    naming the same faces, with and without the thread."""
    errors = []
    for threads in (True, False):
        monkeypatch.setattr(dual_attributes, "second_core", lambda threads=threads: threads)
        mesh, corner_edge = simplex_mesh("sphere")
        wrong = corner_edge.copy()
        wrong[[4, 40]] = wrong[[40, 4]]
        with pytest.raises(MeshError) as error:
            convert(mesh, TO_TRIANGLES, corner_edge=wrong, parallel=True)
        errors.append((error.value.kind, str(error.value), error.value.indices.tolist()))
    assert errors[0] == errors[1]
    assert errors[0][0] == "malformed" and errors[0][2]


@pytest.mark.parametrize("threads", [True, False])
def test_the_points_error_comes_before_the_maps_error(threads, monkeypatch):
    """A NaN point (refused by the points) and wrong corner edges (by the maps): the points' refusal
    is reported, as when the maps are built after the points."""
    monkeypatch.setattr(dual_attributes, "second_core", lambda: threads)
    mesh, corner_edge = simplex_mesh("torus")
    wrong = corner_edge.copy()
    wrong[[4, 40]] = wrong[[40, 4]]
    with pytest.raises(MeshError) as error:      # the maps alone refuse these corner edges
        convert(mesh, TO_TRIANGLES, corner_edge=wrong)
    assert error.value.kind == "malformed"
    mesh.points[7] = np.nan
    with pytest.raises(MeshError) as error:
        convert(mesh, TO_TRIANGLES, corner_edge=wrong, parallel=True)
    assert error.value.kind != "malformed" and "points" in str(error.value)


def test_in_background_hands_back_the_value_or_the_error_once_asked(monkeypatch):
    for threads in (True, False):
        monkeypatch.setattr(dual_attributes, "second_core", lambda threads=threads: threads)
        calls = []
        result = in_background(lambda x, calls=calls: calls.append(x) or 2 * x, 21)
        if not threads:
            assert calls == []                                  # one core: made when asked for
        assert result() == 42 and calls == [21]
        failing = in_background(lambda: 1 / 0)
        with pytest.raises(ZeroDivisionError):
            failing()


def with_loose_vertex(mesh):
    """``mesh`` with one more vertex that no triangle uses (the topology drops it: the frame moves)."""
    points = np.concatenate([mesh.points, mesh.points[:1] + 5.0])
    attributes = dict(mesh.attributes)
    attributes["weight"] = Attribute("POINT", "FLOAT", np.append(attributes["weight"].values, np.float32(0.5)))
    return PolygonMesh(points, mesh.corner_verts, mesh.face_offsets, mesh.edges, attributes)


@pytest.mark.parametrize("method, refine", [("tangent_planes", 0), ("tangent_planes", 1), ("center_of_mass", 0)])
@pytest.mark.parametrize("loose", [False, True])
def test_normals_beside_the_topology_give_the_sequential_simplex_mesh(method, refine, loose, monkeypatch):
    """The tangent planes' inputs computed beside the topology are used only where they are the
    sequential ones (no loose vertex, no refinement, tangent planes): the same mesh every way."""
    from simplex_dual.core import dual_geometry

    monkeypatch.setattr(dual_attributes, "second_core", lambda: True)
    mesh, corner_edge = triangle_mesh("torus")
    mesh = with_loose_vertex(mesh) if loose else mesh
    calls = []
    normals = dual_geometry.vertex_normals
    monkeypatch.setattr(dual_geometry, "vertex_normals", lambda *args: calls.append(1) or normals(*args))
    threaded = convert(mesh, TO_SIMPLEX, method, corner_edge=corner_edge, refine=refine, parallel=True)
    used = method == "tangent_planes" and not refine and not loose
    # computed once when the early normals are used; begun early, then computed again where not
    expected = 1 if used else 2 if (method == "tangent_planes" and not refine) else None
    if expected is not None:
        assert len(calls) == expected
    sequential = convert(mesh, TO_SIMPLEX, method, corner_edge=corner_edge, refine=refine)
    assert_same_dual(threaded, sequential)


def test_normals_begun_on_nan_points_warn_nothing_and_the_points_are_refused(monkeypatch):
    import warnings

    monkeypatch.setattr(dual_attributes, "second_core", lambda: True)
    mesh, corner_edge = triangle_mesh("sphere")
    mesh.points[3] = np.nan
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with pytest.raises(MeshError) as error:
            convert(mesh, TO_SIMPLEX, corner_edge=corner_edge, parallel=True)
    assert error.value.kind == "non_finite" and 3 in error.value.indices.tolist()
    assert not [w for w in caught if issubclass(w.category, RuntimeWarning)]


def test_optional_work_gives_none_for_an_error_and_warns_nothing(monkeypatch):
    for threads in (True, False):
        monkeypatch.setattr(dual_attributes, "second_core", lambda threads=threads: threads)
        assert in_background(lambda: 1 / 0, optional=True)() is None
        assert np.isnan(in_background(lambda: np.float32(0) / np.float32(0), optional=True)())


@pytest.mark.parametrize("name", sorted(MESHES))
@pytest.mark.parametrize("sharpen", [0.0, 2.0 / 3.0])
def test_face_inputs_beside_the_topology_give_the_sequential_triangulation(name, sharpen, monkeypatch):
    """The way back's face inputs (closed_face_inputs) begun beside the topology are used only on
    the float32 path of closed, sharpened tangent planes, and give the sequential triangulation."""
    from simplex_dual.core import dual_geometry

    monkeypatch.setattr(dual_attributes, "second_core", lambda: True)
    mesh, corner_edge = simplex_mesh(name)
    calls = []
    inputs = dual_geometry.closed_face_inputs
    monkeypatch.setattr(dual_attributes, "closed_face_inputs", lambda *args: calls.append(1) or inputs(*args))
    threaded = convert(mesh, TO_TRIANGLES, sharpen=sharpen, corner_edge=corner_edge, parallel=True)
    assert len(calls) == (1 if sharpen else 0)
    assert_same_dual(threaded, convert(mesh, TO_TRIANGLES, sharpen=sharpen, corner_edge=corner_edge))


def test_face_inputs_refuse_what_they_cannot_size():
    from simplex_dual.core.dual_geometry import closed_face_inputs

    points = np.zeros((4, 3), np.float32)
    good = (np.array([0, 1, 2, 1, 2, 3]), np.array([0, 3, 6]))
    assert closed_face_inputs(points, *good) is not None
    for cv, offsets in [(good[0], np.array([0, 3, 10 ** 12])), (good[0], np.array([0, 2, 6])),
                        (np.array([0, 1, 2, 1, 2, 9]), good[1]), (good[0], np.array([1, 3, 6]))]:
        assert closed_face_inputs(points, cv, offsets) is None
    assert closed_face_inputs(points.astype(np.float64), *good) is None
