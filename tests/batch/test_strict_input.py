# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""Issue 12, strict input: every case of the issue through ``batch.cli.main`` in-process.

Each bad input gives exit 1 and one line ``simplex_dual: error: FILE: problem`` naming the
first offending elements, and writes nothing; ``--repair`` is the explicit way forward.
"""

import hashlib
import json
import os
import re
import stat

import numpy as np
import pytest

from simplex_dual.core.attributes import PolygonMesh
from simplex_dual.core.generators import icosphere, mobius_band, torus_grid, write_obj, write_ply
from simplex_dual.core.mesh_files import parse_mesh, read_mesh, write_mesh

bpy = pytest.importorskip("bpy")
from simplex_dual.batch.cli import main  # noqa: E402


def run(capsys, *args):
    """(status, stdout, stderr) of one in-process run."""
    status = main([str(a) for a in args])
    out = capsys.readouterr()
    assert "Traceback" not in out.err
    return status, out.out, out.err


def error_line(err, *fragments):
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("simplex_dual: error: ") and "internal error" not in lines[0], lines[0]
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    return lines[0]


def snapshot(folder):
    return {name: hashlib.sha256((folder / name).read_bytes()).hexdigest()
            for name in sorted(os.listdir(folder)) if (folder / name).is_file()}


def binary_ply(path, V, F):
    write_mesh(path, PolygonMesh(np.asarray(V, float), np.asarray(F).ravel(), np.arange(0, np.size(F) + 1, 3)))


@pytest.fixture
def ball(tmp_path):
    V, F = icosphere(2)
    write_ply(tmp_path / "ball.ply", V, F)
    return tmp_path, V, F


def refused(capsys, folder, args, *fragments, status=1):
    before = snapshot(folder)
    code, _, err = run(capsys, *args)
    assert code == status, err
    line = error_line(err, *fragments)
    assert snapshot(folder) == before and not [n for n in os.listdir(folder) if n.startswith(".simplex_dual-")]
    return line


# --- reading is exact or refused ---------------------------------------------------------------

@pytest.mark.parametrize("writer", ["ascii", "binary"])
@pytest.mark.parametrize("bad", ["nan", "inf"])
def test_non_finite_ply_coordinates_are_refused(capsys, ball, writer, bad):
    folder, V, F = ball
    V = V.copy()
    V[17, 2] = float(bad)
    path = folder / "bad.ply"
    (write_ply if writer == "ascii" else binary_ply)(path, V, F)
    refused(capsys, folder, ("to-simplex", path, "-o", folder / "out.ply"),
            "bad.ply: vertices with NaN or infinite coordinates (1: 17)")


def test_duplicate_faces_are_refused_naming_the_pairs(capsys, ball):
    folder, V, F = ball
    path = folder / "dup.ply"
    write_ply(path, V, np.concatenate([F, F[[5]][:, ::-1], F[[9]]]))
    line = refused(capsys, folder, ("to-simplex", path, "-o", folder / "out.ply"),
                   f"face {len(F)} repeats 5", f"face {len(F) + 1} repeats 9", "--repair removes them")
    assert "dup.ply" in line


@pytest.mark.parametrize("ext", [".ply", ".obj"])
def test_face_indices_out_of_range_are_refused(capsys, ball, ext):
    folder, V, F = ball
    bad = F.copy()
    bad[12, 1] = len(V) + 3
    path = folder / f"range{ext}"
    (write_ply if ext == ".ply" else write_obj)(path, V, bad)
    refused(capsys, folder, ("to-simplex", path, "-o", folder / "out.ply"), "faces with vertex indices outside",
            "(1: 12)")


def test_obj_with_an_unparseable_number_is_refused_naming_the_line(capsys, ball):
    folder, V, F = ball
    path = folder / "garbled.obj"
    write_obj(path, V, F)
    lines = path.read_text().splitlines()
    lines[6] = lines[6].replace(".", ",", 1)
    path.write_text("\n".join(lines) + "\n")
    refused(capsys, folder, ("to-simplex", path, "-o", folder / "out.ply"), "garbled.obj: line 7:", "is not a number")


def test_obj_loose_vertices_are_kept_and_counted(capsys, ball):
    folder, V, F = ball
    path = folder / "loose.obj"
    write_obj(path, np.concatenate([V, [[3.0, 3, 3], [4.0, 4, 4]]]), F)
    status, out, _ = run(capsys, "inspect", path, "--json", "-")
    assert status == 0 and json.loads(out)["loose_vertices"] == 2


def test_truncated_ply_says_where_it_ends(capsys, ball):
    folder, V, F = ball
    path = folder / "cut.ply"
    binary_ply(path, V, F)
    path.write_bytes(path.read_bytes()[:-100])
    refused(capsys, folder, ("to-simplex", path, "-o", folder / "out.ply"),
            "cut.ply: the file ends inside face", f"of {len(F)} (the header declares {len(V)} vertices and {len(F)} faces)")


def test_a_folder_as_input_is_named_as_such(capsys, ball):
    folder, _, _ = ball
    (folder / "meshes").mkdir()
    refused(capsys, folder, ("to-simplex", folder / "meshes", "-o", folder / "out.ply"),
            "meshes: it is a folder, not a mesh file")


# --- compare -----------------------------------------------------------------------------------

def compare(capsys, folder, V, scale, F):
    write_obj(folder / "a.obj", V * scale, F)
    write_obj(folder / "b.obj", 1.01 * V * scale, F)
    status, out, err = run(capsys, "compare", folder / "a.obj", folder / "b.obj", "--json", "-")
    assert status == 0, err
    return json.loads(out)


def test_compare_is_finite_and_scale_free(capsys, ball):
    folder, V, F = ball
    reference = compare(capsys, folder, V, 1.0, F)
    assert 0.002 < reference["mean"] < 0.003
    for scale in (1e30, 1e-30, 1e200, 1e-200):
        data = compare(capsys, folder, V, scale, F)
        for key in ("min", "max", "mean", "rms"):
            assert np.isfinite(data[key])
            assert data[key] == pytest.approx(reference[key], rel=1e-5, abs=1e-9), (scale, key)
        assert data["diagonal"] == pytest.approx(reference["diagonal"] * scale, rel=1e-12)


def test_compare_refuses_a_mesh_of_zero_size(capsys, ball):
    folder, V, F = ball
    write_obj(folder / "point.obj", np.zeros_like(V), F)
    refused(capsys, folder, ("compare", folder / "point.obj", folder / "ball.ply"),
            "point.obj: the mesh has zero size")


# --- outputs -----------------------------------------------------------------------------------

@pytest.mark.parametrize("mask, mode", [(0o022, 0o644), (0o027, 0o640), (0o077, 0o600)])
def test_outputs_follow_the_umask(capsys, ball, mask, mode):
    folder, _, _ = ball
    old = os.umask(mask)
    try:
        assert run(capsys, "to-simplex", folder / "ball.ply", "-o", folder / "sm.ply")[0] == 0
        assert run(capsys, "inspect", folder / "sm.ply", "--json", folder / "sm.json")[0] == 0
    finally:
        os.umask(old)
    for name in ("sm.ply", "sm.json"):
        assert stat.S_IMODE(os.stat(folder / name).st_mode) == mode, name


def test_an_output_that_resolves_to_an_input_is_refused(capsys, ball):
    folder, _, _ = ball
    os.symlink(folder / "ball.ply", folder / "link.ply")
    os.link(folder / "ball.ply", folder / "hard.ply")
    for target in ("link.ply", "hard.ply"):
        refused(capsys, folder, ("to-simplex", folder / "ball.ply", "-o", folder / target),
                f"{target}: the output path is an input")
    assert os.path.islink(folder / "link.ply")
    refused(capsys, folder, ("inspect", folder / "ball.ply", "--json", folder / "link.ply"), "is an input")


def test_a_symlink_to_another_file_is_written_through(capsys, ball):
    folder, _, _ = ball
    (folder / "old.ply").write_text("old")
    os.symlink(folder / "old.ply", folder / "link.ply")
    assert run(capsys, "to-simplex", folder / "ball.ply", "-o", folder / "link.ply")[0] == 0
    assert os.path.islink(folder / "link.ply")
    assert read_mesh(folder / "old.ply").points.shape[0] == 320


def test_several_inputs_with_a_file_output_is_a_usage_error(capsys, ball):
    folder, V, F = ball
    write_ply(folder / "other.ply", V, F)
    refused(capsys, folder, ("to-simplex", folder / "ball.ply", folder / "other.ply", "-o", folder / "out.ply"),
            "several inputs need an output folder", status=2)


def test_output_folders_one_rule_the_output_is_made_its_parent_must_exist(capsys, ball):
    folder, V, F = ball
    write_ply(folder / "other.ply", V, F)
    status, out, err = run(capsys, "to-simplex", folder / "ball.ply", folder / "other.ply", "-o", f"{folder / 'new'}/")
    assert status == 0, err
    assert sorted(os.listdir(folder / "new")) == ["ball.ply", "other.ply"]
    refused(capsys, folder, ("to-simplex", folder / "ball.ply", "-o", f"{folder / 'no' / 'deeper'}/"),
            "the folder it would go in", "does not exist")
    refused(capsys, folder, ("to-simplex", folder / "ball.ply", "-o", folder / "no" / "x.ply"),
            "the folder it would go in", "does not exist")
    refused(capsys, folder, ("report", folder / "ball.ply", "-o", folder / "no" / "report"),
            "the folder it would go in", "does not exist")


def test_report_carries_on_past_a_bad_input(capsys, tmp_path):
    write_ply(tmp_path / "ball.ply", *icosphere(1))
    V, F = icosphere(1)
    write_ply(tmp_path / "broken.ply", V, np.concatenate([F, F[:1]]))
    status, out, err = run(capsys, "report", tmp_path / "broken.ply", tmp_path / "ball.ply", "-o", tmp_path / "r",
                           "--cycles", "0", "--quiet")
    assert status == 1
    error_line(err, "broken.ply: faces with the same vertices as an earlier face")
    report = json.loads((tmp_path / "r" / "report.json").read_text())
    assert [m["name"] for m in report["meshes"]] == ["ball"]
    assert [f["input"] for f in report["failed"]] == [str(tmp_path / "broken.ply")]
    page = (tmp_path / "r" / "index.html").read_text()
    assert "Inputs that failed" in page and "broken.ply" in page and "repeats 0" in page
    assert not (tmp_path / "r" / "broken").exists()


# --- repair ------------------------------------------------------------------------------------

def bowtie_scan(n=24):
    """A range scan: a bumpy height field with a few squares missing so that 3 vertices are bowties."""
    u, v = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n), indexing="ij")
    z = 0.2 * np.sin(4 * u) * np.cos(3 * v) + 0.05 * np.sin(11 * u * v)
    V = np.stack([u, v, z], -1).reshape(-1, 3)
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    cells, removed = (n - 1) ** 2, []
    for i, j in ((5, 5), (11, 14), (17, 8)):
        for square in ((i + 1) * (n - 1) + j, i * (n - 1) + j + 1):
            removed += [square, square + cells]
    return V, F[np.setdiff1d(np.arange(len(F)), removed)]


def test_a_bowtie_scan_is_refused_then_converts_with_repair_and_tangent_planes_win(capsys, tmp_path):
    V, F = bowtie_scan()
    write_ply(tmp_path / "scan.ply", V, F)
    refused(capsys, tmp_path, ("to-simplex", tmp_path / "scan.ply", "-o", tmp_path / "sm.ply"),
            "vertices where separate fans of faces meet (3:", "--repair splits them")
    means = {}
    for method in ("tangent-planes", "center-of-mass"):
        status, out, err = run(capsys, "to-simplex", tmp_path / "scan.ply", "--repair", "--method", method,
                               "-o", tmp_path / f"sm-{method}.ply")
        assert status == 0, err
        assert "split 3 non-manifold vertices into 6, one per fan of faces" in out
        status, _, err = run(capsys, "to-triangles", tmp_path / f"sm-{method}.ply", "--method", method,
                             "-o", tmp_path / f"back-{method}.ply")
        assert status == 0, err
        back = read_mesh(tmp_path / f"back-{method}.ply")
        assert len(back.points) == len(V) + 3 and len(back.face_offsets) - 1 == len(F)
        status, out, err = run(capsys, "compare", tmp_path / "scan.ply", tmp_path / f"back-{method}.ply",
                               "--json", "-")
        assert status == 0, err
        means[method] = json.loads(out)["mean"]
    assert means["tangent-planes"] < 0.7 * means["center-of-mass"], means


def test_repair_is_never_the_default_and_says_what_it_changed(capsys, tmp_path):
    V, F = torus_grid(12, 8)
    faces = np.concatenate([F, F[[3]]])
    faces[7] = faces[7][::-1]
    write_ply(tmp_path / "t.ply", np.concatenate([V, [[5.0, 5, 5]]]), faces)
    status, out, err = run(capsys, "inspect", tmp_path / "t.ply", "--json", "-")
    info = json.loads(out)
    assert status == 0 and info["duplicate_faces"] == 1 and info["loose_vertices"] == 1
    status, out, err = run(capsys, "inspect", tmp_path / "t.ply", "--repair", "--json", "-")
    info = json.loads(out)
    assert info["repaired"] == [f"removed 1 duplicate face (face {len(F)} repeats 3)",
                                "reversed 1 face to orient 1 component consistently (face 7)",
                                f"dropped 1 loose vertex (in no face: vertex {len(V)})"]
    assert info["kind"] == "triangulation" and info["loose_vertices"] == 0 and info["duplicate_faces"] == 0


def test_a_non_orientable_surface_is_refused_and_repair_says_it_cannot_help(capsys, tmp_path):
    write_ply(tmp_path / "band.ply", *mobius_band())
    refused(capsys, tmp_path, ("to-simplex", tmp_path / "band.ply", "-o", tmp_path / "sm.ply"),
            "edges whose two faces disagree on orientation", "--repair reorients the faces of every orientable")
    refused(capsys, tmp_path, ("to-simplex", tmp_path / "band.ply", "--repair", "-o", tmp_path / "sm.ply"),
            "the surface is not orientable, so no orientation of its faces agrees",
            "--repair left 1 non-orientable component as it is (faces 0, 1, 2, 3, 4, …)")
    status, out, err = run(capsys, "report", tmp_path / "band.ply", "--repair", "-o", tmp_path / "report")
    assert status == 1 and "the surface is not orientable" in err


def test_repair_of_a_blend_keeps_its_vertex_groups_and_shape_keys(tmp_path):
    """A .blend input keeps what only Blender holds (vertex groups, shape keys) through --repair."""
    from simplex_dual.blender.attributes import read_shape_keys, read_vertex_groups
    from simplex_dual.blender.file_io import imported_mesh

    V, F = torus_grid(12, 8)
    faces = np.concatenate([F, F[[3]]])                       # a duplicate face: refused without --repair
    mesh = bpy.data.meshes.new("Scan")
    mesh.from_pydata(V.tolist(), [], faces.tolist())
    obj = bpy.data.objects.new("Scan", mesh)
    weights = np.linspace(0.1, 0.9, len(V))
    group = obj.vertex_groups.new(name="Hip")
    for index, weight in enumerate(weights):
        group.add([index], float(weight), "REPLACE")
    obj.shape_key_add(name="Basis", from_mix=False)
    obj.shape_key_add(name="Lift", from_mix=False).data.foreach_set("co", (V + [0, 0, 1.0]).astype(np.float32).ravel())
    path = tmp_path / "scan.blend"
    bpy.data.libraries.write(str(path), {obj})
    bpy.data.objects.remove(obj)
    bpy.data.meshes.remove(mesh)
    notes = []
    with imported_mesh(str(path), repair=True, notes=notes) as repaired:
        assert notes == [f"removed 1 duplicate face (face {len(F)} repeats 3)"]
        assert len(repaired.polygons) == len(F)
        groups = read_vertex_groups(repaired)
        shape_keys, _ = read_shape_keys(repaired)
    assert list(groups) == ["Hip"] and np.allclose(groups["Hip"], weights, atol=1e-6)
    assert list(shape_keys.co) == ["Basis", "Lift"] and np.allclose(shape_keys.co["Lift"], V + [0, 0, 1.0], atol=1e-6)


# --- fuzz through the command line -------------------------------------------------------------

def test_mutated_inputs_never_give_a_traceback_or_a_wrong_output(capsys, tmp_path):
    V, F = icosphere(1)
    seeds = {}
    write_ply(tmp_path / "seed.ply", V, F)
    seeds[".ply"] = (tmp_path / "seed.ply").read_bytes()
    binary_ply(tmp_path / "seed.ply", V, F)
    seeds["b.ply"] = (tmp_path / "seed.ply").read_bytes()
    write_obj(tmp_path / "seed.obj", V, F)
    seeds[".obj"] = (tmp_path / "seed.obj").read_bytes()
    rng = np.random.default_rng(7)
    outcomes = {0: 0, 1: 0}
    for k in range(45):
        key = list(seeds)[k % 3]
        data = bytearray(seeds[key])
        if rng.random() < 0.5:
            data = data[:int(rng.integers(len(data)))]
        else:
            for _ in range(int(rng.integers(1, 4))):
                data[int(rng.integers(len(data)))] = int(rng.choice(list(b"0123456789 .-naex\n\x00\xff")))
        source = tmp_path / f"m{k}{key[-4:]}"
        source.write_bytes(bytes(data))
        target = tmp_path / f"out{k}.ply"
        status, _, err = run(capsys, "to-simplex", source, "-o", target)
        assert status in (0, 1), err
        outcomes[status] += 1
        if status:
            error_line(err, source.name)
            assert not target.exists()
        else:
            mesh = parse_mesh(bytes(data), key[-4:])   # what the input holds, read again
            result = read_mesh(target)
            assert np.isfinite(result.points).all()
            assert len(result.face_offsets) - 1 == np.unique(mesh.corner_verts).size  # a face per vertex
    assert outcomes[1] > 10 and outcomes[0] > 3
    assert not [n for n in os.listdir(tmp_path) if n.startswith(".simplex_dual-")]
    assert not re.search("Traceback", capsys.readouterr().err)


def test_a_folder_conversion_carries_on_past_missing_and_folder_inputs(capsys, ball):
    folder, _, _ = ball
    (folder / "meshes").mkdir()
    status, out, err = run(capsys, "to-simplex", folder / "missing.ply", folder / "meshes", folder / "ball.ply",
                           "-o", f"{folder / 'out'}/")
    assert status == 1
    lines = err.strip().splitlines()
    assert len(lines) == 2 and "missing.ply: no such file" in lines[0] and "meshes: it is a folder" in lines[1]
    assert os.listdir(folder / "out") == ["ball.ply"]
