# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Half-edges from known corner edges (Blender's path) agree with the sorted path."""

import numpy as np
import pytest

from simplex_dual.core import MeshError, to_simplex, to_triangles
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components
from simplex_dual.core.topology import face_offsets_of_triangles, half_edges


def corner_edges(corner_verts, offsets, n, seed=0):
    """Edge id of every corner, numbered in a random order as an editor might."""
    he = half_edges(corner_verts, offsets, n, require_manifold=False, with_edges=True)
    shuffle = np.random.default_rng(seed).permutation(len(he.edges))
    return shuffle[he.edge_of_corner]


def triangle_arrays(F):
    return F.ravel(), face_offsets_of_triangles(len(F))


@pytest.mark.parametrize("mesh", [icosphere(2), open_cap(), two_components(), torus_grid(12, 6, closed_v=False)],
                         ids=["sphere", "cap", "two", "tube"])
def test_twins_from_corner_edges_equal_the_sorted_twins(mesh):
    V, F = mesh
    cv, offsets = triangle_arrays(F)
    sorted_twins = half_edges(cv, offsets, len(V)).twin
    known = half_edges(cv, offsets, len(V), corner_edge=corner_edges(cv, offsets, len(V))).twin
    np.testing.assert_array_equal(known, sorted_twins)
    assert (sorted_twins >= 0).sum() > 0


@pytest.mark.parametrize("mesh", [icosphere(2), open_cap()], ids=["sphere", "cap"])
def test_both_directions_give_the_same_result_with_corner_edges(mesh):
    V, F = mesh
    cv, offsets = triangle_arrays(F)
    plain = to_simplex(V, F)
    known = to_simplex(V, F, corner_edge=corner_edges(cv, offsets, len(V)))
    np.testing.assert_array_equal(known.points, plain.points)
    np.testing.assert_array_equal(known.corner_verts, plain.corner_verts)
    simplex_edges = corner_edges(plain.corner_verts, plain.face_offsets, len(plain.points), seed=1)
    back = to_triangles(plain.points, plain.corner_verts, plain.face_offsets, plain.lead_face,
                        corner_edge=simplex_edges)
    np.testing.assert_array_equal(back.triangles, F)
    np.testing.assert_array_equal(back.vertices, to_triangles(plain.points, plain.corner_verts,
                                                              plain.face_offsets, plain.lead_face).vertices)


def refusal(F, n, **options):
    cv, offsets = triangle_arrays(F)
    with pytest.raises(MeshError) as info:
        half_edges(cv, offsets, n, **options)
    return info.value


def test_refusals_name_the_same_edges_with_corner_edges():
    non_manifold = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    V, flipped = icosphere(1)
    flipped = flipped.copy()
    flipped[7] = flipped[7, ::-1]
    for F, n, kind in ((non_manifold, 5, "non_manifold_edges"), (flipped, len(V), "inconsistent_orientation")):
        cv, offsets = triangle_arrays(F)
        by_sort = refusal(F, n)
        by_edges = refusal(F, n, corner_edge=corner_edges(cv, offsets, n))
        assert by_sort.kind == by_edges.kind == kind
        np.testing.assert_array_equal(by_edges.indices, by_sort.indices)


def test_corner_edges_that_contradict_the_corners_are_refused():
    V, F = icosphere(1)
    cv, offsets = triangle_arrays(F)
    wrong = corner_edges(cv, offsets, len(V))
    wrong[[0, 1]] = wrong[[1, 0]]  # two corners of one triangle swap edges
    assert refusal(F, len(V), corner_edge=wrong).kind == "malformed"
    assert refusal(F, len(V), corner_edge=wrong[:-1]).kind == "malformed"
    assert refusal(F, len(V), corner_edge=wrong - wrong.max() - 1).kind == "malformed"
