# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""core.mesh_files: PLY, OBJ and STL read exactly or refused, written back; a fuzz test of the readers."""

import re
import struct
import time

import numpy as np
import pytest

from simplex_dual.core import MeshError
from simplex_dual.core.attributes import Attribute, PolygonMesh
from simplex_dual.core.generators import icosphere, open_cap, write_obj, write_ply
from simplex_dual.core.mesh_files import FileError, duplicate_faces, parse_mesh, read_mesh, welded, write_mesh

TYPES = {"char": "i1", "uchar": "u1", "short": "i2", "ushort": "u2", "int": "i4", "uint": "u4",
         "float": "f4", "double": "f8"}


def triangles(mesh):
    assert (np.diff(mesh.face_offsets) == 3).all()
    return mesh.corner_verts.reshape(-1, 3)


def polygons(mesh):
    return [mesh.corner_verts[a:b].tolist() for a, b in zip(mesh.face_offsets[:-1], mesh.face_offsets[1:])]


def ply_bytes(fmt, vertex_props, vertex_rows, faces, count_type="uchar", index_type="int", face_props=(),
              face_rows=None, extra_header=""):
    """A PLY file built by hand: vertex_props [(type, name)], rows of values, faces as index lists."""
    header = ["ply", f"format {fmt} 1.0", "comment made by the test", f"element vertex {len(vertex_rows)}"]
    header += [f"property {t} {n}" for t, n in vertex_props]
    header += [f"element face {len(faces)}", f"property list {count_type} {index_type} vertex_indices"]
    header += [f"property {t} {n}" for t, n in face_props]
    header = "\n".join(header) + "\n" + extra_header + "end_header\n"
    if fmt == "ascii":
        body = "".join(" ".join(repr(v) if isinstance(v, float) else str(v) for v in row) + "\n" for row in vertex_rows)
        for k, face in enumerate(faces):
            tail = list(face_rows[k]) if face_rows else []
            body += " ".join(str(v) for v in [len(face), *face, *tail]) + "\n"
        return header.encode() + body.encode()
    order = "<" if fmt == "binary_little_endian" else ">"
    out = bytearray(header.encode())
    for row in vertex_rows:
        for (t, _), v in zip(vertex_props, row):
            out += np.array(v, dtype=order + TYPES[t]).tobytes()
    for k, face in enumerate(faces):
        out += np.array(len(face), dtype=order + TYPES[count_type]).tobytes()
        out += np.array(face, dtype=order + TYPES[index_type]).tobytes()
        for (t, _), v in zip(face_props, face_rows[k] if face_rows else []):
            out += np.array(v, dtype=order + TYPES[t]).tobytes()
    return bytes(out)


SQUARE_POINTS = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.5, 1.0]]
PYRAMID = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [0, 3, 2, 1]]  # four triangles and a quad


# --- PLY ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian", "binary_big_endian"])
@pytest.mark.parametrize("coordinate", ["float", "double", "int", "short"])
def test_ply_reads_every_value_of_every_format_and_type(fmt, coordinate):
    points = np.array(SQUARE_POINTS) if coordinate in ("float", "double") else np.trunc(SQUARE_POINTS) * 3
    rows = [[*(p if coordinate in ("float", "double") else map(int, p)), i * 7, -i, 0.25 * i]
            for i, p in enumerate(points.tolist())]
    props = [(coordinate, "x"), (coordinate, "y"), (coordinate, "z"), ("ushort", "label"), ("char", "tiny"),
             ("double", "quality")]
    data = ply_bytes(fmt, props, rows, PYRAMID, count_type="uchar", index_type="uint",
                     face_props=[("int", "group")], face_rows=[[10 + k] for k in range(5)])
    mesh = parse_mesh(data, ".ply")
    np.testing.assert_array_equal(mesh.points, points)
    assert polygons(mesh) == PYRAMID
    assert mesh.points.dtype == np.float64 and mesh.corner_verts.dtype == np.int64
    label, tiny, quality, group = (mesh.attributes[k] for k in ("label", "tiny", "quality", "group"))
    assert (label.domain, label.data_type) == ("POINT", "INT") and label.values.tolist() == [0, 7, 14, 21, 28]
    assert tiny.data_type == "INT8" and tiny.values.tolist() == [0, -1, -2, -3, -4]
    assert quality.data_type == "FLOAT" and quality.values.tolist() == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert (group.domain, group.data_type) == ("FACE", "INT") and group.values.tolist() == [10, 11, 12, 13, 14]


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian"])
def test_ply_faces_of_mixed_sizes_any_count_type(fmt):
    """Mixed sizes cannot be read with one fixed-size view: the record walk must find every face."""
    rng = np.random.default_rng(1)
    faces = [list(rng.choice(50, size=int(rng.integers(3, 9)), replace=False)) for _ in range(300)]
    points = rng.random((50, 3)).astype(np.float32).astype(float).tolist()
    for count_type in ("uchar", "ushort", "int"):
        data = ply_bytes(fmt, [("float", c) for c in "xyz"], points, faces, count_type=count_type,
                         index_type="int", face_props=[("float", "weight")],
                         face_rows=[[0.5 * k] for k in range(len(faces))])
        mesh = parse_mesh(data, ".ply", repairable=True)
        assert polygons(mesh) == faces
        assert mesh.attributes["weight"].values.tolist() == [0.5 * k for k in range(len(faces))]


def test_ply_colors_uvs_and_other_elements():
    props = [("float", "x"), ("float", "y"), ("float", "z"), ("uchar", "red"), ("uchar", "green"), ("uchar", "blue")]
    rows = [[*p, 10 * i, 20 * i, 30 * i] for i, p in enumerate(SQUARE_POINTS)]
    faces = PYRAMID[:4]
    header_extra = "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
    data = ply_bytes("ascii", props, rows, faces, extra_header=header_extra)
    data = data.replace(b"end_header\n", b"end_header\n")
    body_end = data + b"0 1\n1 2\n"
    mesh = parse_mesh(body_end, ".ply")
    color = mesh.attributes["Col"]
    assert (color.domain, color.data_type) == ("POINT", "BYTE_COLOR")
    np.testing.assert_array_equal(color.values, [[10 * i, 20 * i, 30 * i, 255] for i in range(5)])
    assert set(mesh.attributes) == {"Col"}  # the edge element is checked and skipped
    uv_header = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 1\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\n"
                 "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 6 0 0 1 0 0 1\n")
    uv = parse_mesh(uv_header.encode(), ".ply").attributes["UVMap"]
    assert (uv.domain, uv.data_type) == ("CORNER", "FLOAT2")
    np.testing.assert_array_equal(uv.values, [[0, 0], [1, 0], [0, 1]])


def ball_ply(tmp_path, fmt="binary"):
    V, F = icosphere(1)
    path = tmp_path / "ball.ply"
    if fmt == "ascii":
        write_ply(path, V, F)
    else:
        write_mesh(path, PolygonMesh(V, F.ravel(), np.arange(0, F.size + 1, 3)))
    return path, V, F


def refused(data, ext, kind, *fragments, repairable=False):
    with pytest.raises(MeshError) as info:
        parse_mesh(data, ext, repairable=repairable)
    message = str(info.value)
    assert info.value.kind == kind, (info.value.kind, message)
    assert "\n" not in message
    for fragment in fragments:
        assert fragment in message, message
    return info.value


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian", "binary_big_endian"])
@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_ply_non_finite_coordinates_are_refused_naming_the_vertex(fmt, bad):
    rows = [list(p) for p in SQUARE_POINTS]
    rows[3][1] = bad
    data = ply_bytes(fmt, [("float", c) for c in "xyz"], rows, PYRAMID)
    error = refused(data, ".ply", "non_finite", "NaN or infinite", "(1: 3)")
    assert error.indices.tolist() == [3] and error.domain == "VERT"


def test_ply_out_of_range_and_negative_indices_are_refused():
    data = ply_bytes("binary_little_endian", [("float", c) for c in "xyz"], SQUARE_POINTS,
                     [[0, 1, 4], [1, 2, 5], [2, 3, 4], [-1, 0, 4]])
    error = refused(data, ".ply", "bad_indices", "outside 0..4", "(2: 1, 3)")
    assert error.domain == "FACE" and error.indices.tolist() == [1, 3]


def test_duplicate_faces_in_any_rotation_or_orientation_are_refused_naming_the_pairs():
    faces = PYRAMID + [[4, 0, 1], [2, 1, 4], [1, 2, 3, 0]]   # rotated, reversed, the quad reversed
    data = ply_bytes("ascii", [("float", c) for c in "xyz"], SQUARE_POINTS, faces)
    error = refused(data, ".ply", "duplicate_faces", "face 5 repeats 0", "face 6 repeats 1", "face 7 repeats 4")
    assert error.indices.tolist() == [5, 6, 7] and error.domain == "FACE"
    assert duplicate_faces(np.array([0, 1, 2, 0, 1, 3]), np.array([0, 3, 6])).shape == (0, 2)  # shared edge only
    mesh = parse_mesh(data, ".ply", repairable=True)       # a repair may take them
    assert len(mesh.face_offsets) - 1 == 8


def test_degenerate_faces_are_refused_unless_repairable():
    data = ply_bytes("ascii", [("float", c) for c in "xyz"], SQUARE_POINTS, PYRAMID + [[0, 0, 1], [2, 3]])
    refused(data, ".ply", "degenerate_faces", "(2: 5, 6)")
    assert len(parse_mesh(data, ".ply", repairable=True).face_offsets) == 8


def test_truncated_and_overlong_ply_are_refused(tmp_path):
    path, _, _ = ball_ply(tmp_path)
    data = path.read_bytes()
    header_end = data.index(b"end_header\n") + len(b"end_header\n")
    refused(data[:header_end + 100], ".ply", "truncated", "the file ends inside vertex 8 of 42",
            "42 vertices and 80 faces")
    refused(data[:-7], ".ply", "truncated", "inside face 79 of 80")
    refused(data + b"\x00\x01", ".ply", "bad_file", "2 bytes follow the last element")
    refused(data[:header_end - 5], ".ply", "truncated", "no end_header")
    ascii_path, _, _ = ball_ply(tmp_path, "ascii")
    text = ascii_path.read_bytes()
    refused(text[:-12], ".ply", "truncated", "inside face 79 of 80")
    refused(text + b"7 7\n", ".ply", "bad_file", "2 values follow the last element")


def test_malformed_ply_headers_and_values_name_the_line():
    good = ply_bytes("ascii", [("float", c) for c in "xyz"], SQUARE_POINTS, PYRAMID)
    refused(b"plx" + good[3:], ".ply", "bad_file", "not a PLY file")
    refused(good.replace(b"property float y", b"property flaot y"), ".ply", "bad_file", "header line 6")
    refused(good.replace(b"element vertex 5", b"element vertex five"), ".ply", "bad_file", "whole number")
    refused(good.replace(b"property float z\n", b""), ".ply", "bad_file", "no z property")
    refused(good.replace(b"0.5 0.5 1.0", b"0.5 0,5 1.0"), ".ply", "bad_file", "line 15", "'0,5' is not a number")
    refused(good.replace(b"4 0 3 2 1", b"4 0 3 2.5 1"), ".ply", "bad_file", "holds 2.5")
    refused(good.replace(b"format ascii 1.0", b"format ascii 2.0"), ".ply", "bad_file", "format")


def test_huge_declared_counts_fail_fast_without_allocating():
    good = ply_bytes("binary_little_endian", [("float", c) for c in "xyz"], SQUARE_POINTS, PYRAMID)
    for edited in (good.replace(b"element face 5", b"element face 99999999999999"),
                   good.replace(b"element vertex 5", b"element vertex 99999999999999")):
        start = time.perf_counter()
        refused(edited, ".ply", "truncated")
        assert time.perf_counter() - start < 1.0


# --- OBJ ---------------------------------------------------------------------------------------

OBJ = b"""# a comment
mtllib scene.mtl
o thing
v 0 0 0
v 1 0 0\r
v 1 1 0
v 0 1 0
v 0.5 0.5 1 # apex
v 9 9 9
vt 0 0
vt 1 0
vt 1 1
vn 0 0 1
g side
usemtl red
s off
f 1/1/1 2/2/1 5/3/1
f 2/2 3/3 5/1
\tf -3//1 -2//1 -1//1
f 4 1 \\
  5
f 1 4 3 2
"""


def test_obj_reads_every_corner_form_negative_indices_and_keeps_loose_vertices():
    mesh = parse_mesh(OBJ.replace(b"f 1/1/1 2/2/1 5/3/1\nf 2/2 3/3 5/1\n", b""), ".obj")
    assert mesh.points.shape == (6, 3) and mesh.points[5].tolist() == [9, 9, 9]  # loose vertex 5 kept
    assert polygons(mesh) == [[3, 4, 5], [3, 0, 4], [0, 3, 2, 1]]
    assert mesh.attributes == {}                                 # vn, o, g, s, usemtl, mtllib: nothing


def test_obj_texture_coordinates_become_the_corner_uv_map():
    text = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0.25 0.5\nvt 1 0\nvt 0 1 0\nf 1/1 2/2 3/3\nf 2/2/7 4/1/7 3/-1/7\n"
    mesh = parse_mesh(text, ".obj")
    uv = mesh.attributes["UVMap"]
    assert (uv.domain, uv.data_type) == ("CORNER", "FLOAT2")
    np.testing.assert_array_equal(uv.values, np.float32([[0.25, 0.5], [1, 0], [0, 1], [1, 0], [0.25, 0.5], [0, 1]]))
    assert polygons(mesh) == [[0, 1, 2], [1, 3, 2]]


def test_obj_refusals_name_the_line():
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 x\nf 1 2 3\n", ".obj", "bad_file", "line 3", "'x' is not a number")
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", ".obj", "bad_indices", "outside 1..3", "(1: 0)")
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", ".obj", "bad_indices")
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\n", ".obj", "bad_indices")
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n", ".obj", "non_finite", "(1: 2)")
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1\nf 1 2 3\n", ".obj", "bad_file", "line 3", "x y z")
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n", ".obj", "bad_file", "line 4", "'l'")
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2 3\n", ".obj", "bad_file", "line 4", "texture coordinates")
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3.0\n", ".obj", "bad_file", "line 4", "whole number")
    refused(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 3 1 2\n", ".obj", "duplicate_faces", "face 1 repeats 0")


# --- STL ---------------------------------------------------------------------------------------

def stl_binary(corners):
    corners = np.asarray(corners, dtype="<f4").reshape(-1, 3, 3)
    out = b"solid but binary".ljust(80, b" ") + struct.pack("<I", len(corners))
    for triangle in corners:
        out += np.zeros(3, "<f4").tobytes() + triangle.tobytes() + b"\0\0"
    return out


def stl_ascii(corners):
    lines = ["solid test"]
    for triangle in np.asarray(corners, dtype=float).reshape(-1, 3, 3):
        lines += ["  facet normal 0 0 1", "    outer loop"]
        lines += [f"      vertex {x!r} {y!r} {z!r}" for x, y, z in triangle]
        lines += ["    endloop", "  endfacet"]
    return ("\n".join(lines + ["endsolid test"]) + "\n").encode()


@pytest.mark.parametrize("make", [stl_binary, stl_ascii])
def test_stl_welds_equal_coordinates_in_first_appearance_order(make):
    corners = [[[1, 0, 0], [0, 1, 0], [0, 0, -0.0]], [[0, 0, 0], [0, 1, 0], [0.5, 0.5, 1]]]
    mesh = parse_mesh(make(corners), ".stl")
    assert mesh.points.tolist() == [[1, 0, 0], [0, 1, 0], [0, 0, 0], [0.5, 0.5, 1]]  # -0.0 is 0.0
    assert triangles(mesh).tolist() == [[0, 1, 2], [2, 1, 3]]


def test_stl_refusals():
    corners = [[[1, 0, 0], [0, 1, 0], [0, 0, 0]], [[0, 0, 0], [0, 1, 0], [np.nan, 0.5, 1]]]
    refused(stl_binary(corners), ".stl", "non_finite", "(1: 1)")
    refused(stl_binary(corners[:1])[:-10], ".stl", "truncated", "inside triangle 0 of 1")
    good = stl_binary(corners[:1])
    refused(good + b"xx", ".stl", "bad_file", "2 bytes follow")
    refused(stl_ascii(corners[:1]).replace(b"outer loop", b"outer lop"), ".stl", "bad_file", "'lop'")
    refused(stl_ascii(corners[:1]).replace(b"vertex 1.0", b"vertex 1.O"), ".stl", "bad_file", "'1.O'")
    refused(stl_ascii(corners[:1]).replace(b"endloop\n", b""), ".stl", "truncated")


def test_welded_is_exact_on_a_large_soup():
    V, F = icosphere(3)
    corners = V[F].reshape(-1, 3)
    mesh = welded(corners)
    np.testing.assert_array_equal(mesh.points[triangles(mesh)], V[F])
    assert len(mesh.points) == len(V)


# --- files and writers -------------------------------------------------------------------------

def test_read_mesh_file_errors(tmp_path):
    with pytest.raises(FileError, match="no such file"):
        read_mesh(tmp_path / "missing.ply")
    (tmp_path / "folder.ply").mkdir()
    with pytest.raises(FileError, match="folder"):
        read_mesh(tmp_path / "folder.ply")
    with pytest.raises(FileError, match="unknown file type"):
        read_mesh(tmp_path / "mesh.xyz")


def test_ascii_generators_read_back_exactly(tmp_path):
    V, F = open_cap()
    write_ply(tmp_path / "cap.ply", V, F)
    write_obj(tmp_path / "cap.obj", V, F)
    for name in ("cap.ply", "cap.obj"):
        mesh = read_mesh(tmp_path / name)
        np.testing.assert_allclose(mesh.points, V, rtol=1e-7, atol=1e-7)  # 'float': float32
        np.testing.assert_array_equal(triangles(mesh), F)


def every_kind_of_attribute(n, f, k):
    rng = np.random.default_rng(3)
    return {
        "quality": Attribute("POINT", "FLOAT", rng.random(n).astype(np.float32)),
        "label": Attribute("POINT", "INT", rng.integers(-9, 9, n).astype(np.int32)),
        "flag": Attribute("FACE", "BOOLEAN", rng.random(f) < 0.5),
        "small": Attribute("FACE", "INT8", rng.integers(-9, 9, f).astype(np.int8)),
        "direction": Attribute("POINT", "FLOAT_VECTOR", rng.random((n, 3)).astype(np.float32)),
        "pair": Attribute("FACE", "INT16_2D", rng.integers(-9, 9, (f, 2)).astype(np.int16)),
        "pair32": Attribute("POINT", "INT32_2D", rng.integers(-9, 9, (n, 2)).astype(np.int32)),
        "rotation": Attribute("FACE", "QUATERNION", rng.random((f, 4)).astype(np.float32)),
        "matrix": Attribute("POINT", "FLOAT4X4", rng.random((n, 4, 4)).astype(np.float32)),
        "linear": Attribute("POINT", "FLOAT_COLOR", rng.random((n, 4)).astype(np.float32)),
        "paint": Attribute("POINT", "BYTE_COLOR", rng.integers(0, 256, (n, 4)).astype(np.uint8)),
        "st": Attribute("POINT", "FLOAT2", rng.random((n, 2)).astype(np.float32)),
        "UVMap": Attribute("CORNER", "FLOAT2", rng.random((k, 2)).astype(np.float32)),
        "has space": Attribute("POINT", "FLOAT", np.zeros(n, np.float32)),
    }


def test_ply_writer_keeps_every_point_and_face_attribute_exactly(tmp_path):
    V, F = icosphere(1)
    attributes = every_kind_of_attribute(len(V), len(F), F.size)
    mesh = PolygonMesh(V, F.ravel(), np.arange(0, F.size + 1, 3), None, attributes)
    dropped = write_mesh(tmp_path / "all.ply", mesh)
    assert sorted(dropped) == ["UVMap", "has space"]
    back = read_mesh(tmp_path / "all.ply")
    for domain in ("POINT", "FACE"):  # each domain keeps its order
        assert ([n for n, a in back.attributes.items() if a.domain == domain]
                == [n for n, a in attributes.items() if a.domain == domain and n not in dropped])
    for name, attribute in back.attributes.items():
        original = attributes[name]
        assert (attribute.domain, attribute.data_type) == (original.domain, original.data_type), name
        assert attribute.values.dtype == original.values.dtype and np.array_equal(attribute.values, original.values)
    np.testing.assert_array_equal(back.points, V.astype(np.float32))
    header = (tmp_path / "all.ply").read_bytes().split(b"end_header")[0]
    assert b"property uchar red" in header and b"format binary_little_endian" in header


def test_ply_writer_uses_double_where_float_would_lose_the_range(tmp_path):
    V, F = icosphere(0)
    for scale in (1e-300, 1e300):
        write_mesh(tmp_path / "s.ply", PolygonMesh(V * scale, F.ravel(), np.arange(0, F.size + 1, 3)))
        back = read_mesh(tmp_path / "s.ply")
        np.testing.assert_array_equal(back.points, V * scale)


def test_ply_writer_mixed_face_sizes_with_face_attributes(tmp_path):
    cv = np.concatenate([np.ravel(f) for f in PYRAMID])
    offsets = np.concatenate([[0], np.cumsum([len(f) for f in PYRAMID])])
    mesh = PolygonMesh(np.array(SQUARE_POINTS), cv, offsets, None,
                       {"g": Attribute("FACE", "INT", np.arange(5, dtype=np.int32))})
    write_mesh(tmp_path / "m.ply", mesh)
    back = read_mesh(tmp_path / "m.ply")
    assert polygons(back) == PYRAMID and back.attributes["g"].values.tolist() == [0, 1, 2, 3, 4]


def test_obj_writer_is_exact_and_keeps_the_uv_map(tmp_path):
    V, F = icosphere(1)
    V = V * np.pi
    attributes = every_kind_of_attribute(len(V), len(F), F.size)
    mesh = PolygonMesh(V, F.ravel(), np.arange(0, F.size + 1, 3), None, attributes)
    dropped = write_mesh(tmp_path / "a.obj", mesh)
    assert "UVMap" not in dropped and set(dropped) == set(attributes) - {"UVMap"}
    back = read_mesh(tmp_path / "a.obj")
    np.testing.assert_array_equal(back.points, V)                 # repr: exact float64
    np.testing.assert_array_equal(triangles(back), F)
    np.testing.assert_array_equal(back.attributes["UVMap"].values, attributes["UVMap"].values)


def test_stl_writer_triangles_only(tmp_path):
    V, F = icosphere(1)
    write_mesh(tmp_path / "a.stl", PolygonMesh(V, F.ravel(), np.arange(0, F.size + 1, 3)))
    back = read_mesh(tmp_path / "a.stl")
    np.testing.assert_array_equal(back.points[triangles(back)], V[F].astype(np.float32))
    quad = PolygonMesh(np.array(SQUARE_POINTS), np.arange(4), np.array([0, 4]))
    with pytest.raises(MeshError) as info:
        write_mesh(tmp_path / "q.stl", quad)
    assert info.value.kind == "not_triangles"


# --- fuzz --------------------------------------------------------------------------------------

ALLOWED_KINDS = {"bad_file", "truncated", "non_finite", "bad_indices", "degenerate_faces", "duplicate_faces"}


def seeds():
    """Valid files of every format: (extension, bytes)."""
    V, F = icosphere(1)
    V32 = V.astype(np.float32).astype(np.float64)
    mixed = F.tolist()
    ascii_ply = ply_bytes("ascii", [("float", c) for c in "xyz"] + [("uchar", "red"), ("uchar", "green"),
                                                                    ("uchar", "blue")],
                          [[*p, 1, 2, 3] for p in V32.tolist()], mixed, face_props=[("int", "id")],
                          face_rows=[[k] for k in range(len(mixed))])
    binary = ply_bytes("binary_little_endian", [("float", c) for c in "xyz"], V32.tolist(), F.tolist())
    big = ply_bytes("binary_big_endian", [("double", c) for c in "xyz"], V.tolist(), F.tolist(),
                    count_type="int", index_type="uint")
    quads = [[0, 1, 2, 3], [4, 0, 3, 5], [1, 4, 5, 2], [4, 1, 0], [3, 2, 5]]
    prism = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0, 1], [0.5, 1, 1]]
    walk = ply_bytes("binary_little_endian", [("float", c) for c in "xyz"], prism, quads, count_type="ushort")
    obj = "".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in V.tolist()) + "vt 0 0\nvt 1 0\nvt 0 1\n"
    obj += "".join(f"f {a + 1}/1 {b + 1}/2 {c + 1}/3\n" for a, b, c in F.tolist())
    walk_ascii = ply_bytes("ascii", [("float", c) for c in "xyz"], prism, quads, face_props=[("uchar", "tag")],
                           face_rows=[[k] for k in range(len(quads))])
    return [(".ply", ascii_ply), (".ply", binary), (".ply", big), (".ply", walk), (".ply", walk_ascii),
            (".obj", obj.encode()),
            (".stl", stl_binary(V32[F])), (".stl", stl_ascii(V32[F]))]


def mutate(data, rng):
    """One seeded mutation: a truncation, byte flips, or an edit of a header line or a number."""
    data = bytearray(data)
    choice = rng.integers(6)
    if choice == 0:
        return bytes(data[:int(rng.integers(0, len(data)))])
    if choice == 1:
        for _ in range(int(rng.integers(1, 4))):
            data[int(rng.integers(len(data)))] = int(rng.integers(256))
        return bytes(data)
    text = bytes(data)
    numbers = [m for m in re.finditer(rb"-?\d+(\.\d+)?(e-?\d+)?", text[:4000])]
    if choice == 2 and numbers:  # a number (a count in a header, an index, a coordinate) replaced
        m = numbers[int(rng.integers(len(numbers)))]
        new = [b"0", b"-1", b"99999999999", b"3", b"nan", b"1e999", b"7.5", b"x"][int(rng.integers(8))]
        return text[:m.start()] + new + text[m.end():]
    lines = text.split(b"\n")
    k = int(rng.integers(min(len(lines), 40)))
    if choice == 3:                                         # a line dropped
        return b"\n".join(lines[:k] + lines[k + 1:])
    if choice == 4:                                         # a line repeated
        return b"\n".join(lines[:k + 1] + lines[k:])
    words = [b"float", b"double", b"uchar", b"int", b"list", b"vertex", b"face", b"f", b"v", b"vt", b"facet"]
    lines[k] = re.sub(rb"\b(float|double|uchar|int|list|vertex|face|f|v|vt|facet)\b",
                      words[int(rng.integers(len(words)))], lines[k], count=1)
    return b"\n".join(lines)


def declared_counts(ext, data):
    """(vertices, faces) a mutated file declares, as far as its own text says (None: unknown)."""
    if ext == ".ply":
        header = data.split(b"end_header")[0]
        v = re.search(rb"^element vertex (\d+)\s*$", header, re.M)
        f = re.search(rb"^element face (\d+)\s*$", header, re.M)
        return int(v.group(1)) if v else None, int(f.group(1)) if f else 0
    if ext == ".obj":
        text = re.sub(rb"\\\r?\n", b" ", data)
        return (len(re.findall(rb"(?m)^[ \t]*v[ \t]", text)), len(re.findall(rb"(?m)^[ \t]*f[ \t]", text)))
    if data.lstrip()[:5].lower() == b"solid" and len(data) != 84 + 50 * struct.unpack("<I", data[80:84])[0]:
        return None, len(re.findall(rb"(?i)\bendfacet\b", data))
    return None, struct.unpack("<I", data[80:84])[0] if len(data) >= 84 else None


def test_fuzz_mutated_files_are_read_exactly_or_refused_in_one_sentence():
    """A few hundred seeded mutations: never another exception, never a hang, never a wrong mesh."""
    rng = np.random.default_rng(12)
    accepted = refused_count = 0
    start = time.perf_counter()
    for ext, seed in seeds():
        for _ in range(60):
            data = mutate(seed, rng)
            began = time.perf_counter()
            try:
                mesh = parse_mesh(data, ext)
            except MeshError as error:
                assert error.kind in ALLOWED_KINDS, (ext, error.kind, str(error))
                assert str(error) and "\n" not in str(error)
                refused_count += 1
            else:
                accepted += 1
                n, f = len(mesh.points), len(mesh.face_offsets) - 1
                assert np.isfinite(mesh.points).all()
                assert mesh.corner_verts.size == 0 or (0 <= mesh.corner_verts.min() and mesh.corner_verts.max() < n)
                assert mesh.face_offsets[0] == 0 and mesh.face_offsets[-1] == mesh.corner_verts.size
                assert (np.diff(mesh.face_offsets) >= 3).all()
                vertices, faces = declared_counts(ext, data)
                assert faces is None or f == faces, (ext, f, faces)
                assert vertices is None or n == vertices, (ext, n, vertices)
                for attribute in mesh.attributes.values():
                    assert len(attribute.values) == mesh.domain_size(attribute.domain)
            assert time.perf_counter() - began < 2.0, "a mutated file took too long"
    assert accepted > 20 and refused_count > 250
    assert time.perf_counter() - start < 30
