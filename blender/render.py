"""Renders of meshes colored per vertex (Workbench), with a camera framed on the model."""

import bpy
import numpy as np
from mathutils import Vector

from ..core import face_offsets_of_triangles
from .file_io import blender_output_silenced
from .mesh_data import new_mesh

IMAGE_SIZE = (800, 600)


def frame_camera(camera, points, aspect):
    """Orthographic camera looking along the bounding box's thinnest axis (tilted a little), its
    middle axis up (a landscape picture), centred on the points as projected and framing them all."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    center, extent = (lo + hi) / 2, hi - lo
    order = np.argsort(extent)
    view, up = np.eye(3)[order[0]], np.eye(3)[order[1]]
    direction = view + 0.35 * np.cross(up, view) + 0.25 * up
    direction /= np.linalg.norm(direction)
    rotation = Vector(-direction).to_track_quat("-Z", "Y").to_matrix()
    right, image_up = np.array(rotation.col[0]), np.array(rotation.col[1])
    offset = points - center
    u, v = offset @ right, offset @ image_up
    mid = right * (u.max() + u.min()) / 2 + image_up * (v.max() + v.min()) / 2
    width, height = u.max() - u.min(), v.max() - v.min()
    distance = 2.0 * np.linalg.norm(extent) + 1e-9
    camera.data.type = "ORTHO"
    camera.data.ortho_scale = 1.08 * max(width, height * aspect, 1e-9)
    camera.location = Vector(center + mid + direction * distance)
    camera.rotation_euler = rotation.to_euler()
    camera.data.clip_start, camera.data.clip_end = distance * 1e-3, distance * 4


def render_colored(points, triangles, rgba, path, size=IMAGE_SIZE):
    """Render triangles colored per vertex (linear RGBA (n, 4)) with Workbench into PNG ``path``."""
    scene = bpy.data.scenes.new("simplex_dual_render")
    mesh = new_mesh("simplex_dual_render", points, triangles.ravel(), face_offsets_of_triangles(len(triangles)))
    colors = mesh.color_attributes.new("color", "FLOAT_COLOR", "POINT")
    colors.data.foreach_set("color", rgba.astype(np.float32).ravel())
    mesh.color_attributes.active_color = colors
    obj = bpy.data.objects.new("simplex_dual_render", mesh)
    camera = bpy.data.objects.new("simplex_dual_camera", bpy.data.cameras.new("simplex_dual_camera"))
    try:
        scene.collection.objects.link(obj)
        scene.collection.objects.link(camera)
        scene.camera = camera
        render = scene.render
        render.engine = "BLENDER_WORKBENCH"
        render.resolution_x, render.resolution_y = size
        render.resolution_percentage = 100
        render.image_settings.file_format = "PNG"
        render.filepath = path
        scene.display.shading.light = "STUDIO"
        scene.display.shading.color_type = "VERTEX"
        scene.display_settings.display_device = "sRGB"
        scene.view_settings.view_transform = "Standard"
        scene.world = bpy.data.worlds.new("simplex_dual_world")
        scene.world.color = (1.0, 1.0, 1.0)
        frame_camera(camera, points, size[0] / size[1])
        with blender_output_silenced():
            bpy.ops.render.render(write_still=True, scene=scene.name)
    finally:
        bpy.data.objects.remove(obj)
        bpy.data.objects.remove(camera)
        bpy.data.meshes.remove(mesh)
        world = scene.world
        bpy.data.scenes.remove(scene)
        if world is not None:
            bpy.data.worlds.remove(world)
