# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""core.mesh_files pinned exactly: every refusal's whole sentence, the boundaries of each format
(empty elements, the last byte, 255/256 corners, float32's range), the bytes the writers put
down, and writes split into many blocks (CHUNK_ITEMS made small) equal to one-block writes."""

import struct

import numpy as np
import pytest

from simplex_dual.core import MeshError
from simplex_dual.core import mesh_files as mf
from simplex_dual.core.attributes import Attribute, PolygonMesh
from simplex_dual.core.mesh_files import FileError, parse_mesh, read_mesh, write_mesh

TRIANGLE = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
SQUARE = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.5, 1.0]]


def refusal(data, ext, repairable=False):
    with pytest.raises(MeshError) as info:
        parse_mesh(data, ext, repairable=repairable)
    return info.value


def said(data, ext, kind, message, repairable=False):
    """The refusal's kind and whole sentence."""
    error = refusal(data, ext, repairable)
    assert (error.kind, str(error)) == (kind, message)
    return error


def polygons(mesh):
    return [mesh.corner_verts[a:b].tolist() for a, b in zip(mesh.face_offsets[:-1], mesh.face_offsets[1:])]


def mesh_of(points, faces, attributes=None):
    cv = np.array([v for f in faces for v in f], dtype=np.int64)
    offsets = np.concatenate([[0], np.cumsum([len(f) for f in faces])]).astype(np.int64)
    return PolygonMesh(np.asarray(points, dtype=np.float64), cv, offsets, None, attributes or {})


def binary_ply(vertex_header, vertex_bytes, face_header="", face_bytes=b"", faces=None, order="<"):
    """A binary PLY from header fragments and packed bodies (faces: the face element's count)."""
    fmt = "binary_little_endian" if order == "<" else "binary_big_endian"
    header = f"ply\nformat {fmt} 1.0\n{vertex_header}"
    if faces is not None:
        header += f"element face {faces}\n{face_header}"
    return (header + "end_header\n").encode() + vertex_bytes + face_bytes


def xyz_header(n):
    return f"element vertex {n}\nproperty float x\nproperty float y\nproperty float z\n"


def xyz_bytes(points):
    return np.asarray(points, dtype="<f4").tobytes()


def face_record(corners, count="<u1", index="<i4"):
    return np.array(len(corners), dtype=count).tobytes() + np.array(corners, dtype=index).tobytes()


LIST = "property list uchar int vertex_indices\n"


# --- STL: sizes, boundaries, whole sentences ---------------------------------------------------

def binary_stl(corners, header=b"", count=None):
    corners = np.asarray(corners, dtype="<f4").reshape(-1, 3, 3)
    out = header.ljust(80, b" ") + struct.pack("<I", len(corners) if count is None else count)
    for triangle in corners:
        out += np.zeros(3, "<f4").tobytes() + triangle.tobytes() + b"\0\0"
    return out


def test_stl_of_no_triangles_is_an_empty_mesh():
    for data in (binary_stl([]), b"solid empty\nendsolid empty\n"):
        mesh = parse_mesh(data, ".stl")
        assert mesh.points.shape == (0, 3) and mesh.points.dtype == np.float64
        assert mesh.corner_verts.shape == (0,) and mesh.corner_verts.dtype == np.int64
        assert mesh.face_offsets.tolist() == [0] and mesh.face_offsets.dtype == np.int64


def test_stl_sizes_around_the_header_and_the_records_give_the_exact_sentence():
    one = binary_stl([TRIANGLE])
    said(one[:83], ".stl", "truncated", "the binary STL file ends inside its 84-byte header")
    said(one[:84], ".stl", "truncated", "the file ends inside triangle 0 of 1 (the header declares 1 triangles)")
    two = binary_stl([TRIANGLE, TRIANGLE], count=2)
    said(two[:134], ".stl", "truncated", "the file ends inside triangle 1 of 2 (the header declares 2 triangles)")
    said(two[:150], ".stl", "truncated", "the file ends inside triangle 1 of 2 (the header declares 2 triangles)")
    said(two + b"x", ".stl", "bad_file", "1 bytes follow the 2 triangles the header declares")
    said(one + b"xyz", ".stl", "bad_file", "3 bytes follow the 1 triangles the header declares")


def test_stl_welding_keeps_every_coordinate_in_its_place():
    corners = [[[1, 2, 3], [4, 5, 6], [7, 8, 9]], [[4, 5, 6], [1, 2, 3], [10, 11, 12]]]
    for data in (binary_stl(corners), ascii_stl(corners)):
        mesh = parse_mesh(data, ".stl")
        assert mesh.points.tolist() == [[1, 2, 3], [4, 5, 6], [7, 8, 9], [10, 11, 12]]
        assert polygons(mesh) == [[0, 1, 2], [1, 0, 3]]
        assert mesh.face_offsets.dtype == np.int64 and mesh.corner_verts.dtype == np.int64


def ascii_stl(corners, lead=""):
    lines = [f"{lead}solid test"]
    for triangle in np.asarray(corners, dtype=float).reshape(-1, 3, 3):
        lines += ["facet normal 0 0 1", "outer loop", *(f"vertex {x!r} {y!r} {z!r}" for x, y, z in triangle),
                  "endloop", "endfacet"]
    return ("\n".join(lines + ["endsolid test"]) + "\n").encode()


def test_ascii_stl_after_leading_blanks_and_its_refusals():
    corners = [TRIANGLE, [[0, 0, 1], [1, 0, 1], [0, 1, 1]]]
    mesh = parse_mesh(ascii_stl(corners, lead="\n  "), ".stl")
    assert mesh.points.tolist() == [*TRIANGLE, [0, 0, 1], [1, 0, 1], [0, 1, 1]]
    good = ascii_stl(corners)
    for old, new, column in ((b"facet normal 0 0 1\nouter", b"facex normal 0 0 1\nouter", "'facet'"),
                             (b"outer loop", b"outr loop", "'outer'"), (b"endloop", b"endlop", "'endloop'"),
                             (b"endfacet", b"endfacit", "'endfacet'")):
        error = refusal(good.replace(old, new, 1), ".stl")
        assert error.kind == "bad_file" and str(error).startswith("facet 0 of the ASCII STL file has ")
        assert str(error).endswith(f"where {column} belongs")
    said(good.replace(b"vertex 0.0 0.0 1.0", b"vertex 0.0 0.0 1.x"), ".stl", "bad_file",
         "facet 1 of the ASCII STL file has '1.x' where a number belongs")
    said(good.replace(b"endfacet\nendsolid", b"endsolid"), ".stl", "truncated",
         "the ASCII STL file ends inside facet 1")
    long_number = b"0." + b"0" * 61 + b"1"                     # 64 characters: still read
    assert len(long_number) == 64
    mesh = parse_mesh(good.replace(b"vertex 1.0 0.0 0.0", b"vertex " + long_number + b" 0.0 0.0", 1), ".stl")
    assert mesh.points[1].tolist() == [float(long_number), 0, 0]
    said(good.replace(b"vertex 1.0 0.0 0.0", b"vertex " + long_number + b"5 0.0 0.0", 1), ".stl", "bad_file",
         "line 5: not an ASCII STL file (a word of 65 characters)")


def test_stl_that_starts_with_solid_is_read_as_text_unless_a_zero_byte_is_in_its_first_4096():
    binary = b"solid x\n" + b" " * 4087 + b"\0"              # a zero byte at 4095: binary
    said(binary, ".stl", "truncated", "the file ends inside triangle 80 of 538976288 "
                                      "(the header declares 538976288 triangles)")  # the count is 4 spaces
    text = b"solid x\n" + b" " * 4088 + b"\0"                # at 4096: read as text
    said(text, ".stl", "truncated", "the ASCII STL file ends inside facet 0")


def test_stl_writer_bytes(tmp_path):
    points = [[0, 0, 0], [2, 0, 0], [0, 3, 0], [1, 1, 1], [5, 5, 5]]
    mesh = mesh_of(points, [[0, 1, 2], [0, 2, 1], [3, 3, 4]], {"w": Attribute("POINT", "FLOAT", np.zeros(5, np.float32))})
    assert write_mesh(tmp_path / "a.stl", mesh) == ["w"]
    data = (tmp_path / "a.stl").read_bytes()
    assert data[:80] == b"simplex_dual".ljust(80, b" ") and len(data) == 84 + 3 * 50
    assert struct.unpack("<I", data[80:84]) == (3,)
    table = np.frombuffer(data, dtype=mf.STL_RECORD, offset=84)
    np.testing.assert_array_equal(table["normal"], [[0, 0, 1], [0, 0, -1], [0, 0, 0]])  # unit; none when degenerate
    np.testing.assert_array_equal(table["corners"], np.float32(points)[[[0, 1, 2], [0, 2, 1], [3, 3, 4]]])
    assert (table["attribute"] == 0).all()
    tilted = mesh_of([[0, 0, 0], [1, 0, 0], [0, 1, 1]], [[0, 1, 2]])
    write_mesh(tmp_path / "t.stl", tilted, comments=["made\nby\rhand"])
    data = (tmp_path / "t.stl").read_bytes()
    assert data[:80] == b"made by hand".ljust(80, b" ")
    np.testing.assert_array_equal(np.frombuffer(data, dtype=mf.STL_RECORD, offset=84)["normal"],
                                  np.float32([[0, -np.sqrt(0.5), np.sqrt(0.5)]]))
    write_mesh(tmp_path / "s.stl", tilted, comments=["Solid" + "é" + "x" * 100, "second"])
    data = (tmp_path / "s.stl").read_bytes()
    assert data[:80] == (b"binary Solid?" + b"x" * 100)[:80]   # never read as an ASCII STL
    assert parse_mesh(data, ".stl").points.shape == (3, 3)
    with pytest.raises(MeshError) as info:
        write_mesh(tmp_path / "q.stl", mesh_of(SQUARE, [[0, 1, 4], [0, 1, 2, 3], [1, 2, 4], [4, 3, 2, 1]]))
    error = info.value
    assert (error.kind, error.domain, error.indices.tolist()) == ("not_triangles", "FACE", [1, 3])
    assert str(error) == "STL files hold triangles only; these faces are not (2: 1, 3)"


# --- PLY: empty and one-record elements, lists beside scalars, the last byte -------------------

def test_binary_ply_without_faces_or_face_element_keeps_types():
    props = "property int group\n" + LIST + "property uchar flag\n"
    for data in (binary_ply(xyz_header(3), xyz_bytes(TRIANGLE), props, faces=0),
                 binary_ply(xyz_header(3), xyz_bytes(TRIANGLE))):
        mesh = parse_mesh(data, ".ply")
        assert mesh.points.tolist() == TRIANGLE
        assert mesh.corner_verts.shape == (0,) and mesh.face_offsets.tolist() == [0]
    mesh = parse_mesh(binary_ply(xyz_header(3), xyz_bytes(TRIANGLE), props, faces=0), ".ply")
    assert [(n, a.domain, a.data_type, a.values.shape) for n, a in mesh.attributes.items()] == [
        ("group", "FACE", "INT", (0,)), ("flag", "FACE", "INT", (0,))]


@pytest.mark.parametrize("order", ["<", ">"])
def test_binary_ply_of_one_face_with_scalars_around_the_lists(order):
    """A scalar before vertex_indices and a texcoord list after it: record 0's layout is what
    the fixed-size view reads."""
    header = "property uchar flag\n" + LIST + "property list uchar float texcoord\nproperty short tag\n"
    record = (np.array(7, order + "u1").tobytes() + face_record([2, 0, 1], order + "u1", order + "i4")
              + np.array(6, order + "u1").tobytes() + np.array([0, 0.5, 1, 0, 0, 1], order + "f4").tobytes()
              + np.array(-3, order + "i2").tobytes())
    points = np.asarray(TRIANGLE, order + "f4").tobytes()
    mesh = parse_mesh(binary_ply(xyz_header(3), points, header, record, faces=1, order=order), ".ply")
    assert polygons(mesh) == [[2, 0, 1]]
    assert mesh.attributes["flag"].values.tolist() == [7] and mesh.attributes["tag"].values.tolist() == [-3]
    assert mesh.attributes["UVMap"].values.tolist() == [[0, 0.5], [1, 0], [0, 1]]


def mixed_faces_ply(faces, flags=None, declared=None, count="<u1"):
    """Binary PLY over SQUARE with a face scalar before the list when ``flags`` is given."""
    header = ("property uchar flag\n" if flags is not None else "") + \
        f"property list {mf.PLY_NAMES[np.dtype(count).str[1:]]} int vertex_indices\n"
    body = b"".join((np.array(flags[k], "<u1").tobytes() if flags is not None else b"") + face_record(f, count)
                    for k, f in enumerate(faces))
    return binary_ply(xyz_header(5), xyz_bytes(SQUARE), header, body, faces=len(faces) if declared is None else declared)


def test_binary_ply_faces_of_mixed_sizes_with_a_scalar_first():
    faces = [[0, 1, 4], [0, 3, 2, 1], [1, 2, 4], [2, 3, 4]]
    mesh = parse_mesh(mixed_faces_ply(faces, flags=[5, 6, 7, 8]), ".ply")
    assert polygons(mesh) == faces and mesh.attributes["flag"].values.tolist() == [5, 6, 7, 8]
    for count in ("<i2", "<i4"):
        assert polygons(parse_mesh(mixed_faces_ply(faces, count=count), ".ply")) == faces


def test_empty_faces_are_read_when_repairable_even_as_the_last_byte():
    mesh = parse_mesh(mixed_faces_ply([[], []]), ".ply", repairable=True)
    assert mesh.face_offsets.tolist() == [0, 0, 0]
    mesh = parse_mesh(mixed_faces_ply([[0, 1, 4], []]), ".ply", repairable=True)   # its count is the last byte
    assert mesh.face_offsets.tolist() == [0, 3, 3] and polygons(mesh) == [[0, 1, 4], []]
    mesh = parse_mesh(mixed_faces_ply([[]]), ".ply", repairable=True)
    assert mesh.face_offsets.tolist() == [0, 0]
    said(mixed_faces_ply([[0, 1, 4], []]), ".ply", "degenerate_faces",
         "faces with fewer than 3 corners or a vertex used twice (1: 1)")


def test_binary_ply_truncations_name_the_record_where_the_data_ends():
    faces = [[0, 1, 2], [0, 1, 2, 3], [1, 2, 3]]                 # 43 bytes of faces
    for declared in (4, 11, 43):
        said(mixed_faces_ply(faces, declared=declared), ".ply", "truncated",
             f"the file ends inside face 3 of {declared} (the header declares 5 vertices and {declared} faces)",
             repairable=True)
    said(mixed_faces_ply(faces[:2], declared=4), ".ply", "truncated",       # the first record past the end
         "the file ends inside face 2 of 4 (the header declares 5 vertices and 4 faces)")
    said(mixed_faces_ply([[0, 1, 2]], declared=2), ".ply", "truncated",
         "the file ends inside face 1 of 2 (the header declares 5 vertices and 2 faces)")
    negative = mixed_faces_ply([[0, 1, 2]], count="<i1").replace(b"\x03\x00\x00\x00\x00", b"\xff\x00\x00\x00\x00")
    said(negative, ".ply", "bad_file", "face 0 has a negative vertex_indices length")
    only_vertices = binary_ply(xyz_header(3), xyz_bytes(TRIANGLE)[:-1])
    said(only_vertices, ".ply", "truncated", "the file ends inside vertex 2 of 3 (the header declares 3 vertices)")
    said(binary_ply(xyz_header(3), xyz_bytes(TRIANGLE) + b"\0"), ".ply", "bad_file",
         "1 bytes follow the last element the header declares (3 vertices)")


def test_a_huge_declared_face_count_names_the_record_where_the_data_ends():
    said(mixed_faces_ply([[0, 1, 2], [0, 1, 2, 3], [1, 2, 3]], declared=1000), ".ply", "truncated",
         "the file ends inside face 3 of 1000 (the header declares 5 vertices and 1000 faces)", repairable=True)
    said(ascii_ply(FIVE, ["3 0 1 2", "4 0 1 2 3", "3 1 2 3"], declared=1000), ".ply", "truncated",
         "the file ends inside face 3 of 1000 (the header declares 5 vertices and 1000 faces)")


def test_ply_uint_properties_above_int32_become_float():
    header = xyz_header(3) + "property uint big\nproperty uint fits\nproperty ushort small\n"
    rows = b"".join(np.array(p, "<f4").tobytes() + struct.pack("<IIH", big, fits, 65535)
                    for p, big, fits in zip(TRIANGLE, (2 ** 31, 0, 1), (2 ** 31 - 1, 0, 1)))
    data = binary_ply(header, rows)
    attributes = parse_mesh(data, ".ply").attributes
    assert (attributes["big"].data_type, attributes["big"].values.dtype) == ("FLOAT", np.float32)
    assert attributes["big"].values.tolist() == [2.0 ** 31, 0, 1]
    assert (attributes["fits"].data_type, attributes["fits"].values.tolist()) == ("INT", [2 ** 31 - 1, 0, 1])
    assert (attributes["small"].data_type, attributes["small"].values.tolist()) == ("INT", [65535] * 3)


# --- writers: headers, count types, names that are taken, blocks -------------------------------

def header_lines(path):
    data = path.read_bytes()
    return data[:data.index(b"end_header\n")].decode().splitlines()


def test_ply_writer_header_is_exact(tmp_path):
    attributes = {"weight": Attribute("POINT", "FLOAT", np.float32([1, 2, 3])),
                  "paint": Attribute("POINT", "BYTE_COLOR", np.uint8([[1, 2, 3, 4]] * 3)),
                  "label": Attribute("FACE", "INT", np.int32([7])),
                  "small": Attribute("FACE", "INT8", np.int8([-1])),
                  "flag": Attribute("FACE", "BOOLEAN", np.array([True])),
                  "edge_w": Attribute("EDGE", "FLOAT", np.float32([0, 0, 0])),
                  "uv": Attribute("CORNER", "FLOAT2", np.float32([[0, 0]] * 3))}
    dropped = write_mesh(tmp_path / "a.ply", mesh_of(TRIANGLE, [[0, 1, 2]], attributes), comments=["one\ntwo\rthree"])
    assert dropped == ["edge_w", "uv"]
    assert header_lines(tmp_path / "a.ply") == [
        "ply", "format binary_little_endian 1.0", "comment one two three",
        "comment simplex_dual_attribute vertex paint BYTE_COLOR red green blue alpha",
        "comment simplex_dual_attribute face flag BOOLEAN flag",
        "element vertex 3", "property float x", "property float y", "property float z", "property float weight",
        "property uchar red", "property uchar green", "property uchar blue", "property uchar alpha",
        "element face 1", "property list uchar int vertex_indices", "property int label", "property char small",
        "property uchar flag"]
    back = read_mesh(tmp_path / "a.ply")
    assert polygons(back) == [[0, 1, 2]] and list(back.attributes) == ["weight", "paint", "label", "small", "flag"]


@pytest.mark.parametrize("corners, count_name", [(255, "uchar"), (256, "int")])
def test_ply_writer_count_type_holds_the_largest_face(tmp_path, corners, count_name):
    angle = np.linspace(0, 2 * np.pi, corners, endpoint=False)
    points = np.stack([np.cos(angle), np.sin(angle), np.zeros(corners)], axis=1)
    faces = [list(range(corners)), [0, 1, corners - 1]]         # mixed sizes: the record-by-record writer
    for chosen in (faces, faces[:1]):
        write_mesh(tmp_path / "big.ply", mesh_of(points, chosen))
        assert f"property list {count_name} int vertex_indices" in header_lines(tmp_path / "big.ply")
        assert polygons(read_mesh(tmp_path / "big.ply")) == chosen
    write_mesh(tmp_path / "t.ply", mesh_of(TRIANGLE, [[0, 1, 2]]))
    assert "property list uchar int vertex_indices" in header_lines(tmp_path / "t.ply")


def test_ply_writer_mixed_sizes_without_face_attributes(tmp_path):
    faces = [[0, 1, 4], [0, 3, 2, 1], [1, 2, 4], [2, 3, 4], [3, 0, 4]]
    write_mesh(tmp_path / "m.ply", mesh_of(SQUARE, faces))
    data = (tmp_path / "m.ply").read_bytes()
    body = data[data.index(b"end_header\n") + 11:]
    assert body[5 * 12:] == b"".join(face_record(f) for f in faces)
    assert polygons(read_mesh(tmp_path / "m.ply")) == faces


def test_ply_writer_leaves_out_names_that_are_taken_and_keeps_the_rest(tmp_path):
    n = len(SQUARE)
    attributes = {"x": Attribute("POINT", "FLOAT", np.zeros(n, np.float32)),
                  "has space": Attribute("POINT", "FLOAT", np.zeros(n, np.float32)),
                  "after": Attribute("POINT", "INT", np.arange(n, dtype=np.int32)),
                  "texcoord": Attribute("FACE", "FLOAT", np.zeros(2, np.float32)),
                  "vertex_indices": Attribute("FACE", "INT", np.zeros(2, np.int32)),
                  "kept": Attribute("FACE", "FLOAT", np.float32([0.5, 1.5]))}
    dropped = write_mesh(tmp_path / "n.ply", mesh_of(SQUARE, [[0, 1, 4], [0, 3, 2, 1]], attributes))
    assert dropped == ["x", "has space", "texcoord", "vertex_indices"]
    back = read_mesh(tmp_path / "n.ply")
    assert list(back.attributes) == ["after", "kept"] and back.attributes["after"].values.tolist() == list(range(n))


@pytest.mark.parametrize("taken", ["red", "green", "blue", "alpha"])
def test_a_byte_color_whose_channel_names_are_taken_keeps_its_own_names(tmp_path, taken):
    colors = np.uint8([[10, 20, 30, 40], [50, 60, 70, 80], [90, 100, 110, 120]])
    attributes = {taken: Attribute("POINT", "FLOAT", np.float32([1, 2, 3])),
                  "paint": Attribute("POINT", "BYTE_COLOR", colors),
                  "second": Attribute("POINT", "BYTE_COLOR", colors[::-1].copy())}
    write_mesh(tmp_path / "c.ply", mesh_of(TRIANGLE, [[0, 1, 2]], attributes))
    lines = header_lines(tmp_path / "c.ply")
    assert "property uchar paint_r" in lines and "property uchar second_a" in lines
    assert sum(line.endswith(f" {taken}") and line.startswith("property") for line in lines) == 1
    back = read_mesh(tmp_path / "c.ply").attributes
    assert list(back) == [taken, "paint", "second"] and back[taken].values.tolist() == [1, 2, 3]
    assert (back["paint"].values == colors).all() and (back["second"].values == colors[::-1]).all()


def test_two_byte_colors_the_first_as_red_green_blue(tmp_path):
    colors = np.uint8([[10, 20, 30, 40], [50, 60, 70, 80], [90, 100, 110, 120]])
    attributes = {"paint": Attribute("POINT", "BYTE_COLOR", colors),
                  "second": Attribute("POINT", "BYTE_COLOR", colors[::-1].copy())}
    write_mesh(tmp_path / "c.ply", mesh_of(TRIANGLE, [[0, 1, 2]], attributes))
    lines = header_lines(tmp_path / "c.ply")
    assert [line for line in lines if line.startswith("property uchar")] == [
        "property uchar red", "property uchar green", "property uchar blue", "property uchar alpha",
        "property uchar second_r", "property uchar second_g", "property uchar second_b", "property uchar second_a"]
    back = read_mesh(tmp_path / "c.ply").attributes
    assert (back["paint"].values == colors).all() and (back["second"].values == colors[::-1]).all()


def test_coordinates_are_float_up_to_float32s_range_and_double_beyond(tmp_path):
    big, tiny = float(np.finfo(np.float32).max), float(np.finfo(np.float32).tiny)
    for points, name in (([[big, 0, 0], [0, tiny, 0], [0, 0, 1]], "float"),
                         ([[big * 2, 0, 0], [0, tiny, 0], [0, 0, 1]], "double"),
                         ([[big, 0, 0], [0, tiny / 2, 0], [0, 0, 1]], "double")):
        write_mesh(tmp_path / "r.ply", mesh_of(points, [[0, 1, 2]]))
        assert f"property {name} x" in header_lines(tmp_path / "r.ply")
        assert read_mesh(tmp_path / "r.ply").points.tolist() == points


def test_writes_in_many_blocks_equal_one_block(tmp_path, monkeypatch):
    """CHUNK_ITEMS made tiny: every writer goes block by block; the files must not change."""
    rng = np.random.default_rng(0)
    points = rng.standard_normal((23, 3))
    sizes = [3, 4, 3, 5, 3, 3, 6, 4, 3, 3, 3]
    faces = [list(rng.choice(23, size=s, replace=False)) for s in sizes]
    triangles = [f[:3] for f in faces]
    k = sum(sizes)
    uv = {"UVMap": Attribute("CORNER", "FLOAT2", rng.random((k, 2)).astype(np.float32)),
          "g": Attribute("FACE", "INT", np.arange(len(faces), dtype=np.int32))}
    cases = [("mixed.ply", faces, uv), ("mixed.obj", faces, uv), ("tri.ply", triangles, {}), ("tri.obj", triangles, {}),
             ("tri.stl", triangles, {}), ("plain.obj", faces, {})]
    expected = {}
    for name, chosen, attributes in cases:
        write_mesh(tmp_path / name, mesh_of(points, chosen, attributes))
        expected[name] = (tmp_path / name).read_bytes()
    for chunk in (8, 12, 16):
        monkeypatch.setattr(mf, "CHUNK_ITEMS", chunk)
        for name, chosen, attributes in cases:
            write_mesh(tmp_path / name, mesh_of(points, chosen, attributes))
            assert (tmp_path / name).read_bytes() == expected[name], (chunk, name)
        back = read_mesh(tmp_path / "mixed.ply")                 # and read back in blocks too
        assert polygons(back) == faces and back.attributes["g"].values.tolist() == list(range(len(faces)))
    monkeypatch.undo()
    back = read_mesh(tmp_path / "mixed.obj")
    assert polygons(back) == faces and (back.attributes["UVMap"].values == uv["UVMap"].values).all()
    np.testing.assert_array_equal(back.points, points)


def test_obj_writer_bytes_and_its_choice_of_uv_map(tmp_path):
    points = [[0.0, 0.0, 0.0], [1.5, 0.0, -2.0], [0.0, 0.1, 1e-300]]
    write_mesh(tmp_path / "a.obj", mesh_of(points, [[0, 1, 2]]), comments=["first\nline", "second"])
    assert (tmp_path / "a.obj").read_bytes() == (b"# first line\n# second\nv 0.0 0.0 0.0\nv 1.5 0.0 -2.0\n"
                                                 b"v 0.0 0.1 1e-300\nf 1 2 3\n")
    uv = np.float32([[0.5, 0.25], [1, 0], [0.1, 1]])
    attributes = {"face_pair": Attribute("FACE", "FLOAT2", np.float32([[9, 9]])),
                  "other": Attribute("CORNER", "FLOAT2", uv[::-1].copy()),
                  "UVMap": Attribute("CORNER", "FLOAT2", np.array([[0.5, 0.25], [1, 0], [0.1, 1]]))}  # float64 given
    dropped = write_mesh(tmp_path / "b.obj", mesh_of(points, [[0, 1, 2]], attributes))
    assert dropped == ["face_pair", "other"]
    text = (tmp_path / "b.obj").read_bytes()
    assert text.endswith(b"vt 0.10000000149011612 1.0\nvt 0.5 0.25\nvt 1.0 0.0\nf 1/2 2/3 3/1\n")  # float32 values
    del attributes["UVMap"]
    assert write_mesh(tmp_path / "c.obj", mesh_of(points, [[0, 1, 2]], attributes)) == ["face_pair"]
    back = read_mesh(tmp_path / "c.obj")
    assert (back.attributes["UVMap"].values == uv[::-1]).all()


def test_file_errors_are_one_exact_sentence(tmp_path, monkeypatch):
    with pytest.raises(FileError) as info:
        read_mesh(tmp_path / "missing.ply")
    assert str(info.value) == "no such file"
    (tmp_path / "folder.obj").mkdir()
    with pytest.raises(FileError) as info:
        read_mesh(tmp_path / "folder.obj")
    assert str(info.value) == "it is a folder, not a mesh file"
    for name, shown_as in (("mesh", "'(none)'"), ("mesh.PLYX", "'.plyx'")):
        with pytest.raises(FileError) as info:
            read_mesh(tmp_path / name)
        assert str(info.value) == f"unknown file type {shown_as}; expected one of .ply, .obj, .stl"
    assert mf.file_format("A.STL") == ".stl"
    present = tmp_path / "present.stl"
    present.write_bytes(b"")
    for error, shown_as in ((PermissionError(13, "Permission denied"), "Permission denied"), (OSError("boom"), "boom")):
        def refuse(*args, error=error):
            raise error
        monkeypatch.setattr(mf, "open", refuse, raising=False)    # the module's open: as root no chmod refuses
        with pytest.raises(FileError) as info:
            read_mesh(present)
        assert str(info.value) == f"it cannot be read ({shown_as})"


def test_read_mesh_refuses_what_a_repair_removes_unless_asked(tmp_path):
    path = tmp_path / "d.obj"
    path.write_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 2\n")
    with pytest.raises(MeshError) as info:
        read_mesh(path)
    assert info.value.kind == "degenerate_faces" and info.value.indices.tolist() == [1]
    assert polygons(read_mesh(path, repairable=True)) == [[0, 1, 2], [0, 0, 1]]


def test_header_refusals_are_exact_and_name_vertices_by_default():
    good = ("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
            "end_header\n0 0 0\n")
    error = said(good.replace("element vertex 1", "element vertex 2").encode(), ".ply", "truncated",
                 "the file ends inside vertex 1 of 2 (the header declares 2 vertices)")
    assert error.domain == "VERT" and error.indices.tolist() == []
    said(good.replace("0 0 0\n", "0 0 0 1\n").encode(), ".ply", "bad_file",
         "1 values follow the last element the header declares (1 vertex)")
    other = good.replace("element vertex 1\nproperty float x\nproperty float y\nproperty float z\n",
                         "element point 1\nproperty float w\n")
    said(other.encode(), ".ply", "bad_file", "the PLY file has no vertex element")
    edge = good.replace("end_header", "element edge 2\nproperty int a\nend_header")
    said(edge.encode() + b"5\n", ".ply", "truncated",
         "the file ends inside edge 1 of 2 (the header declares 1 vertex)")
    said(good.replace("0 0 0\n", "0 0 0.5e\n").encode(), ".ply", "bad_file", "line 8: '0.5e' is not a number")
    said(good.replace("0 0 0\n", "0 0\n0x1\n").encode(), ".ply", "bad_file", "line 9: '0x1' is not a number")


def typed_ply(comment, face_props, face_values):
    """ASCII PLY of one triangle with face properties ``face_props`` [(type, name)] and a typed comment."""
    header = ["ply", "format ascii 1.0", f"comment simplex_dual_attribute {comment}", "element vertex 3",
              "property float x", "property float y", "property float z", "element face 1",
              "property list uchar int vertex_indices", *(f"property {t} {n}" for t, n in face_props), "end_header"]
    body = ["0 0 0", "1 0 0", "0 1 0", " ".join(["3 0 1 2", *map(str, face_values)])]
    return ("\n".join(header + body) + "\n").encode()


def kinds(mesh):
    return {name: (a.domain, a.data_type, a.values.tolist()) for name, a in mesh.attributes.items()}


def test_typed_comments_are_followed_only_when_the_properties_fit_exactly():
    pair = [("short", "p_x"), ("short", "p_y")]
    assert kinds(parse_mesh(typed_ply("face p INT16_2D p_x p_y", pair, [3, -4]), ".ply")) == {
        "p": ("FACE", "INT16_2D", [[3, -4]])}                   # the face's only scalars: still fits
    plain = {"p_x": ("FACE", "INT", [3]), "p_y": ("FACE", "INT", [-4])}
    for comment in ("face p INT16_2D p_x", "face p INT16_2D p_x p_x", "face p INT16_2D p_x p_y p_z",
                    "face p INT16_2D p_x vertex_indices", "face p NOT_A_TYPE p_x p_y", "vertex p INT16_2D p_x p_y"):
        assert kinds(parse_mesh(typed_ply(comment, pair, [3, -4]), ".ply")) == plain, comment
    wide = [("int", "p_x"), ("int", "p_y")]
    assert kinds(parse_mesh(typed_ply("face p INT16_2D p_x p_y", wide, [40000, 0]), ".ply")) == {
        "p_x": ("FACE", "INT", [40000]), "p_y": ("FACE", "INT", [0])}      # above int16: not that type
    assert kinds(parse_mesh(typed_ply("face p INT16_2D p_x p_y", wide, [-40000, 0]), ".ply"))["p_x"][2] == [-40000]
    floats = [("float", "p_x"), ("float", "p_y")]
    assert kinds(parse_mesh(typed_ply("face p INT16_2D p_x p_y", floats, [3, 4]), ".ply")) == {
        "p_x": ("FACE", "FLOAT", [3.0]), "p_y": ("FACE", "FLOAT", [4.0])}  # floats are not integers
    assert kinds(parse_mesh(typed_ply("face q FLOAT2 p_x p_y", wide, [3, 4]), ".ply")) == {
        "p_x": ("FACE", "INT", [3]), "p_y": ("FACE", "INT", [4])}          # integers are not floats
    flag = [("uchar", "f")]
    assert kinds(parse_mesh(typed_ply("face f BOOLEAN f", flag, [1]), ".ply")) == {"f": ("FACE", "BOOLEAN", [True])}
    assert kinds(parse_mesh(typed_ply("face f BOOLEAN f", flag, [2]), ".ply")) == {"f": ("FACE", "INT", [2])}
    color = [("float", f"c_{k}") for k in "rgba"]
    assert kinds(parse_mesh(typed_ply("face c FLOAT_COLOR c_r c_g c_b c_a", color, [0.5, 0, 1, 1]), ".ply")) == {
        "c": ("FACE", "FLOAT_COLOR", [[0.5, 0, 1, 1]])}
    assert len(kinds(parse_mesh(typed_ply("face c FLOAT_COLOR c_r c_g c_b", color, [0.5, 0, 1, 1]), ".ply"))) == 4


def test_counts_are_described_in_the_singular_and_plural():
    assert mf.describe_counts([mf.PlyElement("vertex", 1), mf.PlyElement("face", 2)]) == "1 vertex and 2 faces"
    assert mf.describe_counts([mf.PlyElement("vertex", 0), mf.PlyElement("face", 1)]) == "0 vertices and 1 face"
    assert mf.describe_counts([mf.PlyElement("edge", 3)]) == "its elements"
    assert mf.line_number(b"a\nb\nc", 0) == 1 and mf.line_number(b"a\nb\nc", 2) == 2 and mf.line_number(b"\n\n", 2) == 3


# --- OBJ: every line form, blanks, colors, widths, whole sentences -----------------------------

def test_obj_vertex_colors_weights_and_widths():
    mesh = parse_mesh(b"v 0 0 0 0.5 0.25 1\nv 1 0 0 0 1 0\nv 0 1 0 1 1 1\nf 1 2 3\n", ".obj")
    color = mesh.attributes["Color"]
    assert (color.domain, color.data_type, color.values.dtype) == ("POINT", "FLOAT_COLOR", np.float32)
    assert color.values.tolist() == [[0.5, 0.25, 1, 1], [0, 1, 0, 1], [1, 1, 1, 1]]
    assert mesh.points.tolist() == TRIANGLE
    weighted = parse_mesh(b"v 0 0 0 2\nv 1 0 0 3\nv 0 1 0 4\nf 1 2 3\n", ".obj")
    assert weighted.points.tolist() == TRIANGLE and weighted.attributes == {}
    single = parse_mesh(b"v 1 2 3\n", ".obj")
    assert single.points.tolist() == [[1, 2, 3]] and single.face_offsets.tolist() == [0]
    empty = parse_mesh(b"# nothing\n", ".obj")
    assert empty.points.shape == (0, 3) and empty.face_offsets.tolist() == [0]
    sentence = "a vertex needs x y z (or x y z w, or x y z r g b), the same on every vertex line"
    for text, line in ((b"v 1 2 3 4 5\nv 0 0 0 0 0\n", 1), (b"v 1\nv 0 0 0\n", 1), (b"v 0 0 0\nv 0 0 0 1\n", 2),
                       (b"v 0 0 0 1 2 3 4\n", 1), (b"v " + b"1 " * 259 + b"\n", 1)):
        said(text, ".obj", "bad_file", f"line {line}: {sentence}")
    said(b"v 1/2 0 0\n", ".obj", "bad_file", "line 1: '1/2' is not a number")


def test_obj_texture_coordinate_widths():
    base = b"v 0 0 0\nv 1 0 0\nv 0 1 0\n"
    mesh = parse_mesh(base + b"vt 0.5\nvt 0.25 0.75 9\nvt 1 1\nf 1/1 2/2 3/3\n", ".obj")
    uv = mesh.attributes["UVMap"]
    assert uv.values.dtype == np.float32 and uv.values.tolist() == [[0.5, 0], [0.25, 0.75], [1, 1]]
    said(base + b"vt 0 0\nvt\nf 1/1 2/1 3/1\n", ".obj", "bad_file", "line 5: a texture coordinate needs u [v [w]]")
    said(base + b"vt 0 0 0 0\n", ".obj", "bad_file", "line 4: a texture coordinate needs u [v [w]]")
    said(base + b"vt 0 x\n", ".obj", "bad_file", "line 4: 'x' is not a number")
    said(base + b"vt 0 0\nf 1/1 2/2 3/1\n", ".obj", "bad_indices",
         "faces with texture coordinate indices outside 1..1 (1: 0)")
    said(base + b"f 1/1 2/1 3/1\n", ".obj", "bad_indices",
         "faces with texture coordinate indices but the file has none (1: 0)")
    said(base + b"f 1 2 4\nf 1 2 3\nf -4 1 2\n", ".obj", "bad_indices", "faces with vertex indices outside 1..3 (2: 0, 2)")


def test_obj_blanks_comments_indents_and_continuations():
    text = (b"# one # two\nv 0 0 0 # a # b\r\nv\t1\v0\f0 \r\n" + b" " * 100 + b"v 0 1 0\n"
            + b"\t" * 70 + b"f 1 2 \\\n 3")                    # indents past 64, a continuation at the very end
    mesh = parse_mesh(text, ".obj")
    assert mesh.points.tolist() == TRIANGLE and polygons(mesh) == [[0, 1, 2]]
    said(b"v 0 0 0\nv 1\x0e 0 0\n", ".obj", "bad_file", "line 2: '1\\x0e' is not a number")  # 14 is no blank


def test_obj_lines_of_each_kind_interleaved_and_in_many_runs():
    lines = []
    for k in range(4100):                                     # > 4096 runs of v and of vt lines
        lines += [f"v {k} {k % 7} {k % 3}", f"vt {k % 5} {k % 11}"]
    lines += ["f 1/1 2/2 3/3", "f 4100/4100 1/1 2/2", "f 3/5 4/6 5/7"]
    mesh = parse_mesh("\n".join(lines).encode(), ".obj")
    k = np.arange(4100)
    np.testing.assert_array_equal(mesh.points, np.stack([k, k % 7, k % 3], axis=1))
    assert polygons(mesh) == [[0, 1, 2], [4099, 0, 1], [2, 3, 4]]
    np.testing.assert_array_equal(mesh.attributes["UVMap"].values, np.float32([[t % 5, t % 11] for t in
                                                                              (0, 1, 2, 4099, 0, 1, 4, 5, 6)]))
    few = parse_mesh(b"v 0 0 0\nvt 0 1\nv 1 0 0\nvt 1 1\nv 0 1 0\nvt 0 0\nf 1/3 2/2 3/1\n", ".obj")
    assert few.points.tolist() == TRIANGLE and few.attributes["UVMap"].values.tolist() == [[0, 0], [1, 1], [0, 1]]


def test_obj_faces_of_many_corners_and_their_forms():
    n = 300
    angle = np.linspace(0, 2 * np.pi, n, endpoint=False)
    text = "".join(f"v {np.cos(a)!r} {np.sin(a)!r} 0\n" for a in angle) + "f " + " ".join(map(str, range(1, n + 1)))
    assert polygons(parse_mesh(text.encode(), ".obj")) == [list(range(n))]
    base = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
    for bad in (b"f 1/ 2 3", b"f /1 2 3", b"f 1/1/1/1 2/1/1 3/1/1", b"f 1//1/ 2//1 3//1"):
        said(base + bad + b"\n", ".obj", "bad_file", "line 6: a face corner must be v, v/vt, v//vn or v/vt/vn")
    said(base + b"f 1 2 3\nf 1//1 2/1 3/1/1\n", ".obj", "bad_file",
         "line 6: some face corners have texture coordinates and others do not")  # the first without
    said(base + b"f 1 2 x\n", ".obj", "bad_file", "line 6: 'x' is not a whole number")
    said(base + b"f 1 2 3.0\n", ".obj", "bad_file", "line 6: '3.0' is not a whole number")
    said(base + b"curv 0 1 1 2\n", ".obj", "bad_file", "line 6: OBJ statement 'curv' is not supported "
                                                       "(lines, points and free-form geometry are not polygon faces)")


# --- PLY: ASCII records, header and layout sentences, names ------------------------------------

def ascii_ply(vertex_rows, face_rows, face_header=LIST, vertex_header=None, declared=None, extra=""):
    vertex_header = vertex_header or "property float x\nproperty float y\nproperty float z\n"
    header = (f"ply\nformat ascii 1.0\n{extra}element vertex {len(vertex_rows)}\n{vertex_header}"
              f"element face {len(face_rows) if declared is None else declared}\n{face_header}end_header\n")
    return (header + "".join(row + "\n" for row in vertex_rows + face_rows)).encode()


FIVE = ["0 0 0", "1 0 0", "1 1 0", "0 1 0", "0 0 1"]


def test_ascii_ply_records_with_scalars_around_the_lists():
    header = "property uchar flag\n" + LIST + "property list uchar float texcoord\nproperty int group\n"
    uniform = ascii_ply(FIVE, ["7 3 0 1 4 6 0 0 1 0 0 1 -2", "255 3 1 2 4 6 1 1 0 1 1 0 5"], header)
    mesh = parse_mesh(uniform, ".ply")
    assert polygons(mesh) == [[0, 1, 4], [1, 2, 4]]
    assert mesh.attributes["flag"].values.tolist() == [7, 255] and mesh.attributes["group"].values.tolist() == [-2, 5]
    assert mesh.attributes["UVMap"].values.tolist() == [[0, 0], [1, 0], [0, 1], [1, 1], [0, 1], [1, 0]]
    header = "property uchar flag\n" + LIST + "property int group\n"
    mixed = ascii_ply(FIVE, ["7 3 0 1 4 -2", "8 4 0 3 2 1 9", "9 0 4", "6 3 2 3 4 1"], header)
    mesh = parse_mesh(mixed, ".ply", repairable=True)
    assert polygons(mesh) == [[0, 1, 4], [0, 3, 2, 1], [], [2, 3, 4]]
    assert mesh.attributes["flag"].values.tolist() == [7, 8, 9, 6] and mesh.attributes["group"].values.tolist() == [
        -2, 9, 4, 1]
    mesh = parse_mesh(ascii_ply(FIVE, ["0", "0"]), ".ply", repairable=True)
    assert mesh.face_offsets.tolist() == [0, 0, 0]
    none = parse_mesh(ascii_ply(FIVE, [], "property int group\n" + LIST), ".ply")
    assert none.face_offsets.tolist() == [0] and kinds(none) == {"group": ("FACE", "INT", [])}
    odd = ascii_ply(["0  0\t0 ", " 1 0 0", "0 1 0   "], ["3 0 1 2 "])  # blanks of every width
    assert parse_mesh(odd, ".ply").points.tolist() == TRIANGLE
    point_one = parse_mesh(ascii_ply(["0.1 0 0", "1 0 0", "0 1 0"], ["3 0 1 2"]), ".ply")
    assert point_one.points[0, 0] == float(np.float32(0.1))     # declared float: read as float32, like binary


def test_ascii_ply_refusals_name_the_line_and_the_record():
    said(ascii_ply(FIVE, [], declared=1), ".ply", "truncated",
         "the file ends inside face 0 of 1 (the header declares 5 vertices and 1 face)")
    said(ascii_ply(FIVE, ["3 0 1 4", "4 0 3 2 1", "3 2 3"]), ".ply", "truncated",
         "the file ends inside face 2 of 3 (the header declares 5 vertices and 3 faces)")
    said(ascii_ply(FIVE, ["3.5 0 1 4"]), ".ply", "bad_file",
         "line 15: face property 'vertex_indices' is declared uchar but holds 3.5")
    said(ascii_ply(FIVE, ["3 0 1 4", "3 0 1.5 2"]), ".ply", "bad_file",
         "line 16: face property 'vertex_indices' is declared int but holds 1.5")
    said(ascii_ply(FIVE, ["3 0 1 4 1", "4 0 3 2 1 2.5"], LIST + "property int group\n"), ".ply", "bad_file",
         "line 17: face property 'group' is declared int but holds 2.5")
    said(ascii_ply(FIVE, ["3 0 1 4 256"], LIST + "property uchar tag\n"), ".ply", "bad_file",
         "line 16: face property 'tag' is declared uchar but holds 256.0")
    said(ascii_ply(FIVE, ["3 0 1 4 -1"], LIST + "property uchar tag\n"), ".ply", "bad_file",
         "line 16: face property 'tag' is declared uchar but holds -1.0")


def test_a_bad_list_length_after_the_first_record_is_named_as_such():
    said(ascii_ply(FIVE, ["3 0 1 4", "4.5 0 3 2 1", "3 2 3 4"]), ".ply", "bad_file",
         "line 16: face property 'vertex_indices' is declared uchar but holds 4.5")
    negative = mixed_faces_ply([[0, 1, 2], [0, 1, 2, 3], [1, 2, 3]], count="<i1")
    negative = negative[:-13] + b"\xfd" + negative[-12:]     # face 2's length: -3
    said(negative, ".ply", "bad_file", "face 2 has a negative vertex_indices length")


def test_ply_header_sentences(monkeypatch):
    good = ascii_ply(TRIANGLE_TEXT, ["3 0 1 2"]).decode()
    assert parse_mesh(good.replace("\n", "\r\n").encode(), ".ply").points.tolist() == TRIANGLE    # CRLF headers
    assert parse_mesh(good.replace("format ascii 1.0", "format ascii 1").encode(), ".ply").points.tolist() == TRIANGLE
    with_info = good.replace("format ascii 1.0\n", "format ascii 1.0\nobj_info made by hand\ncomment a b c d e f\n"
                             "comment notes vertex z2 FLOAT x\n")
    assert parse_mesh(with_info.encode(), ".ply").points.tolist() == TRIANGLE
    cases = [
        (good.replace("ply\n", "ply x\n", 1), "not a PLY file (it does not start with a 'ply' line)"),
        (good.replace("format ascii 1.0", "format ascii"),
         "PLY header line 2: expected 'format ascii|binary_little_endian|binary_big_endian 1.0'"),
        (good.replace("format ascii 1.0", "format ascii 1.0\nformat ascii 1.0"),
         "PLY header line 3: expected 'format ascii|binary_little_endian|binary_big_endian 1.0'"),
        (good.replace("format ascii 1.0\n", ""), "the PLY header has no format line"),
        (good.replace("end_header", "element vertex 2\nend_header"), "PLY header line 9: element 'vertex' is declared twice"),
        (good.replace("format ascii 1.0\n", "format ascii 1.0\nproperty float w\n"),
         "PLY header line 3: a property before any element"),
        (good.replace("property float y", "property float x"), "PLY header line 5: property 'x' is declared twice"),
        (good.replace("element face", "elemnt face"), "PLY header line 7: unknown PLY keyword 'elemnt'"),
        (good.replace("property list uchar int vertex_indices", "property list uchar int"),
         "PLY header line 8: expected 'property TYPE NAME' or 'property list INTTYPE TYPE NAME' with PLY types, "
         "got 'list uchar int'"),
        (good.replace("property list uchar int", "property list float int"),
         "PLY header line 8: expected 'property TYPE NAME' or 'property list INTTYPE TYPE NAME' with PLY types, "
         "got 'list float int vertex_indices'"),
        (good.replace("property list uchar int", "property list byte int"),
         "PLY header line 8: expected 'property TYPE NAME' or 'property list INTTYPE TYPE NAME' with PLY types, "
         "got 'list byte int vertex_indices'"),
        (good.replace("end_header", "element edge 2\nend_header"), "PLY element 'edge' has 2 items but no properties"),
        (good.replace("element vertex 3\nproperty float x\nproperty float y\nproperty float z\n", ""),
         "the PLY file has no vertex element"),
        (good.replace("property float y\nproperty float z\n", ""), "the PLY vertex element has no y, z property"),
        (good.replace("property float z\n", "property float z\nproperty list uchar int n\nproperty list uchar int m\n"),
         "the PLY vertex element has list properties (n, m), which cannot be held"),
        (good.replace("property list uchar int vertex_indices", "property int vertex_indices"),
         "the PLY face element has no vertex_indices list"),
        (good.replace("vertex_indices", "corners"), "the PLY face element has no vertex_indices list"),
        (good.replace("uchar int vertex_indices", "uchar float vertex_indices"),
         "the PLY face vertex indices are not integers"),
        (good.replace("vertex_indices\n", "vertex_indices\nproperty list uchar int a\nproperty list uchar int b\n"),
         "the PLY face list properties a, b cannot be held"),
    ]
    for text, message in cases:
        said(text.encode(), ".ply", "bad_file", message)
    said(good.encode().replace(b"format", b"\xffformat"), ".ply", "bad_file", "PLY header line 2 is not text")
    said(good.encode()[:good.index("end_header")], ".ply", "truncated", "the PLY header has no end_header line")
    assert parse_mesh(good.replace("vertex_indices", "vertex_index").encode(), ".ply").points.tolist() == TRIANGLE
    said(ascii_ply(TRIANGLE_TEXT, ["3 0 1 2 4 0 0 1 0"], LIST + "property list uchar float texcoord\n"), ".ply",
         "bad_file", "faces whose texcoord list is not two numbers per corner (1: 0)")
    lines = good.count("\n", 0, good.index("end_header")) + 1
    monkeypatch.setattr(mf, "MAX_HEADER_LINES", lines)
    assert parse_mesh(good.encode(), ".ply").points.tolist() == TRIANGLE
    said(good.replace("ply\n", "ply\ncomment one more\n", 1).encode(), ".ply", "bad_file",
         "the PLY header has no end_header line")


TRIANGLE_TEXT = ["0 0 0", "1 0 0", "0 1 0"]


def test_ply_attribute_names_colors_and_typed_comments():
    vertex = ("property float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
              "property uchar blue\nproperty uchar alpha\nproperty float w\n")
    face = LIST + "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float w\n"
    data = ascii_ply(["0 0 0 1 2 3 4 0.5", "1 0 0 5 6 7 8 1.5", "0 1 0 9 10 11 12 2.5"], ["3 0 1 2 20 30 40 7"],
                     face, vertex)
    attributes = parse_mesh(data, ".ply").attributes
    assert list(attributes) == ["Col", "w", "face_Col", "face_w"]
    assert attributes["Col"].values.tolist() == [[1, 2, 3, 4], [5, 6, 7, 8], [9, 10, 11, 12]]
    assert attributes["face_Col"].values.tolist() == [[20, 30, 40, 255]]          # no alpha: opaque
    assert kinds(parse_mesh(data, ".ply"))["face_w"] == ("FACE", "FLOAT", [7.0])
    floats = ascii_ply(["0 0 0 0.5 0.5 0.5", "1 0 0 0 0 0", "0 1 0 1 1 1"], ["3 0 1 2"], LIST,
                       "property float x\nproperty float y\nproperty float z\nproperty float red\n"
                       "property float green\nproperty float blue\n")
    assert list(parse_mesh(floats, ".ply").attributes) == ["red", "green", "blue"]   # not bytes: no color
    pair = "property short a\nproperty short b\nproperty short c\n"
    typed = ascii_ply(TRIANGLE_TEXT, ["3 0 1 2 1 2 3"], LIST + pair,
                      extra="comment simplex_dual_attribute face p INT16_2D a b\n"
                            "comment simplex_dual_attribute face p INT16_2D b c\n"
                            "comment simplex_dual_attribute face q INT16_2D b c\n"
                            "comment simplex_dual_attribute face r INT16_2D c b\n")
    assert kinds(parse_mesh(typed, ".ply")) == {"p": ("FACE", "INT16_2D", [[1, 2]]), "c": ("FACE", "INT", [3])}
    taken = ascii_ply(["0 0 0 1 2", "1 0 0 1 2", "0 1 0 1 2"], ["3 0 1 2 5 6"], LIST + "property short a\nproperty short b\n",
                      "property float x\nproperty float y\nproperty float z\nproperty short u\nproperty short p\n",
                      extra="comment simplex_dual_attribute face p INT16_2D a b\n")
    assert list(parse_mesh(taken, ".ply").attributes) == ["u", "p", "a", "b"]       # "p" is a point's: not typed


def test_mesh_checks_by_default_and_their_sentences():
    mesh = mesh_of(SQUARE, [[0, 1, 4], [1, 2, 2], [0, 1, 4, 3]])
    with pytest.raises(MeshError) as info:
        mf.check_mesh(mesh)
    assert (info.value.kind, str(info.value), info.value.domain) == (
        "degenerate_faces", "faces with fewer than 3 corners or a vertex used twice (1: 1)", "FACE")
    data = ascii_ply(FIVE, ["3 1 2 2"])
    assert refusal(data, ".ply").kind == "degenerate_faces"
    with pytest.raises(MeshError):
        parse_mesh(data, ".ply")                               # refused without asking
    assert mf.check_mesh(mesh, repairable=True) is mesh
    said(ascii_ply(FIVE, ["3 0 1 5"]), ".ply", "bad_indices", "faces with vertex indices outside 0..4 (1: 0)")
    error = said(ascii_ply(["0 0 0", "1 0 0", "0 1 0", "0 0 nan", "1 1 1"], ["3 0 1 2"]), ".ply", "non_finite",
                 "vertices with NaN or infinite coordinates (1: 3)")
    assert error.domain == "VERT"
    error = said(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", ".obj", "bad_indices",
                 "faces with vertex indices outside 1..3 (1: 0)")
    assert error.domain == "FACE"
    relative = parse_mesh(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -3 -2 -1\n", ".obj")
    assert polygons(relative) == [[0, 1, 2], [1, 2, 3]]       # relative to the vertices before each face
    pairs = mf.duplicate_faces(np.array([0, 1, 2, 0, 1, 2, 3, 3, 2, 1, 0]), np.array([0, 3, 7, 11]))
    assert pairs.tolist() == [[1, 2]] and pairs.dtype == np.int64
    pairs = mf.duplicate_faces(np.array([0, 1, 2, 3, 4, 0, 1, 2, 3, 2, 1, 0, 4, 5, 6]), np.array([0, 4, 5, 9, 13, 15]),)
    assert pairs.tolist() == [[0, 2]]
    pairs = mf.duplicate_faces(np.array([0, 1, 2, 1, 2, 3, 0, 1, 2, 3, 3, 2, 1, 0]), np.array([0, 3, 6, 10, 14]))
    assert pairs.tolist() == [[2, 3]]                           # after a size with no repeats, the next size
    none = mf.duplicate_faces(np.array([0, 1, 2]), np.array([0, 0, 0, 3]))
    assert none.shape == (0, 2) and none.dtype == np.int64     # empty faces are never duplicates
    assert mf.degenerate_faces(np.array([1, 2, 2, 0, 1, 3, 5, 5, 4]), np.array([0, 3, 6, 9])).tolist() == [0, 2]


def colliding_rows():
    """Two different rows of 2 words with the same 64-bit hash as row_groups mixes it (the mix is invertible)."""
    def mix(h, word):
        with np.errstate(over="ignore"):
            h = h ^ np.uint64(word)
            h = h * np.uint64(0xBF58476D1CE4E5B9)
            return h ^ (h >> np.uint64(31))

    seed = np.uint64(0x9E3779B97F4A7C15)
    a0, a1, b0 = 1, 2, 3
    b1 = int(mix(seed, a0) ^ np.uint64(a1) ^ mix(seed, b0))
    return np.array([[a0, a1], [b0, b1], [a0, a1]], dtype=np.uint64).view(np.int64)


def test_row_groups_are_exact_even_when_hashes_collide():
    pair = colliding_rows()                                    # rows a, b, a: a and b collide
    for rows, expected in ((pair, [[0, 2], [1]]), (pair[[1, 0, 1]], [[0, 2], [1]]), (pair[[1, 0, 1, 0]], [[0, 2], [1, 3]])):
        order, starts, first = mf.row_groups(rows)
        groups = sorted(sorted(order[a:b].tolist()) for a, b in zip(starts, [*starts[1:], len(rows)]))
        assert groups == expected and sorted(first.tolist()) == [g[0] for g in expected]
    points = np.array([[0.0, 1.0, 2.0], [3.0, 4.0, 5.0], [0.0, 1.0, 2.0], [3.0, 4.0, 6.0]])
    order, starts, first = mf.row_groups(points)
    assert sorted(first.tolist()) == [0, 1, 3] and len(starts) == 3


def test_more_boundaries_of_the_stl_writer_and_reader(tmp_path):
    small = mesh_of([[1, 1, 1], [1.5, 1, 1], [1, 1.5, 1], [2, 2, 2], [4, 2, 2], [2, 5, 2]], [[0, 1, 2], [3, 5, 4]])
    write_mesh(tmp_path / "s.stl", small, comments=["x" * 100])       # away from the origin, area below 1/2
    data = (tmp_path / "s.stl").read_bytes()
    assert data[:80] == b"x" * 80 and len(data) == 84 + 2 * 50
    np.testing.assert_array_equal(np.frombuffer(data, dtype=mf.STL_RECORD, offset=84)["normal"], [[0, 0, 1], [0, 0, -1]])
    nan = binary_stl([TRIANGLE, [[0, 0, 0], [1, 0, 0], [np.nan, 1, 0]]])
    error = said(nan, ".stl", "non_finite", "triangles with NaN or infinite corners (1: 1)")
    assert error.domain == "FACE"
    three = ascii_stl([TRIANGLE] * 3)
    cut = three[:three.rindex(b"facet normal") + len(b"facet")] + b"\nendsolid test\n"   # 43 words
    said(cut, ".stl", "truncated", "the ASCII STL file ends inside facet 2")
    long_word = b"1" * 65
    twice = ascii_stl([TRIANGLE, TRIANGLE]).replace(b"vertex 0.0 1.0 0.0", b"vertex 0.0 " + long_word + b" 0.0")
    said(twice, ".stl", "bad_file", "line 6: not an ASCII STL file (a word of 65 characters)")   # the first of two
    corners = [TRIANGLE, [[0, 0, 1], [1, 0, 1], [0, 1, 1]]]
    said(ascii_stl(corners).replace(b"vertex 0.0 0.0 1.0", b"vertex 0.x 0.0 1.0"), ".stl", "bad_file",
         "facet 1 of the ASCII STL file has '0.x' where a number belongs")
    said(ascii_stl(corners).replace(b"vertex 0.0 1.0 1.0", b"vertex 0.0 1.0 1.z"), ".stl", "bad_file",
         "facet 1 of the ASCII STL file has '1.z' where a number belongs")     # the last number of the text
    said(ascii_stl(corners).replace(b"vertex 0.0 1.0 1.0", b"vertex 0.0 1.0 1_0"), ".stl", "bad_file",
         "facet 1 of the ASCII STL file has '1_0' where a number belongs")     # Python reads it, numpy does not
    said(binary_ply(xyz_header(3), xyz_bytes(TRIANGLE), LIST, faces=1), ".ply", "truncated",
         "the file ends inside face 0 of 1 (the header declares 3 vertices and 1 face)")


def test_numbers_python_reads_but_numpy_does_not_are_named_too():
    said(b"v 1_0 0 0\n", ".obj", "bad_file", "line 1: '1_0' is not a number")
    said(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2_0 3\n", ".obj", "bad_file", "line 4: '2_0' is not a whole number")
    said(ascii_ply(TRIANGLE_TEXT, ["3 0 1 2"]) + b"0,5", ".ply", "bad_file", "line 14: '0,5' is not a number")
    long_token = b"1" * 30 + b"x" * 15
    said(b"v 0 0 " + long_token + b"\n", ".obj", "bad_file", f"line 1: '{(b'1' * 30 + b'x' * 10).decode()}' is not a number")


def test_last_details_of_obj_faces_ply_lists_and_names():
    base = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
    said(base + b"f 1 2 3\nf 1/ 2 3\n", ".obj", "bad_file", "line 7: a face corner must be v, v/vt, v//vn or v/vt/vn")
    said(base + b"f 1//1/1 2//1 3//1\n", ".obj", "bad_file", "line 6: a face corner must be v, v/vt, v//vn or v/vt/vn")
    said(base + b"f 1/1 2/1 3/1\nf 1 2 3\n", ".obj", "bad_file",
         "line 7: some face corners have texture coordinates and others do not")
    said(base + b"f 1/x 2/1 3/1\n", ".obj", "bad_file", "line 6: 'x' is not a whole number")
    said(b"v\t0 0 0\nv 1\x0e 0 0\n", ".obj", "bad_file", "line 2: '1\\x0e' is not a number")   # with a tab to replace
    assert polygons(parse_mesh(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 \\\n", ".obj")) == [[0, 1, 2]]  # "\" joins nothing
    no_faces = parse_mesh(b"v 0 0 0\n", ".obj")
    assert no_faces.corner_verts.dtype == np.int64 and no_faces.face_offsets.dtype == np.int64
    points_only = parse_mesh(binary_ply(xyz_header(3), xyz_bytes(TRIANGLE)), ".ply")
    assert points_only.corner_verts.dtype == np.int64 and points_only.face_offsets.dtype == np.int64
    said(b"ply\rformat ascii 1.0\nend_header\n", ".ply", "bad_file", "not a PLY file (it does not start with a 'ply' line)")
    n = 130                                                    # 260 texture numbers: beyond a uchar's range when doubled
    corners = " ".join(map(str, range(n)))
    uvs = " ".join("0.5" for _ in range(2 * n))
    angle = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rows = [f"{np.cos(a)!r} {np.sin(a)!r} 0" for a in angle]
    big = parse_mesh(ascii_ply(rows, [f"{n} {corners} {2 * n} {uvs}"], LIST + "property list ushort float texcoord\n"),
                     ".ply")
    uv = big.attributes["UVMap"]
    assert uv.values.dtype == np.float32 and uv.values.shape == (n, 2) and (uv.values == 0.5).all()
    error = said(ascii_ply(TRIANGLE_TEXT, ["3 0 1 2 4 0 0 1 0"], LIST + "property list uchar float texcoord\n"), ".ply",
                 "bad_file", "faces whose texcoord list is not two numbers per corner (1: 0)")
    assert error.domain == "FACE"


def test_a_continuation_at_the_very_end_of_an_obj_file_keeps_its_line():
    assert polygons(parse_mesh(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 \\", ".obj")) == [[0, 1, 2]]


def test_duplicate_face_sentences_name_five_then_say_more():
    faces = ["3 0 1 2", "3 2 1 0", "3 1 2 0", "3 0 2 1", "3 2 0 1", "3 1 0 2", "3 0 1 2", "3 0 2 3"]
    rows = ["0 0 0", "1 0 0", "0 1 0", "1 1 1"]
    said(ascii_ply(rows, faces), ".ply", "duplicate_faces", "faces with the same vertices as an earlier face (6: "
         "face 1 repeats 0, face 2 repeats 0, face 3 repeats 0, face 4 repeats 0, face 5 repeats 0, …)")
    said(ascii_ply(rows, faces[:6]), ".ply", "duplicate_faces", "faces with the same vertices as an earlier face (5: "
         "face 1 repeats 0, face 2 repeats 0, face 3 repeats 0, face 4 repeats 0, face 5 repeats 0)")


def test_ply_names_that_clash_with_typed_attributes_and_colors():
    props = "property short a\nproperty short b\nproperty short c\nproperty short d\nproperty float e\n"
    data = ascii_ply(TRIANGLE_TEXT, ["3 0 1 2 1 2 3 4 0.5"], LIST + props,
                     extra="comment simplex_dual_attribute face p INT16_2D a b\n"
                           "comment simplex_dual_attribute face p INT16_2D c d\n"
                           "comment simplex_dual_attribute face e INT16_2D c d\n")
    assert kinds(parse_mesh(data, ".ply")) == {"p": ("FACE", "INT16_2D", [[1, 2]]), "e": ("FACE", "INT16_2D", [[3, 4]]),
                                               "face_e": ("FACE", "FLOAT", [0.5])}
    colors = "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty short u\nproperty short v\n"
    data = ascii_ply(TRIANGLE_TEXT, ["3 0 1 2 10 20 30 5 6"], LIST + colors,
                     extra="comment simplex_dual_attribute face Col INT16_2D u v\n")
    attributes = parse_mesh(data, ".ply").attributes
    assert list(attributes) == ["face_Col", "Col"] and attributes["face_Col"].values.dtype == np.uint8
    assert attributes["face_Col"].values.tolist() == [[10, 20, 30, 255]] and attributes["Col"].values.tolist() == [[5, 6]]
    vertex = "property float x\nproperty float y\nproperty float z\nproperty float w\n"
    plain = ascii_ply(["0 0 0 1", "1 0 0 2", "0 1 0 3"], ["3 0 1 2"], LIST, vertex,
                      extra="comment notes vertex z2 FLOAT w\n")          # six words, but not a typed comment
    assert list(parse_mesh(plain, ".ply").attributes) == ["w"]
