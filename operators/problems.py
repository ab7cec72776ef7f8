"""Remember the elements a refused conversion named, and select them in Edit Mode."""

import bpy
import numpy as np

_last = {}  # object name -> (domain, indices)


def remember_problem(obj, error):
    """Keep ``error.indices`` for ``obj`` so that the panel can offer to select them."""
    if error.indices.size:
        _last[obj.name] = (error.domain, error.indices, str(error))
    else:
        _last.pop(obj.name, None)


def remember_indices(obj, domain, indices, message):
    if len(indices):
        _last[obj.name] = (domain, np.asarray(indices), message)


def problem_of(obj):
    return _last.get(obj.name) if obj is not None else None


def forget_all():
    _last.clear()


class MESH_OT_simplex_dual_select_problems(bpy.types.Operator):
    """Select, in Edit Mode, the vertices, edges or faces that stopped the last conversion"""

    bl_idname = "mesh.simplex_dual_select_problems"
    bl_label = "Select Problems"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return problem_of(context.active_object) is not None

    def execute(self, context):
        obj = context.active_object
        domain, indices, message = problem_of(obj)
        if context.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
        count = select_elements(obj.data, domain, indices)
        context.tool_settings.mesh_select_mode = (domain == "VERT", domain == "EDGE", domain == "FACE")
        bpy.ops.object.mode_set(mode="EDIT")
        self.report({"INFO"}, f"Selected {count}: {message}")
        return {"FINISHED"}


def select_elements(mesh, domain, indices):
    """Make exactly ``indices`` of ``domain`` selected (vertex pairs for edges); returns the count."""
    nv, ne, nf = len(mesh.vertices), len(mesh.edges), len(mesh.polygons)
    vert = np.zeros(nv, dtype=bool)
    edge = np.zeros(ne, dtype=bool)
    face = np.zeros(nf, dtype=bool)
    if domain == "EDGE":
        pairs = np.empty(2 * ne, dtype=np.int32)
        mesh.edges.foreach_get("vertices", pairs)
        pairs = np.sort(pairs.reshape(-1, 2), axis=1).astype(np.int64)
        wanted = np.sort(np.asarray(indices, dtype=np.int64).reshape(-1, 2), axis=1)
        edge = np.isin(pairs[:, 0] * nv + pairs[:, 1], wanted[:, 0] * nv + wanted[:, 1])
        vert[pairs[edge].ravel()] = True
        count = int(edge.sum())
    elif domain == "FACE":
        face[indices[indices < nf]] = True
        count = int(face.sum())
    else:
        vert[indices[indices < nv]] = True
        count = int(vert.sum())
    mesh.vertices.foreach_set("select", vert)
    mesh.edges.foreach_set("select", edge)
    mesh.polygons.foreach_set("select", face)
    return count


CLASSES = (MESH_OT_simplex_dual_select_problems,)
