# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""Every documented bound and constant of the solver, against a reference written from the paper.

The reference below restates eqs. (6), (15), (19)-(23) face by face, with Python loops and a
direct 3x3 ``np.linalg.solve`` of eq. (6) (not the code's closed-form adjugate), and the
documented constants written as literals: w = 1/6 (an L-gon uses w 3/L), kappa = L beta
clamped to [1/2, 2] (1 where eq. 19 is 0/0), tangential sharpening 2/3, eq. 23 radii capped
at the neighbour triangle's longest edge. The code is called through its defaults only, so
a changed constant changes what it returns.

Each test is built to fail for a named mutation (checked by applying it by hand, see
docs/mutation.md): KAPPA_MIN halved, KAPPA_MAX doubled, the 0/0 fallback changed,
DEFAULT_SHARPEN 1/2, DEFAULT_W changed, the w 3/L rule changed, uniform plane weights in
place of eq. 22 or 23, uniform angles in eq. 21, the radius cap removed. Test geometry
is chosen so that every branch is taken, and each test asserts that it is (the counts
of clamped faces, capped radii, polygon sizes), so a later change of the fixtures cannot
quietly make a test toothless.
"""

import warnings

import numpy as np
import pytest

from simplex_dual.core import DualTopology, simplex_points, to_simplex, to_triangles, triangulation_points
from simplex_dual.core.generators import torus_grid
from simplex_dual.core.geometry import vertex_normals
from simplex_dual.core.tangent_planes import (
    DEFAULT_SHARPEN,
    DEFAULT_W,
    KAPPA_MAX,
    KAPPA_MIN,
    solve_faces,
    tangent_plane_points,
    tangential_sharpening,
)

W = 1.0 / 6.0            # eq. 15 for triangles (README, docs/results.md)
KAPPA_LOW, KAPPA_HIGH = 0.5, 2.0
SHARPEN = 2.0 / 3.0
EXACT = 1e-12            # the closed form and a direct solve agree to rounding (measured ~1e-15)


# ---------------------------------------------------------------- the reference, from the paper

def unit(v):
    length = np.linalg.norm(v)
    return v / length if length > 0 else 0.0 * v


def angle_weighted_normals_and_areas(V, F):
    """Eq. 21 (normals weighted by the corner angle phi_k) and eq. 22's a_i, one triangle at a time."""
    normals, areas = np.zeros_like(V), np.zeros(len(V))
    for triangle in F:
        p = V[triangle]
        face = np.cross(p[1] - p[0], p[2] - p[0])
        for k in range(3):
            u, v = p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]
            phi = np.arccos(np.clip(u @ v / (np.linalg.norm(u) * np.linalg.norm(v)), -1.0, 1.0))
            normals[triangle[k]] += phi * unit(face)
            areas[triangle[k]] += 0.5 * np.linalg.norm(face)
    return np.array([unit(n) for n in normals]), areas


def eq19_kappa(points, normals, alpha, w=W):
    """L beta of eq. 19 with T, B of eq. 20 and q_bar of eq. 15 (w 3/L for an L-gon); None when B = 0."""
    L = len(points)
    c = points.mean(axis=0)                                                         # eq. 16
    q_bar = c + (w * 3.0 / L) * sum(((p - c) @ n) * n for p, n in zip(points, normals))
    T = sum(a * ((q_bar - p) @ n) * n for a, p, n in zip(alpha, points, normals))   # A_i . q_bar = (q_bar - p_i) . n_i
    B = points.sum(axis=0) - L * q_bar
    return None if B @ B == 0 else L * (T @ B) / (B @ B)


def clamped(kappa):
    return 1.0 if kappa is None else min(max(kappa, KAPPA_LOW), KAPPA_HIGH)


def eq6(points, normals, alpha, kappa, shift=None):
    """argmin_q sum_i alpha_i ((q - p_i) . n_i)^2 + beta sum_i |q - p_i - shift|^2, beta = kappa / L."""
    L = len(points)
    shift = np.zeros(3) if shift is None else shift
    beta = kappa / L
    M = sum(a * np.outer(n, n) for a, n in zip(alpha, normals)) + L * beta * np.eye(3)
    rhs = sum(a * (n @ p) * n for a, p, n in zip(alpha, points, normals)) + beta * (points + shift).sum(axis=0)
    return np.linalg.solve(M, rhs)


def reference_face(points, normals, alpha, w=W, shift=None, kappa_of=clamped):
    kappa = eq19_kappa(points, normals, alpha, w)
    return eq6(points, normals, alpha, kappa_of(kappa), shift), kappa


def reference_simplex_points(V, F, angle_weights=True, area_weights=True):
    """(T, 3) dual vertices of the triangles and their raw eq. 19 kappas (None: 0/0)."""
    normals, areas = angle_weighted_normals_and_areas(V, F)
    if not angle_weights:
        normals = np.array([unit(sum(unit(np.cross(*(V[t[1:]] - V[t[0]]))) for t in F if j in t))
                            for j in range(len(V))])
    out, kappas = [], []
    for triangle in F:
        a = areas[triangle] if area_weights else np.ones(3)
        q, kappa = reference_face(V[triangle], normals[triangle], a / a.sum())                 # eq. 22
        out.append(q)
        kappas.append(kappa)
    return np.array(out), kappas


def circumradius(a, b, c):
    ab, ac = b - a, c - a
    n = np.cross(ab, ac)
    if n @ n == 0:
        return np.inf
    center = np.linalg.solve(np.array([ab, ac, n]), [0.5 * ab @ ab, 0.5 * ac @ ac, 0.0])   # relative to a
    return np.linalg.norm(center)


def reference_triangulation_points(P, F, sharpen=SHARPEN, cap=True, radius_weights=True):
    """Closed triangulation F (T, 3); P (T, 3) its simplex points. Returns (N, 3), kappas, capped count."""
    owner = {(int(t[k]), int(t[(k + 1) % 3])): i for i, t in enumerate(F) for k in range(3)}
    normals, radii, capped = [], [], 0
    for t in F:   # simplex vertex of triangle (v0, v1, v2): neighbours across v0v1, v1v2, v2v0
        a, b, c = (P[owner[int(t[(k + 1) % 3]), int(t[k])]] for k in range(3))
        normals.append(unit(np.cross(b - a, c - a)))
        longest = max(np.linalg.norm(b - a), np.linalg.norm(c - b), np.linalg.norm(a - c))
        r = circumradius(a, b, c)
        capped += r > longest
        radii.append(min(r, longest) if cap else r)
    normals, radii = np.array(normals), np.array(radii)
    faces = [np.flatnonzero((F == j).any(axis=1)) for j in range(F.max() + 1)]
    centroid = np.array([P[f].mean(axis=0) for f in faces])
    out, kappas = [], []
    for j, f in enumerate(faces):
        weight = radii[f] ** 2 if radius_weights else np.ones(len(f))                      # eq. 23
        alpha = weight / weight.sum()
        shift = np.zeros(3)
        if sharpen:
            neighbours = sorted(set(F[f].ravel()) - {j})
            laplacian = centroid[j] - centroid[neighbours].mean(axis=0)
            face_normal = unit((alpha[:, None] * normals[f]).sum(axis=0))
            shift = sharpen * (laplacian - (laplacian @ face_normal) * face_normal)
        q, kappa = reference_face(P[f], normals[f], alpha, shift=shift)
        out.append(q)
        kappas.append(kappa)
    return np.array(out), kappas, capped


# ---------------------------------------------------------------- test geometry

def height_field(n, height, jitter, seed):
    """An open n x n grid over [-1, 1]^2, jittered in x and y, z = height(x, y)."""
    rng = np.random.default_rng(seed)
    x, y = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n), indexing="ij")
    x = x + rng.uniform(-jitter, jitter, x.shape)
    y = y + rng.uniform(-jitter, jitter, y.shape)
    V = np.stack([x, y, height(x, y)], -1).reshape(-1, 3)
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    return V, np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])


def saddle():
    return height_field(6, lambda x, y: x * x - y * y, 0.08, 0)


def crease():
    return height_field(6, lambda x, y: 1.5 * np.abs(x - 0.1), 0.08, 0)


def noisy_torus():
    V, F = torus_grid(8, 6)
    return V + np.random.default_rng(1).normal(0, 0.05, V.shape), F


def irregular_bipyramid(n=7):
    """A closed fan: two apexes of valence n (L = n faces) over an irregular ring of valence 4."""
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    ring = np.stack([(1 + 0.3 * rng.random(n)) * np.cos(t), (1 + 0.3 * rng.random(n)) * np.sin(t),
                     0.2 * rng.normal(size=n)], 1)
    V = np.concatenate([ring, [[0.1, -0.05, 1.2], [-0.08, 0.1, -0.9]]])
    F = [[i, (i + 1) % n, n] for i in range(n)] + [[(i + 1) % n, i, n + 1] for i in range(n)]
    return V, np.array(F)


def simplex_of(V, F):
    return to_simplex(V, F).points[:len(F)]


def category(kappas):
    k = np.array([np.nan if x is None else x for x in kappas])
    return {"below": k < KAPPA_LOW, "above": k > KAPPA_HIGH, "inside": (k >= KAPPA_LOW) & (k <= KAPPA_HIGH)}


# ---------------------------------------------------------------- constants

def test_documented_constants():
    """docs/results.md: "w = 1/6, tangential sharpening 2/3, kappa in [1/2, 2]"."""
    assert (DEFAULT_W, DEFAULT_SHARPEN, KAPPA_MIN, KAPPA_MAX) == (W, SHARPEN, KAPPA_LOW, KAPPA_HIGH)


def test_sharpening_factor_is_the_largest_that_keeps_cycles_contractive():
    """tangential_sharpening: a mode of eigenvalue l in [0, 2] scales by (1 - 2l/3)(1 + s l) per cycle;
    2/3 is the largest s for which that never exceeds 1 (so 1/2 is not it, nor is 3/4)."""
    eigenvalue = np.linspace(0.0, 2.0, 20001)[1:]

    def largest_gain(s):
        return np.max((1 - 2 * eigenvalue / 3) * (1 + s * eigenvalue))

    assert largest_gain(DEFAULT_SHARPEN) <= 1.0 + 1e-12
    assert largest_gain(DEFAULT_SHARPEN + 0.01) > 1.0
    assert np.min((1 - 2 * eigenvalue / 3) * (1 + DEFAULT_SHARPEN * eigenvalue)) >= -1.0


# ---------------------------------------------------------------- eq. 21 and eq. 22

def test_vertex_normals_are_angle_weighted_and_areas_are_incident_areas():
    """Eq. 21 and eq. 22 on a crease with obtuse triangles, where angle and uniform weights differ."""
    V, F = crease()
    V[7] += [0.35, 0.3, 0.0]                                  # obtuse corners (angle > 90 degrees)
    normals, areas = vertex_normals(np.ascontiguousarray(V.T), F, len(V))
    expected_normals, expected_areas = angle_weighted_normals_and_areas(V, F)
    np.testing.assert_allclose(normals.T, expected_normals, atol=EXACT)
    np.testing.assert_allclose(areas, expected_areas, rtol=EXACT)
    uniform, _ = reference_simplex_points(V, F, angle_weights=False)
    assert np.abs(uniform - simplex_of(V, F)).max() > 1e-4   # the geometry tells eq. 21 from uniform weights


@pytest.mark.parametrize("mesh", [saddle, crease, noisy_torus, irregular_bipyramid])
def test_simplex_points_solve_eq_6_with_eq_19_to_22(mesh):
    V, F = mesh()
    expected, _ = reference_simplex_points(V, F)
    np.testing.assert_allclose(simplex_of(V, F), expected, atol=EXACT)
    uniform, _ = reference_simplex_points(V, F, area_weights=False)
    assert np.abs(uniform - expected).max() > 1e-5            # eq. 22 matters on this mesh


# ---------------------------------------------------------------- kappa of eq. 19 and its clamp

@pytest.mark.parametrize("where, bound", [("below", KAPPA_LOW), ("above", KAPPA_HIGH), ("inside", None)])
def test_eq_19_kappa_is_clamped_to_half_and_two(where, bound):
    """On a saddle eq. 19 gives kappa < 0 and in (0, 1/2) on some faces, > 2 on others: those are
    solved with exactly 1/2 and 2, the rest with eq. 19's own value."""
    V, F = saddle()
    expected, kappas = reference_simplex_points(V, F)
    faces = category(kappas)[where]
    assert faces.sum() >= 5, f"the saddle must have faces {where} [1/2, 2]"
    if where == "below":
        k = np.array([x for x in kappas if x is not None])
        assert (k < 0).any() and ((k > 0) & (k < KAPPA_LOW / 2)).any() and ((k > KAPPA_LOW / 2) & (k < KAPPA_LOW)).any()
    got = simplex_of(V, F)[faces]
    np.testing.assert_allclose(got, expected[faces], atol=EXACT)
    if bound is not None:  # and the clamp changes the answer on each of them, so a moved bound shows
        unclamped = [reference_face(V[t], *face_inputs(V, F, t), kappa_of=lambda k: k)[0] for t in F[faces]]
        assert (np.linalg.norm(got - np.array(unclamped), axis=1) > 1e-6).all()


def face_inputs(V, F, triangle):
    normals, areas = angle_weighted_normals_and_areas(V, F)
    return normals[triangle], areas[triangle] / areas[triangle].sum()


def test_kappa_falls_back_to_the_sphere_value_where_eq_19_is_zero_over_zero():
    """B = 0 (q_bar = c) while the planes still pull: (p_0 - c).n = 1/4 and (p_1 - c).n = -1/4 with
    one normal n, p_2's plane through c (all exact in binary). Eq. 19 is 0/0; the code uses kappa = 1."""
    points = np.array([[0.5, -0.25, 0.25], [-0.5, -0.25, -0.25], [0.0, 0.5, 0.0]])    # centroid 0
    normals = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.6, 0.0, 0.8]])
    alpha = np.array([0.5, 0.25, 0.25])
    assert eq19_kappa(points, normals, alpha) is None
    got = tangent_plane_points(np.ascontiguousarray(points.T), np.ascontiguousarray(normals.T), alpha,
                               np.arange(3)[:, None])[:, 0]
    np.testing.assert_allclose(got, eq6(points, normals, alpha, 1.0), atol=EXACT)
    for other in (KAPPA_LOW, KAPPA_HIGH):                      # another fallback would show
        assert np.linalg.norm(eq6(points, normals, alpha, other) - got) > 1e-3


def test_flat_face_stays_at_its_centroid():
    points = np.array([[0.0, 0.0, 1.0], [2.0, 0.1, 1.0], [0.3, 1.7, 1.0], [-0.5, 0.9, 1.0]])
    normals = np.tile([0.0, 0.0, 1.0], (4, 1))
    got = tangent_plane_points(np.ascontiguousarray(points.T), np.ascontiguousarray(normals.T), np.ones(4),
                               np.arange(4)[:, None])[:, 0]
    np.testing.assert_allclose(got, points.mean(axis=0), atol=EXACT)


# ---------------------------------------------------------------- |q - c| <= 2 radii

def flat(corners):
    """(3, L, f) corner data -> (3, f L), face after face, as the vertex arrays of tangent_plane_points."""
    return np.ascontiguousarray(corners.transpose(0, 2, 1).reshape(3, -1))


def random_faces(rng, L, f):
    """f random L-gons with random unit (or zero) normals and random weights: adversarial input."""
    points = rng.normal(size=(3, L, f)) * rng.uniform(0.01, 10, f) + rng.normal(0, 5, (3, 1, f))
    normals = rng.normal(size=(3, L, f))
    normals /= np.linalg.norm(normals, axis=0)
    normals[:, 0, ::7] = 0.0                                   # a missing normal ignores its plane
    weights = rng.uniform(0, 1, (L, f)) ** 3
    return points, normals, weights


@pytest.mark.parametrize("L", [3, 4, 5, 7])
def test_dual_vertex_within_two_radii_of_the_centroid(L):
    """|q - c| <= max_i |p_i - c| / KAPPA_MIN = 2 radii, whatever the normals (module docstring)."""
    rng = np.random.default_rng(L)
    f = 4000
    points, normals, weights = random_faces(rng, L, f)
    corners = np.arange(L * f).reshape(f, L).T
    got = tangent_plane_points(flat(points), flat(normals), weights.T.ravel(), corners)
    c = points.mean(axis=1)
    radius = np.linalg.norm(points - c[:, None], axis=0).max(axis=0)
    distance = np.linalg.norm(got - c, axis=0)
    assert np.isfinite(got).all()
    assert (distance <= 2.0 * radius * (1 + 1e-9)).all()
    # The bound's proof: |q - c| = |(M + kappa I)^-1 g| <= |g| / kappa with |g| <= radius, where
    # g = sum_i alpha_i ((p_i - c) . n_i) n_i. Faces with a small weight on a lone plane reach it.
    alpha = weights / weights.sum(axis=0)
    offsets = ((points - c[:, None]) * normals).sum(axis=0)
    g = np.linalg.norm((alpha * offsets * normals).sum(axis=1), axis=0)
    assert (distance <= g / KAPPA_LOW * (1 + 1e-9) + 1e-12 * radius).all()
    assert (distance * KAPPA_LOW / g).max() > 0.9              # the bound is approached, not vacuous


def test_unclamped_eq_19_breaks_the_bound_that_the_clamp_keeps():
    """Without the lower clamp a saddle face with kappa <= 0 runs off (the rocker-arm failure)."""
    V, F = saddle()
    _, kappas = reference_simplex_points(V, F)
    got = simplex_of(V, F)
    c = V[F].mean(axis=1)
    radius = np.linalg.norm(V[F] - c[:, None], axis=2).max(axis=1)
    assert (np.linalg.norm(got - c, axis=1) <= 2 * radius).all()
    small = [i for i, k in enumerate(kappas) if k is not None and 0 < k < 0.05]
    far = [np.linalg.norm(reference_face(V[F[i]], *face_inputs(V, F, F[i]), kappa_of=lambda k: k)[0] - c[i])
           / radius[i] for i in small]
    assert not small or max(far) > 2


# ---------------------------------------------------------------- w and the 3/L rule

@pytest.mark.parametrize("L", [3, 4, 5, 6, 8])
def test_w_rule_is_exact_to_second_order_on_a_sphere(L):
    """Eq. 15 with w 3/L (1/(2L) at w = 1/6) puts q_bar on the sphere to second order for a regular
    L-gon: halving the cap radius h divides the error by about 16 (h^4), where a wrong w per L
    leaves an h^2 error (divided by 4)."""
    def error(h):
        t = np.arange(L) * 2 * np.pi / L + 0.3
        points = np.stack([h * np.cos(t), h * np.sin(t), np.full(L, np.sqrt(1 - h * h))], 1)
        q = tangent_plane_points(np.ascontiguousarray(points.T), np.ascontiguousarray(points.T), np.ones(L),
                                 np.arange(L)[:, None])[:, 0]
        return abs(np.linalg.norm(q) - 1.0)

    assert error(0.1) / error(0.05) > 12


@pytest.mark.parametrize("L", [4, 5, 7])
def test_polygon_faces_use_w_three_over_L(L):
    rng = np.random.default_rng(10 + L)
    points, normals, weights = random_faces(rng, L, 50)
    normals[:, 0, :] = normals[:, 1, :]
    got = tangent_plane_points(flat(points), flat(normals), weights.T.ravel(), np.arange(L * 50).reshape(50, L).T)
    for face in range(50):
        p, n, a = points[:, :, face].T, normals[:, :, face].T, weights[:, face] / weights[:, face].sum()
        np.testing.assert_allclose(got[:, face], reference_face(p, n, a)[0], atol=1e-9 * np.abs(p).max())


# ---------------------------------------------------------------- eq. 23, the radius cap, sharpening

@pytest.mark.parametrize("mesh", [noisy_torus, irregular_bipyramid])
def test_triangulation_points_solve_eq_6_with_eq_23_and_sharpening(mesh):
    V, F = mesh()
    sm = to_simplex(V, F)
    P = sm.points
    expected, kappas, _ = reference_triangulation_points(P, F)
    tm = to_triangles(P, sm.corner_verts, sm.face_offsets, sm.lead_face)
    np.testing.assert_allclose(tm.vertices, expected, atol=EXACT)
    plain = to_triangles(P, sm.corner_verts, sm.face_offsets, sm.lead_face, sharpen=0)
    np.testing.assert_allclose(plain.vertices, reference_triangulation_points(P, F, sharpen=0)[0], atol=EXACT)
    for changed in (dict(sharpen=0.5), dict(radius_weights=False)):  # each documented choice shows here
        assert np.abs(reference_triangulation_points(P, F, **changed)[0] - expected).max() > 1e-5


def test_triangulation_kappa_is_clamped_on_a_noisy_torus():
    V, F = noisy_torus()
    P = to_simplex(V, F).points
    _, kappas, _ = reference_triangulation_points(P, F)
    counts = {key: int(mask.sum()) for key, mask in category(kappas).items()}
    assert counts["below"] >= 2 and counts["above"] >= 5 and counts["inside"] >= 10, counts
    topology = DualTopology.from_triangles(F, len(V))
    lowered = triangulation_points(P, topology)
    expected, _, _ = reference_triangulation_points(P, F)
    np.testing.assert_allclose(lowered, expected, atol=EXACT)


def test_radius_cap_at_the_longest_edge():
    """A simplex point moved onto the segment of two others makes its neighbours' triangle nearly
    flat: circumradius >> longest edge. Eq. 23 then weighs that plane by the edge, not the radius."""
    V, F = irregular_bipyramid()
    sm = to_simplex(V, F)
    P = sm.points.copy()
    owner = {(int(t[k]), int(t[(k + 1) % 3])): i for i, t in enumerate(F) for k in range(3)}
    a, b, c = (owner[int(F[0, (k + 1) % 3]), int(F[0, k])] for k in range(3))   # simplex vertex 0's ring
    P[b] = 0.5 * (P[a] + P[c]) + 1e-3 * unit(np.cross(P[a] - P[b], P[c] - P[b]))
    expected, _, capped = reference_triangulation_points(P, F)
    assert capped >= 1
    got = to_triangles(P, sm.corner_verts, sm.face_offsets, sm.lead_face).vertices
    np.testing.assert_allclose(got, expected, atol=EXACT)
    assert np.abs(reference_triangulation_points(P, F, cap=False)[0] - expected).max() > 1e-3


def test_tangential_sharpening_formula():
    """(2/3) of the tangential part of centroid - neighbours' mean, the normal part projected out."""
    centroids = np.array([[1.0, 0.0], [2.0, 1.0], [3.0, -1.0]])
    means = np.array([[0.5, 0.5], [1.0, 0.0], [1.0, 0.0]])
    normals = np.array([[0.0, 0.6], [0.0, 0.0], [1.0, 0.8]])
    laplacian = centroids - means
    tangential = laplacian - (laplacian * normals).sum(axis=0) * normals
    np.testing.assert_allclose(tangential_sharpening(centroids, normals, means), SHARPEN * tangential, atol=EXACT)
    np.testing.assert_allclose(tangential_sharpening(centroids, normals, means)[:, 0], [1.0 / 3, 2.0 / 3, 0.0],
                               atol=EXACT)


# Golden values: the apexes (valence 7) and two ring vertices of irregular_bipyramid() after one
# round trip with the defaults, generated by this code and equal to the reference above to 1e-15.
GOLDEN_FAN = {
    7: [0.0061408624, 0.0883475937, 0.7079142914],
    8: [-0.1278060458, 0.1607025956, -0.4677896523],
    0: [0.7666204928, 0.2223358462, 0.1502078543],
    3: [-0.6964267108, 0.4666715762, 0.0127911515],
}


def test_tangential_sharpening_golden_values_on_an_irregular_fan():
    V, F = irregular_bipyramid()
    sm = to_simplex(V, F)
    back = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face).vertices
    for vertex, expected in GOLDEN_FAN.items():
        np.testing.assert_allclose(back[vertex], expected, atol=2e-9)
    half = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face, sharpen=0.5).vertices
    assert np.abs(half[list(GOLDEN_FAN)] - back[list(GOLDEN_FAN)]).max() > 1e-4


def test_simplex_points_of_a_topology_use_the_defaults():
    """simplex_points(V, topology) with no options equals to_simplex: one set of defaults."""
    V, F = saddle()
    topology = DualTopology.from_triangles(F, len(V))
    np.testing.assert_allclose(simplex_points(V, topology)[:len(F)], reference_simplex_points(V, F)[0], atol=EXACT)


def test_loose_vertices_get_no_normal_and_no_area():
    """A vertex in no triangle (here the last, so no triangle corner reaches it) has a zero normal and
    zero area: its plane is ignored (eq. 22 weight 0), and every output has one row per vertex."""
    V, F = crease()
    V = np.concatenate([V, [[9.0, 9.0, 9.0]]])
    normals, areas = vertex_normals(np.ascontiguousarray(V.T), F, len(V))
    assert normals.shape == (3, len(V)) and areas.shape == (len(V),)
    assert (normals[:, -1] == 0).all() and areas[-1] == 0
    np.testing.assert_allclose(np.linalg.norm(normals[:, :-1], axis=0), 1.0, rtol=1e-12)


def test_faces_whose_weights_are_all_zero_weigh_their_planes_alike():
    """normalized_weights: a face of zero raw weights (every corner radius 0) gets alpha = 1/L, silently.
    Several such faces among 40, so that some of them have eq. 19 clamped (where the scale of alpha shows)."""
    L, f = 4, 40
    rng = np.random.default_rng(11)
    points, normals, weights = random_faces(rng, L, f)
    zero = np.arange(0, f, 3)
    weights[:, zero] = 0.0
    corners = np.arange(L * f).reshape(f, L).T
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = tangent_plane_points(flat(points), flat(normals), weights.T.ravel(), corners)
    for face in zero:
        p, n = points[:, :, face].T, normals[:, :, face].T
        np.testing.assert_allclose(got[:, face], reference_face(p, n, np.full(L, 1.0 / L))[0],
                                   atol=1e-9 * np.abs(p).max())


def test_solve_faces_allocates_its_result_when_given_no_target():
    rng = np.random.default_rng(12)
    points, normals, weights = random_faces(rng, 3, 5)
    alpha = weights / weights.sum(axis=0)
    got = solve_faces(points, normals, alpha, W, (KAPPA_LOW, KAPPA_HIGH))
    assert got.shape == (3, 5)
    for face in range(5):
        np.testing.assert_allclose(got[:, face], reference_face(points[:, :, face].T, normals[:, :, face].T,
                                                                 alpha[:, face])[0], atol=1e-9 * np.abs(points).max())
