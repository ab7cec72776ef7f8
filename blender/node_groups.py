# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The conversions as Geometry Nodes groups, built from code: live, non-destructive duals.

Two node groups, each a field tree around Blender's own Dual Mesh node:

* **Simplex Dual** (triangulation -> simplex mesh, paper section 3): every output vertex is
  placed by the tangent-plane solve of eqs. (6)-(20), with the plane weights of eq. (22) and
  the angle-weighted normals of eq. (21) (Blender's own vertex normals are eq. 21's; the tests
  compare them with ``core.geometry.vertex_normals``).
* **Simplex Dual to Triangles** (simplex mesh -> triangulation, section 4): the same solve
  with the planes and weights r^2 of eq. (23) and the core's tangential sharpening.

Both take Geometry, Method (Tangent Planes / Center of Mass), w and Keep Boundaries, and read
the core's constants (DEFAULT_W, KAPPA_MIN, KAPPA_MAX, DEFAULT_SHARPEN): a change there
changes :data:`GROUP_STAMP`, and :func:`ensure_group` / :func:`refresh_node_groups` rebuild
the groups in place.

Each equation is a small group of its own (hidden from the Add menu by a leading dot), built
by one function below: readable in the node editor, and quick to build (every change to a
node tree costs time proportional to its size, so one 400-node tree takes seconds to make).

How the sums become fields (see ``core.tangent_planes.solve_faces``). The solve sums over
the corners of one element:
* a triangle (to simplex): its three vertices are read by index (Corners of Face, Vertex
  of Corner, Evaluate at Index), likewise an edge's two for the boundary midpoints;
* a simplex face of any size (to triangles): a point field read on a face is Blender's mean
  over the face's vertices, (1/L) sum. The 1/L cancels in alpha = u / sum u and in eq. 15's
  w*3/L (w*3/L sum = 3 w mean). o_i = (p_i - c).n_i needs the face's centroid, so that is
  captured first and o_i is formed per corner (no cancellation in float32).
Domain means are the expensive part (about 10 ms per vector on a million corners), reads by
index are cheap, hence the two forms.

Numbering (what the Dual Mesh node does; the tests rely on it): output vertex i is the dual
of face i, output face j the dual of vertex j; with Keep Boundaries the boundary-edge
midpoints follow in ascending edge index, then the boundary corners in ascending vertex
index. The core numbers midpoints in half-edge order: helpers match by position.

This module registers nothing; ``ui/node_menu.py`` decides when the groups are made.
"""

import bpy

from ..core.tangent_planes import DEFAULT_SHARPEN, DEFAULT_W, KAPPA_MAX, KAPPA_MIN

SIMPLEX_GROUP = "Simplex Dual"
TRIANGLES_GROUP = "Simplex Dual to Triangles"
GROUP_NAMES = (SIMPLEX_GROUP, TRIANGLES_GROUP)
KIND_PROPERTY = "simplex_dual_group"      # custom property: which of our groups a tree is
STAMP_PROPERTY = "simplex_dual_version"   # custom property: the graph version it was built as
GRAPH_VERSION = 2                         # bump whenever a builder below changes a graph
GROUP_STAMP = f"{GRAPH_VERSION}:w={DEFAULT_W!r}:kappa={KAPPA_MIN!r}-{KAPPA_MAX!r}:sharpen={DEFAULT_SHARPEN!r}"

METHOD_TANGENT_PLANES, METHOD_CENTER_OF_MASS = "Tangent Planes", "Center of Mass"
# The Method menu's items in creation order: a menu socket stores its item's identifier,
# which Blender numbers from 0 in that order (what a modifier's input holds).
METHOD_ITEMS = (METHOD_TANGENT_PLANES, METHOD_CENTER_OF_MASS)
METHOD_VALUE = {"TANGENT_PLANES": 0, "CENTER_OF_MASS": 1}  # operators' enum -> menu value

# Attribute names written by the groups: the operator path's (blender/conversion.py).
LEAD_FACE, POINT_DUAL, FACE_DUAL, ROLE = "simplex_lead_face", "point_dual_index", "face_dual_index", "simplex_role"

COLUMN, ROW = 200.0, -160.0  # layout grid of the generated graphs
ZERO = (0.0, 0.0, 0.0)


# ------------------------------------------------------------------------------------------
# A small builder: nodes, links and constants.

class Graph:
    """Builds one node tree. Operands are output sockets or Python constants."""

    def __init__(self, tree, interface):
        self.tree = tree
        self.group_input = self.node("NodeGroupInput")
        self.group_output = self.node("NodeGroupOutput")
        self.inputs = {name: self.group_input.outputs[name] for in_out, name, *_ in interface if in_out == "INPUT"}

    def output(self, **values):
        for name, value in values.items():
            self.connect(value, self.group_output.inputs[name.replace("_", " ")])

    # nodes and links ------------------------------------------------------------------------
    def node(self, idname, label=None, **properties):
        node = self.tree.nodes.new(idname)
        for key, value in properties.items():
            setattr(node, key, value)
        if label:
            node.label = label
        return node

    def connect(self, value, socket):
        """Link an output socket into ``socket``, or set its default to a constant."""
        if isinstance(value, bpy.types.NodeSocket):
            self.tree.links.new(value, socket)
        elif value is not None:
            socket.default_value = value

    def group(self, name, **inputs):
        """A node of our group ``name`` (ensured first), its inputs given by name ('_' for ' ')."""
        node = self.node("GeometryNodeGroup")
        node.node_tree = ensure_group(name)
        for key, value in inputs.items():
            self.connect(value, node.inputs[key.replace("_", " ")])
        return node.outputs

    # math ---------------------------------------------------------------------------------------
    def math(self, operation, a, b=None, c=None, label=None):
        node = self.node("ShaderNodeMath", label, operation=operation)
        for socket, value in zip(node.inputs, (a, b, c)):
            self.connect(value, socket)
        return node.outputs[0]

    def add(self, a, b):
        return self.math("ADD", a, b)

    def sub(self, a, b):
        return self.math("SUBTRACT", a, b)

    def mul(self, a, b, label=None):
        return self.math("MULTIPLY", a, b, label=label)

    def div(self, a, b):
        return self.math("DIVIDE", a, b)  # Blender's divide gives 0 for a zero divisor

    def vmath(self, operation, a, b=None, scale=None, label=None):
        node = self.node("ShaderNodeVectorMath", label, operation=operation)
        self.connect(a, node.inputs[0])
        self.connect(b, node.inputs[1])
        self.connect(scale, node.inputs[3])
        return node.outputs[1] if operation in ("DOT_PRODUCT", "LENGTH", "DISTANCE") else node.outputs[0]

    def vadd(self, a, b):
        return self.vmath("ADD", a, b)

    def vsub(self, a, b):
        return self.vmath("SUBTRACT", a, b)

    def vmul(self, a, b):
        """Component-wise product."""
        return self.vmath("MULTIPLY", a, b)

    def scale(self, v, s, label=None):
        return self.vmath("SCALE", v, scale=s, label=label)

    def dot(self, a, b):
        return self.vmath("DOT_PRODUCT", a, b)

    def cross(self, a, b):
        return self.vmath("CROSS_PRODUCT", a, b)

    def length(self, v):
        return self.vmath("LENGTH", v)

    def normalize(self, v):
        return self.vmath("NORMALIZE", v)  # zero stays zero

    def separate(self, v):
        node = self.node("ShaderNodeSeparateXYZ")
        self.connect(v, node.inputs[0])
        return node.outputs[0], node.outputs[1], node.outputs[2]

    def combine(self, x, y, z):
        node = self.node("ShaderNodeCombineXYZ")
        for socket, value in zip(node.inputs, (x, y, z)):
            self.connect(value, socket)
        return node.outputs[0]

    def total(self, terms, vector=True):
        result = terms[0]
        for term in terms[1:]:
            result = self.vadd(result, term) if vector else self.add(result, term)
        return result

    def compare(self, operation, a, b, data_type="FLOAT"):
        node = self.node("FunctionNodeCompare", data_type=data_type, operation=operation)
        inputs = enabled(node.inputs)
        self.connect(a, inputs[0])
        self.connect(b, inputs[1])
        return node.outputs["Result"]

    def switch(self, condition, if_false, if_true, input_type="FLOAT", label=None):
        """Blender's Switch: lazy (only the chosen side is computed) when ``condition`` is one value."""
        node = self.node("GeometryNodeSwitch", label, input_type=input_type)
        for socket, value in zip(enabled(node.inputs), (condition, if_false, if_true)):
            self.connect(value, socket)
        return node.outputs[0]

    def boolean(self, operation, a, b=None):
        node = self.node("FunctionNodeBooleanMath", operation=operation)
        self.connect(a, node.inputs[0])
        self.connect(b, node.inputs[1])
        return node.outputs[0]

    # fields -------------------------------------------------------------------------------------
    def input(self, idname, output=0):
        return self.node(idname).outputs[output]

    def on_domain(self, domain, value, data_type="FLOAT_VECTOR"):
        """Evaluate ``value`` on ``domain``, read on the caller's: Blender's adaptation (a point
        field read on a face is the mean of its vertices, a corner field the mean of its corners …).
        Mesh topology inputs exist on their own domain only, so they are read through this."""
        node = self.node("GeometryNodeFieldOnDomain", domain=domain, data_type=data_type)
        self.connect(value, enabled(node.inputs)[0])
        return enabled(node.outputs)[0]

    def at_index(self, domain, value, index, data_type="FLOAT_VECTOR"):
        node = self.node("GeometryNodeFieldAtIndex", domain=domain, data_type=data_type)
        self.connect(value, named(node.inputs, "Value"))
        self.connect(index, named(node.inputs, "Index"))
        return enabled(node.outputs)[0]

    def capture(self, geometry, domain, fields, label=None):
        """Capture Attribute with several items: evaluates ``fields`` {name: (type, field)} once, on
        ``domain``; returns (geometry, {name: field of the stored values})."""
        node = self.node("GeometryNodeCaptureAttribute", label, domain=domain)
        self.connect(geometry, node.inputs[0])
        outputs = {}
        for name, (data_type, field) in fields.items():
            node.capture_items.new(SOCKET_TYPE.get(data_type, data_type), name)
            self.connect(field, node.inputs[name])
            outputs[name] = node.outputs[name]
        return node.outputs[0], outputs

    def store(self, geometry, name, domain, data_type, value):
        node = self.node("GeometryNodeStoreNamedAttribute", name, data_type=data_type, domain=domain)
        self.connect(geometry, node.inputs["Geometry"])
        self.connect(name, node.inputs["Name"])
        self.connect(value, named(node.inputs, "Value"))
        return node.outputs[0]

    def dual_mesh(self, geometry, keep_boundaries):
        node = self.node("GeometryNodeDualMesh")
        self.connect(geometry, node.inputs["Mesh"])
        self.connect(keep_boundaries, node.inputs["Keep Boundaries"])
        return node.outputs[0]

    def set_position(self, geometry, position, selection=None):
        node = self.node("GeometryNodeSetPosition")
        self.connect(geometry, node.inputs["Geometry"])
        self.connect(selection, node.inputs["Selection"])
        self.connect(position, node.inputs["Position"])
        return node.outputs[0]

    def face_count_of_vertex(self):
        return self.input("GeometryNodeInputMeshVertexNeighbors", 1)

    # layout -------------------------------------------------------------------------------------
    def arrange(self):
        """Columns by link depth from the group input, rows in building order."""
        sources = {node.name: [] for node in self.tree.nodes}
        for link in self.tree.links:
            sources[link.to_node.name].append(link.from_node.name)
        depth = {}

        def depth_of(name):
            if name not in depth:
                depth[name] = 0  # (there are no cycles)
                depth[name] = 1 + max((depth_of(s) for s in sources[name]), default=-1)
            return depth[name]

        rows = {}
        for node in self.tree.nodes:
            column = depth_of(node.name)
            rows[column] = rows.get(column, 0) + 1
            node.location = (column * COLUMN, (rows[column] - 1) * ROW)


SOCKET_TYPE = {"FLOAT_VECTOR": "VECTOR"}  # attribute type -> capture item (socket) type


def enabled(sockets):
    return [s for s in sockets if s.enabled and s.bl_idname != "NodeSocketVirtual"]


def named(sockets, name):
    return next(s for s in enabled(sockets) if s.name == name)


def vector(name, description=""):
    return ("INPUT", name, "NodeSocketVector", {"description": description})


def vector_out(name, description=""):
    return ("OUTPUT", name, "NodeSocketVector", {"description": description})


# ------------------------------------------------------------------------------------------
# The equations, one group each.

PLANES_OUT = [vector_out("Normal", "unit normal n (zero: no plane)"),
              ("OUTPUT", "Weight", "NodeSocketFloat", {"description": "raw plane weight u"})]
MOMENTS_OUT = [vector_out("Centroid", "c, the mean of the corners"), vector_out("dq", "q_bar - c (eq. 15)"),
               vector_out("N Diagonal", "sum alpha n n^T: xx, yy, zz"),
               vector_out("N Cyclic", "sum alpha n n^T: xy, yz, zx"), vector_out("g", "sum alpha o n")]


def permuted(graph, v):
    """(v_y, v_z, v_x): v * permuted(u) holds the cyclic products (xy, yz, zx)."""
    x, y, z = graph.separate(v)
    return graph.combine(y, z, x)


VERTEX_PLANES = ".Simplex Dual: Vertex Planes (eqs. 21-22)"
VERTEX_PLANES_INTERFACE = PLANES_OUT + [vector_out("n n"), vector_out("n n cyclic")]


def build_vertex_planes(graph):
    """Per triangulation vertex: the angle-weighted normal (eq. 21: Blender's vertex normal) and
    the incident area (eq. 22: the sum of its faces' areas, their mean times their count)."""
    area = graph.mul(graph.on_domain("FACE", graph.input("GeometryNodeInputMeshFaceArea"), "FLOAT"),
                     graph.on_domain("POINT", graph.face_count_of_vertex(), "INT"), label="incident area")
    normal = graph.on_domain("POINT", graph.input("GeometryNodeInputNormal"))
    graph.output(Normal=normal, Weight=area, n_n=graph.vmul(normal, normal),
                 n_n_cyclic=graph.vmul(normal, permuted(graph, normal)))


NEIGHBOUR_PLANES = ".Simplex Dual: Neighbour Planes (eq. 23)"
NEIGHBOUR_PLANES_INTERFACE = PLANES_OUT + [vector_out("u n"), vector_out("u n n"), vector_out("u n n cyclic")]


def build_neighbour_planes(graph):
    """Eq. 23 per simplex vertex: the plane through its three neighbours, weight r^2 of their circle.

    The neighbours in the mesh's order: the vertex's first corner gives a = the next and b =
    the previous vertex of its face (counter-clockwise around the vertex), its second corner c.
    (b - a) x (c - a) is then oriented as the core's counter-clockwise neighbours. r is capped
    at the longest side (core: simplex_normals_and_radii).
    Vertices without exactly 3 faces (the boundary helpers) get no plane.
    """
    def corner(k):
        corners = graph.node("GeometryNodeCornersOfVertex")
        graph.connect(k, corners.inputs["Sort Index"])
        return corners.outputs["Corner Index"], corners.outputs["Total"]

    def vertex_after(corner_index, offset):
        offset_corner = graph.node("GeometryNodeOffsetCornerInFace")
        graph.connect(corner_index, offset_corner.inputs["Corner Index"])
        graph.connect(offset, offset_corner.inputs["Offset"])
        vertex = graph.node("GeometryNodeVertexOfCorner")
        graph.connect(offset_corner.outputs[0], vertex.inputs["Corner Index"])
        return vertex.outputs[0]

    first, face_count = corner(0)
    second, _ = corner(1)
    a, b = vertex_after(first, 1), vertex_after(first, -1)
    # The faces around the vertex run (a, b), (b, c), (c, a) as (next, previous): the second corner
    # is in (b, c), then c is its previous vertex, or in (c, a), then c is its next.
    second_next = vertex_after(second, 1)
    c = graph.switch(graph.compare("EQUAL", second_next, b, "INT"), second_next, vertex_after(second, -1), "INT",
                     label="c")
    position = graph.input("GeometryNodeInputPosition")
    pa, pb, pc = (graph.at_index("POINT", position, v) for v in (a, b, c))
    ab, bc, ca = graph.vsub(pb, pa), graph.vsub(pc, pb), graph.vsub(pa, pc)
    double_area_normal = graph.cross(ca, ab)                                          # (b - a) x (c - a)
    sides = [graph.length(v) for v in (ab, bc, ca)]
    product = graph.mul(graph.mul(sides[0], sides[1]), sides[2])
    longest = graph.math("MAXIMUM", graph.math("MAXIMUM", sides[0], sides[1]), sides[2], label="longest side")
    circle = graph.div(product, graph.math("MAXIMUM", graph.mul(2.0, graph.length(double_area_normal)), 1e-30),
                       )                                                               # abc / 4K
    radius = graph.math("MINIMUM", circle, longest, label="r")
    interior = graph.compare("EQUAL", face_count, 3, "INT")   # helpers have 1 or 2 faces
    normal = graph.switch(interior, ZERO, graph.normalize(double_area_normal), "VECTOR", label="n")
    weight = graph.switch(interior, 0.0, graph.mul(radius, radius), label="u = r^2")
    weighted = graph.scale(normal, weight, label="u n")
    graph.output(Normal=normal, Weight=weight, u_n=weighted, u_n_n=graph.vmul(weighted, normal),
                 u_n_n_cyclic=graph.vmul(weighted, permuted(graph, normal)))


CORNER_MOMENTS_INTERFACE = [("INPUT", "Smoothness", "NodeSocketFloat", {"default": DEFAULT_W}),
                            vector("Normal"), ("INPUT", "Weight", "NodeSocketFloat", {}),
                            vector("n n"), vector("n n cyclic")] + MOMENTS_OUT
TRIANGLE_MOMENTS = ".Simplex Dual: Triangle Moments (eqs. 15, 22)"
EDGE_MOMENTS = ".Simplex Dual: Edge Moments (eqs. 15, 22)"


def corner_vertices(graph, size):
    """The vertex index at each corner of the element the fields are read on: a triangle's three
    (read on faces) or an edge's two (read on edges)."""
    if size == 2:
        vertices = graph.node("GeometryNodeInputMeshEdgeVertices")
        return [vertices.outputs[0], vertices.outputs[1]]
    indices = []
    for k in range(size):
        corner = graph.node("GeometryNodeCornersOfFace")
        graph.connect(k, corner.inputs["Sort Index"])
        vertex = graph.node("GeometryNodeVertexOfCorner")
        graph.connect(corner.outputs["Corner Index"], vertex.inputs["Corner Index"])
        indices.append(vertex.outputs["Vertex Index"])
    return indices


def build_corner_moments(graph, size):
    """Moments of an element with ``size`` corners, its vertices' data read by index.

    alpha_i = u_i / sum u, uniform where the sum is 0 (core: normalized_weights): with
    z = [sum u <= 0], alpha_i = (u_i + z) / (sum u + L z). dq = w 3/L sum o_i n_i (eq. 15).
    """
    inputs = graph.inputs
    position = graph.input("GeometryNodeInputPosition")
    corners = []
    for vertex in corner_vertices(graph, size):
        corners.append({"p": graph.at_index("POINT", position, vertex),
                        **{name: graph.at_index("POINT", inputs[name], vertex, "FLOAT" if name == "Weight" else
                                                "FLOAT_VECTOR") for name in ("Normal", "Weight", "n n", "n n cyclic")}})
    centroid = graph.scale(graph.total([c["p"] for c in corners]), 1.0 / size, label="c")
    weight_sum = graph.total([c["Weight"] for c in corners], vector=False)
    zero = graph.compare("LESS_EQUAL", weight_sum, 0.0)
    denominator = graph.math("MULTIPLY_ADD", zero, float(size), weight_sum)
    offset_normal, n_diagonal, n_cyclic, rhs = [], [], [], []
    for corner in corners:
        alpha = graph.div(graph.add(corner["Weight"], zero), denominator, )
        offset = graph.dot(graph.vsub(corner["p"], centroid), corner["Normal"])        # o_i
        offset_normal.append(graph.scale(corner["Normal"], offset))
        n_diagonal.append(graph.scale(corner["n n"], alpha))
        n_cyclic.append(graph.scale(corner["n n cyclic"], alpha))
        rhs.append(graph.scale(corner["Normal"], graph.mul(alpha, offset)))
    dq = graph.scale(graph.total(offset_normal), graph.mul(inputs["Smoothness"], 3.0 / size, label=f"w 3/{size}"),
                     label="dq (eq. 15)")
    graph.output(Centroid=centroid, dq=dq, N_Diagonal=graph.total(n_diagonal), N_Cyclic=graph.total(n_cyclic),
                 g=graph.total(rhs))


FACE_MOMENTS = ".Simplex Dual: Face Moments (eqs. 15, 23)"
FACE_MOMENTS_INTERFACE = [("INPUT", "Geometry", "NodeSocketGeometry", {}),
                          ("INPUT", "Smoothness", "NodeSocketFloat", {"default": DEFAULT_W}),
                          vector("Normal"), ("INPUT", "Weight", "NodeSocketFloat", {}), vector("u n"),
                          vector("u n n"), vector("u n n cyclic"),
                          ("OUTPUT", "Geometry", "NodeSocketGeometry", {})] + MOMENTS_OUT + [
                          vector_out("Normal Sum", "mean u n: the face normal before normalizing")]


def build_face_moments(graph):
    """Moments of every face of a polygon mesh (any corner count), by Blender's face means.

    A face whose weights are all 0 gets N = g = 0 where the core takes uniform weights; that
    only happens to the faces of boundary helpers, whose normals are 0 as well.
    """
    inputs = graph.inputs
    position = graph.input("GeometryNodeInputPosition")
    geometry, first = graph.capture(inputs["Geometry"], "FACE", {
        "Centroid": ("FLOAT_VECTOR", graph.on_domain("POINT", position)),
        "Weight": ("FLOAT", graph.on_domain("POINT", inputs["Weight"], "FLOAT"))}, label="Centroid, weight")
    centroid, per_weight = first["Centroid"], graph.div(1.0, first["Weight"])
    offset = graph.dot(graph.vsub(position, centroid), inputs["Normal"])                  # o_i per corner
    geometry, terms = graph.capture(geometry, "CORNER", {
        "o n": ("FLOAT_VECTOR", graph.scale(inputs["Normal"], offset)),
        "o u n": ("FLOAT_VECTOR", graph.scale(inputs["u n"], offset))}, label="Corner terms")

    def weighted_mean(field, domain="POINT"):
        return graph.scale(graph.on_domain(domain, field), per_weight)

    dq = graph.scale(graph.on_domain("CORNER", terms["o n"]), graph.mul(inputs["Smoothness"], 3.0, label="3 w"),
                     label="dq (eq. 15)")
    graph.output(Geometry=geometry, Centroid=centroid, dq=dq, N_Diagonal=weighted_mean(inputs["u n n"]),
                 N_Cyclic=weighted_mean(inputs["u n n cyclic"]), g=weighted_mean(terms["o u n"], "CORNER"),
                 Normal_Sum=graph.on_domain("POINT", inputs["u n"]))


SOLVE = ".Simplex Dual: Solve (eqs. 6-20)"
SOLVE_INTERFACE = [vector("Centroid"), vector("dq"), vector("N Diagonal"), vector("N Cyclic"), vector("g"),
                   vector("Shift", "tangential correction, added as kappa * shift"),
                   vector_out("q", "the dual point")]


def build_solve(graph):
    """q = c + (N + kappa I)^-1 (g + kappa shift): eq. 6 minimised, beta = kappa / L of eq. 19.

    kappa = (dq . g - dq^T N dq) / |dq|^2 (T . dq of eq. 20 with the alpha-weighted residuals),
    clamped to [KAPPA_MIN, KAPPA_MAX], 1 where dq vanishes; the 3x3 system is solved by the
    adjugate, whose columns for a symmetric matrix are cross products of its rows
    (core: solve_faces, solve_spd3).
    """
    inputs = graph.inputs
    dq, n_diagonal, n_cyclic, rhs = inputs["dq"], inputs["N Diagonal"], inputs["N Cyclic"], inputs["g"]
    quadratic = graph.add(graph.dot(n_diagonal, graph.vmul(dq, dq)),
                          graph.mul(2.0, graph.dot(n_cyclic, graph.vmul(dq, permuted(graph, dq)))))
    dq2 = graph.dot(dq, dq)
    literal = graph.div(graph.sub(graph.dot(dq, rhs), quadratic), dq2)
    clamped = graph.math("MINIMUM", graph.math("MAXIMUM", literal, KAPPA_MIN), KAPPA_MAX,
                         label=f"clamp [{KAPPA_MIN:g}, {KAPPA_MAX:g}]")
    kappa = graph.switch(graph.compare("GREATER_THAN", dq2, 0.0), 1.0, clamped, label="kappa (eq. 19)")
    rhs = graph.vadd(rhs, graph.scale(inputs["Shift"], kappa))
    dx, dy, dz = graph.separate(n_diagonal)
    oxy, oyz, ozx = graph.separate(n_cyclic)
    r0 = graph.combine(graph.add(dx, kappa), oxy, ozx)
    r1 = graph.combine(oxy, graph.add(dy, kappa), oyz)
    r2 = graph.combine(ozx, oyz, graph.add(dz, kappa))
    c0, c1, c2 = graph.cross(r1, r2), graph.cross(r2, r0), graph.cross(r0, r1)
    gx, gy, gz = graph.separate(rhs)
    adjugate_rhs = graph.total([graph.scale(c0, gx), graph.scale(c1, gy), graph.scale(c2, gz)])
    x = graph.scale(adjugate_rhs, graph.div(1.0, graph.dot(r0, c0)), label="x")
    graph.output(q=graph.vadd(inputs["Centroid"], x))


SHARPENING = ".Simplex Dual: Tangential Sharpening"
SHARPENING_INTERFACE = [vector("Centroid"), vector("Normal Sum"), vector_out("Shift")]


def build_sharpening(graph):
    """DEFAULT_SHARPEN * the tangential part of (c - the mean centroid of the faces across the edges).

    A face's edge reads the mean of its two faces and the face the mean of its edges, so
    2 (that) - c is the neighbours' mean (core: neighbour_means, tangential_sharpening).
    """
    centroid = graph.inputs["Centroid"]
    face_normal = graph.normalize(graph.inputs["Normal Sum"])
    around = graph.on_domain("FACE", graph.on_domain("EDGE", centroid))
    laplacian = graph.vsub(centroid, graph.vsub(graph.scale(around, 2.0), centroid))
    tangential = graph.vsub(laplacian, graph.scale(face_normal, graph.dot(laplacian, face_normal)))
    graph.output(Shift=graph.scale(tangential, DEFAULT_SHARPEN, label=f"sharpen {DEFAULT_SHARPEN:.4g}"))


BOOKKEEPING = ".Simplex Dual: Simplex Attributes"
BOOKKEEPING_INTERFACE = [("INPUT", "Geometry", "NodeSocketGeometry", {}),
                         ("INPUT", "Triangles", "NodeSocketInt", {"description": "the triangulation's face count"}),
                         ("INPUT", "Lead", "NodeSocketInt", {"description": "each triangle's lead face"}),
                         ("INPUT", "Vertex", "NodeSocketInt", {"description": "each face's triangulation vertex"}),
                         ("OUTPUT", "Geometry", "NodeSocketGeometry", {})]


def build_bookkeeping(graph):
    """The operator path's attributes on a simplex mesh: point and face dual index, role, lead face."""
    inputs = graph.inputs
    index = graph.input("GeometryNodeInputIndex")
    is_triangle = graph.compare("LESS_THAN", index, inputs["Triangles"], "INT")
    midpoint = graph.compare("EQUAL", graph.face_count_of_vertex(), 2, "INT")
    role = graph.switch(is_triangle, graph.switch(midpoint, 2, 1, "INT"), 0, "INT", label="role")
    geometry = graph.store(inputs["Geometry"], POINT_DUAL, "POINT", "INT", graph.switch(is_triangle, -1, index, "INT"))
    geometry = graph.store(geometry, ROLE, "POINT", "INT", role)
    geometry = graph.store(geometry, LEAD_FACE, "POINT", "INT", graph.switch(is_triangle, -1, inputs["Lead"], "INT"))
    graph.output(Geometry=graph.store(geometry, FACE_DUAL, "FACE", "INT", inputs["Vertex"]))


TRIANGULATION = ".Simplex Dual: Triangulation"
TRIANGULATION_INTERFACE = [("INPUT", "Geometry", "NodeSocketGeometry", {}),
                           vector("Position", "each simplex face's dual vertex"),
                           ("INPUT", "Vertex", "NodeSocketInt", {"description": "each simplex vertex's index"}),
                           ("OUTPUT", "Geometry", "NodeSocketGeometry", {})]


def build_triangulation(graph):
    """Dual Mesh without boundaries: triangle k = the k-th interior simplex vertex, vertex j =
    face j, placed at ``Position``; the operator path's face and point dual indices."""
    inputs = graph.inputs
    captured, face = graph.capture(inputs["Geometry"], "FACE", {"Position": ("FLOAT_VECTOR", inputs["Position"])})
    placed = graph.set_position(graph.dual_mesh(captured, False), face["Position"])
    with_faces = graph.store(placed, FACE_DUAL, "FACE", "INT", inputs["Vertex"])
    graph.output(Geometry=graph.store(with_faces, POINT_DUAL, "POINT", "INT", graph.input("GeometryNodeInputIndex")))


# ------------------------------------------------------------------------------------------
# The two groups.

PUBLIC_INTERFACE = [
    ("INPUT", "Geometry", "NodeSocketGeometry", {}),
    ("INPUT", "Method", "NodeSocketMenu", {
        "description": "Tangent Planes keeps the shape (Galdames & Jaillet); Center of Mass is Blender's "
                       "Dual Mesh, which shrinks it", "single": True}),
    ("INPUT", "Smoothness", "NodeSocketFloat", {
        "default": DEFAULT_W, "min": 0.0, "max": 10.0, "single": True,
        "description": "How far each new vertex moves from its face's center toward the tangent planes: "
                       "0 keeps it at the center, the default 1/6 keeps a sphere exactly round"}),
    ("INPUT", "Keep Boundaries", "NodeSocketBool", {
        "default": True, "single": True, "description": "Open borders stay where they are (boundary helpers)"}),
    ("OUTPUT", "Geometry", "NodeSocketGeometry", {}),
]


def any_of(graph, geometry, domain, condition):
    """One boolean: whether ``condition`` holds anywhere on ``domain`` (drives lazy switches)."""
    statistic = graph.node("GeometryNodeAttributeStatistic", domain=domain, data_type="FLOAT")
    graph.connect(geometry, statistic.inputs["Geometry"])
    graph.connect(graph.switch(condition, 0.0, 1.0), named(statistic.inputs, "Attribute"))
    return graph.compare("GREATER_THAN", named(statistic.outputs, "Max"), 0.0)


def method_switch(graph, tangent, center_of_mass):
    """The Method menu picks one branch; only that branch is evaluated."""
    menu = graph.node("GeometryNodeMenuSwitch", "Method", data_type="GEOMETRY")
    for item, name in zip(menu.enum_items, METHOD_ITEMS):
        item.name = name
    graph.connect(graph.inputs["Method"], menu.inputs[0])
    graph.connect(tangent, menu.inputs[1])
    graph.connect(center_of_mass, menu.inputs[2])
    graph.output(Geometry=menu.outputs[0])


def triangulated(graph, geometry):
    """Quads and n-gons split into triangles first (Beauty, as the operators' bmesh step does),
    behind a lazy switch: a triangle mesh skips the node."""
    node = graph.node("GeometryNodeTriangulate")
    graph.connect(geometry, node.inputs["Mesh"])
    if "Quad Method" in node.inputs:        # 4.3+: menu sockets
        node.inputs["Quad Method"].default_value = "Beauty"
        node.inputs["N-gon Method"].default_value = "Beauty"
    else:                                   # 4.2: node properties
        node.quad_method, node.ngon_method = "BEAUTY", "BEAUTY"
    polygon = graph.compare("GREATER_THAN", graph.input("GeometryNodeInputMeshFaceNeighbors"), 3, "INT")
    return graph.switch(any_of(graph, geometry, "FACE", polygon), geometry, node.outputs[0], "GEOMETRY",
                        label="Polygons?")


def build_simplex(graph):
    """Triangulation -> simplex mesh (eqs. 6-22); the Dual Mesh node makes the topology."""
    w, keep = graph.inputs["Smoothness"], graph.inputs["Keep Boundaries"]
    geometry = triangulated(graph, graph.inputs["Geometry"])
    size = graph.node("GeometryNodeAttributeDomainSize", component="MESH")
    graph.connect(geometry, size.inputs[0])
    triangle_count = size.outputs["Face Count"]
    # Bookkeeping: each triangle's first vertex as a simplex face index (faces skip loose vertices).
    used = graph.compare("GREATER_THAN", graph.face_count_of_vertex(), 0, "INT")
    accumulate = graph.node("GeometryNodeAccumulateField", data_type="INT", domain="POINT")
    graph.connect(used, accumulate.inputs["Value"])
    rank = accumulate.outputs["Trailing"]                          # used vertices before this one
    lead = graph.at_index("POINT", rank, corner_vertices(graph, 1)[0], "INT")
    geometry, face = graph.capture(geometry, "FACE", {"Lead": ("INT", lead)}, label="Lead face")
    geometry, point = graph.capture(geometry, "POINT", {"Vertex": ("INT", graph.input("GeometryNodeInputIndex"))},
                                    label="Vertex index")
    planes = graph.group(VERTEX_PLANES)
    planed, plane = graph.capture(geometry, "POINT", {
        name: ("FLOAT" if name == "Weight" else "FLOAT_VECTOR", planes[name])
        for name in ("Normal", "Weight", "n n", "n n cyclic")}, label="Planes")
    plane_inputs = {"Smoothness": w, "Normal": plane["Normal"], "Weight": plane["Weight"], "n_n": plane["n n"],
                    "n_n_cyclic": plane["n n cyclic"]}

    def solved(moments_group):
        moments = graph.group(moments_group, **plane_inputs)
        return graph.group(SOLVE, Centroid=moments["Centroid"], dq=moments["dq"], N_Diagonal=moments["N Diagonal"],
                           N_Cyclic=moments["N Cyclic"], g=moments["g"], Shift=ZERO)["q"]

    # Triangle duals are solved on the triangles: the Dual Mesh node carries q to vertex i.
    solved_geometry, triangle = graph.capture(planed, "FACE", {"q": ("FLOAT_VECTOR", solved(TRIANGLE_MOMENTS))},
                                              label="Triangle duals")
    # Boundary midpoints: the same solve over each edge's two vertices, on open meshes only; the
    # node's three edges at a midpoint all come from its boundary edge.
    boundary = graph.compare("EQUAL", graph.input("GeometryNodeInputMeshEdgeNeighbors"), 1, "INT")
    has_boundary = graph.boolean("AND", keep, any_of(graph, geometry, "EDGE", boundary))
    edged, edge = graph.capture(solved_geometry, "EDGE", {"q": ("FLOAT_VECTOR", solved(EDGE_MOMENTS))},
                                label="Midpoint duals")
    solved_geometry = graph.switch(has_boundary, solved_geometry, edged, "GEOMETRY", label="Open mesh?")
    dual = graph.dual_mesh(solved_geometry, keep)
    is_triangle = graph.compare("LESS_THAN", graph.input("GeometryNodeInputIndex"), triangle_count, "INT")
    placed = graph.set_position(dual, triangle["q"], is_triangle)
    is_midpoint = graph.boolean("AND", graph.boolean("NOT", is_triangle),
                                graph.compare("EQUAL", graph.face_count_of_vertex(), 2, "INT"))
    midpoint = graph.at_index("EDGE", edge["q"], graph.input("GeometryNodeEdgesOfVertex"))
    placed = graph.switch(has_boundary, placed, graph.set_position(placed, midpoint, is_midpoint), "GEOMETRY",
                          label="Open mesh?")                                     # corners stay on their vertex
    tangent = graph.group(BOOKKEEPING, Geometry=placed, Triangles=triangle_count, Lead=face["Lead"],
                          Vertex=point["Vertex"])["Geometry"]
    center = graph.group(BOOKKEEPING, Geometry=graph.dual_mesh(geometry, keep), Triangles=triangle_count,
                         Lead=face["Lead"], Vertex=point["Vertex"])["Geometry"]
    method_switch(graph, tangent, center)


def boundary_corners(graph, geometry):
    """Per simplex face: whether it holds a boundary corner helper (a vertex of one face) and its
    position. Captured only when the mesh has such a vertex (a lazy switch): closed meshes skip it."""
    is_corner = graph.compare("EQUAL", graph.face_count_of_vertex(), 1, "INT")
    weight = graph.switch(is_corner, 0.0, 1.0)
    share = graph.on_domain("POINT", weight, "FLOAT")
    where = graph.scale(graph.on_domain("POINT", graph.scale(graph.input("GeometryNodeInputPosition"), weight)),
                        graph.div(1.0, share))
    bordered, border = graph.capture(geometry, "FACE", {
        "Has Corner": ("BOOLEAN", graph.compare("GREATER_THAN", share, 0.0)),
        "Corner": ("FLOAT_VECTOR", where)}, label="Boundary corners")
    geometry = graph.switch(any_of(graph, geometry, "POINT", is_corner), geometry, bordered, "GEOMETRY",
                            label="Open mesh?")
    return geometry, border


def build_triangles(graph):
    """Simplex mesh -> triangulation (eq. 23 and the core's tangential sharpening)."""
    w, keep = graph.inputs["Smoothness"], graph.inputs["Keep Boundaries"]
    bordered, border = boundary_corners(graph, graph.inputs["Geometry"])
    bordered, point = graph.capture(bordered, "POINT", {"Vertex": ("INT", graph.input("GeometryNodeInputIndex"))},
                                    label="Vertex index")
    planes = graph.group(NEIGHBOUR_PLANES)
    names = ("Normal", "Weight", "u n", "u n n", "u n n cyclic")
    planed, plane = graph.capture(bordered, "POINT", {
        name: ("FLOAT" if name == "Weight" else "FLOAT_VECTOR", planes[name]) for name in names}, label="Planes")
    moments = graph.group(FACE_MOMENTS, Geometry=planed, Smoothness=w,
                          **{name.replace(" ", "_"): plane[name] for name in names})
    shift = graph.group(SHARPENING, Centroid=moments["Centroid"], Normal_Sum=moments["Normal Sum"])["Shift"]
    q = graph.group(SOLVE, Centroid=moments["Centroid"], dq=moments["dq"], N_Diagonal=moments["N Diagonal"],
                    N_Cyclic=moments["N Cyclic"], g=moments["g"], Shift=shift)["q"]
    at_corner = graph.boolean("AND", keep, border["Has Corner"])                        # borders stay in place
    tangent = graph.group(TRIANGULATION, Geometry=moments["Geometry"], Vertex=point["Vertex"],
                          Position=graph.switch(at_corner, q, border["Corner"], "VECTOR"))["Geometry"]
    center = graph.switch(at_corner, graph.on_domain("POINT", graph.input("GeometryNodeInputPosition")),
                          border["Corner"], "VECTOR")
    method_switch(graph, tangent, graph.group(TRIANGULATION, Geometry=bordered, Vertex=point["Vertex"],
                                              Position=center)["Geometry"])


# name: (builder, interface, description)
GROUPS = {
    VERTEX_PLANES: (build_vertex_planes, VERTEX_PLANES_INTERFACE, "Eqs. 21-22 per triangulation vertex"),
    NEIGHBOUR_PLANES: (build_neighbour_planes, NEIGHBOUR_PLANES_INTERFACE, "Eq. 23 per simplex vertex"),
    TRIANGLE_MOMENTS: (lambda graph: build_corner_moments(graph, 3), CORNER_MOMENTS_INTERFACE,
                       "The sums of the solve over a triangle's corners"),
    EDGE_MOMENTS: (lambda graph: build_corner_moments(graph, 2), CORNER_MOMENTS_INTERFACE,
                   "The sums of the solve over an edge's two vertices"),
    FACE_MOMENTS: (build_face_moments, FACE_MOMENTS_INTERFACE, "The sums of the solve over each face's corners"),
    SOLVE: (build_solve, SOLVE_INTERFACE, "kappa of eq. 19 and the 3x3 solve of eq. 6"),
    SHARPENING: (build_sharpening, SHARPENING_INTERFACE, "The core's tangential sharpening"),
    BOOKKEEPING: (build_bookkeeping, BOOKKEEPING_INTERFACE, "The operator path's simplex attributes"),
    TRIANGULATION: (build_triangulation, TRIANGULATION_INTERFACE, "Dual Mesh to triangles, placed"),
    SIMPLEX_GROUP: (build_simplex, PUBLIC_INTERFACE,
                    "Triangle mesh to simplex mesh, keeping the shape (Simplex Dual extension)"),
    TRIANGLES_GROUP: (build_triangles, PUBLIC_INTERFACE,
                      "Simplex mesh to triangle mesh, keeping the shape (Simplex Dual extension)"),
}


# ------------------------------------------------------------------------------------------
# Creating, finding and refreshing the groups.

def find_group(name):
    """Our local group ``name`` (found by its kind property, so renames are followed), or None."""
    ours = [g for g in bpy.data.node_groups
            if g.bl_idname == "GeometryNodeTree" and g.library is None and g.get(KIND_PROPERTY) == name]
    ours.sort(key=lambda g: (g.name != name, g.name))  # the one with the plain name first
    return ours[0] if ours else None


def is_current(tree):
    """Built by this version, and its inner groups are still there."""
    return tree.get(STAMP_PROPERTY) == GROUP_STAMP and all(
        node.node_tree is not None for node in tree.nodes if node.bl_idname == "GeometryNodeGroup")


def interface_matches(tree, interface):
    """Same inputs and outputs, each in order (Blender lists the outputs first)."""
    items = [(item.in_out, item.name, item.bl_socket_idname) for item in tree.interface.items_tree
             if item.item_type == "SOCKET"]
    wanted = [(in_out, name, socket_type) for in_out, name, socket_type, _ in interface]
    return all([i for i in items if i[0] == side] == [i for i in wanted if i[0] == side] for side in ("INPUT", "OUTPUT"))


def make_interface(tree, interface):
    """The group's sockets; an interface that already matches is kept, so that modifier values
    and links to group nodes (both keyed by socket identifier) survive a rebuild."""
    if interface_matches(tree, interface):
        return
    tree.interface.clear()
    for in_out, name, socket_type, options in interface:
        socket = tree.interface.new_socket(name, in_out=in_out, socket_type=socket_type,
                                           description=options.get("description", ""))
        if "default" in options:
            socket.default_value = options["default"]
        if "min" in options:
            socket.min_value, socket.max_value = options["min"], options["max"]
        if options.get("single"):
            socket.force_non_field = True


def build_group(tree, name):
    """(Re)build ``tree`` in place as group ``name``: its users (modifiers, group nodes) keep it."""
    builder, interface, description = GROUPS[name]
    make_interface(tree, interface)
    tree.nodes.clear()
    graph = Graph(tree, interface)
    builder(graph)
    if name in GROUP_NAMES:  # the Method menu's items exist once its Menu Switch is linked
        tree.interface.items_tree["Method"].default_value = METHOD_TANGENT_PLANES
    graph.arrange()
    tree[KIND_PROPERTY] = name
    tree[STAMP_PROPERTY] = GROUP_STAMP
    tree.description = description
    return tree


def ensure_group(name):
    """Our group ``name`` (and the inner groups it uses): reused when current, rebuilt in place
    when another version built it, created when missing. Calling it again adds nothing."""
    tree = find_group(name)
    if tree is None:
        return build_group(bpy.data.node_groups.new(name, "GeometryNodeTree"), name)
    if not is_current(tree):
        build_group(tree, name)
    return tree


def ensure_node_groups():
    """(simplex_group, triangles_group), ensured (see :func:`ensure_group`)."""
    return tuple(ensure_group(name) for name in GROUP_NAMES)


def refresh_node_groups():
    """Rebuild the groups a file already has that another version built; create no new one
    (inner groups excepted, where a rebuilt group needs them). Returns how many were rebuilt."""
    stale = [name for name in GROUPS if (tree := find_group(name)) is not None and not is_current(tree)]
    for name in stale:
        ensure_group(name)
    return len(stale)


def node_count(tree, seen=None):
    """Nodes of ``tree`` and of the groups inside it (each counted once), frames and group nodes
    excluded: the size of the field tree."""
    seen = set() if seen is None else seen
    seen.add(tree.name)
    count = 0
    for node in tree.nodes:
        if node.bl_idname == "GeometryNodeGroup":
            if node.node_tree is not None and node.node_tree.name not in seen:
                count += node_count(node.node_tree, seen)
        elif node.bl_idname not in ("NodeFrame", "NodeGroupInput", "NodeGroupOutput"):
            count += 1
    return count


def interface_inputs(tree):
    """{input name: identifier} of a group, e.g. {"Smoothness": "Socket_2", …} (the modifier's keys)."""
    return {item.name: item.identifier for item in tree.interface.items_tree
            if item.item_type == "SOCKET" and item.in_out == "INPUT"}


def set_modifier_inputs(modifier, method=None, w=None, keep_boundaries=None):
    """Set a Simplex Dual modifier's inputs (method: 'TANGENT_PLANES' / 'CENTER_OF_MASS')."""
    keys = interface_inputs(modifier.node_group)
    for name, value in (("Method", None if method is None else METHOD_VALUE[method]),
                        ("Smoothness", None if w is None else float(w)),
                        ("Keep Boundaries", None if keep_boundaries is None else bool(keep_boundaries))):
        if value is not None:
            modifier[keys[name]] = value
    modifier.id_data.update_tag()
