# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Simplex angle, metric parameters and circle radius (paper eqs. 2-5, Delingette 1999).

For simplex vertex p with neighbours N1, N2, N3 (counter-clockwise): C, r the circle
through the neighbours, N its plane's unit normal, h the projection of p on that
plane, H = (p - h) . N the signed height, d = |C - h|.

Sign convention. Eq. (2) as printed gives rho ~ 0 for a vertex just above its
neighbours' plane but rho ~ pi just below it, and disagrees with eq. (5). We use the
convention that makes (2) continuous and consistent with (4)-(5): sin(rho) has the
sign of H. Then tan(rho) = 2 r H / (r^2 - d^2 - H^2), i.e.

    rho = atan2(2 r H, r^2 - d^2 - H^2)

which needs no circumsphere (R is infinite for a flat vertex) and inverts exactly to
eq. (5)'s L(r, d, rho) = H.
"""

from dataclasses import dataclass

import numpy as np

from .geometry import chunks, cross, dot, norm


@dataclass(frozen=True)
class SimplexGeometry:
    """Per-vertex simplex quantities (S vertices; NaN rows where a vertex has no 3 neighbours).

    angle: (S,) simplex angle rho in [-pi, pi]. metric: (S, 3) epsilon_1..3, summing to 1.
    radius: (S,) r. normal: (S, 3) N. center: (S, 3) C. height: (S,) H. distance: (S,) d.
    """

    angle: np.ndarray
    metric: np.ndarray
    radius: np.ndarray
    normal: np.ndarray
    center: np.ndarray
    height: np.ndarray
    distance: np.ndarray

    @property
    def mean_curvature(self):
        """|sin rho| / r (S,): Delingette's mean-curvature estimate, in 1 / length units."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.abs(np.sin(self.angle)) / self.radius


def simplex_geometry(points, neighbours):
    """Compute :class:`SimplexGeometry` of points (S, 3) with neighbour indices (S, 3), -1 = none.

    Computed block by block (components first), so temporaries stay in cache.
    """
    S = points.shape[0]
    Pt = np.ascontiguousarray(points.T)
    scalars = {key: np.full(S, np.nan) for key in ("angle", "radius", "height", "distance")}
    vectors = {key: np.full((3, S), np.nan) for key in ("metric", "normal", "center")}
    rows = np.flatnonzero(neighbours[:, 0] >= 0)
    ring = np.ascontiguousarray(neighbours[rows].T)                    # (3, s)
    every = rows.size == S  # then blocks are slices, much cheaper to scatter into than index arrays
    for block in chunks(rows.size):
        target = block if every else rows[block]
        values = vertex_simplex_geometry(Pt[:, target], np.take(Pt, ring[:, block], axis=1))
        for key, value in values.items():
            if key in scalars:
                scalars[key][target] = value
            else:
                vectors[key][:, target] = value
    return SimplexGeometry(metric=vectors["metric"].T, normal=vectors["normal"].T, center=vectors["center"].T,
                           **scalars)


def simplex_attribute_values(points, neighbours, n_rows=None):
    """The written subset of :func:`simplex_geometry`: angle (P,), metric (P, 3), radius (P,), float32.

    points (S, 3), neighbours (S, 3) as there; P = ``n_rows`` (default S) rows, rows past S
    and rows without 3 neighbours are 0 (as ``np.nan_to_num`` of the NaN rows would give).
    Values are those of :func:`simplex_geometry` to float64 rounding (see
    :func:`vertex_simplex_attributes`; float32 points are computed in float64 too), rounded
    once to float32 (Blender stores these attributes as float32). Written straight from each
    block into the three outputs instead of seven NaN-filled float64 arrays padded and cast
    afterwards.
    """
    S = points.shape[0]
    P = S if n_rows is None else int(n_rows)
    Pt = np.ascontiguousarray(points.T)
    angle = np.zeros(P, dtype=np.float32)
    metric = np.zeros((P, 3), dtype=np.float32)
    radius = np.zeros(P, dtype=np.float32)
    has = neighbours[:, 0] >= 0
    every = bool(has.all())   # (a closed mesh) then no (S,) int64 row list is built: 0.2 instead of 1 ms at S = 327,680
    rows = None if every else np.flatnonzero(has)
    del has
    # every row: a view, no (3, S) copy (2 x 46 MiB at 2 million points, the conversion's peak)
    ring = neighbours.T if every else np.ascontiguousarray(neighbours[rows].T)   # (3, s)
    # float32 points (the operators' path) are gathered as float32 and computed in float64 block
    # by block: exactly the float64 values of the stored positions. In float32 this took 0.55x
    # the time, but the Gram matrix cancels at thin neighbour triangles (on a noisy icosphere the
    # angle erred by 1.6e-2 rad, the metric by 1e-3) and even regular rows lost ~10 float32 steps.
    wide = np.float64
    for block in chunks(S if every else rows.size):
        target = block if every else rows[block]
        angle[target], radius[target], (metric[target, 0], metric[target, 1], metric[target, 2]) = \
            vertex_simplex_attributes(Pt[:, target].astype(wide, copy=False),
                                      np.take(Pt, ring[:, block], axis=1).astype(wide, copy=False))
    # np.nan_to_num in float64 then float32 is NaN -> 0 (an infinity stays one, the largest
    # float64 overflowing float32): one pass over the outputs instead of three per block.
    for values in (angle, metric, radius):
        np.copyto(values, 0.0, where=np.isnan(values))
    return angle, metric, radius


def vertex_simplex_attributes(p, neighbours):
    """(angle (s,), radius (s,), metric (3 rows (s,))) of s vertices, as :func:`vertex_simplex_geometry`, in fewer passes.

    Everything in the neighbours' plane is written in the basis (ab, ac) with a the first
    neighbour: the projection h - a = e2 ab + e3 ac (eq. 3, Cramer on the dot products),
    the circumcenter C - a = c2 ab + c3 ac with (C - a) . ab = |ab|^2 / 2 and
    (C - a) . ac = |ac|^2 / 2, so r^2 and d^2 = |C - h|^2 are quadratic forms in the
    Gram matrix (d00, d01, d11), and H = (ap . n) / |n|: no normal, center or foot built.
    Degenerate neighbour triangles (n = 0) give NaN or inf, as there.

    Each value is the same floating-point expression as in the plain form (noted per line),
    evaluated into a few (s,) scratch rows reused in place instead of a new array per
    operation: 0.85x the time per block, the results bit for bit the same.
    """
    s, dtype = p.shape[1], np.result_type(p, neighbours)               # float64 from simplex_attribute_values
    a = neighbours[:, 0]
    edges = np.empty((3, 3, s), dtype)                                  # (component, [ab, ac, ap], s)
    np.subtract(neighbours[:, 1:], a[:, None], out=edges[:, :2])
    np.subtract(p, a, out=edges[:, 2])
    ab, ac, ap = edges[:, 0], edges[:, 1], edges[:, 2]
    term = np.empty(s, dtype)

    def dot_into(x, y, out):                                            # x0 y0 + x1 y1 + x2 y2
        np.multiply(x[0], y[0], out=out)
        out += np.multiply(x[1], y[1], out=term)
        out += np.multiply(x[2], y[2], out=term)
        return out

    n = np.empty((3, s), dtype)                                         # ab x ac
    for i, (j, k) in enumerate(((1, 2), (2, 0), (0, 1))):               # n_i = ab_j ac_k - ab_k ac_j
        np.multiply(ab[j], ac[k], out=n[i])
        n[i] -= np.multiply(ab[k], ac[j], out=term)
    n2, d00, d01, d11, d20, d21, ap_n = rows = np.empty((7, s), dtype)
    for (x, y), out in zip(((n, n), (ab, ab), (ab, ac), (ac, ac), (ap, ab), (ap, ac), (ap, n)), rows):
        dot_into(x, y, out)
    del n, edges, rows
    with np.errstate(divide="ignore", invalid="ignore"):
        inverse = np.divide(1.0, n2, out=n2)                            # 1 / n2; n2 = d00 d11 - d01^2 (Lagrange)
        e2 = np.multiply(d11, d20)                                      # (d11 d20 - d01 d21) / n2
        e2 -= np.multiply(d01, d21, out=term)
        e2 *= inverse
        e3 = np.multiply(d00, d21)                                      # (d00 d21 - d01 d20) / n2
        e3 -= np.multiply(d01, d20, out=term)
        e3 *= inverse
        half_inverse = np.multiply(0.5, inverse, out=d20)               # d20, d21 spent from here
        c2 = np.subtract(d00, d01)                                      # d11 (d00 - d01) half_inverse
        c2 *= d11
        c2 *= half_inverse
        c3 = np.subtract(d11, d01, out=d21)                             # d00 (d11 - d01) half_inverse
        c3 *= d00
        c3 *= half_inverse
        r2 = np.multiply(c2, d00)                                       # 0.5 (c2 d00 + c3 d11)
        r2 += np.multiply(c3, d11, out=term)
        r2 *= 0.5
        H = np.sqrt(inverse, out=inverse)                               # (ap . n) sqrt(inverse)
        H *= ap_n
        u = np.subtract(c2, e2, out=c2)
        v = np.subtract(c3, e3, out=c3)
        d2 = np.multiply(u, u, out=half_inverse)                        # u u d00 + 2 u v d01 + v v d11
        d2 *= d00
        np.multiply(2.0, u, out=term)
        term *= v
        term *= d01
        d2 += term
        np.multiply(v, v, out=term)
        term *= d11
        d2 += term
        r = np.sqrt(r2)
        y = np.multiply(2.0, r, out=u)                                  # 2 r H
        y *= H
        x = np.subtract(r2, d2, out=v)                                  # r2 - d2 - H H
        x -= np.multiply(H, H, out=term)
        angle = np.arctan2(y, x)
    # the metric as three rows, written by the caller straight into its (P, 3) float32 columns (no
    # (s, 3) float64 stack in between)
    first = np.subtract(1.0, e2)                                        # 1 - e2 - e3
    first -= e3
    return angle, r, (first, e2, e3)


def vertex_simplex_geometry(p, neighbours):
    """Eqs. (2)-(3) for s vertices: p (3, s), neighbours (3, 3 neighbours, s) -> dict of rows."""
    a, b, c = neighbours[:, 0], neighbours[:, 1], neighbours[:, 2]
    ab, ac, ap = b - a, c - a, p - a
    n = cross(ab, ac)
    n2 = dot(n, n)
    N = n / np.sqrt(np.where(n2 > 0, n2, np.inf))
    d00, d01, d11 = dot(ab, ab), dot(ab, ac), dot(ac, ac)
    with np.errstate(divide="ignore", invalid="ignore"):
        C = a + (d11 * cross(n, ab) + d00 * cross(ac, n)) / (2.0 * np.where(n2 > 0, n2, np.nan))  # circumcenter
    r = norm(C - a)
    H = dot(ap, N)
    h = p - H * N
    # Barycentric coordinates of h in (a, b, c), eq. (3), by Cramer's rule on the dot products.
    d20, d21 = dot(ap, ab), dot(ap, ac)
    with np.errstate(divide="ignore", invalid="ignore"):
        e2 = (d11 * d20 - d01 * d21) / n2
        e3 = (d00 * d21 - d01 * d20) / n2
    d = norm(C - h)
    return {"angle": np.arctan2(2.0 * r * H, r * r - d * d - H * H), "metric": np.stack([1.0 - e2 - e3, e2, e3]),
            "radius": r, "normal": N, "center": C, "height": H, "distance": d}


def height_from_angle(r, d, rho):
    """Eq. (5): L(r, d, rho), the signed height of a vertex above its neighbours' plane.

    Written with sin and cos instead of tan (no chi switch, no inf at |rho| = pi/2),
    choosing of the two equivalent forms the one without cancellation.
    """
    s, c = np.sin(rho), np.cos(rho)
    root = np.sqrt(np.maximum(r * r * c * c + (r * r - d * d) * s * s, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        positive = (r * r - d * d) * s / (root + r * c)
        negative = (root - r * c) / s
    return np.where(c >= 0, positive, negative)


def rebuild_points(points, neighbours, geometry):
    """Eqs. (3)-(4): vertex positions from neighbours and (metric, angle, radius, distance).

    Returns (S, 3); rows without neighbours are NaN. The inverse of :func:`simplex_geometry`.
    """
    has = neighbours[:, 0] >= 0
    nb = points[neighbours[has]]                                       # (s, 3, 3)
    h = np.einsum("sk,ski->si", geometry.metric[has], nb)
    L = height_from_angle(geometry.radius[has], geometry.distance[has], geometry.angle[has])
    out = np.full_like(points, np.nan)
    out[has] = h + L[:, None] * geometry.normal[has]
    return out


def metric_deviation(geometry):
    """(S,) distance of (eps_1, eps_2, eps_3) from the regular (1/3, 1/3, 1/3): 0 = centered vertex."""
    return np.linalg.norm(geometry.metric - 1.0 / 3.0, axis=1)
