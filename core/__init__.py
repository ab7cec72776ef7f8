"""Simplex Dual core: pure numpy, arrays in and arrays out. Never imports Blender.

Public API:
    to_simplex, to_triangles           the two conversions (paper sections 3 and 4)
    simplex_points, triangulation_points, DualTopology    geometry on a fixed topology
    simplex_geometry, rebuild_points   eqs. (2)-(5)
    metro_samples, sample_surface, distance_summary, bounding_box_diagonal   surface distance
    mesh_statistics                    what a mesh is (kind, genus, boundary loops, …)
    colormap                           values -> linear RGBA (viridis-like or diverging)
    MeshError                          the one error type, with offending indices
"""

from .dual import (CENTER_OF_MASS, METHODS, TANGENT_PLANES, SimplexMesh, Triangulation,
                   simplex_points, to_simplex, to_triangles, triangulation_points)
from .colormap import colormap, finite_range, symmetric_range
from .dual_topology import DualTopology
from .errors import MeshError
from .mesh_stats import mesh_statistics
from .simplex_geometry import metric_deviation, rebuild_points, simplex_geometry
from .surface_distance import (AREA, METRO, SAMPLINGS, bounding_box_diagonal, distance_summary, metro_samples,
                               sample_surface)
from .tangent_planes import DEFAULT_SHARPEN, DEFAULT_W
