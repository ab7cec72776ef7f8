# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Simplex Dual core: pure numpy, arrays in and arrays out. Never imports Blender.

Public API:
    to_simplex, to_triangles           the two conversions (paper sections 3 and 4)
    simplex_points, triangulation_points, DualTopology    geometry on a fixed topology
    simplex_geometry, rebuild_points   eqs. (2)-(5)
    refine_triangulation, refine_simplex, SimplexPointsJacobian, DEFAULT_REFINE
                                       the refined inverse of either conversion (docs/refine.md)
    round_trip, round_trip_of_arrays, cycle_errors, surface_distance,
    metro_samples, sample_surface, distance_summary, bounding_box_diagonal   the measurement protocol
    generators                         icosphere, torus, open cap, several components (numpy meshes)
    mesh_statistics                    what a mesh is (kind, genus, boundary loops, …)
    colormap                           values -> linear RGBA (viridis-like or diverging)
    MeshError                          the one error type, with offending indices
"""

from .colormap import colormap, finite_range, symmetric_range
from .dual import (
                   CENTER_OF_MASS,
                   METHODS,
                   TANGENT_PLANES,
                   SimplexMesh,
                   Triangulation,
                   simplex_points,
                   to_simplex,
                   to_triangles,
                   triangulation_points,
)
from .dual_topology import DualTopology
from .errors import MeshError
from .measurement import (
                   AREA,
                   METRO,
                   SAMPLINGS,
                   bounding_box_diagonal,
                   cycle_errors,
                   distance_summary,
                   metro_samples,
                   round_trip,
                   round_trip_of_arrays,
                   sample_surface,
                   surface_distance,
)
from .mesh_stats import mesh_statistics
from .refine import DEFAULT_REFINE, SimplexPointsJacobian, refine_simplex, refine_triangulation
from .simplex_geometry import metric_deviation, rebuild_points, simplex_geometry
from .tangent_planes import DEFAULT_SHARPEN, DEFAULT_W
from .topology import face_offsets_of_triangles
