# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Renders of meshes colored per vertex (Workbench): a view chosen from the model, soft light,
and the color bar with its scale drawn into the image itself.

A heat map copied into a slide keeps its scale: the bar and its end labels are scene objects
in front of the orthographic camera, rendered with the model. The studio light is fixed to
the view, so the bar (facing the camera) is shaded as the model's surfaces that face the
viewer: its colors are what those surfaces show.
"""

from dataclasses import dataclass

import bpy
import numpy as np
from mathutils import Matrix, Vector

from ..core import colormap, face_offsets_of_triangles
from .file_io import blender_output_silenced
from .mesh_data import new_mesh, set_point_colors

IMAGE_SIZE = (800, 600)
LEGEND_BAND = 0.17  # fraction of the image height below the model kept for the color bar and its labels
MARGIN = 1.06       # the model's projection fills the frame but for 6 %
TEXT_BLACK = (0.0, 0.0, 0.0, 1.0)


@dataclass(frozen=True)
class ColorScale:
    """What a heat map's colors mean: values ``lo``..``hi`` of ``colormap(kind)``, in ``unit``.

    ``title`` names the quantity; ``clipped_above`` says the top color also stands for larger values.
    """

    lo: float
    hi: float
    unit: str
    title: str
    kind: str = "sequential"
    clipped_above: bool = True

    def end_labels(self):
        """The texts at the bar's two ends, e.g. ('0', '≥ 0.0942 %')."""
        top = f"{self.hi:.3g} {self.unit}".strip()
        return f"{self.lo:.3g}", ("≥ " + top) if self.clipped_above else top


def principal_axes(points):
    """((3, 3) columns: the axes of least, middle and largest spread of (n, 3) points, snapped).

    Models are mostly made aligned with their file's axes, and a pose (a galloping horse's
    legs) turns the exact principal axes away from them: where every principal axis lies
    within 30 degrees of a distinct coordinate axis, the coordinate axes are used, and
    ``snapped`` is True.
    """
    offset = points - points.mean(axis=0)
    _, axes = np.linalg.eigh(offset.T @ offset)            # columns by ascending spread
    nearest = np.argmax(np.abs(axes), axis=0)
    if np.unique(nearest).size == 3 and (np.abs(axes).max(axis=0) > np.cos(np.radians(30))).all():
        return np.eye(3)[:, nearest], True
    return axes, False


def principal_view(points, side=1):
    """(direction to the camera (3,), image up (3,)) chosen from the model's (n, 3) points.

    The camera looks along the axis of least spread, so the picture shows the model's largest
    side. The picture is landscape, so the longer of the two remaining sides runs across it
    and the shorter one is upright (a horse stands, whichever axis its file calls up); where
    the two are within 10 % of each other, the file's own up decides: +Y (scans and most
    formats), or +Z (Blender's) when Y is the view axis. The view faces its axis's positive
    side; ``side=-1`` shows the opposite side. A small turn and tilt shows the relief.
    """
    axes, _ = principal_axes(points)
    view, middle, largest = axes.T
    offset = points - points.mean(axis=0)
    middle_extent, largest_extent = (np.ptp(offset @ a) for a in (middle, largest))
    if middle_extent >= 0.9 * largest_extent:
        file_up = np.eye(3)[2] if abs(view[1]) > 0.9 else np.eye(3)[1]
        up = file_up - (file_up @ view) * view
        up /= np.linalg.norm(up)
    else:
        world_up = np.eye(3)[2] if abs(middle[2]) >= abs(middle[1]) else np.eye(3)[1]
        up = middle if middle @ world_up >= 0 else -middle
    view = view if view[int(np.argmax(np.abs(view)))] >= 0 else -view
    view = side * view
    direction = view + 0.3 * np.cross(up, view) + 0.2 * up
    return direction / np.linalg.norm(direction), up


def camera_rotation(direction, up):
    """3x3 rotation of a camera looking along -``direction`` with ``up`` as the image's up."""
    forward = -direction
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    image_up = np.cross(right, forward)
    return np.stack([right, image_up, -forward], axis=1)   # columns: camera x, y, z


def frame_camera(camera, points, aspect, direction, up, band=LEGEND_BAND):
    """Orthographic ``camera`` looking at the points along -``direction``, framing them all above
    the bottom ``band`` of the image. Returns (rotation (3, 3), image width, height) in world units."""
    rotation = camera_rotation(direction, up)
    right, image_up = rotation[:, 0], rotation[:, 1]
    lo, hi = points.min(axis=0), points.max(axis=0)
    center = (lo + hi) / 2
    u, v = (points - center) @ right, (points - center) @ image_up
    width, height = MARGIN * (u.max() - u.min()), MARGIN * (v.max() - v.min())
    frame_width = max(width, height * aspect / (1 - band), 1e-9)
    frame_height = frame_width / aspect
    # The model's middle sits in the middle of the part above the band.
    mid = right * (u.max() + u.min()) / 2 + image_up * ((v.max() + v.min()) / 2 - band * frame_height / 2)
    distance = 2.0 * np.linalg.norm(hi - lo) + 1e-9
    camera.data.type = "ORTHO"
    camera.data.ortho_scale = frame_width
    camera.location = Vector(center + mid + direction * distance)
    camera.rotation_euler = Matrix(rotation.tolist()).to_euler()
    camera.data.clip_start, camera.data.clip_end = distance * 1e-3, distance * 4
    return rotation, frame_width, frame_height


def colored_mesh(name, points, corner_verts, face_offsets, rgba):
    """A new mesh with a point color attribute ``rgba`` (n, 4) linear, made the active one."""
    mesh = new_mesh(name, points, corner_verts, face_offsets)
    set_point_colors(mesh, "color", rgba)
    return mesh


def text_mesh(text, height, align):
    """A new flat mesh of ``text`` (Blender's built-in font), ``height`` world units tall, black.

    ``align``: 'LEFT' | 'CENTER' | 'RIGHT'.
    """
    curve = bpy.data.curves.new("simplex_dual_text", "FONT")
    curve.body, curve.size, curve.align_x = text, height, align
    holder = bpy.data.objects.new("simplex_dual_text", curve)
    try:
        mesh = bpy.data.meshes.new_from_object(holder)
    finally:
        bpy.data.objects.remove(holder)
        bpy.data.curves.remove(curve)
    set_point_colors(mesh, "color", np.tile(TEXT_BLACK, (len(mesh.vertices), 1)))
    return mesh


def legend_meshes(scale, frame_width, frame_height, band=LEGEND_BAND, steps=64):
    """The color bar and its labels as meshes in image coordinates (x right, y up, origin at the
    image center, world units), inside the bottom ``band``: [(mesh, (x, y) offset)]."""
    bar_width, bar_height = 0.5 * frame_width, 0.22 * band * frame_height
    left, bottom = -bar_width / 2, -frame_height / 2 + 0.45 * band * frame_height
    x = left + bar_width * np.linspace(0.0, 1.0, steps + 1)
    points = np.concatenate([np.stack([x, np.full_like(x, bottom), np.zeros_like(x)], 1),
                             np.stack([x, np.full_like(x, bottom + bar_height), np.zeros_like(x)], 1)])
    k = np.arange(steps)
    quads = np.stack([k, k + 1, steps + 2 + k, steps + 1 + k], axis=1)   # counter-clockwise, facing +z
    values = np.tile(np.linspace(scale.lo, scale.hi, steps + 1), 2)
    bar = colored_mesh("simplex_dual_color_bar", points, quads.ravel(), np.arange(0, quads.size + 1, 4),
                       colormap(values, scale.lo, scale.hi, scale.kind))
    text_height = 0.3 * band * frame_height
    lo_text, hi_text = scale.end_labels()
    label_y = bottom + bar_height / 2 - 0.35 * text_height
    gap = 0.02 * frame_width
    title_y = bottom - 1.15 * text_height
    return [(bar, (0.0, 0.0)),
            (text_mesh(lo_text, text_height, "RIGHT"), (left - gap, label_y)),
            (text_mesh(hi_text, text_height, "LEFT"), (left + bar_width + gap, label_y)),
            (text_mesh(scale.title, 0.8 * text_height, "CENTER"), (0.0, title_y))]


def render_colored(points, triangles, rgba, path, scale=None, side=1, size=IMAGE_SIZE):
    """Render triangles colored per vertex (linear RGBA (n, 4)) with Workbench into PNG ``path``.

    ``scale`` (:class:`ColorScale`) draws the color bar and its scale into the image;
    ``side=-1`` shows the model from the opposite side. Everything made is removed after.
    """
    aspect = size[0] / size[1]
    band = LEGEND_BAND if scale is not None else 0.0
    scene = bpy.data.scenes.new("simplex_dual_render")
    meshes = [colored_mesh("simplex_dual_render", points, triangles.ravel(),
                           face_offsets_of_triangles(len(triangles)), rgba)]
    objects = [bpy.data.objects.new("simplex_dual_render", meshes[0])]
    camera = bpy.data.objects.new("simplex_dual_camera", bpy.data.cameras.new("simplex_dual_camera"))
    objects.append(camera)
    try:
        for obj in objects:
            scene.collection.objects.link(obj)
        scene.camera = camera
        direction, up = principal_view(points, side)
        rotation, width, height = frame_camera(camera, points, aspect, direction, up, band)
        if scale is not None:
            # In front of everything, just past the near clip plane: orthographic, so its size is exact.
            depth = 2.0 * camera.data.clip_start
            for mesh, (x, y) in legend_meshes(scale, width, height, band):
                meshes.append(mesh)
                obj = bpy.data.objects.new(mesh.name, mesh)
                placement = np.eye(4)
                placement[:3, :3] = rotation
                placement[:3, 3] = np.array(camera.location) + rotation @ np.array([x, y, -depth])
                obj.matrix_world = Matrix(placement.tolist())
                scene.collection.objects.link(obj)
                objects.append(obj)
        render = scene.render
        render.engine = "BLENDER_WORKBENCH"
        render.resolution_x, render.resolution_y = size
        render.resolution_percentage = 100
        render.image_settings.file_format = "PNG"
        render.filepath = path
        shading = scene.display.shading
        shading.light = "STUDIO"
        shading.color_type = "VERTEX"
        shading.show_specular_highlight = False   # a highlight washes the colors out
        scene.display_settings.display_device = "sRGB"
        scene.view_settings.view_transform = "Standard"
        scene.world = bpy.data.worlds.new("simplex_dual_world")
        scene.world.color = (1.0, 1.0, 1.0)
        with blender_output_silenced():
            bpy.ops.render.render(write_still=True, scene=scene.name)
    finally:
        camera_data = camera.data
        for obj in objects:
            bpy.data.objects.remove(obj)
        bpy.data.cameras.remove(camera_data)
        for mesh in meshes:
            bpy.data.meshes.remove(mesh)
        world = scene.world
        bpy.data.scenes.remove(scene)
        if world is not None:
            bpy.data.worlds.remove(world)
