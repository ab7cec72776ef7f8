# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""core.nearest's building blocks pinned exactly on a strip of three triangles: the neighbours
across every edge, the rings around every vertex, the sides of an edge, the distinct edges,
altitudes and unit normals, ring minima; the vertex search a block at a time."""

import numpy as np

from simplex_dual.core.generators import icosphere
from simplex_dual.core.nearest import (
    VERTEX_BLOCK,
    CorrespondingSurface,
    TriangleNeighbourhoods,
    blocks,
    normals_and_altitudes,
    ring_minimum,
    shortest_altitudes,
    triangle_table,
)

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


def test_distinct_edges_in_key_order_with_their_sides():
    hood = TriangleNeighbourhoods.of(STRIP, 6)
    edges, sides = hood.unique_edges()
    assert edges.tolist() == [[0, 1], [0, 2], [1, 2], [1, 3], [1, 4], [2, 3], [3, 4]]   # ascending u * 6 + v
    assert [sorted(pair) for pair in sides.tolist()] == [[0, 0], [0, 0], [0, 1], [1, 2], [2, 2], [1, 1], [2, 2]]
    np.testing.assert_array_equal(np.sort(sides, axis=1), np.sort(hood.edge_sides(edges), axis=1))


def test_normals_and_altitudes_are_the_tables_and_shortest_altitudes_value_for_value():
    points = np.array([[0, 0, 0], [4, 0, 0], [0, 3, 0], [1, 1, 1], [0, 0, 2]], dtype=float)
    triangles = np.array([[0, 1, 2], [2, 1, 0], [0, 1, 4], [3, 3, 3], [0, 3, 3]])
    normals, altitudes = normals_and_altitudes(points, triangles)
    np.testing.assert_array_equal(normals, triangle_table(points, triangles)[9:12])
    np.testing.assert_array_equal(altitudes, shortest_altitudes(points, triangles))
    assert normals[:, :3].T.tolist() == [[0, 0, 1], [0, 0, -1], [0, -1, 0]] and not normals[:, 3:].any()
    np.testing.assert_allclose(altitudes, [2.4, 2.4, 8 / np.sqrt(20), 0, 0], rtol=1e-15)


def test_the_vertex_search_a_block_at_a_time_is_the_search_at_once():
    V, F = icosphere(6)                                                  # 40,962 vertices: two blocks
    assert len(V) > VERTEX_BLOCK
    W = V * (1 + 1e-3 * np.sin(7 * V[:, 0]))[:, None]
    search = CorrespondingSurface(W, F, V)
    every = np.arange(len(V))
    whole = search.at_vertices(V, every)
    np.testing.assert_array_equal(np.concatenate([search.at_vertices(V[:100], every[:100]),
                                                  search.at_vertices(V[100:], every[100:])]), whole)
    np.testing.assert_array_equal(whole[::4001], [search.at_vertices(V[i:i + 1], every[i:i + 1])[0]
                                                  for i in range(0, len(V), 4001)])
