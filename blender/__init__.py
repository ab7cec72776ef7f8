"""The Blender adapters: bpy meshes, files, renders and nearest-point queries <-> core arrays.

Registers nothing and imports nothing at package level, so each module pulls in
only what it needs (``bpy``, ``bmesh``, ``mathutils``).
"""
