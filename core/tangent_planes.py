# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The point nearest to a set of tangent planes and points (paper eqs. 6-20), batched.

For each face with corner points p_i (L of them), unit normals n_i and plane weights
alpha_i (summing to 1), the dual vertex q minimises

    D(q) = sum_i alpha_i ((q - p_i) . n_i)^2 + beta * sum_i |q - p_i|^2       (eq. 6)

Writing kappa = L * beta (the total weight of the points against the planes' 1) and
c the face centroid, the minimiser solves the 3x3 SPD system

    (sum_i alpha_i n_i n_i^T + kappa I) (q - c) = sum_i alpha_i ((p_i - c) . n_i) n_i

so |q - c| <= max_i |p_i - c| / kappa: a lower bound on kappa bounds how far q can
stray from its face.

Choice of w (eq. 15). On a sphere each (p_i - c) . n_i is twice the sagitta of c for
any regular L-gon, so q_bar = c + (1/2) mean_i[((p_i - c) . n_i) n_i] is exact to
second order: w = 1/(2L), scale-invariant. The public ``w`` is the paper's w for
triangles (default 1/6); an L-gon uses w * 3 / L, the same curvature compensation.

Choice of beta (eq. 19). In kappa form eq. 19 reads kappa = -(T . dq) / |dq|^2 with
dq = q_bar - c, and equals 1 on a sphere. Taken literally it fails where the surface
is flat or folded: |dq| -> 0 makes it 0/0, and at creases, noise or saddle-like
faces T and dq disagree, giving kappa <= 0 (D is then not convex and q runs to the
far intersection of nearly parallel planes: on rocker-arm.obj one vertex lands 7
bounding-box diagonals away) or kappa ~ 0 (the same, barely damped). Those few
faces are where the literal method's maximum error exceeds center of mass. We keep
eq. 19 where it is meaningful and clamp kappa to within a factor 2 of the sphere
value, [1/2, 2]; where |dq| vanishes we use the sphere value 1. This keeps the
solve SPD, the output finite and |q - c| <= max |p_i - c| / KAPPA_MIN = 2 radii.
"""

import functools
import operator

import numpy as np

from .geometry import chunks, normalize, working_dtype

DEFAULT_W = 1.0 / 6.0
DEFAULT_SHARPEN = 2.0 / 3.0
KAPPA_MIN = 0.5
KAPPA_MAX = 2.0


def tangent_plane_points(positions, normals, weights, corners, w=DEFAULT_W,
                         kappa_range=(KAPPA_MIN, KAPPA_MAX), neighbour_means=None, sharpen=DEFAULT_SHARPEN,
                         out=None, corner_positions=None):
    """Dual vertices (3, f) of f faces with L corners each; see :func:`solve_faces`.

    positions, normals: (3, n) per vertex of the faces' mesh (normals unit or zero);
    weights: (n,) raw plane weights, normalised per face into alpha (eq. 22 or 23);
    corners: (L, f) vertex ids of each face. neighbour_means: optional (3, f), each
    face's neighbours' mean centroid; with it the point term's center moves by
    :func:`tangential_sharpening` (factor ``sharpen``), the face normal being the
    alpha-weighted mean of its corner normals.
    Corners are gathered block by block (no (3, L, f) array built here); the result
    goes into ``out`` (3, f) when given, else into a new array of the precision of
    ``positions`` (float32 or float64, :func:`.geometry.working_dtype`; give normals and
    weights in it too, or numpy widens each block). corner_positions: optional (3, L, f), the
    caller's ``positions[:, corners]`` when it has gathered them already (then not gathered again).
    """
    f = corners.shape[1]
    out = np.empty((3, f), working_dtype(positions)) if out is None else out
    for block in chunks(f):
        # one contiguous intp copy of the block's ids: np.take makes one of any other index, per call
        idx = np.ascontiguousarray(corners[:, block], dtype=np.intp)
        points = np.take(positions, idx, axis=1) if corner_positions is None else corner_positions[:, :, block]
        corner_normals = np.take(normals, idx, axis=1)
        alpha = normalized_weights(np.take(weights, idx))
        means = None if neighbour_means is None else neighbour_means[:, block]
        solve_faces(points, corner_normals, alpha, w, kappa_range, means, sharpen, out=out[:, block])
    return out


def solve_faces(points, normals, alpha, w, kappa_range, neighbour_means=None, sharpen=DEFAULT_SHARPEN, out=None):
    """Dual vertices of f faces with L corners each (eq. 6 with beta from eq. 19).

    points, normals: (3, L, f) components first, faces last: corner positions and unit
        normals (a zero normal ignores that plane).
    alpha: (L, f) plane weights summing to 1 per face. w: the paper's w for triangles.
    neighbour_means: optional (3, f); with it the point term's center moves from the
        centroid by :func:`tangential_sharpening` (factor ``sharpen``, face normal the
        alpha-weighted mean of the corner normals); the bound on |q - c| grows by that.
    Returns (3, f) in the precision of the inputs (float32 only if all are), always finite,
    written into ``out`` when given. The system is well conditioned in any precision: its
    eigenvalues lie in [kappa, 1 + kappa] with kappa >= KAPPA_MIN, so float32 solves err
    by a few float32 roundings of |q - c| and of the centroid.

    Written as a few hundred operations on contiguous (f,) rows (loops run over the 3
    components and L corners only): numpy is memory-bound here, and this touches each
    input once instead of building (3, L, f) temporaries.
    """
    L = points.shape[1]
    dims, corners = range(3), range(L)
    if points.dtype == np.float32:
        # Relative to the first corner: differences of a face's nearby float32 coordinates are
        # exact (Sterbenz), so p_i - c errs by ulp(edge), not ulp(|p|). The sagittas (p_i - c) . n_i
        # cancel in eq. 19's kappa; with the plain centroid a noisy face's float32 kappa erred by
        # 1e-3 and its point by 1e-6 of the diagonal (tests/core/test_float32_path.py).
        offset = [[points[k, i] - points[k, 0] for i in corners[1:]] for k in dims]   # p_i - p_0, i > 0
        mean_offset = [total(offset[k]) * (1.0 / L) for k in dims]
        c = [points[k, 0] + mean_offset[k] for k in dims]
        d = [[-mean_offset[k]] + [o - mean_offset[k] for o in offset[k]] for k in dims]   # p_i - c
    else:
        c = [total(points[k, i] for i in corners) * (1.0 / L) for k in dims]
        d = [[points[k, i] - c[k] for i in corners] for k in dims]              # p_i - c
    n = normals
    o = [d[0][i] * n[0, i] + d[1][i] * n[1, i] + d[2][i] * n[2, i] for i in corners]
    wL = w * 3.0 / L
    dq = [wL * total(o[i] * n[k, i] for i in corners) for k in dims]            # eq. 15: q_bar - c
    along = [dq[0] * n[0, i] + dq[1] * n[1, i] + dq[2] * n[2, i] for i in corners]
    weighted_residual = [alpha[i] * (along[i] - o[i]) for i in corners]         # alpha_i A_i . q_bar
    # T . dq with T of eq. 20 (sum of weighted residuals times normals) is sum_i residual_i (n_i . dq).
    T_dq = total(weighted_residual[i] * along[i] for i in corners)
    dq2 = dq[0] * dq[0] + dq[1] * dq[1] + dq[2] * dq[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = -T_dq / dq2                                                     # L * eq. 19
    kappa = np.clip(np.where(dq2 > 0, kappa, 1.0), *kappa_range)
    an = [[alpha[i] * n[k, i] for i in corners] for k in dims]
    g = [total(an[k][i] * o[i] for i in corners) for k in dims]
    if neighbour_means is not None:
        face_normal = normalize(np.stack([total(an[k]) for k in dims]))
        shift = tangential_sharpening(np.stack(c), face_normal, neighbour_means, sharpen)
        g = [g[k] + kappa * shift[k] for k in dims]
    M = [total(an[a][i] * n[b, i] for i in corners) for a, b in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))]
    M[0] += kappa
    M[3] += kappa
    M[5] += kappa
    x = solve_spd3(M, g)
    out = np.empty((3, c[0].size), c[0].dtype) if out is None else out
    for k in dims:
        np.add(c[k], x[k], out=out[k])
    return out


def total(terms):
    """The sum of arrays without the extra pass of ``sum`` (which starts from 0)."""
    return functools.reduce(operator.add, terms)


def solve_spd3(M, g):
    """Solve symmetric positive definite 3x3 systems in closed form (adjugate / determinant).

    M: the six entries (m00, m01, m02, m11, m12, m22), each (f,). g: 3 rows (f,). Returns 3 rows.
    """
    m00, m01, m02, m11, m12, m22 = M
    a00 = m11 * m22 - m12 * m12
    a01 = m02 * m12 - m01 * m22
    a02 = m01 * m12 - m02 * m11
    a11 = m00 * m22 - m02 * m02
    a12 = m01 * m02 - m00 * m12
    a22 = m00 * m11 - m01 * m01
    inv_det = 1.0 / (m00 * a00 + m01 * a01 + m02 * a02)
    g0, g1, g2 = g
    return [(a00 * g0 + a01 * g1 + a02 * g2) * inv_det,
            (a01 * g0 + a11 * g1 + a12 * g2) * inv_det,
            (a02 * g0 + a12 * g1 + a22 * g2) * inv_det]


def normalized_weights(raw):
    """(L, f) non-negative weights -> columns summing to 1 (uniform where a column sums to 0)."""
    column_sum = raw.sum(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = raw / column_sum
    # the uniform weights only where needed (rarely): one (L, f) pass less than np.where, same values
    unset = ~(column_sum > 0)
    if unset.any():
        alpha[:, unset] = 1.0 / raw.shape[0]
    return alpha


def tangential_sharpening(centroids, normals, neighbour_means, sharpen=DEFAULT_SHARPEN):
    """Tangential correction (3, f) of f face centroids for the simplex -> triangulation step.

    Beyond the paper. A round trip places each triangulation vertex at the centroid of
    its ring of triangle centers, which tangentially is V + (2/3) Lap(V) with Lap the
    umbrella Laplacian (x_j minus the mean of its neighbours): the cycle is a Laplacian
    smoothing, and on irregular fans it slides vertices by edge lengths, which the
    tangent planes (normal direction only) cannot undo. Inverting it to first order
    gives V ~ c + (2/3) Lap(c), computable from the faces' centroids ``c``.

    Per cycle a tangential mode of Laplacian eigenvalue l in [0, 2] is then scaled by
    (1 - 2l/3)(1 + s l); s = 2/3 is the largest s for which that never exceeds 1, so
    repeated cycles stay contractive. Only the tangential part is used (projected out
    along ``normals``), the normal part being the planes' job.

    centroids, normals (unit or zero), neighbour_means: (3, f), the last the mean
    centroid of each face's neighbours (the faces of the vertex's edge neighbours).
    """
    laplacian = centroids - neighbour_means
    return sharpen * (laplacian - (laplacian * normals).sum(axis=0) * normals)
