# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The lean paths of the conversion against the general ones they replace (issue 13): same results."""

import numpy as np
import pytest

from simplex_dual.core import DualTopology, face_offsets_of_triangles, simplex_geometry, to_simplex
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, two_components
from simplex_dual.core.simplex_geometry import simplex_attribute_values
from simplex_dual.core.topology import half_edges, sorted_edges

MESHES = {"sphere": icosphere(2), "open": open_cap(3), "torus": torus_grid(12, 7), "two": two_components()}


@pytest.mark.parametrize("name", sorted(MESHES))
def test_sorted_edges_are_the_half_edge_structure_s_edges(name):
    V, F = MESHES[name]
    offsets = face_offsets_of_triangles(len(F))
    full = half_edges(F.ravel(), offsets, len(V), require_manifold=False, with_edges=True)
    edges, edge_of_corner = sorted_edges(F.ravel(), offsets, len(V))
    np.testing.assert_array_equal(edges, full.edges)
    np.testing.assert_array_equal(edge_of_corner, full.edge_of_corner)


@pytest.mark.parametrize("name", sorted(MESHES))
def test_written_simplex_quantities_equal_the_full_geometry_rounded(name):
    V, F = MESHES[name]
    V = V + 0.01 * np.sin(7 * V)                     # a surface that is not a sphere: angles vary
    sm = to_simplex(V, F)
    neighbours = sm.topology.neighbours
    full = simplex_geometry(sm.points, neighbours)
    angle, metric, radius = simplex_attribute_values(sm.points, neighbours)
    assert angle.dtype == metric.dtype == radius.dtype == np.float32
    np.testing.assert_allclose(angle, np.nan_to_num(full.angle).astype(np.float32), rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(metric, np.nan_to_num(full.metric).astype(np.float32), rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(radius, np.nan_to_num(full.radius).astype(np.float32), rtol=1e-6, atol=1e-9)
    helpers = neighbours[:, 0] < 0                     # boundary corners have no 3 neighbours: zeros
    assert not angle[helpers].any() and not radius[helpers].any()


def test_simplex_topology_corner_table_points_at_each_triangle_corner():
    V, F = open_cap(3)
    sm = to_simplex(V, F)
    topology = DualTopology.from_simplex(sm.corner_verts, sm.face_offsets, len(sm.points), sm.lead_face)
    corners = topology.triangle_corners                 # (T, 3) simplex corners of every triangle corner
    faces = np.searchsorted(topology.face_offsets, corners, side="right") - 1
    np.testing.assert_array_equal(faces, topology.triangles)          # corner k lies in face triangles[k]
    np.testing.assert_array_equal(topology.face_corner_verts[corners],
                                  np.repeat(topology.triangle_vertex[:, None], 3, axis=1))
