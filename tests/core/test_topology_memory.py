# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Peak memory of the topology and the element maps (issue 12), in units of one (k,) int64 array.

Measured with tracemalloc (numpy's allocations) on a 80,000-triangle torus (k = 240,000 corners)
with Blender-like inputs (edges and corner edges given). Before the lean passes these peaks were
8.8-11.1 (``from_triangles``: three materialised corner cycles and int64 twin scratch) and 6.0-8.0
(``dual_elements``: int64 maps and the int32 inputs widened); now 5.2 and 2.7-3.2. The bounds sit
between, so a regression to either old way fails.
"""

import tracemalloc

import numpy as np
import pytest

from simplex_dual.core import DualTopology, face_offsets_of_triangles
from simplex_dual.core.dual_attributes import TO_SIMPLEX, dual_elements
from simplex_dual.core.generators import torus_grid
from simplex_dual.core.topology import sorted_edges

V, F = torus_grid(200, 200)
K = F.size
EDGES, CORNER_EDGE = sorted_edges(F.ravel(), face_offsets_of_triangles(len(F)), len(V))


def peak_in_arrays(call):
    """(peak of traced allocations in units of a (K,) int64 array, the call's result)."""
    tracemalloc.start()
    try:
        result = call()
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    return peak / (8 * K), result


@pytest.mark.parametrize("dtype", [np.int64, np.int32])
def test_triangle_topology_peak_stays_near_five_corner_arrays(dtype):
    faces, corner_edge = F.astype(dtype), CORNER_EDGE.astype(dtype)
    with_edges, topology = peak_in_arrays(lambda: DualTopology.from_triangles(faces, len(V), corner_edge))
    by_sort, _ = peak_in_arrays(lambda: DualTopology.from_triangles(faces, len(V)))
    assert with_edges < 6.5 and by_sort < 6.5, (with_edges, by_sort)
    assert topology.triangles.dtype == dtype            # the input's own array, not a widened copy
    assert np.shares_memory(topology.triangles, faces)


@pytest.mark.parametrize("dtype, bound", [(np.int64, 4.2), (np.int32, 3.5)])
def test_simplex_element_maps_peak_and_hold_int32(dtype, bound):
    faces, edges, corner_edge = F.astype(dtype), EDGES.astype(dtype), CORNER_EDGE.astype(dtype)
    topology = DualTopology.from_triangles(faces, len(V), corner_edge)
    peak, elements = peak_in_arrays(lambda: dual_elements(topology, TO_SIMPLEX, len(V), edges, corner_edge))
    assert peak < bound, peak
    held = sum(a.nbytes for a in (elements.edges, elements.corner_edge, elements.corner_source,
                                  elements.point_source, elements.edge_source)) / (8 * K)
    assert held < 2.5, held                                 # int32: 1.9 of these arrays (int64: 3.8)
