# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Property-based tests (hypothesis) on generated surfaces: closed and open, several genera,
several components, noisy and near-degenerate triangles."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from simplex_dual.core import MeshError, face_offsets_of_triangles, mesh_statistics, to_simplex, to_triangles
from simplex_dual.core.generators import icosphere, torus_grid


def relabel(V, F, rng):
    """Shuffle vertex and triangle order and rotate triangles: indices must not matter."""
    perm = rng.permutation(len(V))
    inverse = np.argsort(perm)
    F = inverse[F][rng.permutation(len(F))]
    shift = rng.integers(0, 3, len(F))
    F = np.take_along_axis(F, (np.arange(3) + shift[:, None]) % 3, axis=1)
    return V[perm], F


@st.composite
def surfaces(draw):
    """A random triangulated surface (V, F) and its expected genus-and-components Euler number."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    parts = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["sphere", "torus", "tube"]))
        if kind == "sphere":
            V, F = icosphere(draw(st.integers(0, 2)))
        else:
            V, F = torus_grid(draw(st.integers(3, 9)), draw(st.integers(3, 7)), r=draw(st.floats(0.1, 0.6)),
                              closed_v=kind == "torus")
        V = V * draw(st.floats(1e-3, 1e3)) + rng.normal(0, 10, 3)
        parts.append((V, F))
    offsets = np.cumsum([0] + [len(V) for V, _ in parts])
    V = np.concatenate([V for V, _ in parts])
    F = np.concatenate([F + o for (_, F), o in zip(parts, offsets)])
    scale = np.linalg.norm(V.max(0) - V.min(0))
    V = V + rng.normal(0, draw(st.sampled_from([0.0, 1e-3, 2e-2])) * scale / np.sqrt(len(V)), V.shape)
    if draw(st.booleans()):  # near-degenerate: pull some vertices onto a neighbour
        for t in rng.choice(len(F), size=min(3, len(F)), replace=False):
            a, b = F[t, 0], F[t, 1]
            V[a] = V[b] + draw(st.sampled_from([0.0, 1e-12, 1e-7])) * scale
    if draw(st.booleans()):  # open it further: delete a few triangles, keep it manifold
        F = np.delete(F, rng.choice(len(F), size=min(2, len(F) // 4), replace=False), axis=0)
    return relabel(V, F, rng)


def manifold(V, F):
    stats = mesh_statistics(len(V), F.ravel(), face_offsets_of_triangles(len(F)))
    return stats if stats["kind"] == "triangulation" else None


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(surfaces(), st.sampled_from(["tangent_planes", "center_of_mass"]))
def test_round_trip_is_exact_finite_and_keeps_euler(surface, method):
    V, F = surface
    stats = manifold(V, F)
    if stats is None:  # a deletion made a bow-tie vertex: that input must be refused instead
        try:
            to_simplex(V, F)
        except MeshError as error:
            assert error.indices.size > 0
        return
    sm = to_simplex(V, F, method=method)
    tm = to_triangles(sm.points, sm.corner_verts, sm.face_offsets, sm.lead_face, method=method)
    used = np.unique(F)
    remap = np.full(len(V), -1)
    remap[used] = np.arange(len(used))
    np.testing.assert_array_equal(tm.triangles, remap[F])
    assert np.isfinite(sm.points).all() and np.isfinite(tm.vertices).all()
    dual = mesh_statistics(len(sm.points), sm.corner_verts, sm.face_offsets)
    assert dual["kind"] == "simplex"
    assert dual["euler"] == stats["euler"] and dual["components"] == stats["components"]
    assert dual["genus"] == stats["genus"] and dual["boundary_loops"] == stats["boundary_loops"]
    if stats["boundary_loops"] == 0:  # eq. (1) per closed surface: V_TM - V_SM / 2 = 2 (1 - g) summed
        assert len(used) - len(sm.points) / 2 == stats["euler"]
    # No point far from its face: within twice the face's radius of its centroid (bound of the solver).
    centroids = V[F].mean(axis=1)
    radius = np.linalg.norm(V[F] - centroids[:, None], axis=2).max(axis=1)
    # Rounding allows a few ulps of the coordinates: a triangle whose corners coincide has radius 0,
    # and its dual vertex lands within ~1e-15 of the centroid (Hypothesis found one).
    rounding = 1e-12 * np.abs(centroids).max(axis=1)
    assert (np.linalg.norm(sm.points[:len(F)] - centroids, axis=1) <= 2.0 * radius * (1 + 1e-9) + rounding).all()
