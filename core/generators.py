# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Meshes generated in numpy: the shared test, demo and benchmark meshes (no files, no Blender).

Each returns (V (n, 3) float64, F (m, 3) int64 counter-clockwise triangles); the writers
make small ASCII files for tests of the batch command."""

import pathlib

import numpy as np


def icosphere(level):
    """Unit icosphere: (n, 3) vertices, (20 * 4**level, 3) counter-clockwise triangles."""
    t = (1.0 + 5 ** 0.5) / 2.0
    V = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
                  [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], float)
    F = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9],
                  [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2],
                  [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
                  [8, 6, 7], [9, 8, 1]])
    for _ in range(level):
        edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
        unique, inverse = np.unique(edges, axis=0, return_inverse=True)
        mid = V.shape[0] + inverse.reshape(3, -1).T            # (m, 3): edges 01, 12, 20
        V = np.concatenate([V, V[unique].mean(axis=1)])
        a, b, c = F.T
        ab, bc, ca = mid.T
        F = np.concatenate([np.stack(x, 1) for x in
                            ([a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca])])
    return V / np.linalg.norm(V, axis=1, keepdims=True), F


def torus_grid(nu, nv, R=1.0, r=0.35, closed_v=True):
    """Torus (or, with ``closed_v=False``, an open tube) triangulated from an nu x nv grid."""
    rows = nv if closed_v else nv + 1
    u, v = np.meshgrid(np.arange(nu) * 2 * np.pi / nu, np.arange(rows) * 2 * np.pi / nv, indexing="ij")
    V = np.stack([(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)], -1)
    idx = np.arange(nu * rows).reshape(nu, rows)
    i0 = idx
    i1 = np.roll(idx, -1, axis=0)
    if closed_v:
        j1 = np.roll(i0, -1, axis=1)
        k1 = np.roll(i1, -1, axis=1)
        a, b, c, d = i0, i1, k1, j1
    else:
        a, b, c, d = i0[:, :-1], i1[:, :-1], i1[:, 1:], i0[:, 1:]
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return V.reshape(-1, 3), F


def two_components():
    """An icosphere and a torus side by side: (V, F), 2 components, genus 0 and 1."""
    V1, F1 = icosphere(2)
    V2, F2 = torus_grid(16, 8)
    return np.concatenate([V1, V2 + [3.0, 0, 0]]), np.concatenate([F1, F2 + len(V1)])


def open_cap(level=3, z_cut=0.5):
    """An icosphere with the triangles above ``z_cut`` removed: one boundary loop."""
    V, F = icosphere(level)
    keep = V[F][:, :, 2].max(axis=1) < z_cut
    F = F[keep]
    used = np.unique(F)
    remap = np.full(len(V), -1)
    remap[used] = np.arange(len(used))
    return V[used], remap[F]


def mobius_band(around=24, across=3, width=0.6):
    """A Möbius band: (V (around * across, 3), F), one boundary loop, non-orientable (no
    choice of face orientations agrees: the last strip of triangles meets the first flipped)."""
    u = np.repeat(np.linspace(0, 2 * np.pi, around, endpoint=False), across)
    v = np.tile(np.linspace(-width / 2, width / 2, across), around)
    V = np.stack([(1 + v * np.cos(u / 2)) * np.cos(u), (1 + v * np.cos(u / 2)) * np.sin(u), v * np.sin(u / 2)], 1)
    i, j = np.meshgrid(np.arange(around), np.arange(across - 1), indexing="ij")
    a = i * across + j
    b = a + 1
    c = np.where(i < around - 1, a + across, across - 1 - j)     # the next column; after the last, the first reversed
    d = np.where(i < around - 1, b + across, across - 2 - j)
    F = np.concatenate([np.stack([a, c, d], -1).reshape(-1, 3), np.stack([a, d, b], -1).reshape(-1, 3)])
    return V, F


def write_ply(path, V, faces):
    """ASCII PLY with (n, 3) vertices and a list of faces (each a sequence of indices)."""
    lines = ["ply", "format ascii 1.0", f"element vertex {len(V)}", "property float x", "property float y",
             "property float z", f"element face {len(faces)}", "property list uchar int vertex_indices",
             "end_header"]
    lines += [" ".join(f"{x:.9g}" for x in v) for v in V]
    lines += [" ".join(map(str, [len(f), *f])) for f in faces]
    pathlib.Path(path).write_text("\n".join(lines) + "\n")


def write_obj(path, V, faces):
    """Wavefront OBJ with (n, 3) vertices and faces (1-based on disk)."""
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in V]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in faces]
    pathlib.Path(path).write_text("\n".join(lines) + "\n")
