# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The refined inverse (beyond the paper): invert one conversion exactly instead of approximately.

On a fixed :class:`.DualTopology` the forward map is known exactly: triangulation
positions V (N, 3) give simplex positions F(V) = :func:`.simplex_points`, and simplex
positions P (S, 3) give G(P) = :func:`.triangulation_points`. The paper's conversions
are one pass of each; the round trip G(F(V)) loses a little every time. Here:

* :func:`refine_triangulation` finds the triangulation whose simplex mesh is P,

      V* = argmin_V  E(V) = |F(V) - P|^2        (sum over triangle and midpoint vertices)

  a least-squares problem (3T + 3B equations, 3(N - C) unknowns: the C boundary vertices
  are exact and stay fixed, a boundary vertex being its corner's position). It is solved
  by damped Gauss-Newton: at V linearise F(V + d) ~ F(V) + J d with the exact Jacobian J
  of eqs. (6)-(22) (:class:`SimplexPointsJacobian`, transpose included), solve
  min |J d - r| approximately by CGLS (conjugate gradients on the normal equations,
  started at d = 0, so every iterate is a descent direction and early stopping is a
  regulariser: directions F hardly sees are not moved), then halve the step until E
  decreases. An edited simplex mesh with no exact dual gets the least-squares one.

* :func:`refine_simplex` finds a simplex mesh whose triangulation is V,
  G(P) = V. There are more unknowns (3S) than equations (3N), so P is sought among
  forward images P = F(U): the square system R(U) = G(F(U)) = V, whose Jacobian is the
  round trip's, close to the identity. It is solved by Anderson acceleration of the
  fixed-point step U <- U + (V - R(U)) (secant information, no derivative of G needed),
  again with a step accepted only if the residual |G(P) - V| decreases.

Why a plain defect correction V <- V + G(P) - G(F(V)) is not used: its fixed points
solve G(F(V)) = G(P), not E's normal equations; where G is a poor local inverse of F
(near-flat fans, kappa at its clamp, eq. 19) it moves vertices that E does not ask to
move: measured on horse.ply, the largest vertex error grows again from iteration 8 on
(vertex 3057's from the first) while the residual still falls. Gauss-Newton on E does
not: one step cut the horse's mean vertex error 14 times (docs/refine.md).

Guarantees (by construction, not by luck): the residual history never increases, a
candidate is accepted only if its residual is finite and strictly lower, so the result
is always finite; when no halving of the step helps, iteration stops there.
"""

import numpy as np

from .dual_geometry import CENTER_OF_MASS, TANGENT_PLANES, check_method, check_points, simplex_points, triangulation_points
from .geometry import chunks, cross, dot, gather, vertex_normals
from .tangent_planes import DEFAULT_SHARPEN, DEFAULT_W, KAPPA_MAX, KAPPA_MIN, normalized_weights

DEFAULT_REFINE = 3         # iterations when refinement is asked for: 1 makes 150 cycles drift more (docs/refine.md)
DEFAULT_INNER = 20         # CGLS iterations per Gauss-Newton step (docs/refine.md)
DEFAULT_WINDOW = 10        # Anderson history for refine_simplex
MAX_HALVINGS = 8           # step lengths 1, 1/2, ..., 1/256 before giving up


# --------------------------------------------------------------------------------------------
# The exact Jacobian of simplex_points
# --------------------------------------------------------------------------------------------

def inverse3(M):
    """Inverses (3, 3, f) of f symmetric 3x3 matrices (3, 3, f), by the adjugate."""
    a00 = M[1, 1] * M[2, 2] - M[1, 2] * M[1, 2]
    a01 = M[0, 2] * M[1, 2] - M[0, 1] * M[2, 2]
    a02 = M[0, 1] * M[1, 2] - M[0, 2] * M[1, 1]
    a11 = M[0, 0] * M[2, 2] - M[0, 2] * M[0, 2]
    a12 = M[0, 1] * M[0, 2] - M[0, 0] * M[1, 2]
    a22 = M[0, 0] * M[1, 1] - M[0, 1] * M[0, 1]
    inv_det = 1.0 / (M[0, 0] * a00 + M[0, 1] * a01 + M[0, 2] * a02)
    return np.stack([np.stack([a00, a01, a02]), np.stack([a01, a11, a12]),
                     np.stack([a02, a12, a22])]) * inv_det


def outer(a, b):
    """(3, 3, f) outer products of (3, f) rows."""
    return a[:, None] * b[None, :]


def matvec3(A, x):
    """(3, f): A (3, 3, f) times x (3, f), face by face (contiguous A: every A[a, b] one row)."""
    return np.stack([A[a, 0] * x[0] + A[a, 1] * x[1] + A[a, 2] * x[2] for a in range(3)])


def rmatvec3(A, u):
    """(3, f): A^T u for A (3, 3, f), u (3, f), face by face."""
    return np.stack([A[0, b] * u[0] + A[1, b] * u[1] + A[2, b] * u[2] for b in range(3)])


def matmul3(A, B):
    """(3, 3, f): A (3, 3, f) times B (3, 3, f), face by face."""
    return np.einsum("ikf,kjf->ijf", A, B)


def face_jacobian(points, normals, raw_weights, w=DEFAULT_W, kappa_range=(KAPPA_MIN, KAPPA_MAX)):
    """Derivatives of :func:`.tangent_planes.solve_faces` (no sharpening) for f faces of L corners.

    points, normals: (3, L, f); raw_weights: (L, f) plane weights before normalisation.
    Returns (Jp, Jn, Jw): dq/dp_j and dq/dn_j as (3, 3, L, f) (output, input, corner, face)
    and dq/domega_j as (3, L, f).

    With c the centroid, o_i = (p_i - c) . n_i, N = sum alpha_i n_i n_i^T, M = N + kappa I,
    g = sum alpha_i o_i n_i, the dual vertex is q = c + x with M x = g, so
    dq = dc + M^-1 (dg - dN x - dkappa x). kappa is eq. 19, -T.dq / |dq|^2, where it is not
    clamped, else constant; its gradient is -(grad T.dq + kappa grad |dq|^2) / |dq|^2.
    """
    L, f = points.shape[1], points.shape[2]
    eye = np.eye(3)[:, :, None]
    n = normals
    weight_sum = raw_weights.sum(axis=0)
    alpha = normalized_weights(raw_weights)
    c = points.mean(axis=1)
    d = points - c[:, None]
    o = (d * n).sum(axis=0)                                          # (L, f)
    wL = w * 3.0 / L
    dq = wL * (o[None] * n).sum(axis=1)                              # eq. 15: q_bar - c
    along = (dq[:, None] * n).sum(axis=0)
    residual = alpha * (along - o)
    T_dq = (residual * along).sum(axis=0)
    dq2 = (dq * dq).sum(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        raw = -T_dq / dq2
    lo, hi = kappa_range
    kappa = np.clip(np.where(dq2 > 0, raw, 1.0), lo, hi)
    free_kappa = (dq2 > 0) & (raw > lo) & (raw < hi)                 # where eq. 19 is not clamped
    raw = np.where(free_kappa, raw, 0.0)
    inv_dq2 = np.where(free_kappa, 1.0 / np.where(free_kappa, dq2, 1.0), 0.0)
    an = alpha[None] * n
    N = np.einsum("ilf,jlf->ijf", an, n)
    Minv = inverse3(N + kappa * eye)
    x = matvec3(Minv, (an * o[None]).sum(axis=1))
    u = ((alpha * along + residual)[None] * n).sum(axis=1)           # grad of T.dq through dq
    s = ((alpha * along)[None] * n).sum(axis=1)
    n_sum = np.einsum("ilf,jlf->ijf", n, n)

    def kappa_gradient(grad_T, grad_dq2):
        return -(grad_T + raw * grad_dq2) * inv_dq2

    Jp = np.empty((3, 3, L, f))
    Jn = np.empty((3, 3, L, f))
    Ja = np.empty((3, L, f))
    for j in range(L):
        nj, dj = n[:, j], d[:, j]
        # positions: d o_i / d p_j = n_i (delta_ij - 1/L)
        Q = outer(nj, nj) - n_sum / L
        grad = kappa_gradient(wL * matvec3(Q, u) - (alpha[j] * along[j]) * nj + s / L, 2 * wL * matvec3(Q, dq))
        Jp[:, :, j] = eye / L + matmul3(Minv, alpha[j] * outer(nj, nj) - N / L - outer(x, grad))
        # normals: d o_j / d n_j = d_j, and n_j enters N
        R = outer(nj, dj) + o[j] * eye                                # d(o_j n_j) / d n_j
        Rt = R.transpose(1, 0, 2)
        grad = kappa_gradient(wL * matvec3(Rt, u) + (alpha[j] * along[j] + residual[j]) * dq
                              - (alpha[j] * along[j]) * dj, 2 * wL * matvec3(Rt, dq))
        nx = (nj * x).sum(axis=0)
        Jn[:, :, j] = matmul3(Minv, alpha[j] * (R - nx * eye - outer(nj, x)) - outer(x, grad))
        # plane weights alpha_j (dq, and so |dq|^2, does not depend on them)
        grad_alpha = -((along[j] - o[j]) * along[j]) * inv_dq2
        Ja[:, j] = matvec3(Minv, (o[j] - nx) * nj - grad_alpha * x)
    # alpha_i = omega_i / sum omega: d alpha_i / d omega_j = (delta_ij - alpha_i) / sum omega
    mean_Ja = (Ja * alpha[None]).sum(axis=1)
    scale = np.where(weight_sum > 0, 1.0 / np.where(weight_sum > 0, weight_sum, 1.0), 0.0)
    Jw = (Ja - mean_Ja[:, None]) * scale
    return Jp, Jn, Jw


class SimplexPointsJacobian:
    """The Jacobian J of V -> simplex_points(V, topology, method, w) at V, and its transpose.

    Columns of vertices not in ``free`` (N,) bool are zero (boundary vertices stay fixed).
    :meth:`apply` maps (N, 3) to (S, 3), :meth:`transpose` (S, 3) to (N, 3); loose simplex
    rows are zero. F(V) is computed on the way (:attr:`value`, equal to simplex_points).

    Tangent planes: F_t depends on its corners' positions, their angle-weighted normals
    (eq. 21) and incident areas (eq. 22), which depend on the corners' 1-rings. J is
    applied as that chain: triangle geometry -> vertex sums -> normalisation -> the
    per-face derivative of the 3x3 solve (:func:`face_jacobian`, stored, 7L x 3 per face).
    """

    def __init__(self, V, topology, method=TANGENT_PLANES, w=DEFAULT_W, free=None):
        check_method(method, w)
        self.topology = topology
        self.method = method
        self.free = np.ones(topology.n_vertices, dtype=bool) if free is None else free
        Vt = np.ascontiguousarray(V.T)
        self.corners = np.ascontiguousarray(topology.triangles.T)                # (3, T)
        groups = ((topology.triangle_vertex, topology.triangles), (topology.midpoint_vertex, topology.boundary_edges))
        self.groups = [(target, np.ascontiguousarray(face.T)) for target, face in groups if face.size]
        if method == CENTER_OF_MASS:
            return
        self.normals, self.area = vertex_normals(Vt, topology.triangles, topology.n_vertices)
        self.setup_triangles(Vt)
        self.faces = []
        for _, corners in self.groups:
            points, normals = np.take(Vt, corners, axis=1), np.take(self.normals, corners, axis=1)
            weights = np.take(self.area, corners)
            L, f = corners.shape
            Jp, Jn, Jw = np.empty((3, 3, L, f)), np.empty((3, 3, L, f)), np.empty((3, L, f))
            for block in chunks(f):  # per-face work in cache-sized blocks, as the solver does
                Jp[..., block], Jn[..., block], Jw[..., block] = face_jacobian(
                    points[..., block], normals[..., block], weights[:, block], w)
            # one contiguous block per corner: the products below read each row once, in order
            self.faces.append([(np.ascontiguousarray(Jp[:, :, j]), np.ascontiguousarray(Jn[:, :, j]),
                                np.ascontiguousarray(Jw[:, j])) for j in range(corners.shape[0])])

    def setup_triangles(self, Vt):
        """Per-triangle quantities of eq. 21 (normals) and 22 (areas) needed by the chain rule."""
        p = np.take(Vt, self.corners, axis=1)                                   # (3, 3, T)
        self.edges = np.stack([p[:, 1] - p[:, 0], p[:, 2] - p[:, 1], p[:, 0] - p[:, 2]], axis=1)
        e = self.edges
        c = cross(e[:, 2], e[:, 0])
        self.double_area = np.sqrt(dot(c, c))
        positive = self.double_area > 0
        self.inv_double_area = np.where(positive, 1.0 / np.where(positive, self.double_area, 1.0), 0.0)
        self.face_normal = c * self.inv_double_area
        # corner k: leaving edge e_k, entering e_{k-1}; angle atan2(|c|, -e_k . e_{k-1}) (eq. 21)
        self.cosine_term = np.stack([-dot(e[:, k], e[:, k - 1]) for k in range(3)])      # (3, T)
        self.angle = np.arctan2(self.double_area[None], self.cosine_term)
        denominator = self.cosine_term ** 2 + self.double_area[None] ** 2          # |e_k|^2 |e_{k-1}|^2
        self.inv_denominator = np.where(denominator > 0, 1.0 / np.where(denominator > 0, denominator, 1.0), 0.0)
        weighted = np.zeros((3, self.topology.n_vertices))
        flat = self.corners.ravel()
        for a in range(3):  # the unnormalised vertex normal m = sum angle * face normal (its length)
            weighted[a] = np.bincount(flat, weights=(self.angle * self.face_normal[a][None]).ravel(),
                                      minlength=self.topology.n_vertices)
        length = np.sqrt(dot(weighted, weighted))
        self.inv_length = np.where(length > 0, 1.0 / np.where(length > 0, length, 1.0), 0.0)

    # --- forward (J v) ---------------------------------------------------------------------

    def normal_tangents(self, vt):
        """(dn (3, N), d area (N,)) for a position change vt (3, N): eqs. 21-22 differentiated."""
        T = self.corners.shape[1]
        dm = np.empty((3, 3, T))                                  # (component, corner, triangle)
        d_area = np.empty(T)
        for block in chunks(T):  # per-triangle work in cache-sized blocks
            e, f = self.edges[..., block], self.face_normal[:, block]
            g = [np.take(vt, self.corners[k, block], axis=1) for k in range(3)]
            de = (g[1] - g[0], g[2] - g[1], g[0] - g[2])
            dc = cross(de[2], e[:, 0]) + cross(e[:, 2], de[0])
            da = dot(f, dc)                                       # d|c|
            df = (dc - f * da) * self.inv_double_area[block]
            for k in range(3):
                d_cos = -(dot(de[k], e[:, k - 1]) + dot(e[:, k], de[k - 1]))
                d_angle = (self.cosine_term[k, block] * da - self.double_area[block] * d_cos) \
                    * self.inv_denominator[k, block]
                dm[:, k, block] = d_angle * f + self.angle[k, block] * df
            d_area[block] = da
        N = self.topology.n_vertices
        flat = self.corners.ravel()
        dm_vertex = np.stack([np.bincount(flat, weights=dm[a].ravel(), minlength=N) for a in range(3)])
        n = self.normals
        dn = (dm_vertex - n * dot(n, dm_vertex)) * self.inv_length
        d_vertex_area = 0.5 * np.bincount(flat, weights=np.tile(d_area, 3), minlength=N)
        return dn, d_vertex_area

    def apply(self, v):
        """J v: (N, 3) position change -> (S, 3) simplex position change."""
        return self.apply_columns(np.ascontiguousarray(v.T)).T

    def transpose(self, u):
        """J^T u: (S, 3) -> (N, 3), the adjoint of :meth:`apply` (zero at fixed vertices)."""
        return self.transpose_columns(np.ascontiguousarray(u.T)).T

    def apply_columns(self, vt):
        """J v with vectors stored components first: (3, N) -> (3, S)."""
        vt = vt * self.free
        top = self.topology
        out = np.zeros((3, top.n_simplex_vertices))
        out[:, top.corner_vertex] = gather(vt, top.boundary_vertices)
        if self.method == CENTER_OF_MASS:
            for target, corners in self.groups:
                out[:, target] = np.take(vt, corners, axis=1).mean(axis=1)
            return out
        dn, d_area = self.normal_tangents(vt)
        state = np.concatenate([vt, dn, d_area[None]])           # (7, N): what a face's solve reads
        for (target, corners), per_corner in zip(self.groups, self.faces):
            dq = np.zeros((3, corners.shape[1]))
            for block in chunks(corners.shape[1]):
                for j, (Jp, Jn, Jw) in enumerate(per_corner):
                    z = np.take(state, corners[j, block], axis=1)
                    dq[:, block] += matvec3(Jp[..., block], z[:3])
                    dq[:, block] += matvec3(Jn[..., block], z[3:6])
                    dq[:, block] += Jw[:, block] * z[6]
            out[:, target] = dq
        return out

    # --- transpose (J^T u) -----------------------------------------------------------------

    def transpose_columns(self, ut):
        """J^T u with vectors stored components first: (3, S) -> (3, N).

        Every contribution is collected per corner first and summed into vertices by one
        bincount per component at the end (two scatters in all, not one per corner).
        """
        top = self.topology
        N = top.n_vertices
        index, position = [top.boundary_vertices], [gather(ut, top.corner_vertex)]
        if self.method == CENTER_OF_MASS:
            for target, corners in self.groups:
                uf = gather(ut, target) / corners.shape[0]
                index += list(corners)
                position += [uf] * corners.shape[0]
            return scatter(np.concatenate(position, axis=1), np.concatenate(index), N) * self.free
        face_index, normal_area = [], []
        for (target, corners), per_corner in zip(self.groups, self.faces):
            uf = gather(ut, target)
            for j, (Jp, Jn, Jw) in enumerate(per_corner):
                face_index.append(corners[j])
                bar_p, bar_na = np.empty((3, corners.shape[1])), np.empty((4, corners.shape[1]))
                for block in chunks(corners.shape[1]):
                    ub = uf[:, block]
                    bar_p[:, block] = rmatvec3(Jp[..., block], ub)
                    bar_na[:3, block] = rmatvec3(Jn[..., block], ub)
                    bar_na[3, block] = dot(Jw[:, block], ub)
                position.append(bar_p)
                normal_area.append(bar_na)
        face_index = np.concatenate(face_index)
        bar = scatter(np.concatenate(normal_area, axis=1), face_index, N)      # (4, N): normal and area adjoints
        index += [face_index, self.corners.ravel()]
        position += [self.normal_adjoint(bar[:3], bar[3])]
        return scatter(np.concatenate(position, axis=1), np.concatenate(index), N) * self.free

    def normal_adjoint(self, n_bar, area_bar):
        """(3, 3T) position adjoints at the triangle corners (corner-major, as corners.ravel()).

        The transpose of :meth:`normal_tangents`, from normal adjoints (3, N) and area adjoints (N,).
        """
        n = self.normals
        m_bar = (n_bar - n * dot(n, n_bar)) * self.inv_length
        T = self.corners.shape[1]
        out = np.empty((3, 3, T))
        for block in chunks(T):  # per-triangle work in cache-sized blocks
            e, f = self.edges[..., block], self.face_normal[:, block]
            m_k = [np.take(m_bar, self.corners[k, block], axis=1) for k in range(3)]
            f_bar = np.zeros_like(f)
            area = 0.5 * np.take(area_bar, self.corners[:, block]).sum(axis=0)   # d vertex area = d|c| / 2
            e_bar = np.zeros_like(e)
            for k in range(3):
                inv_denominator = self.inv_denominator[k, block]
                angle_bar = dot(m_k[k], f)
                f_bar += self.angle[k, block] * m_k[k]
                area += angle_bar * self.cosine_term[k, block] * inv_denominator
                cos_bar = -angle_bar * self.double_area[block] * inv_denominator
                e_bar[:, k] -= cos_bar * e[:, k - 1]                 # d cos = -(de_k . e_{k-1} + e_k . de_{k-1})
                e_bar[:, k - 1] -= cos_bar * e[:, k]
            c_bar = (f_bar - f * dot(f, f_bar)) * self.inv_double_area[block] + area * f
            e_bar[:, 2] += cross(e[:, 0], c_bar)                     # dc = de_2 x e_0 + e_2 x de_0
            e_bar[:, 0] += cross(c_bar, e[:, 2])
            out[:, 0, block] = e_bar[:, 2] - e_bar[:, 0]
            out[:, 1, block] = e_bar[:, 0] - e_bar[:, 1]
            out[:, 2, block] = e_bar[:, 1] - e_bar[:, 2]
        return out.reshape(3, 3 * T)


def scatter(values, index, n):
    """(c, n) sums of (c, k) ``values`` into columns ``index`` (k,), one bincount per row."""
    return np.stack([np.bincount(index, weights=row, minlength=n) for row in values])


# --------------------------------------------------------------------------------------------
# Gauss-Newton for the triangulation whose simplex mesh is P
# --------------------------------------------------------------------------------------------

def residual_rows(topology):
    """(k,) the simplex vertices whose positions F determines: triangle vertices and midpoints.

    Boundary corners are left out (a corner is its boundary vertex, exact by construction)
    and so are loose simplex vertices (no face, no position to match).
    """
    return np.concatenate([topology.triangle_vertex, topology.midpoint_vertex])


def free_vertices(topology):
    """(N,) bool: the triangulation vertices refinement may move (not on a boundary)."""
    free = np.ones(topology.n_vertices, dtype=bool)
    free[topology.boundary_vertices] = False
    return free


def rms(residual):
    """Root mean square length of (k, 3) residual vectors."""
    return float(np.sqrt(np.mean(np.sum(residual * residual, axis=1)))) if residual.size else 0.0


def diagonal(points):
    """Bounding-box diagonal of (k, 3) points (the unit of every tolerance here)."""
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0))) if len(points) else 0.0


def cgls(apply, transpose, r, iterations):
    """Approximate least-squares solution d of min |J d - r|, started at d = 0.

    apply(d) = J d, transpose(u) = J^T u, on arrays of any one layout (here (3, n)). Conjugate gradients on J^T J d = J^T r: each
    iterate lowers |J d - r| and the first is along J^T r, the steepest descent
    direction of E, so every iterate is a descent direction of E (for E's linearisation);
    few iterations leave alone the directions J hardly sees (a regulariser).
    """
    s = transpose(r)
    d = np.zeros_like(s)
    p = s.copy()
    gamma = float(np.sum(s * s))
    if not gamma > 0:
        return d
    res = r.copy()
    for _ in range(iterations):
        q = apply(p)
        qq = float(np.sum(q * q))
        if not (np.isfinite(qq) and qq > 0):
            break
        step = gamma / qq
        d += step * p
        res -= step * q
        s = transpose(res)
        gamma_next = float(np.sum(s * s))
        if not gamma_next > 1e-30 * gamma:
            break
        p = s + (gamma_next / gamma) * p
        gamma = gamma_next
    return d


def on_rows(J, rows):
    """(apply, transpose) of J restricted to the residual rows, components first: (3, N) -> (3, k) and back."""
    S = J.topology.n_simplex_vertices
    if rows.size == S and (rows == np.arange(S)).all():   # a closed mesh: every simplex vertex is a row
        return J.apply_columns, J.transpose_columns
    full = np.zeros((3, S))

    def transpose(u):
        full[:, rows] = u
        return J.transpose_columns(full)

    return (lambda d: np.take(J.apply_columns(d), rows, axis=1)), transpose


def accept_step(V, d, evaluate, current):
    """Backtracking: the first of V + d, V + d/2, … whose residual is finite and below ``current``.

    evaluate(V) -> (residual (k, 3), sum of squares). Returns (V, residual, sum) of the
    accepted point, or None when no step length up to 2^-MAX_HALVINGS lowers it.
    """
    t = 1.0
    for _ in range(MAX_HALVINGS + 1):
        candidate = V + t * d
        if np.isfinite(candidate).all():
            residual, square = evaluate(candidate)
            if np.isfinite(square) and square < current:
                return candidate, residual, square
        t *= 0.5
    return None


def refine_triangulation(P, topology, V0=None, iterations=DEFAULT_REFINE, tolerance=None,
                         method=TANGENT_PLANES, w=DEFAULT_W, sharpen=DEFAULT_SHARPEN, inner=DEFAULT_INNER):
    """The triangulation (N, 3) whose simplex mesh is P (S, 3): least squares |F(V) - P|.

    V0: start, default the paper's pass triangulation_points(P, topology, method, w, sharpen).
    iterations: at most this many Gauss-Newton steps; tolerance: stop once the RMS residual
    is at most ``tolerance`` times the bounding-box diagonal of the simplex vertices matched
    (:func:`residual_rows`).
    inner: CGLS iterations per step. Boundary vertices are set to their corners and fixed.
    Returns (V (N, 3), history): history[k] the RMS residual |F(V) - P| (model units) after
    k accepted steps, never increasing; it stops early when no step length lowers it.
    """
    check_method(method, w)
    rows = residual_rows(topology)
    P = check_points(P, topology.n_simplex_vertices, "simplex")
    target = P[rows]
    if V0 is None:
        V = triangulation_points(P, topology, method, w, sharpen)
    else:  # a copy: the boundary is written below
        V = np.array(check_points(V0, topology.n_vertices, "vertices")[:topology.n_vertices])
    V[topology.boundary_vertices] = P[topology.corner_vertex]     # exact: a boundary vertex is its corner
    free = free_vertices(topology)

    def evaluate(X):
        residual = target - simplex_points(X, topology, method, w)[rows]
        return residual, float(np.sum(residual * residual))

    residual, square = evaluate(V)
    history = [rms(residual)]
    goal = None if tolerance is None else tolerance * diagonal(target)

    for _ in range(int(iterations)):
        if goal is not None and history[-1] <= goal:
            break
        apply, transpose = on_rows(SimplexPointsJacobian(V, topology, method, w, free), rows)
        d = cgls(apply, transpose, np.ascontiguousarray(residual.T), inner).T
        step = accept_step(V, d, evaluate, square)
        if step is None:
            break
        V, residual, square = step
        history.append(rms(residual))
    return V, history


# --------------------------------------------------------------------------------------------
# Anderson acceleration for a simplex mesh whose triangulation is V
# --------------------------------------------------------------------------------------------

def refine_simplex(V, topology, P0=None, iterations=DEFAULT_REFINE, tolerance=None,
                   method=TANGENT_PLANES, w=DEFAULT_W, sharpen=DEFAULT_SHARPEN, window=DEFAULT_WINDOW):
    """A simplex mesh P (S, 3) with triangulation_points(P) = V (N, 3), as P = F(U).

    Solves R(U) = G(F(U)) = V (F, G: simplex_points, triangulation_points with these
    options) by Anderson acceleration (type II, ``window`` past steps) of U <- U + (V - R(U)),
    starting at U = V (P0 = F(V), the paper's pass; give P0 only if it is F(V)).
    A step is kept only if the residual |G(P) - V| is finite and lower; otherwise the
    history is dropped and the plain step is halved until it is; if none is, it stops.
    iterations, tolerance: as :func:`refine_triangulation` (tolerance against V's diagonal).
    Returns (P (S, 3), history of RMS |G(P) - V|, never increasing).
    """
    check_method(method, w)
    V = check_points(V, topology.n_vertices, "vertices")[:topology.n_vertices]

    def evaluate(U):
        P = simplex_points(U, topology, method, w)
        residual = V - triangulation_points(P, topology, method, w, sharpen)
        return P, residual, float(np.sum(residual * residual))

    U = V.copy()
    if P0 is None:
        P, residual, square = evaluate(U)
    else:
        P = np.array(P0, dtype=np.float64)
        residual = V - triangulation_points(P, topology, method, w, sharpen)
        square = float(np.sum(residual * residual))
    history = [rms(residual)]
    goal = None if tolerance is None else tolerance * diagonal(V)
    past_U, past_residual = [], []                      # Anderson's memory (flattened)

    for _ in range(int(iterations)):
        if goal is not None and history[-1] <= goal:
            break
        candidate = U + residual
        accelerated = bool(past_U)
        if accelerated:
            # Type II: the combination of past steps that minimises the linearised residual.
            dU = np.stack([U.ravel() - x for x in past_U], axis=1)
            dR = np.stack([residual.ravel() - x for x in past_residual], axis=1)
            gamma = np.linalg.lstsq(dR, residual.ravel(), rcond=None)[0]
            candidate = candidate - ((dU + dR) @ gamma).reshape(U.shape)
        past_U = (past_U + [U.ravel()])[-window:]
        past_residual = (past_residual + [residual.ravel()])[-window:]
        accepted = None
        if np.isfinite(candidate).all():
            trial = evaluate(candidate)
            if np.isfinite(trial[2]) and trial[2] < square:
                accepted = candidate, trial
        if accepted is None:  # the accelerated step failed: forget the history, damp the plain step
            past_U, past_residual = [], []
            t = 1.0 if accelerated else 0.5           # without history the full plain step was the candidate
            for _ in range(MAX_HALVINGS + 1):
                trial_U = U + t * residual
                trial = evaluate(trial_U)
                if np.isfinite(trial[2]) and trial[2] < square:
                    accepted = trial_U, trial
                    break
                t *= 0.5
        if accepted is None:
            break
        U, (P, residual, square) = accepted
        history.append(rms(residual))
    return P, history
