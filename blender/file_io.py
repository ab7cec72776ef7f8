# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The one place mesh files are read and written.

.ply, .obj and .stl go through :mod:`..core.mesh_files`: read exactly or refused (what
the core sees is what the file holds, in file order), written by numpy. .blend stays
Blender's. Vertex i of an output is dual element i (STL stores no shared vertices, so it
only ever holds triangles, welded back by exact coordinates when read).

Into Blender (:func:`imported_mesh`): every attribute of the file becomes a Blender
attribute of its name, domain and type (:func:`.attributes.write_attributes`), except
BYTE_COLOR, which becomes a linear FLOAT_COLOR as Blender's own PLY importer makes it, the
active and default color; a name Blender refuses ("position", …) is left out with a note.

Out of Blender (:func:`write_mesh`): every attribute a conversion carries
(:func:`.attributes.read_attributes`) is written where the format can hold it (see
core.mesh_files); the names it cannot hold are returned. ``object_properties`` become
comment lines (PLY, OBJ) or object properties (.blend).

Every write goes to a temporary file in the output's folder that is renamed into place
(nothing is left behind on any error), gets the permissions the umask allows
(0o666 & ~umask, as ``open`` would), and follows a symlink to its target, but never onto
a file listed in ``protect`` (the inputs).
"""

import contextlib
import os
import tempfile

import bpy
import numpy as np

from ..core import MeshError
from ..core.attributes import Attribute, PolygonMesh
from ..core.colormap import srgb_to_linear
from ..core.mesh_files import FileError, check_mesh, read_mesh
from ..core.mesh_files import write_mesh as write_mesh_file
from ..core.repair import not_repaired
from ..core.repair import repair as repair_mesh
from . import attributes as blender_attributes
from .attributes import read_attributes, set_color_flags, write_attributes
from .mesh_data import mesh_edges, mesh_points, mesh_polygons, new_mesh, triangulated_polygons

FORMATS = (".ply", ".obj", ".stl", ".blend")

__all__ = ["FORMATS", "FileError", "extension_of", "check_readable", "check_writable", "imported_mesh",
           "read_polygon_mesh", "read_mesh_arrays", "write_mesh", "write_polygon_mesh", "write_text",
           "same_file", "polygon_mesh_of", "bpy_mesh_of", "repaired_mesh", "blender_output_silenced"]

SHAPE_KEY_COPY = "simplex_dual_shape_key_"  # names of the temporary POINT attributes shape keys ride in


def extension_of(path):
    """The lower-case extension of ``path``, one of FORMATS; FileError for anything else."""
    ext = os.path.splitext(str(path))[1].lower()
    if ext not in FORMATS:
        if os.path.isdir(path):
            raise FileError("it is a folder, not a mesh file")
        raise FileError(f"unknown file type {ext or '(none)'!r}; expected one of {', '.join(FORMATS)}")
    return ext


def check_readable(path):
    """Refuse a missing, unreadable or folder input (FileError); returns its extension."""
    if os.path.isdir(path):
        raise FileError("it is a folder, not a mesh file")
    ext = extension_of(path)
    if not os.path.exists(path):
        raise FileError("no such file")
    if not os.access(path, os.R_OK):
        raise FileError("the file is not readable")
    return ext


@contextlib.contextmanager
def blender_output_silenced():
    """Send Blender's C-level stdout/stderr chatter ("PLY import took …") to a temporary file.

    Yields a callable returning what was printed, for error messages.
    """
    captured = tempfile.TemporaryFile(mode="w+b")
    saved = [os.dup(1), os.dup(2)]
    try:
        for fd in (1, 2):
            os.dup2(captured.fileno(), fd)

        def text():
            captured.flush()
            captured.seek(0)
            return captured.read().decode("utf-8", "replace")

        yield text
    finally:
        for fd, keep in zip((1, 2), saved):
            os.dup2(keep, fd)
            os.close(keep)
        captured.close()


# --- reading -------------------------------------------------------------------------------

def read_polygon_mesh(path, object_name=None, repair=False, strict=True):
    """(PolygonMesh, repair notes) of a mesh file, exactly as it holds it (or repaired).

    Without ``repair`` the readers refuse degenerate and duplicate faces (MeshError)
    unless ``strict`` is False (for describing a mesh, not converting it); with
    ``repair`` they are removed by :func:`core.repair.repair`, whose notes say what changed.
    """
    ext = check_readable(path)
    lenient = repair or not strict
    if ext == ".blend":
        with blend_mesh(path, object_name) as mesh:
            polygon_mesh = polygon_mesh_of(mesh)
        check_mesh(polygon_mesh, repairable=lenient)
    else:
        polygon_mesh = read_mesh(path, repairable=lenient)
    if not repair:
        return polygon_mesh, []
    return repair_mesh(polygon_mesh)


@contextlib.contextmanager
def imported_mesh(path, object_name=None, *, repair=False, notes=None):
    """Yield the mesh of ``path`` as a temporary bpy mesh, removed afterwards.

    ``repair``: run :func:`core.repair.repair` first; its notes (and those of attributes
    Blender could not take) are appended to the list ``notes`` when one is given.
    Raises FileError (missing, unreadable, unknown type) or MeshError (the content).
    """
    ext = check_readable(path)
    if ext == ".blend":  # Blender's own mesh, refused as any file would be, or repaired with all it keeps
        with blend_mesh(path, object_name) as mesh:
            points, cv, offsets = mesh_points(mesh), *mesh_polygons(mesh)
            check_mesh(PolygonMesh(points, cv, offsets), repairable=repair)
            del points, cv, offsets
            repaired, repair_notes = repaired_mesh(mesh, mesh.name) if repair else (None, [])
            if notes is not None:
                notes.extend(repair_notes)
            if repaired is None:
                yield mesh
                return
        try:
            yield repaired
        finally:
            bpy.data.meshes.remove(repaired)
        return
    polygon_mesh, repair_notes = read_polygon_mesh(path, object_name, repair)
    name = os.path.splitext(os.path.basename(path))[0]
    mesh, refused = bpy_mesh_of(polygon_mesh, name)
    del polygon_mesh
    if notes is not None:
        notes.extend(repair_notes + refused)
    try:
        yield mesh
    finally:
        bpy.data.meshes.remove(mesh)


def read_mesh_arrays(path, object_name=None, triangulate=False, *, repair=False, notes=None, strict=True):
    """(points (n, 3), corner_verts (k,), face_offsets (f+1,), triangles (m, 3) or None) of a file.

    ``triangulate`` also gives the faces as triangles (quads and n-gons split by Blender,
    vertex indices kept). ``repair``, ``strict``: see :func:`read_polygon_mesh` (``strict``
    False is refused with ``triangulate``: Blender must not see degenerate faces).
    Raises FileError or MeshError (an empty mesh among others).
    """
    if triangulate and not (strict or repair):
        raise ValueError("triangulate needs a strict read or a repair")
    polygon_mesh, repair_notes = read_polygon_mesh(path, object_name, repair, strict)
    if notes is not None:
        notes.extend(repair_notes)
    points, cv, offsets = polygon_mesh.points, polygon_mesh.corner_verts, polygon_mesh.face_offsets
    if len(offsets) < 2:
        raise MeshError("empty", "the mesh has no faces")
    triangles = None
    if triangulate:
        if (np.diff(offsets) == 3).all():
            triangles = cv.reshape(-1, 3)
        else:
            mesh = new_mesh("simplex_dual_triangulate", points, cv, offsets)
            try:
                triangles = triangulated_polygons(mesh)[0]
            finally:
                bpy.data.meshes.remove(mesh)
    return points, cv, offsets, triangles


@contextlib.contextmanager
def blend_mesh(path, object_name):
    """The mesh of the one (or the named) mesh object of a .blend file; what was loaded is removed after."""
    before_objects, before_meshes = set(bpy.data.objects), set(bpy.data.meshes)
    loaded = []  # what the load made, taken before the caller makes meshes of its own

    def remove_loaded():
        objects, meshes = loaded or (set(bpy.data.objects) - before_objects, set(bpy.data.meshes) - before_meshes)
        for obj in objects:
            bpy.data.objects.remove(obj)
        for mesh in meshes:
            bpy.data.meshes.remove(mesh)

    try:
        obj = load_blend_object(path, object_name)
    except BaseException:
        remove_loaded()
        raise
    loaded[:] = [set(bpy.data.objects) - before_objects, set(bpy.data.meshes) - before_meshes]
    try:
        yield obj.data
    finally:
        remove_loaded()


def load_blend_object(path, object_name):
    try:
        with bpy.data.libraries.load(path, link=False) as (source, target):
            names = list(source.objects)
            if object_name is None:
                target.objects = names
            elif object_name in names:
                target.objects = [object_name]
            else:
                raise FileError(f"it has no object named {object_name!r}")
    except OSError as error:
        raise FileError(f"Blender could not read it ({error})") from None
    meshes = [o for o in target.objects if o is not None and o.type == "MESH"]
    if not meshes:
        raise FileError(f"object {object_name!r} is not a mesh" if object_name else "it holds no mesh object")
    if len(meshes) > 1:
        raise FileError(f"it holds {len(meshes)} mesh objects; choose one with --object NAME")
    return meshes[0]


# --- arrays <-> Blender meshes ---------------------------------------------------------------

def bpy_mesh_of(polygon_mesh, name):
    """(new bpy mesh, notes on attributes Blender refused) from a PolygonMesh, attributes included.

    Attributes go through :func:`.attributes.write_attributes`; a file's BYTE_COLOR becomes a
    linear FLOAT_COLOR, as Blender's own PLY importer makes it, and the first color
    attribute is made active and default. EDGE attributes are not transferred: Blender
    derives its own edges, in its own order.
    """
    mesh = new_mesh(name, polygon_mesh.points, polygon_mesh.corner_verts, polygon_mesh.face_offsets)
    try:
        attributes, notes = {}, []
        for attribute_name, attribute in polygon_mesh.attributes.items():
            if attribute.domain == "EDGE":
                notes.append(f"EDGE attribute {attribute_name!r} is not read (Blender makes its own edges)")
            elif attribute.data_type == "BYTE_COLOR":
                linear = srgb_to_linear(np.asarray(attribute.values, dtype=np.float64) / 255.0)
                linear[:, 3] = np.asarray(attribute.values)[:, 3] / 255.0            # alpha is not gamma-coded
                attributes[attribute_name] = Attribute(attribute.domain, "FLOAT_COLOR", linear.astype(np.float32))
            else:
                attributes[attribute_name] = attribute
        notes += write_attributes(mesh, attributes)
        color = next((a.name for a in mesh.color_attributes), None)
        if color is not None:
            set_color_flags(mesh, color, color)
    except BaseException:
        bpy.data.meshes.remove(mesh)
        raise
    return mesh, notes


def repaired_mesh(mesh, name):
    """(new bpy mesh or None, notes): :func:`core.repair.repair` of ``mesh`` with all it keeps.

    Vertex groups and shape keys ride through the repair as POINT attributes, so they follow
    their vertices (a split vertex's copies get its weights and key positions); UV and color
    flags, custom properties and material slots are copied. None when the repair would change
    nothing: no notes, or only what no repair can change (a non-orientable component).
    """
    polygon_mesh = polygon_mesh_of(mesh)
    groups = blender_attributes.read_vertex_groups(mesh)
    shape_keys, _ = blender_attributes.read_shape_keys(mesh)
    key_names = list(shape_keys.co) if shape_keys is not None else []
    attributes = dict(polygon_mesh.attributes)
    attributes.update((group, Attribute("POINT", "FLOAT", weights)) for group, weights in groups.items())
    attributes.update((f"{SHAPE_KEY_COPY}{k}", Attribute("POINT", "FLOAT_VECTOR", shape_keys.co[key]))
                      for k, key in enumerate(key_names))
    repaired, notes = repair_mesh(PolygonMesh(polygon_mesh.points, polygon_mesh.corner_verts,
                                              polygon_mesh.face_offsets, polygon_mesh.edges, attributes))
    if len(not_repaired(notes)) == len(notes):
        return None, notes
    co = {key: repaired.attributes.pop(f"{SHAPE_KEY_COPY}{k}").values for k, key in enumerate(key_names)}
    result = new_mesh(name, repaired.points, repaired.corner_verts, repaired.face_offsets)
    try:
        refused = write_attributes(result, repaired.attributes)  # Blender's own types, BYTE_COLOR included
        refused += blender_attributes.write_vertex_groups(result, list(groups))
        blender_attributes.write_shape_keys(result, shape_keys, co)
        blender_attributes.set_uv_flags(result, *blender_attributes.uv_flags(mesh))
        set_color_flags(result, *blender_attributes.color_flags(mesh))
        for key in mesh.keys():
            result[key] = mesh[key]
        for material in mesh.materials:
            result.materials.append(material)
    except BaseException:
        bpy.data.meshes.remove(result)
        raise
    return result, notes + refused


def polygon_mesh_of(mesh, colors="NONE"):
    """The PolygonMesh of a bpy mesh: points, faces and the attributes a file can be given.

    ``colors="NONE"``: every attribute :func:`.attributes.read_attributes` carries;
    ``"SRGB"``: the active color attribute only, as BYTE_COLOR (sRGB bytes).
    """
    points = mesh_points(mesh)
    cv, offsets = mesh_polygons(mesh)
    if colors == "SRGB":
        attributes = {}
        color = mesh.color_attributes.active_color
        if color is not None:
            values = np.empty(4 * len(color.data), dtype=np.float32)
            if values.size:
                color.data.foreach_get("color_srgb", values)
            rgba = np.rint(np.clip(values, 0.0, 1.0) * 255).astype(np.uint8).reshape(-1, 4)
            attributes[color.name] = Attribute(color.domain, "BYTE_COLOR", rgba)
        return PolygonMesh(points, cv, offsets, None, attributes)
    attributes, _ = read_attributes(mesh)
    edges = mesh_edges(mesh) if any(a.domain == "EDGE" for a in attributes.values()) else None
    return PolygonMesh(points, cv, offsets, edges, attributes)


# --- writing -------------------------------------------------------------------------------

def same_file(a, b):
    """Whether paths ``a`` and ``b`` name one file (symlinks resolved, hard links compared)."""
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def current_umask():
    """The process umask, read without changing it where /proc tells it."""
    try:
        with open("/proc/self/status") as status:
            for line in status:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def check_writable(path, triangles_only):
    """Refuse an output that cannot be written, before any work is done; returns its extension."""
    ext = extension_of(path)
    target = os.path.realpath(path)
    if os.path.isdir(target):
        raise FileError("it is a folder; give a file name")
    folder = os.path.dirname(target)
    if not os.path.isdir(folder):
        raise FileError(f"the folder it would go in ({folder}) does not exist")
    if not os.access(folder, os.W_OK):
        raise FileError(f"the folder it would go in ({folder}) is not writable")
    if ext == ".stl" and not triangles_only:
        raise FileError("STL files hold triangles only; write the simplex mesh as .ply, .obj or .blend")
    return ext


def atomic_write(path, write, protect=()):
    """Run ``write(temporary path)`` and rename the result onto ``path``; returns what ``write`` returns.

    The temporary file sits in the target's folder (a symlink is followed), gets
    0o666 & ~umask, and is removed on any exception. Refuses (FileError) a target that
    is one of the files in ``protect``.
    """
    for other in protect:
        if same_file(path, other):
            raise FileError("the output path is an input; refusing to overwrite it")
    target = os.path.realpath(path)
    ext = os.path.splitext(target)[1]
    try:
        fd, temporary = tempfile.mkstemp(prefix=".simplex_dual-", suffix=ext, dir=os.path.dirname(target))
    except OSError as error:
        raise FileError(f"it cannot be written ({error.strerror or error})") from None
    os.close(fd)
    try:
        result = write(temporary)
        os.chmod(temporary, 0o666 & ~current_umask())
        os.replace(temporary, target)
    except OSError as error:
        raise FileError(f"it cannot be written ({error.strerror or error})") from None
    finally:
        if os.path.lexists(temporary):
            os.remove(temporary)
    return result


def write_polygon_mesh(polygon_mesh, path, comments=(), protect=()):
    """Write a PolygonMesh to a .ply, .obj or .stl file atomically; returns the attributes it could not hold."""
    ext = check_writable(path, triangles_only=bool((np.diff(polygon_mesh.face_offsets) == 3).all()))
    if ext == ".blend":
        mesh, _ = bpy_mesh_of(polygon_mesh, os.path.splitext(os.path.basename(path))[0])
        try:
            return write_mesh(mesh, path, protect=protect)
        finally:
            bpy.data.meshes.remove(mesh)
    return atomic_write(path, lambda temporary: write_mesh_file(temporary, polygon_mesh, file_format_=ext,
                                                                 comments=comments), protect)


def write_mesh(mesh, path, object_properties=None, colors="NONE", *, protect=()):
    """Write bpy ``mesh`` to ``path`` through a temporary file in the same folder, then rename.

    ``colors``: 'NONE' (every attribute the format can hold) or 'SRGB' (only the active
    color attribute, as red, green, blue, alpha bytes). ``object_properties``: PLY/OBJ
    comments, .blend object properties. ``protect``: files never to write onto.
    Returns the names of the attributes the format could not hold.
    """
    ext = check_writable(path, triangles_only=is_triangle_mesh(mesh))
    if ext != ".blend":
        comments = [f"{key} {value}" for key, value in (object_properties or {}).items()]
        return write_polygon_mesh(polygon_mesh_of(mesh, colors), path, comments, protect)

    def write_blend(temporary):
        obj = bpy.data.objects.new(mesh.name, mesh)
        try:
            for key, value in (object_properties or {}).items():
                obj[key] = value
            bpy.data.libraries.write(temporary, {obj}, fake_user=True)
        finally:
            bpy.data.objects.remove(obj)
        if os.path.getsize(temporary) == 0:
            raise FileError("Blender wrote nothing")
        return []

    with blender_output_silenced():
        return atomic_write(path, write_blend, protect)


def is_triangle_mesh(mesh):
    sizes = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", sizes)
    return bool((sizes == 3).all())


def write_text(path, text, protect=()):
    """Write ``text`` to ``path`` atomically (see :func:`atomic_write`)."""
    def write(temporary):
        with open(temporary, "w") as stream:
            stream.write(text)

    atomic_write(path, write, protect)
