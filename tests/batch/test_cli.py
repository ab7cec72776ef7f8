# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""The batch command, run as a real subprocess against files the tests write."""

import hashlib
import json
import os

import numpy as np
import pytest
from helpers import run_cli, shared_mesh

from simplex_dual.core.generators import icosphere, open_cap, torus_grid, write_obj, write_ply


def digest(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def one_error_line(result, *fragments):
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("simplex_dual: error: ") and "Traceback" not in result.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    return lines[0]


@pytest.fixture
def files(tmp_path):
    V, F = icosphere(2)
    write_ply(tmp_path / "ball.ply", V, F)
    write_obj(tmp_path / "cap.obj", *open_cap())
    write_ply(tmp_path / "torus.ply", *torus_grid(12, 7))
    return tmp_path


def triangles_in(path):
    from simplex_dual.blender.file_io import imported_mesh
    from simplex_dual.blender.mesh_data import mesh_polygons

    with imported_mesh(str(path)) as mesh:
        corner_verts, _ = mesh_polygons(mesh)
    return corner_verts.reshape(-1, 3)


def smallest_first(F):
    return np.take_along_axis(F, (np.arange(3) + F.argmin(axis=1)[:, None]) % 3, axis=1)


def read_faces_json(path):
    out = run_cli("inspect", path, "--json", "-")
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.mark.parametrize("name, ext", [("ball.ply", ".ply"), ("cap.obj", ".obj"), ("torus.ply", ".blend")])
def test_to_simplex_and_back_keeps_triangles_and_indices(files, name, ext):
    source = files / name
    before = digest(source)
    simplex = files / f"sm{ext}"
    out = run_cli("to-simplex", source, "-o", simplex)
    assert out.returncode == 0, out.stderr
    info = read_faces_json(simplex)
    assert info["kind"] == "simplex"
    back = files / f"back{ext if ext != '.blend' else '.obj'}"
    out = run_cli("to-triangles", simplex, "-o", back)
    assert out.returncode == 0, out.stderr
    assert digest(source) == before
    original, result = read_faces_json(source), read_faces_json(back)
    assert result["kind"] == "triangulation" and result["faces"] == original["faces"]
    # Same triangles with the same vertex indices, as Blender's own importer reads them. OBJ
    # keeps no attributes, so there each triangle may start at another corner (its smallest).
    expected, got = triangles_in(source), triangles_in(back)
    if ext == ".obj":
        expected, got = smallest_first(expected), smallest_first(got)
    np.testing.assert_array_equal(got, expected)
    assert not [p for p in os.listdir(files) if p.startswith(".simplex_dual-")]


def test_lead_face_survives_ply_so_triangles_keep_their_corner_order(files):
    V, F = torus_grid(12, 7)
    rotated = np.roll(F, 1, axis=1)                      # triangles not starting at their smallest index
    write_ply(files / "rotated.ply", V, rotated)
    assert run_cli("to-simplex", files / "rotated.ply", "-o", files / "sm.ply").returncode == 0
    assert run_cli("to-triangles", files / "sm.ply", "-o", files / "back.ply").returncode == 0
    np.testing.assert_array_equal(triangles_in(files / "back.ply"), rotated)


def test_json_outputs(files):
    out = run_cli("cycle", files / "ball.ply", "--cycles", "3", "--json", "-")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["method"] == "tangent-planes" and [c["cycle"] for c in data["cycles"]] == [1, 2, 3]
    assert data["cycles"][0]["simplex_error"] == 0.0
    assert all(0 < c["triangulation_error"] < 0.01 for c in data["cycles"])
    out = run_cli("compare", files / "ball.ply", files / "ball.ply", "--json", files / "same.json")
    same = json.load(open(files / "same.json"))                 # icosphere(2): 162 vertices, 320 faces
    assert out.returncode == 0 and same["max"] < 1e-6 and same["sampling"] == "metro"
    # Metro's budget, 10 per face, less the vertices it counts twice
    assert abs(same["samples"] - (10 * 320 - 162)) <= 1
    out = run_cli("compare", files / "ball.ply", files / "ball.ply", "--sampling", "area", "--json", "-")
    area = json.loads(out.stdout)
    assert out.returncode == 0 and area["sampling"] == "area" and area["samples"] > 100_000
    info = read_faces_json(files / "torus.ply")
    assert (info["genus"], info["boundary_loops"], info["euler"], info["kind"]) == (1, 0, 0, "triangulation")
    for key in ("vertices", "edges", "faces", "components", "non_manifold_edges", "non_manifold_vertices",
                "loose_vertices"):
        assert key in info


def test_help_for_every_command():
    for command in ([], ["to-simplex"], ["to-triangles"], ["cycle"], ["compare"], ["inspect"]):
        out = run_cli(*command, "--help")
        assert out.returncode == 0 and "usage: simplex_dual" in out.stdout


def test_progress_on_stderr_unless_quiet(files):
    loud = run_cli("cycle", files / "ball.ply", "--cycles", "12")
    assert loud.returncode == 0 and "cycle 12/12" in loud.stderr and "cycles/s" in loud.stderr
    quiet = run_cli("cycle", files / "ball.ply", "--cycles", "12", "--quiet")
    assert quiet.stderr == ""


def garbage(tmp_path):
    path = tmp_path / "garbage.ply"
    path.write_bytes(os.urandom(2000))
    return path


def test_bad_inputs_fail_cleanly_and_write_nothing(files):
    V, F = icosphere(1)
    write_ply(files / "nonmanifold.ply", np.eye(3).tolist() + [[0, 0, 0], [0, -1, 0]],
              [(3, 0, 1), (0, 3, 2), (3, 0, 4)])
    flipped = F.copy()
    flipped[0] = flipped[0, ::-1]
    write_ply(files / "flipped.ply", V, flipped)
    nan = V.copy()
    nan[1] = np.nan
    write_obj(files / "nan.obj", nan, F)  # Blender's PLY reader turns an ASCII "nan" into 0
    write_ply(files / "empty.ply", V, [])
    (files / "mesh.xyz").write_text("nothing")
    cases = [
        (("to-simplex", files / "missing.ply", "-o", files / "o.ply"), 1, ["missing.ply", "no such file"]),
        (("to-simplex", garbage(files), "-o", files / "o.ply"), 1, ["garbage.ply"]),
        (("to-simplex", files / "mesh.xyz", "-o", files / "o.ply"), 1, ["unknown file type"]),
        (("to-simplex", files / "empty.ply", "-o", files / "o.ply"), 1, ["empty.ply"]),
        (("to-simplex", files / "nonmanifold.ply", "-o", files / "o.ply"), 1, ["more than two faces"]),
        (("to-simplex", files / "flipped.ply", "-o", files / "o.ply"), 1, ["orientation"]),
        (("to-simplex", files / "nan.obj", "-o", files / "o.ply"), 1, ["NaN"]),
        (("to-triangles", files / "ball.ply", "-o", files / "o.ply"), 1, ["is a triangulation"]),
        (("to-simplex", files / "ball.ply", "--method", "magic", "-o", files / "o.ply"), 2, ["invalid choice"]),
        (("to-simplex", files / "ball.ply", "-o", files / "ball.ply"), 1, ["is an input"]),
        (("to-simplex", files / "ball.ply", "-o", files / "nowhere" / "o.ply"), 1, ["does not exist"]),
        (("to-simplex", files / "ball.ply", "-o", files / "o.stl"), 1, ["STL"]),
        (("to-simplex", files / "ball.ply", "--w", "-1", "-o", files / "o.ply"), 2, ["--w"]),
        (("cycle", files / "ball.ply", "--cycles", "0"), 2, ["--cycles"]),
        (("frobnicate",), 2, ["invalid choice"]),
    ]
    before = {p: digest(p) for p in files.iterdir() if p.is_file()}
    for args, status, fragments in cases:
        out = run_cli(*args)
        assert out.returncode == status, (args, out.stderr)
        one_error_line(out, *fragments)
    assert {p: digest(p) for p in files.iterdir() if p.is_file()} == before  # nothing written or changed


def test_folder_conversion_continues_past_a_bad_file(files, tmp_path_factory):
    target = tmp_path_factory.mktemp("out")
    bad = garbage(files)
    out = run_cli("to-simplex", files / "ball.ply", bad, files / "cap.obj", "-o", f"{target}/")
    assert out.returncode == 1
    one_error_line(out, "garbage.ply")
    assert sorted(os.listdir(target)) == ["ball.ply", "cap.obj"]


def test_degenerate_but_valid_meshes_convert_to_finite_coordinates(files):
    V, F = torus_grid(8, 6, closed_v=False)
    V[:, 2] = 0
    V[5] = V[6]
    write_ply(files / "flat.ply", V, F)
    out = run_cli("to-simplex", files / "flat.ply", "-o", files / "flat_sm.obj")
    assert out.returncode == 0, out.stderr
    coords = [list(map(float, line.split()[1:])) for line in open(files / "flat_sm.obj") if line.startswith("v ")]
    assert np.isfinite(coords).all()


def test_quad_dominant_open_suzanne_from_shared_data(tmp_path):
    suzanne = shared_mesh("suzanne.obj")
    out = run_cli("to-simplex", suzanne, "-o", tmp_path / "s.ply")
    assert out.returncode == 0, out.stderr
    assert "triangulated" in out.stdout
    out = run_cli("to-triangles", tmp_path / "s.ply", "-o", tmp_path / "t.obj")
    assert out.returncode == 0, out.stderr
    assert read_faces_json(tmp_path / "t.obj")["components"] == 3
