# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Mesh attributes as plain arrays: what crosses the dual, what files hold.

An attribute is named, lives on one *domain* and has one *data type*, with Blender's
spellings so that the Blender layer maps them one to one:

    domain:    "POINT" | "EDGE" | "FACE" | "CORNER"
    data_type: "FLOAT" (n,) float32, "INT" (n,) int32, "INT8" (n,) int8, "BOOLEAN" (n,) bool,
               "FLOAT2" (n, 2) float32, "INT16_2D" (n, 2) int16, "INT32_2D" (n, 2) int32,
               "FLOAT_VECTOR" (n, 3) float32,
               "FLOAT_COLOR" (n, 4) float32 (linear), "BYTE_COLOR" (n, 4) uint8 (sRGB),
               "QUATERNION" (n, 4) float32 (w, x, y, z), "FLOAT4X4" (n, 4, 4) float32

Meshes pass attributes as ``{name: Attribute}``, in the order they should be created.
"""

from dataclasses import dataclass

import numpy as np

from .errors import MeshError

DOMAINS = ("POINT", "EDGE", "FACE", "CORNER")
DATA_TYPES = {  # Blender data type -> (numpy dtype, shape of one element)
    "FLOAT": (np.float32, ()), "INT": (np.int32, ()), "INT8": (np.int8, ()), "BOOLEAN": (np.bool_, ()),
    "FLOAT2": (np.float32, (2,)), "INT16_2D": (np.int16, (2,)), "INT32_2D": (np.int32, (2,)),
    "FLOAT_VECTOR": (np.float32, (3,)),
    "FLOAT_COLOR": (np.float32, (4,)), "BYTE_COLOR": (np.uint8, (4,)), "QUATERNION": (np.float32, (4,)),
    "FLOAT4X4": (np.float32, (4, 4)),
}


@dataclass(frozen=True)
class Attribute:
    """One attribute: ``values`` (n, *element shape) of ``data_type`` on ``domain``."""

    domain: str
    data_type: str
    values: np.ndarray


@dataclass
class PolygonMesh:
    """A polygon mesh as arrays, with its attributes: what files hold and what crosses the dual.

    points: (n, 3) float64. corner_verts: (k,) int64, the vertex of every face corner,
    faces stored one after another; face_offsets: (f+1,) int64, face i owns corners
    face_offsets[i]:face_offsets[i+1]. edges: (e, 2) int64 vertex pairs in the mesh's own
    edge order, or None where the source has no explicit edges (then EDGE attributes
    cannot be given). attributes: {name: Attribute}, sizes matching their domains.
    """

    points: np.ndarray
    corner_verts: np.ndarray
    face_offsets: np.ndarray
    edges: np.ndarray = None
    attributes: dict = None

    def __post_init__(self):
        if self.attributes is None:
            self.attributes = {}

    def domain_size(self, domain):
        """Number of elements of ``domain`` ("POINT", "EDGE", "FACE", "CORNER")."""
        return {"POINT": len(self.points), "EDGE": 0 if self.edges is None else len(self.edges),
                "FACE": len(self.face_offsets) - 1, "CORNER": len(self.corner_verts)}[domain]


def default_values(data_type, n):
    """(n, *element shape) of ``data_type`` holding Blender's default: zero, the identity
    for QUATERNION (w = 1) and FLOAT4X4. What an element without a source value gets."""
    dtype, shape = DATA_TYPES[data_type]
    values = np.zeros((n, *shape), dtype=dtype)
    if data_type == "QUATERNION":
        values[:, 0] = 1
    elif data_type == "FLOAT4X4":
        values[:] = np.eye(4, dtype=dtype)
    return values


def checked_attribute(name, attribute, size):
    """``attribute`` with its values as the dtype and shape of its data type, or MeshError.

    size: the element count of its domain on the mesh it belongs to.
    """
    if attribute.domain not in DOMAINS or attribute.data_type not in DATA_TYPES:
        raise MeshError("bad_attribute", f"attribute {name!r} has unknown domain {attribute.domain!r} "
                        f"or data type {attribute.data_type!r}", (), "VERT")
    dtype, shape = DATA_TYPES[attribute.data_type]
    values = np.asarray(attribute.values)
    if values.shape != (size, *shape):
        raise MeshError("bad_attribute", f"attribute {name!r} has shape {values.shape}, expected "
                        f"{(size, *shape)} for {attribute.domain} {attribute.data_type}", (), "VERT")
    if values.dtype == dtype and values is attribute.values:
        return attribute
    return Attribute(attribute.domain, attribute.data_type, values.astype(dtype, copy=False))


def attribute_table(attributes):
    """[(name, domain, data_type), ...] of ``{name: Attribute}``, in order: what a mesh carries."""
    return [(name, a.domain, a.data_type) for name, a in attributes.items()]
