# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The closed simplex mesh's topology by fixed-width tables (issue 13) against the general pass.

``DualTopology.from_simplex`` takes a shortcut when every point has exactly 3 corners and no
boundary (``closed_trivalent_topology``): no half-edges, no ring walk. It must give exactly
what the general pass (``from_general_simplex``) gives, field by field and dtype by dtype, and
leave everything it cannot vouch for to the general pass, which refuses with the precise kind.
"""

import dataclasses

import numpy as np
import pytest

from simplex_dual.core import DualTopology, MeshError, dual_topology, to_simplex, to_triangles
from simplex_dual.core.dual_geometry import face_groups
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components
from simplex_dual.core.topology import check_polygons, corner_cycles, next_in_faces

CLOSED = {"icosphere": icosphere(3), "torus": torus_grid(14, 9), "two_components": two_components()}


def simplex_arrays(name, index_type=np.int64):
    V, F = CLOSED[name]
    sm = to_simplex(V, F)
    return sm, sm.corner_verts.astype(index_type), sm.face_offsets.astype(index_type)


def general(cv, offsets, n, lead=None):
    cv, offsets = check_polygons(cv, offsets, n, widen=False)
    return DualTopology.from_general_simplex(cv, offsets, n, lead)


def assert_same_topology(fast, slow):
    for field in dataclasses.fields(DualTopology):
        a, b = getattr(fast, field.name), getattr(slow, field.name)
        if isinstance(b, np.ndarray):
            assert a.dtype == b.dtype and a.shape == b.shape, field.name
            np.testing.assert_array_equal(a, b, err_msg=field.name)
        else:
            assert a == b, field.name


def lead_variants(sm):
    """No lead, the recorded one, and one that is partly not the point's own faces (ignored there)."""
    partly = sm.lead_face.copy()
    partly[::3] = -1
    partly[1::7] = (partly[1::7] + 1) % len(sm.face_offsets)   # some other face: maybe one of the point's
    return {"none": None, "recorded": sm.lead_face, "partly": partly}


@pytest.mark.parametrize("index_type", [np.int32, np.int64])
@pytest.mark.parametrize("lead", ["none", "recorded", "partly"])
@pytest.mark.parametrize("name", sorted(CLOSED))
def test_the_closed_shortcut_gives_the_general_topology(name, lead, index_type):
    sm, cv, offsets = simplex_arrays(name, index_type)
    wanted = lead_variants(sm)[lead]
    n = len(sm.points)
    fast = DualTopology.from_simplex(cv, offsets, n, wanted)
    assert_same_topology(fast, general(cv, offsets, n, wanted))
    if lead == "recorded":   # and the triangles are the original ones, in their corner order
        np.testing.assert_array_equal(fast.triangles, CLOSED[name][1])


def test_the_closed_shortcut_builds_no_half_edges(monkeypatch):
    """The shortcut is taken on a closed simplex mesh (the general pass's half-edges never built),
    and not on an open one."""
    def no_half_edges(*args, **kwargs):
        raise AssertionError("half_edges called")

    sm, cv, offsets = simplex_arrays("torus")
    cap = to_simplex(*open_cap(2))
    monkeypatch.setattr(dual_topology, "half_edges", no_half_edges)
    topology = DualTopology.from_simplex(cv, offsets, len(sm.points), sm.lead_face)
    corners = topology.triangle_corners
    np.testing.assert_array_equal(topology.face_corner_verts[corners],
                                  np.repeat(topology.triangle_vertex[:, None], 3, axis=1))
    with pytest.raises(AssertionError, match="half_edges called"):
        DualTopology.from_simplex(cap.corner_verts, cap.face_offsets, len(cap.points))


def refusal_kind(cv, offsets, n):
    with pytest.raises(MeshError) as info:
        DualTopology.from_simplex(cv, offsets, n)
    return info.value


def test_a_flipped_face_with_every_point_trivalent_is_refused_as_inconsistent():
    sm, cv, offsets = simplex_arrays("icosphere")
    cv = cv.copy()
    face = slice(offsets[5], offsets[6])
    cv[face] = cv[face][::-1]                       # every point still has 3 corners
    error = refusal_kind(cv, offsets, len(sm.points))
    assert error.kind == "inconsistent_orientation"
    flipped = set(sm.corner_verts[face].tolist())
    assert {int(v) for v in np.ravel(error.indices)} <= flipped


def test_two_faces_swapping_a_corner_are_refused_by_the_general_pass():
    """Points 3 corners each, but two faces exchange one point each: the rings no longer close."""
    sm, cv, offsets = simplex_arrays("torus")
    cv = cv.copy()
    a, b = offsets[0], offsets[40]
    cv[a], cv[b] = cv[b], cv[a]
    with pytest.raises(MeshError) as info:
        DualTopology.from_simplex(cv, offsets, len(sm.points))
    assert info.value.kind in ("non_manifold_edges", "inconsistent_orientation", "non_manifold_vertices",
                               "degenerate_faces")


def test_a_point_of_two_corners_and_one_of_four_leave_the_shortcut():
    """3S corners in all, but not 3 each: refused as not 3-connected (the general pass's words)."""
    sm, cv, offsets = simplex_arrays("icosphere")
    cv = cv.copy()
    p = cv[0]
    corners_of_p = np.flatnonzero(cv == p)
    # give one of p's corners to a point q of another face (q's corner count becomes 4)
    face_of = np.repeat(np.arange(len(offsets) - 1), np.diff(offsets))
    q = next(v for v in cv if v != p and not np.isin(v, cv[offsets[face_of[corners_of_p[1]]]:
                                                             offsets[face_of[corners_of_p[1]] + 1]]))
    cv[corners_of_p[1]] = q
    assert np.bincount(cv, minlength=len(sm.points)).max() == 4
    with pytest.raises(MeshError):
        DualTopology.from_simplex(cv, offsets, len(sm.points))


def test_a_closed_simplex_mesh_converts_back_exactly_through_the_shortcut():
    V, F = CLOSED["two_components"]
    sm = to_simplex(V, F)
    back = to_triangles(sm.points, sm.corner_verts.astype(np.int32), sm.face_offsets.astype(np.int32),
                        sm.lead_face)
    np.testing.assert_array_equal(back.triangles, F)
    assert back.triangles.dtype == np.int64 and back.dropped_vertices == 0


@pytest.mark.parametrize("step", [1, -1])
@pytest.mark.parametrize("index_type", [np.int32, np.int64])
def test_next_in_faces_of_polygons_is_the_gather_through_the_cycles(step, index_type):
    sm, cv, offsets = simplex_arrays("torus", index_type)
    _, next_corner, prev_corner = corner_cycles(offsets)
    shifted = next_in_faces(cv, offsets, step=step)
    assert shifted.dtype == cv.dtype
    np.testing.assert_array_equal(shifted, cv[next_corner if step == 1 else prev_corner])


def test_face_groups_are_intp_tables_of_each_face_size():
    V, F = CLOSED["icosphere"]                      # hexagons and the 12 pentagons
    sm = to_simplex(V, F)
    topology = sm.topology
    offsets, cv = topology.face_offsets, topology.face_corner_verts
    for faces in (np.arange(topology.n_vertices), np.arange(0, topology.n_vertices, 3)):
        groups = face_groups(topology, faces)
        assert [L for L, _ in ((c.shape[0], c) for _, c in groups)] == [5, 6]
        assert sum(members.size for members, _ in groups) == faces.size
        for members, corners in groups:
            assert corners.dtype == np.intp
            expected = np.stack([cv[offsets[members] + i] for i in range(corners.shape[0])])
            np.testing.assert_array_equal(corners, expected)


def test_a_face_using_a_point_twice_is_refused_though_every_point_has_3_corners():
    """Face j gets point b twice (a corner of a moved to b), face k gets a instead of b: every
    point keeps 3 corners, and the refusal is check_polygons' own, naming face j."""
    sm, cv, offsets = simplex_arrays("icosphere")
    cv = cv.copy()
    j = 7
    a, b = cv[offsets[j]], cv[offsets[j] + 1]
    faces_of_b = np.repeat(np.arange(len(offsets) - 1), np.diff(offsets))[cv == b]
    k = next(f for f in faces_of_b if f != j and a not in cv[offsets[f]:offsets[f + 1]])
    cv[offsets[j]] = b
    cv[offsets[k] + np.flatnonzero(cv[offsets[k]:offsets[k + 1]] == b)[0]] = a
    assert (np.bincount(cv, minlength=len(sm.points)) == 3).all()
    error = refusal_kind(cv, offsets, len(sm.points))
    assert (error.kind, error.domain) == ("degenerate_faces", "FACE") and j in np.ravel(error.indices)
