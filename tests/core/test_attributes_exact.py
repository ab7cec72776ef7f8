# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""core/attributes.py and the Möbius band generator, exactly: defaults, checks, the band's structure."""

import numpy as np
import pytest

from simplex_dual.core.attributes import (
    DATA_TYPES,
    Attribute,
    PolygonMesh,
    attribute_table,
    checked_attribute,
    default_values,
)
from simplex_dual.core.errors import MeshError
from simplex_dual.core.generators import mobius_band
from simplex_dual.core.mesh_stats import mesh_statistics
from simplex_dual.core.repair import repair
from simplex_dual.core.topology import face_offsets_of_triangles


@pytest.mark.parametrize("data_type", sorted(DATA_TYPES))
def test_defaults_are_blenders(data_type):
    dtype, shape = DATA_TYPES[data_type]
    values = default_values(data_type, 3)
    assert values.dtype == dtype and values.shape == (3, *shape)
    expected = np.zeros((3, *shape), dtype)
    if data_type == "QUATERNION":
        expected[:, 0] = 1                       # w first: the identity rotation
    elif data_type == "FLOAT4X4":
        expected[:] = np.eye(4)
    np.testing.assert_array_equal(values, expected)


def test_checked_attribute_casts_keeps_and_refuses():
    same = Attribute("POINT", "FLOAT", np.arange(3, dtype=np.float32))
    assert checked_attribute("a", same, 3) is same                       # nothing to do: the same object
    widened = checked_attribute("b", Attribute("CORNER", "INT", np.arange(4, dtype=np.int64)), 4)
    assert (widened.domain, widened.data_type, widened.values.dtype) == ("CORNER", "INT", np.int32)
    assert widened.values.tolist() == [0, 1, 2, 3]
    listed = checked_attribute("c", Attribute("FACE", "FLOAT2", [[1, 2], [3, 4]]), 2)
    assert listed.values.dtype == np.float32 and listed.values.tolist() == [[1, 2], [3, 4]]
    cases = [
        (Attribute("VOLUME", "FLOAT", np.zeros(3)), 3,
         "attribute 'x' has unknown domain 'VOLUME' or data type 'FLOAT'"),
        (Attribute("POINT", "DOUBLE", np.zeros(3)), 3,
         "attribute 'x' has unknown domain 'POINT' or data type 'DOUBLE'"),
        (Attribute("EDGE", "FLOAT_VECTOR", np.zeros((3, 2))), 3,
         "attribute 'x' has shape (3, 2), expected (3, 3) for EDGE FLOAT_VECTOR"),
        (Attribute("POINT", "FLOAT", np.zeros(4)), 3, "attribute 'x' has shape (4,), expected (3,) for POINT FLOAT"),
    ]
    for attribute, size, message in cases:
        with pytest.raises(MeshError) as info:
            checked_attribute("x", attribute, size)
        assert (info.value.kind, str(info.value), info.value.domain) == ("bad_attribute", message, "VERT")


def test_domain_sizes_and_the_table():
    mesh = PolygonMesh(np.zeros((4, 3)), np.array([0, 1, 2, 0, 2, 3]), np.array([0, 3, 6]))
    assert mesh.attributes == {}
    assert [mesh.domain_size(d) for d in ("POINT", "EDGE", "FACE", "CORNER")] == [4, 0, 2, 6]
    mesh.edges = np.zeros((5, 2), int)
    assert mesh.domain_size("EDGE") == 5
    mesh.attributes = {"u": Attribute("CORNER", "FLOAT2", np.zeros((6, 2))), "g": Attribute("POINT", "FLOAT", [0] * 4)}
    assert attribute_table(mesh.attributes) == [("u", "CORNER", "FLOAT2"), ("g", "POINT", "FLOAT")]


@pytest.mark.parametrize("around, across", [(24, 3), (10, 4)])
def test_mobius_band_is_one_non_orientable_strip(around, across):
    V, F = mobius_band(around, across)
    assert V.shape == (around * across, 3) and F.shape == (2 * around * (across - 1), 3)
    u = 2 * np.pi * np.arange(around) / around
    v = np.linspace(-0.3, 0.3, across)
    center = (V.reshape(around, across, 3)[:, 0] + V.reshape(around, across, 3)[:, -1]) / 2
    np.testing.assert_allclose(center, np.stack([np.cos(u), np.sin(u), np.zeros(around)], 1), atol=1e-12)
    np.testing.assert_allclose(V.reshape(around, across, 3)[0, :, 0], 1 + v, atol=1e-12)   # u = 0: along x
    stats = mesh_statistics(len(V), F.ravel(), face_offsets_of_triangles(len(F)))
    assert (stats["components"], stats["boundary_loops"], stats["euler"]) == (1, 1, 0)
    assert stats["non_manifold_edges"] == 0 and stats["inconsistent_edges"] > 0
    assert len(np.unique(np.sort(F, axis=1), axis=0)) == len(F)                     # no face twice
    _, notes = repair(PolygonMesh(V, F.ravel(), face_offsets_of_triangles(len(F))))
    assert notes == ["left 1 non-orientable component as it is (faces 0, 1, 2, 3, 4, …)"]
    wide, _ = mobius_band(around, across, width=1.0)
    np.testing.assert_allclose(wide.reshape(around, across, 3)[0, :, 0], 1 + np.linspace(-0.5, 0.5, across))
