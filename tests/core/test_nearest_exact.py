# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""core.nearest's building blocks pinned exactly on a strip of three triangles: the neighbours
across every edge, the rings around every vertex, the sides of an edge, altitudes, ring minima."""

import numpy as np

from simplex_dual.core.nearest import TriangleNeighbourhoods, blocks, ring_minimum, shortest_altitudes

# T0 = (0, 1, 2), T1 = (2, 1, 3), T2 = (1, 4, 3): T0-T1 share (1, 2), T1-T2 share (1, 3); vertex 5 is loose
STRIP = np.array([[0, 1, 2], [2, 1, 3], [1, 4, 3]])


def test_neighbours_across_every_edge_and_rings_around_every_vertex():
    hood = TriangleNeighbourhoods.of(STRIP, 6)
    # each triangle, then across its edges k -> k + 1 (itself on a boundary)
    assert hood.neighbours.tolist() == [[0, 0, 1, 0], [1, 0, 2, 1], [2, 2, 2, 1]]
    assert hood.ring_offsets.tolist() == [0, 1, 4, 6, 8, 9, 9]
    rings = [sorted(hood.ring[a:b].tolist()) for a, b in zip(hood.ring_offsets[:-1], hood.ring_offsets[1:])]
    assert rings == [[0], [0, 1, 2], [0, 1], [1, 2], [2], []]
    assert hood.n_vertices == 6 and hood.triangles.tolist() == STRIP.tolist()
    sides = hood.edge_sides(np.array([[2, 1], [0, 1], [3, 1], [4, 3], [1, 3]]))
    assert [sorted(pair) for pair in sides.tolist()] == [[0, 1], [0, 0], [1, 2], [2, 2], [1, 2]]


def test_the_last_edge_key_and_a_single_triangle():
    hood = TriangleNeighbourhoods.of(np.array([[0, 1, 2]]), 3)
    assert hood.neighbours.tolist() == [[0, 0, 0, 0]]
    assert hood.edge_sides(np.array([[1, 2], [2, 0], [0, 1]])).tolist() == [[0, 0], [0, 0], [0, 0]]


def test_shortest_altitudes_ring_minima_and_blocks():
    points = np.array([[0, 0, 0], [4, 0, 0], [0, 3, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3], [3, 0, 0], [3, 4, 0]],
                      dtype=float)
    triangles = np.array([[0, 1, 2], [1, 2, 0], [3, 4, 5], [3, 3, 3], [0, 6, 7], [6, 7, 0]])  # each edge the longest once
    np.testing.assert_allclose(shortest_altitudes(points, triangles), [2.4, 2.4, 0.0, 0.0, 2.4, 2.4], rtol=1e-15)
    np.testing.assert_allclose(shortest_altitudes(points + [1, 2, 3], triangles), [2.4, 2.4, 0.0, 0.0, 2.4, 2.4],
                               rtol=1e-14)
    assert ring_minimum(np.array([5.0, 3.0, 7.0, 1.0]), np.array([2, 0, 2])).tolist() == [3.0, np.inf, 1.0]
    assert ring_minimum(np.array([2.0]), np.array([0, 1]), fill=-1.0).tolist() == [-1.0, 2.0]
    assert [(s.start, s.stop) for s in blocks(10, 4)] == [(0, 4), (4, 8), (8, 10)]
