"""Mesh files through Blender's own importers and exporters, atomically written.

Axes are identity both ways (forward Y, up Z), so a file read and written comes back
in its own frame, and no vertex is split: vertex i of an output is dual element i
(STL stores no shared vertices, so it only ever holds triangles).
"""

import contextlib
import os
import tempfile

import bpy
import numpy as np

from ..core import MeshError
from .mesh_data import mesh_points, mesh_polygons, triangulated_polygons

FORMATS = (".ply", ".obj", ".stl", ".blend")
AXES = {"forward_axis": "Y", "up_axis": "Z"}


class FileError(Exception):
    """A file that cannot be read or written; the message is one sentence."""


def extension_of(path):
    ext = os.path.splitext(path)[1].lower()
    if ext not in FORMATS:
        raise FileError(f"unknown file type {ext or '(none)'!r}; expected one of {', '.join(FORMATS)}")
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


def last_line(text):
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    errors = [line for line in lines if "error" in line.lower()]
    return (errors or lines or ["no mesh could be read"])[-1]


@contextlib.contextmanager
def imported_mesh(path, object_name=None):
    """Yield the mesh of ``path`` as a temporary bpy mesh; everything imported is removed after.

    Raises :class:`FileError` for a missing, unreadable or meshless file.
    """
    ext = extension_of(path)
    if not os.path.isfile(path):
        raise FileError("no such file")
    if not os.access(path, os.R_OK):
        raise FileError("the file is not readable")
    before_objects, before_meshes = set(bpy.data.objects), set(bpy.data.meshes)
    created = lambda: (set(bpy.data.objects) - before_objects, set(bpy.data.meshes) - before_meshes)  # noqa: E731
    try:
        obj = load_blend_object(path, object_name) if ext == ".blend" else import_file(path, ext)
        objects, meshes = created()
    except BaseException:
        remove(*created())
        raise
    try:
        yield obj.data
    finally:
        remove(objects, meshes)


def remove(objects, meshes):
    """Delete imported objects and meshes (what an import created, nothing else)."""
    for obj in objects:
        bpy.data.objects.remove(obj)
    for mesh in meshes:
        bpy.data.meshes.remove(mesh)


def read_mesh_arrays(path, object_name=None, triangulate=False):
    """(points (n, 3), corner_verts (k,), face_offsets (f+1,), triangles (m, 3) or None) of a file.

    ``triangulate`` also gives the faces as triangles (quads and n-gons split, vertex
    indices kept). Raises FileError or MeshError (an empty mesh).
    """
    extension_of(path)
    with imported_mesh(path, object_name) as mesh:
        if len(mesh.polygons) == 0:
            raise MeshError("empty", "the mesh has no faces")
        triangles = triangulated_polygons(mesh)[0] if triangulate else None
        return (mesh_points(mesh), *mesh_polygons(mesh), triangles)


def import_file(path, ext):
    before = set(bpy.data.objects)
    with blender_output_silenced() as printed:
        try:
            if ext == ".ply":
                bpy.ops.wm.ply_import(filepath=path, merge_verts=False, import_attributes=True, **AXES)
            elif ext == ".obj":
                bpy.ops.wm.obj_import(filepath=path, use_split_objects=False, use_split_groups=False,
                                      validate_meshes=False, **AXES)
            else:
                bpy.ops.wm.stl_import(filepath=path, **AXES)
        except RuntimeError as error:
            raise FileError(f"Blender could not read it ({str(error).strip().splitlines()[-1]})") from None
        meshes = [o for o in set(bpy.data.objects) - before if o.type == "MESH"]
        if len(meshes) != 1:
            raise FileError("it holds no mesh Blender can read" if not meshes else
                            f"it holds {len(meshes)} meshes; expected one"
                            + (f" ({last_line(printed())})" if not meshes else ""))
    return meshes[0]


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


def check_writable(path, triangles_only):
    """Refuse an output that cannot be written, before any work is done."""
    ext = extension_of(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise FileError(f"the output folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise FileError(f"the output folder {folder} is not writable")
    if ext == ".stl" and not triangles_only:
        raise FileError("STL files hold triangles only; write the simplex mesh as .ply, .obj or .blend")
    return ext


def write_mesh(mesh, path, object_properties=None, colors="NONE"):
    """Write ``mesh`` to ``path`` through a temporary file in the same folder, then rename.

    ``colors``: 'NONE' or 'SRGB', whether a PLY carries the active color attribute.
    """
    ext = check_writable(path, triangles_only=is_triangle_mesh(mesh))
    folder = os.path.dirname(os.path.abspath(path))
    fd, temporary = tempfile.mkstemp(prefix=".simplex_dual-", suffix=ext, dir=folder)
    os.close(fd)
    obj = bpy.data.objects.new(mesh.name, mesh)
    for key, value in (object_properties or {}).items():
        obj[key] = value
    scene = bpy.context.scene
    scene.collection.objects.link(obj)
    try:
        for other in bpy.context.view_layer.objects:
            other.select_set(other == obj)
        with blender_output_silenced() as printed:
            try:
                export(obj, temporary, ext, colors)
            except RuntimeError as error:
                raise FileError(f"Blender could not write it ({str(error).strip().splitlines()[-1]})") from None
        if os.path.getsize(temporary) == 0:
            raise FileError(f"Blender wrote nothing ({last_line(printed())})")
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
        bpy.data.objects.remove(obj)


def is_triangle_mesh(mesh):
    sizes = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", sizes)
    return bool((sizes == 3).all())


def export(obj, path, ext, colors="NONE"):
    if ext == ".ply":
        bpy.ops.wm.ply_export(filepath=path, export_selected_objects=True, export_attributes=colors == "NONE",
                              export_normals=False, export_uv=False, export_colors=colors,
                              export_triangulated_mesh=False, apply_modifiers=False, ascii_format=False, **AXES)
    elif ext == ".obj":
        bpy.ops.wm.obj_export(filepath=path, export_selected_objects=True, export_materials=False,
                              export_uv=False, export_normals=False, export_triangulated_mesh=False,
                              apply_modifiers=False, **AXES)
    elif ext == ".stl":
        bpy.ops.wm.stl_export(filepath=path, export_selected_objects=True, ascii_format=False,
                              apply_modifiers=False, **AXES)
    else:
        bpy.data.libraries.write(path, {obj}, fake_user=True)


def write_text(path, text):
    """Write ``text`` to ``path`` through a temporary file in the same folder, then rename."""
    fd, temporary = tempfile.mkstemp(prefix=".simplex_dual-", suffix=os.path.splitext(path)[1],
                                     dir=os.path.dirname(os.path.abspath(path)))
    try:
        with os.fdopen(fd, "w") as stream:
            stream.write(text)
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
