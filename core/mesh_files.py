# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""Mesh files read exactly or refused, and written, in numpy: PLY, OBJ and STL.

    mesh = read_mesh("bunny.ply")            # PolygonMesh: every value the file holds
    dropped = write_mesh("out.obj", mesh)    # names of the attributes OBJ cannot hold

What a reader returns is what the file holds: the declared counts and every value,
in file order (vertex i of the file is point i, face j is face j). A file that is
malformed, truncated, longer than its header says, or whose numbers do not parse is
refused with one :class:`MeshError` sentence naming the problem and the first offending
elements (``kind``: ``bad_file``, ``truncated``, ``non_finite``, ``bad_indices``,
``degenerate_faces``, ``duplicate_faces``). Loose vertices are kept. Nothing here
repairs: see :mod:`.repair`, which is always explicit.

What each format holds (read -> :class:`PolygonMesh` attributes):

* PLY (ascii, binary little/big endian, any scalar type, faces as lists):
  vertex x, y, z are the points; ``vertex_indices`` (or ``vertex_index``) the faces.
  Every other scalar vertex property becomes a POINT attribute of its name, every other
  scalar face property a FACE attribute (``face_NAME`` if a POINT attribute has that
  name): float/double -> FLOAT (float32), char -> INT8, other integers -> INT (uint
  values above 2**31 - 1 -> FLOAT). uchar red, green, blue [, alpha] become one
  BYTE_COLOR "Col" (sRGB bytes, alpha 255 when absent). A face list ``texcoord`` of
  2 floats per corner becomes the CORNER FLOAT2 "UVMap". Other elements (edge,
  material, ...) are checked and skipped; other list properties are refused.
* OBJ: ``v x y z`` (a 4th value, the rational weight, is ignored; ``v x y z r g b``
  adds a POINT FLOAT_COLOR "Color"), ``f`` with ``v``, ``v/vt``, ``v//vn`` and
  ``v/vt/vn`` corners and negative (relative) indices, ``vt u [v [w]]`` as the CORNER
  FLOAT2 "UVMap". ``vn``, ``o``, ``g``, ``s``, ``usemtl``, ``mtllib`` and display
  statements are read past; lines, points and free-form geometry are refused.
* STL (ascii or binary): triangles, their vertices welded where the coordinates are
  exactly equal, in first-appearance order. Normals and the attribute word are ignored.

Writers: PLY binary little endian (POINT and FACE attributes as properties: the first
BYTE_COLOR of a domain as red, green, blue, alpha, vectors and other colors as NAME_x …,
NAME_r …; a ``comment simplex_dual_attribute ELEMENT NAME TYPE PROPERTY…`` line for every
attribute that would not read back as it is, so that this reader restores its type and
name exactly; coordinates as float, or double where float would overflow or flush them
to zero), OBJ (v as the shortest text that reads back exactly, f, and the CORNER FLOAT2
"UVMap" — or the first CORNER FLOAT2 — as vt), STL binary (triangles only). Each returns
the names of the attributes the format could not hold (PLY: CORNER and EDGE attributes
and names that are not one printable word; OBJ: all but the UV map; STL: all).
"""

import os
import re
import warnings

import numpy as np

from .attributes import DATA_TYPES, Attribute, PolygonMesh
from .errors import MeshError, refuse_if

FORMATS = (".ply", ".obj", ".stl")
MAX_HEADER_LINES = 100_000
CHUNK_ITEMS = 1 << 20  # items per block when gathering scattered bytes (bounds the index arrays)


class FileError(Exception):
    """A file that cannot be opened, read or written (missing, a folder, no permission); one sentence."""


def bad_file(message, kind="bad_file", indices=(), domain="VERT"):
    return MeshError(kind, message, indices, domain)


def file_format(path):
    """The lower-case extension of ``path`` if it is one of :data:`FORMATS`; FileError otherwise."""
    ext = os.path.splitext(str(path))[1].lower()
    if ext not in FORMATS:
        raise FileError(f"unknown file type {ext or '(none)'!r}; expected one of {', '.join(FORMATS)}")
    return ext


def read_bytes(path):
    """The whole file, or FileError naming why it cannot be read."""
    path = os.fspath(path)
    if os.path.isdir(path):
        raise FileError("it is a folder, not a mesh file")
    if not os.path.exists(path):
        raise FileError("no such file")
    try:
        with open(path, "rb") as stream:
            return stream.read()
    except OSError as error:
        raise FileError(f"it cannot be read ({error.strerror or error})") from None


def read_mesh(path, *, repairable=False):
    """The :class:`PolygonMesh` of a .ply, .obj or .stl file, exactly as the file holds it.

    Refuses (MeshError) malformed or truncated files, non-finite coordinates and face
    indices out of range; unless ``repairable``, also faces with fewer than 3 corners or
    a repeated vertex (``degenerate_faces``) and faces with the vertex set of an earlier
    face (``duplicate_faces``), which :func:`.repair.repair` removes. FileError when the
    file cannot be opened or has another extension.
    """
    ext = file_format(path)
    return parse_mesh(read_bytes(path), ext, repairable=repairable)


def parse_mesh(data, ext, *, repairable=False):
    """:func:`read_mesh` of a file's bytes ``data``; ``ext``: ".ply", ".obj" or ".stl"."""
    mesh = {".ply": parse_ply, ".obj": parse_obj, ".stl": parse_stl}[ext](data)
    check_mesh(mesh, repairable=repairable)
    return mesh


# --- validation ------------------------------------------------------------------------------

def check_mesh(mesh, *, repairable=False):
    """Refuse what no reader may pass on (see :func:`read_mesh`); returns ``mesh``."""
    points = mesh.points
    refuse_if(~np.isfinite(points).all(axis=1), "non_finite", "vertices with NaN or infinite coordinates")
    cv, offsets = mesh.corner_verts, mesh.face_offsets
    n = len(points)
    if cv.size and (cv.min() < 0 or cv.max() >= n):
        bad = np.flatnonzero((cv < 0) | (cv >= n))
        faces = np.unique(np.searchsorted(offsets, bad, side="right") - 1)
        refuse_if(faces, "bad_indices", f"faces with vertex indices outside 0..{n - 1}", "FACE")
    if not repairable:
        groups = sorted_face_rows(cv, offsets)
        refuse_if(degenerate_faces(cv, offsets, groups), "degenerate_faces",
                  "faces with fewer than 3 corners or a vertex used twice", "FACE")
        pairs = duplicate_faces(cv, offsets, groups)
        if len(pairs):
            shown = ", ".join(f"face {b} repeats {a}" for a, b in pairs[:5]) + (", …" if len(pairs) > 5 else "")
            raise MeshError("duplicate_faces", f"faces with the same vertices as an earlier face "
                            f"({len(pairs)}: {shown})", pairs[:, 1], "FACE")
    return mesh


def row_groups(rows):
    """Group equal rows of (m, L) int64 or float64: (order (m,), run starts, first member of each run).

    ``order`` sorts the rows so that equal rows are adjacent; runs of equal rows start at
    ``starts`` (ascending positions into order); ``first[r]`` is the smallest row index
    of run r. One sort of a 64-bit hash of each row does it; equal hashes of different
    rows (astronomically rare) fall back to a lexicographic sort.
    """
    m = len(rows)
    words = np.ascontiguousarray(rows).view(np.uint64).reshape(m, -1)
    h = np.full(m, 0x9E3779B97F4A7C15, dtype=np.uint64)
    for column in words.T:                                   # splitmix64-style mixing, column by column
        h ^= column
        h *= np.uint64(0xBF58476D1CE4E5B9)
        h ^= h >> np.uint64(31)
    order = np.argsort(h)
    ordered_h = h[order]
    same_hash = ordered_h[1:] == ordered_h[:-1]
    same = same_hash.copy()
    for column in words.T:                                   # equal hashes must be equal rows
        ordered = np.take(column, order)
        same &= ordered[1:] == ordered[:-1]
    if (same != same_hash).any():                            # a collision: sort the rows themselves
        order = np.lexsort(words.T[::-1])
        ordered = words[order]
        same = (ordered[1:] == ordered[:-1]).all(axis=1)
    starts = np.flatnonzero(np.concatenate([[True], ~same])) if m else np.zeros(0, np.int64)
    first = np.minimum.reduceat(order, starts) if m else np.zeros(0, np.int64)
    return order, starts, first


def sorted_face_rows(cv, offsets):
    """[(L, faces (f_L,), their vertex ids sorted in each row (f_L, L))] for every face size L."""
    sizes = np.diff(offsets)
    groups = []
    for L in np.unique(sizes):
        faces = np.flatnonzero(sizes == L)
        rows = (cv.reshape(-1, L) if faces.size == sizes.size
                else cv[offsets[faces][:, None] + np.arange(L)])
        if L == 3:  # min, middle, max without a sort
            a, b, c = rows.T
            lo, hi = np.minimum(np.minimum(a, b), c), np.maximum(np.maximum(a, b), c)
            rows = np.stack([lo, a + b + c - lo - hi, hi], axis=1)
        else:
            rows = np.sort(rows, axis=1)
        groups.append((int(L), faces, rows))
    return groups


def degenerate_faces(cv, offsets, groups=None):
    """(k,) ascending ids of faces with fewer than 3 corners or a vertex used twice."""
    bad = [np.flatnonzero(np.diff(offsets) < 3)]
    for L, faces, rows in groups or sorted_face_rows(cv, offsets):
        if L >= 2:
            bad.append(faces[(rows[:, 1:] == rows[:, :-1]).any(axis=1)])
    return np.sort(np.concatenate(bad)).astype(np.int64)


def duplicate_faces(cv, offsets, groups=None):
    """(d, 2) int64 pairs (first face, later face) with the same vertex set, ordered by later face.

    Any rotation or orientation counts as the same face; every later face is paired with
    the first face of its vertex set.
    """
    pairs = []
    for L, faces, rows in groups or sorted_face_rows(cv, offsets):
        if faces.size < 2 or L == 0:
            continue
        order, starts, first = row_groups(rows)
        if starts.size == faces.size:
            continue
        run = np.repeat(np.arange(starts.size), np.diff(np.append(starts, faces.size)))
        later = order != first[run]
        pairs.append(np.stack([faces[first[run][later]], faces[order[later]]], axis=1))
    if not pairs:
        return np.zeros((0, 2), dtype=np.int64)
    pairs = np.concatenate(pairs)
    return pairs[np.argsort(pairs[:, 1], kind="stable")].astype(np.int64)


# --- text helpers ----------------------------------------------------------------------------

WHITESPACE = np.zeros(256, dtype=bool)
WHITESPACE[[9, 10, 11, 12, 13, 32]] = True
BLANK = re.compile(rb"[\t\n\v\f\r ]")


def line_number(data, position):
    """1-based line of byte ``position`` in ``data``."""
    return data.count(b"\n", 0, position) + 1


def token_starts(buffer):
    """(t,) byte positions where whitespace-separated tokens of ``buffer`` (uint8) start."""
    space = WHITESPACE[buffer]
    start = ~space
    start[1:] &= space[:-1]
    return np.flatnonzero(start)


def token_count(buffer):
    space = WHITESPACE[buffer]
    start = ~space
    start[1:] &= space[:-1]
    return int(np.count_nonzero(start))


def parse_numbers(text, dtype=np.float64):
    """All whitespace-separated numbers of ``text`` (bytes), or None when one does not parse.

    numpy stops at the first token it cannot read, having maybe read its start ("3.0" as an
    integer gives 3), and says so with a warning (a ValueError in later versions): either
    means None, whatever the count. Returns (values or None, how many numpy read or None).
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            values = np.fromstring(text, dtype=dtype, sep=" ")
        except ValueError:
            return None, None
    return (None, values.size) if caught else (values, values.size)


def first_unparsed(text, parsed, dtype=np.float64):
    """(byte position, token) of the first token of ``text`` that is not a number of ``dtype``.

    ``parsed``: how many numbers numpy read before it stopped (None: unknown).
    """
    buffer = np.frombuffer(text, dtype=np.uint8)
    starts = token_starts(buffer)
    convert = int if np.dtype(dtype).kind in "iu" else float
    if parsed is None:  # numpy raised without saying where: every token is a candidate
        candidates = range(starts.size)
    else:  # numpy may have read the start of the bad token ("0,5" gives 0), or it is the next one;
        candidates = range(max(parsed - 1, 0), min(parsed + 1, starts.size))  # or it read them all
    for j in candidates:
        begin = int(starts[j])
        blank = BLANK.search(text, begin)
        token = text[begin:blank.start() if blank else len(text)]
        try:
            convert(token)
        except ValueError:
            return begin, token
    begin = int(starts[candidates[0]]) if len(candidates) else 0
    blank = BLANK.search(text, begin)
    return begin, text[begin:blank.start() if blank else len(text)]


def shown(token):
    return token[:40].decode("ascii", "replace")


# --- PLY ---------------------------------------------------------------------------------------

PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
             "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
             "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}
PLY_NAMES = {"i1": "char", "u1": "uchar", "i2": "short", "u2": "ushort", "i4": "int", "u4": "uint",
             "f4": "float", "f8": "double"}
FACE_LISTS = ("vertex_indices", "vertex_index")
TYPED_COMMENT = "simplex_dual_attribute"


class PlyProperty:
    def __init__(self, name, dtype, count_dtype=None):
        self.name, self.dtype, self.count_dtype = name, np.dtype(dtype), count_dtype and np.dtype(count_dtype)

    @property
    def is_list(self):
        return self.count_dtype is not None


class PlyElement:
    def __init__(self, name, count):
        self.name, self.count, self.properties = name, count, []


def parse_ply_header(data):
    """(format, [PlyElement], body offset, typed comments) of a PLY file; MeshError for a malformed header.

    Typed comments (``comment simplex_dual_attribute ELEMENT NAME DATA_TYPE PROPERTY…``,
    written by :func:`write_ply`) say which properties make up one attribute of which type.
    """
    if not data.startswith(b"ply") or data[3:4] not in (b"\n", b"\r"):
        raise bad_file("not a PLY file (it does not start with a 'ply' line)")
    position, number, fmt, elements, typed = 0, 0, None, [], []
    while True:
        end = data.find(b"\n", position)
        if end < 0:
            raise bad_file("the PLY header has no end_header line", "truncated")
        raw, position, number = data[position:end], end + 1, number + 1
        if number > MAX_HEADER_LINES:
            raise bad_file("the PLY header has no end_header line")
        try:
            words = raw.decode("ascii").split()
        except UnicodeDecodeError:
            raise bad_file(f"PLY header line {number} is not text") from None
        if number == 1:
            if words != ["ply"]:
                raise bad_file("not a PLY file (it does not start with a 'ply' line)")
            continue
        if words[:2] == ["comment", TYPED_COMMENT] and len(words) >= 6:
            typed.append((words[2], words[3], words[4], words[5:]))    # element, name, data type, properties
        if not words or words[0] in ("comment", "obj_info"):
            continue
        keyword = words[0]
        where = f"PLY header line {number}"
        if keyword == "end_header":
            break
        if keyword == "format":
            if fmt is not None or len(words) != 3 or words[1] not in (
                    "ascii", "binary_little_endian", "binary_big_endian") or words[2] not in ("1.0", "1"):
                raise bad_file(f"{where}: expected 'format ascii|binary_little_endian|binary_big_endian 1.0'")
            fmt = words[1]
        elif keyword == "element":
            if len(words) != 3 or not words[2].isdigit():
                raise bad_file(f"{where}: expected 'element NAME COUNT' with a whole number COUNT")
            if any(e.name == words[1] for e in elements):
                raise bad_file(f"{where}: element {words[1]!r} is declared twice")
            elements.append(PlyElement(words[1], int(words[2])))
        elif keyword == "property":
            if not elements:
                raise bad_file(f"{where}: a property before any element")
            if len(words) == 3 and words[1] in PLY_TYPES:
                prop = PlyProperty(words[2], PLY_TYPES[words[1]])
            elif (len(words) == 5 and words[1] == "list" and words[2] in PLY_TYPES and words[3] in PLY_TYPES
                  and PLY_TYPES[words[2]][0] in "iu"):
                prop = PlyProperty(words[4], PLY_TYPES[words[3]], PLY_TYPES[words[2]])
            else:
                raise bad_file(f"{where}: expected 'property TYPE NAME' or 'property list INTTYPE TYPE NAME' "
                               f"with PLY types, got {' '.join(words[1:])!r}")
            if any(p.name == prop.name for p in elements[-1].properties):
                raise bad_file(f"{where}: property {prop.name!r} is declared twice")
            elements[-1].properties.append(prop)
        else:
            raise bad_file(f"{where}: unknown PLY keyword {keyword!r}")
    if fmt is None:
        raise bad_file("the PLY header has no format line")
    for element in elements:
        if element.count and not element.properties:
            raise bad_file(f"PLY element {element.name!r} has {element.count} items but no properties")
    return fmt, elements, position, typed


def describe_counts(elements):
    def plural(name):
        return "vertices" if name == "vertex" else name + "s"

    return " and ".join(f"{e.count} {e.name if e.count == 1 else plural(e.name)}"
                        for e in elements if e.name in ("vertex", "face")) or "its elements"


def check_ply_layout(elements):
    """Refuse, before reading the body, a header without what a mesh needs (x, y, z; face indices)."""
    by_name = {e.name: e for e in elements}
    vertex = by_name.get("vertex")
    if vertex is None:
        raise bad_file("the PLY file has no vertex element")
    props = {p.name: p for p in vertex.properties}
    missing = [c for c in "xyz" if c not in props or props[c].is_list]
    if missing:
        raise bad_file(f"the PLY vertex element has no {', '.join(missing)} property")
    lists = [p.name for p in vertex.properties if p.is_list]
    if lists:
        raise bad_file(f"the PLY vertex element has list properties ({', '.join(lists)}), which cannot be held")
    face = by_name.get("face")
    if face is not None:
        face_props = {p.name: p for p in face.properties}
        index_name = next((name for name in FACE_LISTS if name in face_props), None)
        if index_name is None or not face_props[index_name].is_list:
            raise bad_file("the PLY face element has no vertex_indices list")
        if face_props[index_name].dtype.kind not in "iu":
            raise bad_file("the PLY face vertex indices are not integers")
        others = [p.name for p in face.properties if p.is_list and p.name not in (index_name, "texcoord")]
        if others:
            raise bad_file(f"the PLY face list properties {', '.join(others)} cannot be held")


def parse_ply(data):
    fmt, elements, body, typed = parse_ply_header(data)
    check_ply_layout(elements)
    decoded = (parse_ply_ascii if fmt == "ascii" else parse_ply_binary)(data, body, elements, fmt)
    return ply_mesh(elements, decoded, typed)


class TruncatedError(Exception):
    """The data ends inside record ``index`` of the element being read.

    ``start``: where that record begins, when it begins inside the data (then it either runs
    past the end or holds an invalid list length, which the reader names instead)."""

    def __init__(self, index, start=None):
        self.index, self.start = index, start


def truncated_error(elements, element, index):
    return bad_file(f"the file ends inside {element.name} {index} of {element.count} "
                    f"(the header declares {describe_counts(elements)})", "truncated")


def walk_records(n, size, step):
    """(n,) start of every record of a variable-length element, by pointer doubling.

    ``size``: units from the element's start to the end of the data (R). ``step(q)``:
    the start of the record following a record that starts at each of q (int64 array),
    R + 1 where that record is invalid or runs past the data. Record 0 starts at 0.
    Chains of 2**k records are composed k = 0, 1, … so that the starts come out in
    order after log2(n) gathers over the R + 2 positions, without a per-record loop.
    Raises TruncatedError(i) when record i starts at the end, TruncatedError(i, start) when
    record i starts inside the data but runs past it or is invalid.
    """
    R = int(size)
    index_type = np.int32 if R + 2 < 2 ** 31 else np.int64
    jump = np.empty(R + 2, dtype=index_type)
    for block in range(0, R + 1, CHUNK_ITEMS):
        q = np.arange(block, min(block + CHUNK_ITEMS, R + 1), dtype=np.int64)
        jump[block:block + q.size] = np.minimum(step(q), R + 1)
    jump[R + 1] = R + 1
    starts = np.zeros(1, dtype=index_type)
    while starts.size < n and starts[-1] < R:   # past the end every chain stays past it
        starts = np.concatenate([starts, jump[starts]])
        if starts.size < n:
            jump = jump[jump]
    past = np.flatnonzero(starts[:n] >= R)
    if past.size or starts.size < n:
        i = int(past[0]) if past.size else int(np.argmax(starts >= R))
        if i and starts[i] > R:   # record i - 1 ran past the data, or its length is invalid
            raise TruncatedError(i - 1, int(starts[i - 1]))
        raise TruncatedError(i)
    return starts[:n].astype(np.int64)


# binary

def parse_ply_binary(data, body, elements, fmt):
    """{element name: {property name: values or (counts, items)}} of a binary PLY body."""
    order = "<" if fmt == "binary_little_endian" else ">"
    buffer = np.frombuffer(data, dtype=np.uint8)
    position, decoded = body, {}
    for element in elements:
        try:
            decoded[element.name], position = binary_element(buffer, position, element, order)
        except TruncatedError as error:
            raise truncated_error(elements, element, error.index) from None
    if position != len(data):
        raise bad_file(f"{len(data) - position} bytes follow the last element the header declares "
                       f"({describe_counts(elements)})")
    return decoded


def binary_element(buffer, start, element, order):
    """(values per property, end offset) of one binary element starting at byte ``start``."""
    props, n = element.properties, element.count
    dtypes = [(p.dtype.newbyteorder(order), p.count_dtype and p.count_dtype.newbyteorder(order)) for p in props]
    if n == 0:
        return {p.name: (np.zeros(0, dt) if not p.is_list else (np.zeros(0, np.int64), np.zeros(0, dt)))
                for p, (dt, _) in zip(props, dtypes)}, start
    # Record 0 gives the list lengths; when every record has the same, one structured view reads all.
    fields, offset, lengths = [], start, []
    for i, (p, (dt, cdt)) in enumerate(zip(props, dtypes)):
        if p.is_list:
            if offset + cdt.itemsize > buffer.size:
                raise TruncatedError(0)
            count = int(buffer[offset:offset + cdt.itemsize].view(cdt)[0])
            if count < 0:
                raise bad_file(f"{element.name} 0 has a negative {p.name} length")
            lengths.append(count)
            fields.append((f"c{i}", cdt))
            if count:
                fields.append((f"v{i}", dt, (count,)))
            offset += cdt.itemsize + count * dt.itemsize
        else:
            fields.append((f"v{i}", dt))
            offset += dt.itemsize
    record = np.dtype(fields)
    if start + n * record.itemsize <= buffer.size:
        table = np.frombuffer(buffer, dtype=record, count=n, offset=start)
        listed = [i for i, p in enumerate(props) if p.is_list]
        if all((table[f"c{i}"] == length).all() for i, length in zip(listed, lengths)):
            values = {}
            for i, p in enumerate(props):
                if p.is_list:
                    length = lengths[listed.index(i)]
                    items = table[f"v{i}"].ravel() if length else np.zeros(0, dtypes[i][0])
                    values[p.name] = (np.full(n, length, dtype=np.int64), items)
                else:
                    values[p.name] = table[f"v{i}"]
            return values, start + n * record.itemsize
    elif not any(p.is_list for p in props):
        raise TruncatedError((buffer.size - start) // record.itemsize)
    return binary_variable_element(buffer, start, element, dtypes)


def counts_at(region, positions, cdt):
    """(q,) int64 list lengths of type ``cdt`` stored at byte ``positions`` of ``region``; -1 where they do not fit."""
    size = cdt.itemsize
    inside = positions + size <= region.size
    safe = np.where(inside, positions, 0)
    if size == 1:
        values = region[safe].view(cdt).astype(np.int64)
    else:
        values = region[safe[:, None] + np.arange(size)].view(cdt).ravel().astype(np.int64)
    values[~inside] = -1
    return values


def gather_values(region, positions, dt):
    """(q,) values of type ``dt`` stored at byte ``positions`` of ``region`` (all inside)."""
    out = np.empty(positions.size, dtype=dt)
    size = dt.itemsize
    for block in range(0, positions.size, CHUNK_ITEMS):
        p = positions[block:block + CHUNK_ITEMS]
        out[block:block + p.size] = region[p[:, None] + np.arange(size)].view(dt).ravel()
    return out


def refuse_negative_length(region, q, index, element, dtypes):
    """FileError when record ``index``, starting at byte ``q`` of ``region``, holds a negative list length."""
    for (dt, cdt), p in zip(dtypes, element.properties):   # one record: a loop over its properties
        if not p.is_list:
            q += dt.itemsize
            continue
        if q + cdt.itemsize > region.size:
            return
        count = int(region[q:q + cdt.itemsize].view(cdt)[0])
        if count < 0:
            raise bad_file(f"{element.name} {index} has a negative {p.name} length")
        q += cdt.itemsize + count * dt.itemsize


def binary_variable_element(buffer, start, element, dtypes):
    """An element whose list lengths vary: record starts by :func:`walk_records`, then gathers."""
    region = buffer[start:]
    R = region.size
    smallest = sum(cdt.itemsize if p.is_list else dt.itemsize for (dt, cdt), p in zip(dtypes, element.properties))
    # Records start at least ``smallest`` bytes apart, so the data ends within the first R // smallest + 2
    # of them: walk no more (a huge declared count allocates nothing) and name the record it ends in.
    n = min(element.count, R // smallest + 2)

    def step(q):
        q = q.copy()
        for (dt, cdt), p in zip(dtypes, element.properties):
            if p.is_list:
                counts = counts_at(region, np.minimum(q, R), cdt)
                q = np.where((counts >= 0) & (q <= R), q + cdt.itemsize + counts * dt.itemsize, R + 1)
            else:
                q = q + dt.itemsize
            np.minimum(q, R + 1, out=q)
        return q

    try:
        starts = walk_records(n, R, step)
        end = step(starts[-1:])[0]
        if end > R or n < element.count:
            raise TruncatedError(n - 1, int(starts[-1]))
    except TruncatedError as error:
        if error.start is not None:
            refuse_negative_length(region, error.start, error.index, element, dtypes)
        raise
    values, q = {}, starts
    for (dt, cdt), p in zip(dtypes, element.properties):
        if p.is_list:
            counts = counts_at(region, q, cdt)
            first = q + cdt.itemsize
            items = np.repeat(first - np.cumsum(counts * dt.itemsize) + counts * dt.itemsize, counts)
            items += np.arange(items.size, dtype=np.int64) * dt.itemsize
            values[p.name] = (counts, gather_values(region, items, dt))
            q = first + counts * dt.itemsize
        else:
            values[p.name] = gather_values(region, q, dt)
            q = q + dt.itemsize
    return values, start + int(end)


# ascii

def parse_ply_ascii(data, body, elements, fmt):
    """{element name: {property name: values or (counts, items)}} of an ASCII PLY body.

    The body is one stream of whitespace-separated numbers (PLY does not require an
    element per line), parsed at once; records are laid over it as in binary files.
    """
    text = data[body:]
    values, parsed = parse_numbers(text)
    tokens = token_count(np.frombuffer(text, dtype=np.uint8))
    if values is None or values.size != tokens:
        position, token = first_unparsed(text, parsed)
        raise bad_file(f"line {line_number(data, body + position)}: {shown(token)!r} is not a number")
    position, decoded = 0, {}
    for element in elements:
        try:
            decoded[element.name], position = ascii_element(values, position, element)
        except TruncatedError as error:
            raise truncated_error(elements, element, error.index) from None
        except IntegerError as error:
            starts = token_starts(np.frombuffer(text, dtype=np.uint8))
            line = line_number(data, body + int(starts[error.token]))
            raise bad_file(f"line {line}: {element.name} property {error.name!r} is declared "
                           f"{PLY_NAMES[error.dtype.str[1:]]} but holds {values[error.token]!r}") from None
    if position != values.size:
        raise bad_file(f"{values.size - position} values follow the last element the header declares "
                       f"({describe_counts(elements)})")
    return decoded


class IntegerError(Exception):
    def __init__(self, token, name, dtype):
        self.token, self.name, self.dtype = token, name, dtype


def exact_integers(values, dtype):
    """Mask (n,) of ``values`` that are whole numbers within the range of integer ``dtype``."""
    info = np.iinfo(dtype)
    return (values == np.floor(values)) & (values >= info.min) & (values <= info.max)


def ascii_values(values, tokens, p, dtype):
    """``values[tokens]`` as ``dtype``; IntegerError at the first that an integer type cannot hold."""
    picked = values[tokens]
    if dtype.kind in "iu":
        good = exact_integers(picked, dtype)
        if not good.all():
            raise IntegerError(int(tokens[np.argmin(good)]), p.name, dtype)
        return picked.astype(dtype)
    return picked.astype(dtype)


def refuse_bad_length(region, q, start, props):
    """IntegerError when the record at value ``q`` of ``region`` (= values[start:]) holds a list length
    that is not a whole number in its type's range."""
    for p in props:   # one record: a loop over its properties
        if not p.is_list:
            q += 1
            continue
        if q >= region.size:
            return
        count = region[q]
        if not exact_integers(np.array([count]), p.count_dtype)[0] or count < 0:
            raise IntegerError(start + q, p.name, p.count_dtype)
        q += 1 + int(count)


def ascii_element(values, start, element):
    """(values per property, end token) of one ASCII element starting at token ``start``."""
    props, n, T = element.properties, element.count, values.size
    if n == 0:
        return {p.name: (np.zeros(0, p.dtype) if not p.is_list else (np.zeros(0, np.int64), np.zeros(0, p.dtype)))
                for p in props}, start
    offset, lengths = start, []
    for p in props:  # record 0 gives the list lengths
        if p.is_list:
            if offset >= T:
                raise TruncatedError(0)
            count = values[offset]
            if not exact_integers(np.array([count]), p.count_dtype)[0] or count < 0:
                raise IntegerError(offset, p.name, p.count_dtype)
            lengths.append(int(count))
            offset += 1 + int(count)
        else:
            offset += 1
    width = offset - start
    listed = [i for i, p in enumerate(props) if p.is_list]
    uniform = False
    if start + n * width <= T:
        table = values[start:start + n * width].reshape(n, width)
        columns, column = [], 0
        for i, p in enumerate(props):
            columns.append(column)
            column += 1 + (lengths[listed.index(i)] if p.is_list else 0)
        uniform = all((table[:, columns[i]] == lengths[listed.index(i)]).all() for i in listed)
    elif not listed:
        raise TruncatedError((T - start) // width)
    if uniform:
        base = start + n * 0
        out = {}
        for i, p in enumerate(props):
            first = base + columns[i] + np.arange(n, dtype=np.int64) * width
            if p.is_list:
                length = lengths[listed.index(i)]
                counts = ascii_values(values, first, p, p.count_dtype).astype(np.int64)
                items = (first[:, None] + 1 + np.arange(length)).ravel()
                out[p.name] = (counts, ascii_values(values, items, p, p.dtype))
            else:
                out[p.name] = ascii_values(values, first, p, p.dtype)
        return out, start + n * width
    region = values[start:]
    R = region.size
    declared, n = n, min(n, R // len(props) + 2)   # every property takes a value: as in binary_variable_element

    def step(q):
        q = q.copy()
        for p in props:
            if p.is_list:
                inside = q < R
                counts = region[np.where(inside, q, 0)]
                good = inside & exact_integers(counts, p.count_dtype) & (counts >= 0)
                q = np.where(good, q + 1 + np.where(good, counts, 0).astype(np.int64), R + 1)
            else:
                q = q + 1
            np.minimum(q, R + 1, out=q)
        return q

    try:
        starts = walk_records(n, R, step)
        end = int(step(starts[-1:])[0])
        if end > R or n < declared:
            raise TruncatedError(n - 1, int(starts[-1]))
    except TruncatedError as error:
        if error.start is not None:
            refuse_bad_length(region, error.start, start, props)
        raise
    out, q = {}, starts + start
    for p in props:
        if p.is_list:
            counts = ascii_values(values, q, p, p.count_dtype).astype(np.int64)
            items = np.repeat(q + 1 - np.cumsum(counts) + counts, counts) + np.arange(int(counts.sum()))
            out[p.name] = (counts, ascii_values(values, items, p, p.dtype))
            q = q + 1 + counts
        else:
            out[p.name] = ascii_values(values, q, p, p.dtype)
            q = q + 1
    return out, start + end


# PLY -> PolygonMesh

def scalar_attribute(values):
    """(data type, values) of a scalar PLY property as a Blender attribute."""
    kind, size = values.dtype.kind, values.dtype.itemsize
    if kind == "f":
        return "FLOAT", values.astype(np.float32)
    if kind == "i" and size == 1:
        return "INT8", values.astype(np.int8)
    if kind == "u" and size == 4 and values.size and values.max() > np.iinfo(np.int32).max:
        return "FLOAT", values.astype(np.float32)
    return "INT", values.astype(np.int32)


def typed_attribute(element, values, data_type, properties):
    """The Attribute a typed comment describes, or None when the properties do not fit it exactly."""
    if data_type not in DATA_TYPES:
        return None
    dtype, shape = DATA_TYPES[data_type]
    width = 4 if data_type in ("FLOAT_COLOR", "BYTE_COLOR") else int(np.prod(shape, dtype=np.int64))
    scalars = {p.name for p in element.properties if not p.is_list}
    if len(properties) != width or len(set(properties)) != width or not set(properties) <= scalars:
        return None
    table = np.stack([values[name] for name in properties], axis=1)
    if data_type == "BOOLEAN":
        if not np.isin(table, (0, 1)).all():
            return None
    elif np.dtype(dtype).kind in "iu":
        info = np.iinfo(dtype)
        if table.dtype.kind not in "iu" or (table.size and (table.min() < info.min or table.max() > info.max)):
            return None
    elif table.dtype.kind != "f":
        return None
    return Attribute(element_domain(element), data_type, table.astype(dtype).reshape((element.count, *shape)))


def element_domain(element):
    return "POINT" if element.name == "vertex" else "FACE"


def element_attributes(element, values, skip, taken, typed):
    """{name: Attribute} of an element's scalar properties other than ``skip``.

    Properties named by a typed comment become that attribute; otherwise uchar red,
    green, blue [, alpha] become the BYTE_COLOR "Col" and every other property its own
    attribute (``face_NAME`` when ``taken`` holds NAME).
    """
    domain = element_domain(element)
    position = {p.name: i for i, p in enumerate(element.properties)}
    found, used = [], set(skip)                           # (first property's position, name, attribute)
    for element_name, name, data_type, properties in typed:
        if element_name != element.name or name in taken or any(name == f[1] for f in found) or used & set(properties):
            continue
        attribute = typed_attribute(element, values, data_type, properties)
        if attribute is not None:
            found.append((min(position.get(p, 0) for p in properties), name, attribute))
            used.update(properties)
    names = [p.name for p in element.properties if not p.is_list and p.name not in used]
    colors = [c for c in ("red", "green", "blue", "alpha") if c in names and values[c].dtype == np.uint8]
    if {"red", "green", "blue"} <= set(colors):
        rgba = np.full((element.count, 4), 255, dtype=np.uint8)
        for c in colors:
            rgba[:, ("red", "green", "blue", "alpha").index(c)] = values[c]
        name = "Col" if "Col" not in taken and all(f[1] != "Col" for f in found) else "face_Col"
        found.append((position["red"], name, Attribute(domain, "BYTE_COLOR", rgba)))
        names = [n for n in names if n not in colors]
    for name in names:
        data_type, array = scalar_attribute(values[name])
        key = name if name not in taken and all(f[1] != name for f in found) else f"face_{name}"
        found.append((position[name], key, Attribute(domain, data_type, array)))
    return {name: attribute for _, name, attribute in sorted(found, key=lambda f: f[0])}


def ply_mesh(elements, decoded, typed=()):
    """PolygonMesh of a decoded PLY body whose header passed :func:`check_ply_layout`."""
    by_name = {e.name: e for e in elements}
    vertex, values = by_name["vertex"], decoded["vertex"]
    points = np.stack([values[c].astype(np.float64) for c in "xyz"], axis=1)
    attributes = element_attributes(vertex, values, set("xyz"), set(), typed)
    corner_verts, offsets = np.zeros(0, np.int64), np.zeros(1, np.int64)
    face = by_name.get("face")
    if face is not None:
        index_name = next(name for name in FACE_LISTS if name in {p.name for p in face.properties})
        counts, items = decoded["face"][index_name]
        corner_verts = items.astype(np.int64)
        offsets = np.zeros(counts.size + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        attributes.update(element_attributes(face, decoded["face"], {index_name, "texcoord"}, set(attributes), typed))
        if "texcoord" in decoded["face"]:
            uv_counts, uv = decoded["face"]["texcoord"]
            refuse_if(uv_counts != 2 * counts, "bad_file", "faces whose texcoord list is not two numbers "
                      "per corner", "FACE")
            attributes["UVMap"] = Attribute("CORNER", "FLOAT2", uv.astype(np.float32).reshape(-1, 2))
    return PolygonMesh(points, corner_verts, offsets, None, attributes)


# --- OBJ ---------------------------------------------------------------------------------------

OBJ_IGNORED = (b"vn", b"o", b"g", b"s", b"usemtl", b"mtllib", b"maplib", b"usemap", b"shadow_obj",
               b"trace_obj", b"lod", b"bevel", b"c_interp", b"d_interp", b"ctech", b"stech", b"mg")
OBJ_READ = (b"v", b"vt", b"f")


def parse_obj(data):
    """OBJ text -> PolygonMesh: every line classified at once, then the numbers of each kind parsed at once."""
    text = np.frombuffer(data + b"\n", dtype=np.uint8).copy()
    if np.count_nonzero(text < 14) != np.count_nonzero(text == 10):  # tabs, \v, \f, \r: blanks like spaces
        text[(text >= 9) & (text <= 13) & (text != 10)] = 32
    continued = np.flatnonzero(text[:-1] == 92)                      # "\" before a newline joins two lines
    continued = continued[text[continued + 1] == 10]
    text[continued] = 32
    text[continued + 1] = 32
    text[-1] = 10   # the newline appended above ends the last line even when a "\" before it joined nothing
    newline = np.flatnonzero(text == 10)
    line_start = np.concatenate([[0], newline[:-1] + 1])
    hashes = np.flatnonzero(text == 35)                               # comments run to the end of the line
    if hashes.size:
        line_of = np.searchsorted(newline, hashes)
        first = np.concatenate([[True], line_of[1:] != line_of[:-1]])
        blank_spans(text, hashes[first], newline[line_of[first]])
    start = line_start.copy()                                          # skip leading blanks
    indented = np.flatnonzero(text[start] == 32)
    for _ in range(64):
        if indented.size == 0:
            break
        start[indented] += 1
        indented = indented[text[start[indented]] == 32]
    if indented.size:                                                  # deeper indents: jump to the first non-blank
        filled = np.flatnonzero(text != 32)
        start[indented] = filled[np.searchsorted(filled, start[indented])]
    padded = np.concatenate([text, np.full(16, 32, dtype=np.uint8)])  # longer than any keyword
    kinds = np.full(start.size, -1, dtype=np.int8)                    # -1 unknown, 0 blank, k: keywords[k-1]
    kinds[text[start] == 10] = 0
    rest = np.flatnonzero(kinds == -1)
    heads = []                                                         # heads[i]: byte i of the unclassified lines
    for k, word in enumerate(OBJ_READ + OBJ_IGNORED, start=1):         # the common keywords first
        while len(heads) <= len(word):
            heads.append(padded[start[rest] + len(heads)])
        match = WHITESPACE[heads[len(word)]]
        for i, byte in enumerate(word):
            match &= heads[i] == byte
        kinds[rest[match]] = k
        if match.any():
            rest, heads = rest[~match], [h[~match] for h in heads]
    unknown = np.flatnonzero(kinds == -1)
    if unknown.size:
        line = int(unknown[0])
        word = bytes(text[start[line]:newline[line]]).split()[0]
        raise bad_file(f"line {line + 1}: OBJ statement {shown(word)!r} is not supported "
                       f"(lines, points and free-form geometry are not polygon faces)")
    for k in range(3):                                                 # blank the keywords of v, vt and f
        lines = np.flatnonzero(kinds == k + 1)
        for i in range(len(OBJ_READ[k])):
            text[start[lines] + i] = 32

    def lines_text(lines):
        """(text of ``lines`` one after another, each line's offset in it); the lines keep their newline."""
        if lines.size == 0:
            return np.zeros(0, np.uint8), np.zeros(0, np.int64)
        run_start = np.flatnonzero(np.concatenate([[True], np.diff(lines) != 1]))
        first, last = lines[run_start], lines[np.append(run_start[1:], lines.size) - 1]
        lengths = newline[last] + 1 - line_start[first]
        if run_start.size <= 4096:                                     # few runs: slices
            body = np.concatenate([text[a:b] for a, b in zip(line_start[first], newline[last] + 1)])
        else:
            keep = np.zeros(text.size, dtype=bool)
            blank_spans(keep, line_start[first], newline[last] + 1, True)
            body = text[keep]
        run_offset = np.concatenate([[0], np.cumsum(lengths)[:-1]])
        run = np.repeat(np.arange(run_start.size), np.diff(np.append(run_start, lines.size)))
        return body, run_offset[run] + line_start[lines] - line_start[first][run]

    def numbers(lines, what, dtype=np.float64, slashes=False):
        """(values, numbers per line, text, line offsets) of ``lines``; MeshError naming a bad number."""
        body, offsets = lines_text(lines)
        if slashes:
            body = body.copy()
            body[body == 47] = 32
        per_line = (np.add.reduceat(token_start_mask(body).view(np.uint8), offsets, dtype=np.int32).astype(np.int64)
                    if lines.size else np.zeros(0, np.int64))
        values, parsed = parse_numbers(body.tobytes(), dtype)
        if values is None or values.size != per_line.sum():
            position, token = first_unparsed(body.tobytes(), parsed, dtype)
            line = lines[np.searchsorted(offsets, position, side="right") - 1]
            raise bad_file(f"line {line + 1}: {shown(token)!r} is not {what}")
        return values, per_line

    v_lines = np.flatnonzero(kinds == 1)
    coordinates, per_line = numbers(v_lines, "a number")
    wrong = np.flatnonzero(per_line != (per_line[0] if per_line.size and per_line[0] in (3, 4, 6) else -1))
    if wrong.size:
        raise bad_file(f"line {v_lines[wrong[0]] + 1}: a vertex needs x y z (or x y z w, or x y z r g b), "
                       f"the same on every vertex line")
    width = int(per_line[0]) if per_line.size else 3
    table = coordinates.reshape(-1, width)
    points = np.ascontiguousarray(table[:, :3])
    attributes = {}
    if width == 6:
        rgba = np.ones((len(table), 4), dtype=np.float32)
        rgba[:, :3] = table[:, 3:6]
        attributes["Color"] = Attribute("POINT", "FLOAT_COLOR", rgba)

    vt_lines = np.flatnonzero(kinds == 2)
    uv_values, uv_width = numbers(vt_lines, "a number")
    wrong = np.flatnonzero((uv_width < 1) | (uv_width > 3))
    if wrong.size:
        raise bad_file(f"line {vt_lines[wrong[0]] + 1}: a texture coordinate needs u [v [w]]")
    uv_first = np.concatenate([[0], np.cumsum(uv_width)[:-1]]).astype(np.int64)
    uv = np.zeros((vt_lines.size, 2), dtype=np.float64)
    if vt_lines.size:
        uv[:, 0] = uv_values[uv_first]
        has_v = uv_width >= 2
        uv[has_v, 1] = uv_values[uv_first[has_v] + 1]

    f_lines = np.flatnonzero(kinds == 3)
    corner_verts, offsets, texture = obj_faces(f_lines, lines_text, numbers)
    sizes = np.diff(offsets)

    def defined_before(kind):  # for relative (negative) indices: how many v or vt lines precede each face
        return np.repeat(np.cumsum(kinds == kind)[f_lines], sizes)

    corner_verts = resolve_indices(corner_verts, defined_before, 1, len(points), offsets, "vertex")
    if texture is not None:
        texture = resolve_indices(texture, defined_before, 2, len(uv), offsets, "texture coordinate")
        attributes["UVMap"] = Attribute("CORNER", "FLOAT2", uv[texture].astype(np.float32))
    return PolygonMesh(points, corner_verts, offsets, None, attributes)


def blank_spans(array, begins, ends, value=32):
    """Set ``array[begins[i]:ends[i]] = value`` for sorted, non-overlapping spans, without a loop."""
    mark = np.zeros(array.size + 1, dtype=np.int8)
    mark[begins] += 1
    mark[ends] -= 1
    array[np.cumsum(mark[:-1], dtype=np.int8) > 0] = value


def token_start_mask(buffer):
    """Mask of the bytes that start a token, in text whose only blanks are spaces and newlines."""
    space = (buffer == 32) | (buffer == 10)
    start = ~space
    start[1:] &= space[:-1]
    return start


def resolve_indices(indices, defined_before, kind, total, offsets, what):
    """0-based indices from OBJ's 1-based (positive) or relative (negative) ones; 0 is refused."""
    resolved = indices - 1
    negative = indices < 0
    if negative.any():
        resolved = np.where(negative, defined_before(kind) + indices, resolved)
    bad = (indices == 0) | (resolved < 0) | (resolved >= total)
    if bad.any():
        faces = np.unique(np.searchsorted(offsets, np.flatnonzero(bad), side="right") - 1)
        where = f"outside 1..{total}" if total else "but the file has none"
        refuse_if(faces, "bad_indices", f"faces with {what} indices {where}", "FACE")
    return resolved.astype(np.int64)


def obj_faces(f_lines, lines_text, numbers):
    """(corner_verts (k,) as written, offsets (f+1,), texture indices (k,) or None) of the f lines."""
    if f_lines.size == 0:
        return np.zeros(0, np.int64), np.zeros(1, np.int64), None
    body, line_offsets = lines_text(f_lines)
    token = token_start_mask(body)
    corner_start = np.flatnonzero(token)
    corners_per_face = np.add.reduceat(token.view(np.uint8), line_offsets, dtype=np.int32).astype(np.int64)
    slash = np.flatnonzero(body == 47)
    offsets = np.zeros(f_lines.size + 1, dtype=np.int64)
    np.cumsum(corners_per_face, out=offsets[1:])
    if slash.size == 0:                                                # plain "f a b c" faces
        values, _ = numbers(f_lines, "a whole number", np.int64)
        return values, offsets, None
    corner_of_slash = np.searchsorted(corner_start, slash, side="right") - 1
    after = np.append(body, np.uint8(32))[slash + 1]
    slashes = np.bincount(corner_of_slash, minlength=corner_start.size)
    double = np.bincount(corner_of_slash[after == 47], minlength=corner_start.size)       # "v//vn"
    odd = np.bincount(corner_of_slash[WHITESPACE[after] | (slash == corner_start[corner_of_slash])],
                      minlength=corner_start.size)                                       # "v/" or "/vt"
    # v: no slash; v/vt: one; v/vt/vn: two; v//vn: two with the middle field empty.
    good = (odd == 0) & (((slashes <= 2) & (double == 0)) | ((slashes == 2) & (double == 1)))
    if not good.all():
        corner = int(np.argmin(good))
        line = f_lines[np.searchsorted(line_offsets, corner_start[corner], side="right") - 1]
        raise bad_file(f"line {line + 1}: a face corner must be v, v/vt, v//vn or v/vt/vn")
    with_texture = (slashes >= 1) & (double == 0)
    values, _ = numbers(f_lines, "a whole number", np.int64, slashes=True)
    first = np.concatenate([[0], np.cumsum(1 + slashes - double)[:-1]])   # each corner's first number
    texture = None
    if with_texture.any():
        if not with_texture.all():
            face = np.searchsorted(offsets, int(np.argmin(with_texture)), side="right") - 1
            raise bad_file(f"line {f_lines[face] + 1}: some face corners have texture coordinates and others do not")
        texture = values[first + 1]
    return values[first], offsets, texture


# --- STL ---------------------------------------------------------------------------------------

STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
STL_SOLID_LINES = re.compile(rb"(?m)^[ \t]*(?:end)?solid\b[^\n]*$")


def parse_stl(data):
    if len(data) >= 84:
        count = int(np.frombuffer(data, dtype="<u4", count=1, offset=80)[0])
        if len(data) == 84 + 50 * count:
            corners = np.frombuffer(data, dtype=STL_RECORD, count=count, offset=84)["corners"]
            return welded(corners.reshape(-1, 3))
    if data.lstrip()[:5].lower() == b"solid" and b"\0" not in data[:4096]:  # binary STL holds zero bytes
        return parse_stl_ascii(data)
    if len(data) < 84:
        raise bad_file("the binary STL file ends inside its 84-byte header", "truncated")
    count = int(np.frombuffer(data, dtype="<u4", count=1, offset=80)[0])
    if len(data) < 84 + 50 * count:
        raise bad_file(f"the file ends inside triangle {(len(data) - 84) // 50} of {count} "
                       f"(the header declares {count} triangles)", "truncated")
    raise bad_file(f"{len(data) - 84 - 50 * count} bytes follow the {count} triangles the header declares")


def parse_stl_ascii(data):
    """ASCII STL: 'solid' lines dropped, then 21 words per facet, keywords checked column by column."""
    body = STL_SOLID_LINES.sub(b"", data)
    buffer = np.frombuffer(body, dtype=np.uint8)
    space = WHITESPACE[buffer]
    begins = token_starts(buffer)
    ends = np.flatnonzero(~space & np.append(space[1:], True)) + 1
    if begins.size % 21:
        raise bad_file(f"the ASCII STL file ends inside facet {begins.size // 21}", "truncated")
    longest = int((ends - begins).max()) if begins.size else 1
    if longest > 64:
        at = int(begins[np.argmax(ends - begins)])
        raise bad_file(f"line {line_number(data, data.find(body[at:at + 64]))}: not an ASCII STL file "
                       f"(a word of {longest} characters)")
    table = np.array(body.split(), dtype=f"S{longest}").reshape(-1, 21)
    layout = {0: b"facet", 1: b"normal", 5: b"outer", 6: b"loop", 7: b"vertex", 11: b"vertex",
              15: b"vertex", 19: b"endloop", 20: b"endfacet"}
    for column, word in layout.items():
        wrong = np.flatnonzero(np.char.lower(table[:, column]) != word)
        if wrong.size:
            raise bad_file(f"facet {wrong[0]} of the ASCII STL file has {shown(table[wrong[0], column])!r} "
                           f"where {word.decode()!r} belongs")
    numbers = table[:, [8, 9, 10, 12, 13, 14, 16, 17, 18]].ravel()
    text = b" ".join(numbers.tolist())
    values, parsed = parse_numbers(text)
    if values is None or values.size != numbers.size:
        position, token = first_unparsed(text, parsed)
        bad = int(np.searchsorted(token_starts(np.frombuffer(text, dtype=np.uint8)), position))
        raise bad_file(f"facet {bad // 9} of the ASCII STL file has {shown(token)!r} where a number belongs")
    return welded(values.reshape(-1, 3))


def welded(corners):
    """PolygonMesh of triangles given by their (3m, 3) corner coordinates, equal coordinates welded.

    Vertices are numbered in order of first appearance. -0.0 and 0.0 are one coordinate;
    a triangle with a non-finite corner is refused (NaN is never equal to itself).
    """
    corners = np.asarray(corners, dtype=np.float64) + 0.0          # + 0.0 turns -0.0 into 0.0
    refuse_if(~np.isfinite(corners).all(axis=1).reshape(-1, 3).all(axis=1), "non_finite",
              "triangles with NaN or infinite corners", "FACE")
    if corners.size == 0:
        return PolygonMesh(np.zeros((0, 3)), np.zeros(0, np.int64), np.zeros(1, np.int64))
    order, starts, first = row_groups(corners)
    rank = np.empty(first.size, dtype=np.int64)                     # vertices by first appearance
    by_appearance = np.argsort(first)
    rank[by_appearance] = np.arange(first.size)
    corner_verts = np.empty(corners.shape[0], dtype=np.int64)
    corner_verts[order] = np.repeat(rank, np.diff(np.append(starts, order.size)))
    return PolygonMesh(corners[first[by_appearance]], corner_verts,
                       np.arange(0, corners.shape[0] + 1, 3, dtype=np.int64))


# --- writers -----------------------------------------------------------------------------------

def write_mesh(path, mesh, *, file_format_=None, comments=()):
    """Write ``mesh`` to ``path`` (.ply binary little endian, .obj, .stl binary); returns dropped names.

    The format comes from ``path``'s extension (or ``file_format_``, e.g. ".ply", for a
    temporary name). ``comments``: lines written as PLY/OBJ comments (STL: the first in
    its header). Returns the names of the attributes the format could not hold.
    Raises MeshError ``not_triangles`` for an STL of other polygons.
    """
    ext = file_format_ or file_format(path)
    writer = {".ply": write_ply, ".obj": write_obj, ".stl": write_stl}[ext]
    with open(path, "wb") as stream:
        return writer(stream, mesh, [str(c).replace("\n", " ").replace("\r", " ") for c in comments])


def write_array(stream, array):
    """Write an array's bytes without a copy."""
    stream.write(np.ascontiguousarray(array).view(np.uint8).data)


SUFFIXES = {"FLOAT2": ("_x", "_y"), "INT16_2D": ("_x", "_y"), "INT32_2D": ("_x", "_y"),
            "FLOAT_VECTOR": ("_x", "_y", "_z"), "FLOAT_COLOR": ("_r", "_g", "_b", "_a"),
            "BYTE_COLOR": ("_r", "_g", "_b", "_a"), "QUATERNION": ("_w", "_x", "_y", "_z"),
            "FLOAT4X4": tuple(f"_{i}{j}" for i in range(4) for j in range(4))}
COLUMN_TYPES = {"FLOAT": "<f4", "INT": "<i4", "INT8": "i1", "BOOLEAN": "u1", "FLOAT2": "<f4", "INT16_2D": "<i2",
                "INT32_2D": "<i4", "FLOAT_VECTOR": "<f4", "FLOAT_COLOR": "<f4", "BYTE_COLOR": "u1",
                "QUATERNION": "<f4", "FLOAT4X4": "<f4"}
PLY_NAME = re.compile(r"[!-~]+")  # a PLY property name is one printable ASCII word


def property_columns(attributes, domain, n, taken):
    """([(property name, dtype, (n,) values)], [attribute names left out]) of the ``domain`` attributes.

    The first BYTE_COLOR attribute becomes red, green, blue, alpha (what viewers show);
    vectors and other colors become one property per component (NAME_x, …, NAME_r, …).
    An attribute is left out when a property name it needs is not one printable word or is
    already ``taken`` (x, y, z, vertex_indices, …). Also returns the typed comments
    [(name, data type, property names)] for the attributes that would not read back as
    they are from their properties alone.
    """
    columns, dropped, typed, colored = [], [], [], False
    taken = set(taken)
    for name, attribute in attributes.items():
        if attribute.domain != domain:
            continue
        values = np.asarray(attribute.values).reshape(n, -1)
        if attribute.data_type == "BYTE_COLOR" and not colored and not (taken & {"red", "green", "blue", "alpha"}):
            colored = True                                 # the first byte color: what viewers show
            names = ["red", "green", "blue", "alpha"]
            columns += [(c, "u1", values[:, i]) for i, c in enumerate(names)]
            taken.update(names)
            typed.append((name, "BYTE_COLOR", names))
            continue
        names = [name + suffix for suffix in SUFFIXES.get(attribute.data_type, ("",))]
        if attribute.data_type not in COLUMN_TYPES or any(not PLY_NAME.fullmatch(c) or c in taken for c in names):
            dropped.append(name)
            continue
        taken.update(names)
        columns += [(c, COLUMN_TYPES[attribute.data_type], values[:, i]) for i, c in enumerate(names)]
        if attribute.data_type not in ("FLOAT", "INT", "INT8"):  # these read back as they are
            typed.append((name, attribute.data_type, names))
    return columns, dropped, typed


def coordinate_type(points):
    """"<f4" when float32 holds the points' range, "<f8" when it would overflow or flush them to zero."""
    magnitude = np.abs(points[points != 0])
    if magnitude.size and (magnitude.max() > np.finfo(np.float32).max or magnitude.min() < np.finfo(np.float32).tiny):
        return "<f8"
    return "<f4"


def write_ply(stream, mesh, comments):
    n, f = len(mesh.points), len(mesh.face_offsets) - 1
    sizes = np.diff(mesh.face_offsets)
    vertex_columns = [(c, coordinate_type(mesh.points), mesh.points[:, i]) for i, c in enumerate("xyz")]
    point_columns, dropped_points, point_typed = property_columns(mesh.attributes, "POINT", n, "xyz")
    face_columns, dropped_faces, face_typed = property_columns(mesh.attributes, "FACE", f,
                                                               FACE_LISTS + ("texcoord",))
    vertex_columns += point_columns
    comments = list(comments) + [f"{TYPED_COMMENT} {element} {name} {data_type} {' '.join(names)}"
                                 for element, entries in (("vertex", point_typed), ("face", face_typed))
                                 for name, data_type, names in entries]
    count_type = "u1" if sizes.size == 0 or sizes.max() <= 255 else "<i4"
    header = ["ply", "format binary_little_endian 1.0", *(f"comment {c}" for c in comments), f"element vertex {n}"]
    header += [f"property {PLY_NAMES[np.dtype(t).str[1:]]} {name}" for name, t, _ in vertex_columns]
    header += [f"element face {f}", f"property list {PLY_NAMES[np.dtype(count_type).str[1:]]} int vertex_indices"]
    header += [f"property {PLY_NAMES[np.dtype(t).str[1:]]} {name}" for name, t, _ in face_columns]
    stream.write(("\n".join(header) + "\nend_header\n").encode("utf-8"))
    vertices = np.empty(n, dtype=[(f"p{i}", t) for i, (_, t, _) in enumerate(vertex_columns)])
    for i, (_, _, values) in enumerate(vertex_columns):
        vertices[f"p{i}"] = values
    write_array(stream, vertices)
    del vertices
    write_ply_faces(stream, mesh.corner_verts, mesh.face_offsets, count_type, face_columns)
    dropped = set(dropped_points + dropped_faces)
    return [name for name, a in mesh.attributes.items() if a.domain in ("CORNER", "EDGE") or name in dropped]


def write_ply_faces(stream, corner_verts, offsets, count_type, face_columns):
    """Face records (count, indices, properties), block by block so no array is much larger than a block."""
    sizes = np.diff(offsets)
    f = sizes.size
    if f == 0:
        return
    block = max(CHUNK_ITEMS // max(int(sizes.max()), 1), 1)
    for begin in range(0, f, block):
        end = min(begin + block, f)
        part = sizes[begin:end]
        corners = corner_verts[offsets[begin]:offsets[end]].astype("<i4")
        if (part == part[0]).all():
            L = int(part[0])
            record = np.dtype([("c", count_type), ("v", "<i4", (L,))]
                              + [(f"p{i}", t) for i, (_, t, _) in enumerate(face_columns)])
            table = np.empty(end - begin, dtype=record)
            table["c"] = L
            table["v"] = corners.reshape(-1, L)
            for i, (_, _, values) in enumerate(face_columns):
                table[f"p{i}"] = values[begin:end]
            write_array(stream, table)
            continue
        tail = np.dtype([(f"p{i}", t) for i, (_, t, _) in enumerate(face_columns)]) if face_columns else None
        count_size, tail_size = np.dtype(count_type).itemsize, tail.itemsize if tail else 0
        record_size = count_size + 4 * part + tail_size
        record_start = np.concatenate([[0], np.cumsum(record_size)[:-1]])
        out = np.empty(int(record_size.sum()), dtype=np.uint8)
        counts = part.astype(count_type).view(np.uint8).reshape(-1, count_size)
        out[record_start[:, None] + np.arange(count_size)] = counts
        corner_face = np.repeat(np.arange(part.size), part)
        rank = np.arange(corners.size) - np.repeat(offsets[begin:end] - offsets[begin], part)
        byte_start = record_start[corner_face] + count_size + 4 * rank
        out[byte_start[:, None] + np.arange(4)] = corners.view(np.uint8).reshape(-1, 4)
        if tail:
            table = np.empty(part.size, dtype=tail)
            for i, (_, _, values) in enumerate(face_columns):
                table[f"p{i}"] = values[begin:end]
            tail_start = record_start + count_size + 4 * part
            out[tail_start[:, None] + np.arange(tail_size)] = table.view(np.uint8).reshape(-1, tail_size)
        write_array(stream, out)


def decimal_cells(values):
    """(k, w) uint8 ASCII digits of non-negative integers (k,), right-aligned, NUL-padded on the left."""
    values = np.asarray(values, dtype=np.int64)
    width = max(len(str(int(values.max()))) if values.size else 1, 1)
    powers = 10 ** np.arange(width - 1, -1, -1, dtype=np.int64)
    digits = (values[:, None] // powers) % 10 + 48
    digits[(values[:, None] < powers) & (powers > 1)] = 0              # no leading zeros
    return digits.astype(np.uint8)


def joined_text(*columns):
    """The bytes of cell columns (k, w_i) uint8 laid side by side per row, NUL padding removed."""
    table = np.concatenate(columns, axis=1).ravel()
    return table[table != 0].tobytes()


def constant_cells(text, k):
    return np.tile(np.frombuffer(text.encode("ascii"), dtype=np.uint8), (k, 1))


def float_cells(values):
    """(k, w) uint8 of float64 values (k,) as the shortest text that reads back exactly (repr)."""
    return np.asarray(values, dtype=np.float64).astype("S32").view(np.uint8).reshape(len(values), 32)


def write_obj(stream, mesh, comments):
    points, cv, offsets = mesh.points, mesh.corner_verts, mesh.face_offsets
    corner_uvs = [name for name, a in mesh.attributes.items() if a.domain == "CORNER" and a.data_type == "FLOAT2"]
    uv_name = "UVMap" if "UVMap" in corner_uvs else (corner_uvs[0] if corner_uvs else None)
    stream.write("".join(f"# {c}\n" for c in comments).encode("utf-8"))
    for begin in range(0, len(points), CHUNK_ITEMS // 4):
        part = points[begin:begin + CHUNK_ITEMS // 4]
        stream.write(joined_text(constant_cells("v ", len(part)), float_cells(part[:, 0]), constant_cells(" ", len(part)),
                                 float_cells(part[:, 1]), constant_cells(" ", len(part)), float_cells(part[:, 2]),
                                 constant_cells("\n", len(part))))
    texture = None
    if uv_name is not None:
        uv = np.asarray(mesh.attributes[uv_name].values, dtype=np.float32).reshape(-1, 2)
        unique, texture = np.unique(uv, axis=0, return_inverse=True)
        texture = texture.ravel()
        unique = unique.astype(np.float64)
        k = len(unique)
        stream.write(joined_text(constant_cells("vt ", k), float_cells(unique[:, 0]), constant_cells(" ", k),
                                 float_cells(unique[:, 1]), constant_cells("\n", k)))
    write_obj_faces(stream, cv, offsets, texture)
    return [name for name in mesh.attributes if name != uv_name]


def write_obj_faces(stream, cv, offsets, texture):
    """``f a b c`` lines (1-based; ``a/t`` with texture indices), block by block, no per-face loop.

    Every face becomes the cells ``f``, one `` a`` per corner and a newline, scattered
    into one table whose NUL padding is then dropped.
    """
    f = len(offsets) - 1
    if f == 0:
        return
    sizes = np.diff(offsets)
    block = max(CHUNK_ITEMS // max(int(sizes.max()), 1), 1)
    for begin in range(0, f, block):
        end = min(begin + block, f)
        part = sizes[begin:end]
        corners = cv[offsets[begin]:offsets[end]]
        cells = [constant_cells(" ", corners.size), decimal_cells(corners + 1)]
        if texture is not None:
            cells += [constant_cells("/", corners.size), decimal_cells(texture[offsets[begin]:offsets[end]] + 1)]
        corner_cells = np.concatenate(cells, axis=1)
        faces = end - begin
        table = np.zeros((corners.size + 2 * faces, corner_cells.shape[1]), dtype=np.uint8)
        first = offsets[begin:end] - offsets[begin] + 2 * np.arange(faces)   # row of each face's "f"
        table[first, 0] = ord("f")
        rank = np.arange(corners.size) - np.repeat(offsets[begin:end] - offsets[begin], part)
        table[np.repeat(first, part) + 1 + rank] = corner_cells
        table[first + part + 1, 0] = ord("\n")
        flat = table.ravel()
        stream.write(flat[flat != 0].tobytes())


def write_stl(stream, mesh, comments):
    sizes = np.diff(mesh.face_offsets)
    refuse_if(sizes != 3, "not_triangles", "STL files hold triangles only; these faces are not", "FACE")
    triangles = mesh.corner_verts.reshape(-1, 3)
    header = (comments[0] if comments else "simplex_dual").encode("ascii", "replace")[:80].ljust(80, b" ")
    if header[:5].lower() == b"solid":  # a binary STL must not look like an ASCII one
        header = b"binary " + header[:73]
    stream.write(header)
    stream.write(np.uint32(len(triangles)).astype("<u4").tobytes())
    for begin in range(0, len(triangles), CHUNK_ITEMS):
        t = triangles[begin:begin + CHUNK_ITEMS]
        corners = mesh.points[t]                                        # (b, 3, 3)
        normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        length = np.linalg.norm(normal, axis=1, keepdims=True)
        table = np.zeros(len(t), dtype=STL_RECORD)
        table["normal"] = np.divide(normal, length, out=np.zeros_like(normal), where=length > 0)
        table["corners"] = corners
        write_array(stream, table)
    return list(mesh.attributes)
