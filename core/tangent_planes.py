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
far intersection of nearly parallel planes) or kappa ~ 0 (the same, barely
damped). Those few faces are where the literal method's maximum error exceeds
center of mass. We keep eq. 19 where it is meaningful and clamp kappa to
[KAPPA_MIN, KAPPA_MAX]; where |dq| vanishes we use the sphere value 1. This keeps
the solve SPD, the output finite and |q - c| <= max |p_i - c| / KAPPA_MIN.
"""

import numpy as np

DEFAULT_W = 1.0 / 6.0
KAPPA_MIN = 0.5
KAPPA_MAX = 4.0


def point_weight(offset_to_centroid, normals, alpha, wL, kappa_range=(KAPPA_MIN, KAPPA_MAX)):
    """kappa = L * beta (eq. 19, clamped) for a batch of faces.

    offset_to_centroid: (f, L, 3) p_i - c. normals: (f, L, 3). alpha: (f, L). wL: w for L corners.
    Returns (f,) kappa, and (f, L) the normal offsets (p_i - c) . n_i.
    """
    o = np.einsum("fli,fli->fl", offset_to_centroid, normals)
    dq = wL * np.einsum("fl,fli->fi", o, normals)                         # q_bar - c
    residual = np.einsum("fli,fi->fl", normals, dq) - o                   # n_i . (q_bar - p_i)
    T = np.einsum("fl,fli->fi", alpha * residual, normals)
    dq2 = np.einsum("fi,fi->f", dq, dq)
    scale2 = np.einsum("fli,fli->f", offset_to_centroid, offset_to_centroid)
    meaningful = dq2 > 1e-20 * scale2
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = np.where(meaningful, -np.einsum("fi,fi->f", T, dq) / dq2, 1.0)
    return np.clip(kappa, *kappa_range), o


def solve_spd3(M, g):
    """Solve (f, 3, 3) symmetric positive definite systems M x = g (f, 3) in closed form."""
    m00, m01, m02 = M[:, 0, 0], M[:, 0, 1], M[:, 0, 2]
    m11, m12, m22 = M[:, 1, 1], M[:, 1, 2], M[:, 2, 2]
    a00 = m11 * m22 - m12 * m12
    a01 = m02 * m12 - m01 * m22
    a02 = m01 * m12 - m02 * m11
    a11 = m00 * m22 - m02 * m02
    a12 = m01 * m02 - m00 * m12
    a22 = m00 * m11 - m01 * m01
    det = m00 * a00 + m01 * a01 + m02 * a02
    g0, g1, g2 = g[:, 0], g[:, 1], g[:, 2]
    x = np.stack([a00 * g0 + a01 * g1 + a02 * g2,
                  a01 * g0 + a11 * g1 + a12 * g2,
                  a02 * g0 + a12 * g1 + a22 * g2], axis=1)
    return x / det[:, None]


def tangent_plane_points(points, normals, alpha, w=DEFAULT_W, kappa_range=(KAPPA_MIN, KAPPA_MAX),
                         center_shift=None):
    """Dual vertices of f faces with L corners each (eq. 6 with beta from eq. 19).

    points, normals: (f, L, 3) corner positions and unit (or zero: plane ignored) normals.
    alpha: (f, L) plane weights summing to 1 per face. w: the paper's w for triangles.
    center_shift: optional (f, 3) displacement of the point term's center from the
        centroid (see :func:`tangential_sharpening`); the bound on |q - c| grows by it.
    Returns (f, 3) float64, always finite.
    """
    L = points.shape[1]
    centroid = points.mean(axis=1)
    offset = points - centroid[:, None, :]
    kappa, o = point_weight(offset, normals, alpha, w * 3.0 / L, kappa_range)
    M = np.einsum("fl,fli,flj->fij", alpha, normals, normals)
    M[:, [0, 1, 2], [0, 1, 2]] += kappa[:, None]
    g = np.einsum("fl,fli->fi", alpha * o, normals)
    if center_shift is not None:
        g += kappa[:, None] * center_shift
    return centroid + solve_spd3(M, g)


def normalized_weights(raw):
    """(f, L) non-negative weights -> rows summing to 1 (uniform where a row sums to 0)."""
    total = raw.sum(axis=1, keepdims=True)
    uniform = np.full_like(raw, 1.0 / raw.shape[1])
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(total > 0, raw / total, uniform)


DEFAULT_SHARPEN = 2.0 / 3.0


def tangential_sharpening(centroids, normals, edges, sharpen=DEFAULT_SHARPEN):
    """Tangential correction (N, 3) of face centroids for the simplex -> triangulation step.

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

    centroids: (N, 3); normals: (N, 3) unit or zero; edges: (E, 2) vertex pairs.
    """
    n = centroids.shape[0]
    degree = np.bincount(edges.ravel(), minlength=n).astype(np.float64)
    neighbour_sum = np.zeros_like(centroids)
    for a, b in ((0, 1), (1, 0)):
        for k in range(3):
            neighbour_sum[:, k] += np.bincount(edges[:, a], weights=centroids[edges[:, b], k], minlength=n)
    with np.errstate(invalid="ignore", divide="ignore"):
        laplacian = np.where(degree[:, None] > 0, centroids - neighbour_sum / degree[:, None], 0.0)
    tangential = laplacian - np.einsum("ij,ij->i", laplacian, normals)[:, None] * normals
    return sharpen * tangential
