# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Batches on a Dask cluster (batch/cluster.py): a real `dask scheduler` and `dask worker`s on 127.0.0.1.

Every process listens on the loopback address only, on ports the OS picks (port 0, found
through the scheduler file), and every process a test starts is killed in its fixture's
teardown. The one-process run the cluster is compared with is the real command
(``python -m simplex_dual``) in a subprocess.
"""

import contextlib
import hashlib
import io
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from helpers import run_cli

from simplex_dual.batch.cli import ENTRY
from simplex_dual.batch.cluster import TEMPORARY_NAME, remove_stray_temporaries, run_on_cluster, write_worker_config
from simplex_dual.core.generators import icosphere, open_cap, torus_grid, write_obj, write_ply

W = repr(1 / 6)
OPTIONS = ["--method", "tangent-planes", "--w", W]


def environment(dask_config=None):
    """The workers' and the one-process run's environment: this package importable, Blender's profile a
    temporary folder (conftest), and unbuffered output, as on a terminal, for both (see docs/cluster.md)."""
    env = dict(os.environ)
    if dask_config:
        env["DASK_CONFIG"] = dask_config
    env["PYTHONPATH"] = os.environ["SIMPLEX_DUAL_IMPORT_PATH"] + os.pathsep + env.get("PYTHONPATH", "")
    env["PYTHONUNBUFFERED"] = "1"
    return env


def one_process_run(*args):
    return subprocess.run([sys.executable, "-m", "simplex_dual", *map(str, args)], env=environment(),
                          capture_output=True, text=True, timeout=120)


def driven(**kwargs):
    """run_on_cluster(**kwargs) in this process: (status, stdout, stderr, seconds)."""
    out, err = io.StringIO(), io.StringIO()
    start = time.perf_counter()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = run_on_cluster(entry=ENTRY, **kwargs)
    return status, out.getvalue(), err.getvalue(), time.perf_counter() - start


def error_lines(text):
    return [line for line in text.splitlines() if line.startswith("simplex_dual: error: ")]


def progress_lines(text):
    return [line for line in text.splitlines() if line.startswith("[") and " done] " in line]


def digests(folder):
    return {name: hashlib.sha256(open(os.path.join(folder, name), "rb").read()).hexdigest()
            for name in sorted(os.listdir(folder))}


def strays(folder):
    return sorted(name for name in os.listdir(folder) if name.startswith(".simplex_dual-"))


class Cluster:
    """`dask scheduler` and `dask worker` processes on 127.0.0.1, each in its own process group."""

    def __init__(self, folder, workers):
        self.folder, self.processes, self.workers = folder, {}, {}
        try:
            self.start_all(workers)
        except BaseException:
            self.close()
            raise

    def start_all(self, workers):
        folder = self.folder
        self.dask_config = write_worker_config(os.path.join(folder, "config"))
        scheduler_file = os.path.join(folder, "scheduler.json")
        self.processes["scheduler"] = self.start("scheduler", [
            "scheduler", "--host", "127.0.0.1", "--port", "0", "--scheduler-file", scheduler_file,
            "--no-dashboard", "--dashboard-address", "127.0.0.1:0"])
        deadline = time.monotonic() + 30
        while not os.path.exists(scheduler_file):
            assert time.monotonic() < deadline, "the scheduler did not start"
            time.sleep(0.05)
        time.sleep(0.1)  # the file is written in one go, but give the writer its close
        self.address = json.load(open(scheduler_file))["address"]
        assert self.address.startswith("tcp://127.0.0.1:")
        for k in range(workers):
            name = f"worker-{k}"
            self.processes[name] = self.start(name, [
                "worker", self.address, "--nthreads", "1", "--host", "127.0.0.1", "--name", name,
                "--no-dashboard", "--dashboard-address", "127.0.0.1:0",
                "--death-timeout", "20", "--local-directory", os.path.join(folder, name)])
        self.wait_for_workers(workers)

    def start(self, name, arguments):
        log = open(os.path.join(self.folder, f"{name}.log"), "w")
        return subprocess.Popen([sys.executable, "-m", "dask", *arguments], env=environment(self.dask_config),
                                stdout=log, stderr=subprocess.STDOUT, start_new_session=True)

    def client(self):
        from distributed import Client

        return Client(self.address, timeout=10, set_as_default=False)

    def wait_for_workers(self, count):
        with self.client() as client:
            client.wait_for_workers(count, timeout=30)
            self.workers = {info["name"]: address for address, info in client.scheduler_info()["workers"].items()}

    def kill(self, name):
        """SIGKILL a process and its children (a worker's nanny and worker process), as a crash would."""
        process = self.processes[name]
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)
        process.wait(timeout=10)

    def close(self):
        for name in list(self.processes):
            self.kill(name)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """Eight inputs (PLY and OBJ, closed and open) and two bad files, with one-process reference outputs."""
    root = tmp_path_factory.mktemp("cluster")
    inputs = root / "in"
    inputs.mkdir()
    for level in (2, 3, 4):
        write_ply(inputs / f"ball{level}.ply", *icosphere(level))
    write_ply(inputs / "torus.ply", *torus_grid(24, 12))
    write_obj(inputs / "torus.obj", *torus_grid(30, 10))
    write_obj(inputs / "cap.obj", *open_cap())
    write_ply(inputs / "bigger.ply", *torus_grid(120, 60))
    write_ply(inputs / "small.ply", *torus_grid(8, 6))
    (inputs / "garbage.ply").write_text("this is not a PLY file\n")
    fin = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], float)
    write_ply(inputs / "fin.ply", fin, np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]]))  # an edge of three faces
    paths = sorted(str(p) for p in inputs.iterdir())
    reference = root / "reference"
    reference.mkdir()
    done = one_process_run("to-simplex", *paths, "-o", f"{reference}/", *OPTIONS)
    return {"root": root, "inputs": paths, "reference": str(reference), "one_process": done}


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    running = Cluster(str(tmp_path_factory.mktemp("dask")), workers=2)
    try:
        yield running
    finally:
        running.close()


def planned(inputs, folder):
    return [os.path.join(folder, os.path.basename(p)) for p in inputs]


@pytest.fixture(scope="module")
def cluster_run(folder, cluster):
    out = folder["root"] / "on_cluster"
    out.mkdir()
    summary = folder["root"] / "summary.json"
    status, stdout, stderr, _ = driven(command="to-simplex", inputs=folder["inputs"],
                                       plan_output=planned(folder["inputs"], str(out)), argv_rest=OPTIONS,
                                       scheduler=cluster.address, json_path=str(summary))
    return {"out": str(out), "status": status, "stdout": stdout, "stderr": stderr,
            "summary": json.loads(summary.read_text())}


def test_a_folder_on_the_cluster_gives_the_one_process_run_s_files_lines_and_status(folder, cluster_run):
    reference, run = folder["one_process"], cluster_run
    assert reference.returncode == 1 and run["status"] == 1  # two bad files: 1, the others converted
    assert digests(run["out"]) == digests(folder["reference"])
    assert len(os.listdir(run["out"])) == len(folder["inputs"]) - 2
    # Line for line in input order, only the output folder differs.
    assert run["stdout"].replace(run["out"], "OUT") == reference.stdout.replace(folder["reference"], "OUT")
    assert error_lines(run["stderr"]) == error_lines(reference.stderr)
    assert [line.split(": ")[0] for line in error_lines(run["stderr"])] == ["simplex_dual"] * 2
    assert any("fin.ply" in line for line in error_lines(run["stderr"]))
    assert len(progress_lines(run["stderr"])) == len(folder["inputs"])
    assert "Traceback" not in run["stderr"]
    assert not strays(run["out"])


def test_the_json_summary_lists_every_input_with_its_status_time_and_worker(folder, cluster_run):
    summary = cluster_run["summary"]
    assert [entry["input"] for entry in summary["inputs"]] == folder["inputs"]
    failed = {os.path.basename(e["input"]) for e in summary["inputs"] if e["status"] == "failed"}
    assert failed == {"garbage.ply", "fin.ply"} and summary["failed"] == 2
    for entry in summary["inputs"]:
        assert entry["seconds"] >= 0 and entry["worker"]
        assert (entry["error"] is None) == (entry["status"] == "ok")
        assert entry["exit_status"] == (0 if entry["status"] == "ok" else 1)
    assert summary["workers"] == 2 and summary["lost_workers"] == []


def test_blender_is_imported_once_per_worker_not_once_per_task(cluster_run):
    entries = cluster_run["summary"]["inputs"]
    tasks_per_worker = {}
    for entry in entries:
        tasks_per_worker[entry["worker"]] = tasks_per_worker.get(entry["worker"], 0) + 1
    assert len(tasks_per_worker) <= 2
    assert max(tasks_per_worker.values()) >= 2  # a worker ran several tasks ...
    assert {entry["blender_loads"] for entry in entries} == {1}  # ... and had imported Blender once


def test_local_workers_give_the_same_files(folder, tmp_path):
    status, stdout, stderr, _ = driven(command="to-simplex", inputs=folder["inputs"],
                                       plan_output=planned(folder["inputs"], str(tmp_path)), argv_rest=OPTIONS,
                                       workers=2, json_path=str(tmp_path / "summary.json"))
    summary = json.loads((tmp_path / "summary.json").read_text())
    os.remove(tmp_path / "summary.json")
    assert status == 1, stderr
    assert digests(tmp_path) == digests(folder["reference"])
    assert error_lines(stderr) == error_lines(folder["one_process"].stderr)
    assert summary["scheduler"] == "local cluster of 2 workers" and summary["workers"] == 2
    assert {entry["blender_loads"] for entry in summary["inputs"]} == {1}


def test_a_report_on_the_cluster_is_the_one_process_report(cluster, tmp_path):
    write_ply(tmp_path / "ball.ply", *icosphere(2))
    write_ply(tmp_path / "torus.ply", *torus_grid(12, 7))
    (tmp_path / "bad.ply").write_text("not a mesh\n")
    inputs = [str(tmp_path / name) for name in ("ball.ply", "bad.ply", "torus.ply")]
    options = ["--methods", "tangent-planes", "--cycles", "2", "--quiet"]
    reference = run_cli("report", *inputs, "-o", tmp_path / "one", *options)  # in this process: no Blender start
    status, stdout, stderr, _ = driven(command="report", inputs=inputs, plan_output=str(tmp_path / "many"),
                                       argv_rest=options, scheduler=cluster.address)
    assert reference.returncode == status == 1  # the bad input; the others are reported
    assert error_lines(stderr) == error_lines(reference.stderr) and len(error_lines(stderr)) == 1
    assert stdout == f"{tmp_path / 'many' / 'index.html'}\n"
    assert reference.stdout.splitlines()[-1] == str(tmp_path / "one" / "index.html")
    one, many = (json.loads((tmp_path / name / "report.json").read_text()) for name in ("one", "many"))
    assert many == one and [mesh["name"] for mesh in many["meshes"]] == ["ball", "torus"]
    files = {name: sorted(os.path.relpath(os.path.join(d, f), tmp_path / name)
                          for d, _, fs in os.walk(tmp_path / name) for f in fs) for name in ("one", "many")}
    assert files["many"] == files["one"] and "index.html" in files["one"]  # and no part folder left


def test_a_report_of_only_bad_inputs_writes_nothing_and_names_them_as_given(cluster, tmp_path):
    (tmp_path / "bad.ply").write_text("not a mesh\n")
    with contextlib.chdir(tmp_path):  # a relative input: the worker gets its absolute path, the line says "bad.ply"
        status, stdout, stderr, _ = driven(command="report", inputs=["bad.ply"], plan_output="many",
                                           argv_rest=["--cycles", "0"], scheduler=cluster.address)
    reference = run_cli("report", "bad.ply", "-o", "one", "--cycles", "0", cwd=tmp_path)
    assert reference.returncode == status == 1 and stdout == ""
    assert error_lines(stderr) == error_lines(reference.stderr) and len(error_lines(stderr)) == 1
    assert error_lines(stderr)[0].startswith("simplex_dual: error: bad.ply: ")
    assert not (tmp_path / "one").exists() and not (tmp_path / "many").exists()


def free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_a_scheduler_that_is_not_there_is_one_line(folder, tmp_path):
    address = f"tcp://127.0.0.1:{free_port()}"  # nothing listens there
    status, stdout, stderr, seconds = driven(command="to-simplex", inputs=folder["inputs"][:2],
                                             plan_output=planned(folder["inputs"][:2], str(tmp_path)),
                                             argv_rest=OPTIONS, scheduler=address, connect_timeout=2)
    assert status == 1 and stdout == ""
    assert stderr.splitlines() == error_lines(stderr) and len(stderr.splitlines()) == 1
    assert stderr.startswith(f"simplex_dual: error: cannot reach the Dask scheduler at {address} (")
    assert seconds < 15 and os.listdir(tmp_path) == []


@pytest.mark.parametrize("scheduler, workers, fragment", [("tcp://127.0.0.1:1", 2, "not both"), (None, 0, "at least 1")])
def test_usage_errors_are_exit_2_before_anything_is_submitted(tmp_path, scheduler, workers, fragment):
    status, stdout, stderr, seconds = driven(command="to-simplex", inputs=["a.ply"], plan_output=["b.ply"],
                                             argv_rest=[], scheduler=scheduler, workers=workers)
    assert status == 2 and stdout == "" and len(stderr.splitlines()) == 1 and fragment in stderr
    assert seconds < 1


def test_only_this_run_s_temporaries_are_removed(tmp_path):
    since = time.time()
    old = tmp_path / ".simplex_dual-oldoldol.ply"
    old.write_text("")
    os.utime(old, (since - 3600, since - 3600))  # before the run: not ours
    new = tmp_path / ".simplex_dual-k3j_x9q2.ply"
    new.write_text("ply\nformat binary_little_endian")  # cut short by a killed writer
    kept = [tmp_path / "ball.ply", tmp_path / ".simplex_dual-notes.txt", tmp_path / ".simplex_dual-abc.ply"]
    for path in kept:
        path.write_text("")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / ".simplex_dual-subsub12.ply").write_text("")  # not in the run's folders
    assert TEMPORARY_NAME.match(new.name) and not TEMPORARY_NAME.match("simplex_dual-k3j_x9q2.ply")
    assert remove_stray_temporaries([str(tmp_path), str(tmp_path)], since) == [str(new)]
    assert old.exists() and all(path.exists() for path in kept) and not new.exists()
    assert (tmp_path / "sub" / ".simplex_dual-subsub12.ply").exists()


@pytest.fixture
def fault_cluster(tmp_path, request):
    (tmp_path / "dask").mkdir()
    running = Cluster(str(tmp_path / "dask"), workers=getattr(request, "param", 2))
    try:
        yield running
    finally:
        running.close()


def heavy_inputs(folder, count):
    paths = []
    for k in range(count):
        path = os.path.join(folder, f"part{k:02d}.ply")
        write_ply(path, *torus_grid(100 + 4 * k, 50))
        paths.append(path)
    return paths


def test_a_worker_killed_mid_run_loses_nothing_and_leaves_no_stray_file(fault_cluster, tmp_path):
    inputs_folder, out = tmp_path / "in", tmp_path / "out"
    inputs_folder.mkdir()
    out.mkdir()
    inputs = heavy_inputs(str(inputs_folder), 12)
    expected = tmp_path / "expected"
    expected.mkdir()
    assert run_cli("to-simplex", *inputs, "-o", f"{expected}/", *OPTIONS).returncode == 0
    victim = fault_cluster.workers["worker-1"]
    killed = {}

    def kill_halfway():
        """When a third of the outputs exist and worker-1 is running a task: a crash, and what a cut write leaves."""
        with fault_cluster.client() as client:
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                written = [n for n in os.listdir(out) if not n.startswith(".")]
                if len(written) >= 4 and client.processing().get(victim):
                    fault_cluster.kill("worker-1")
                    killed["after"] = len(written)
                    (out / ".simplex_dual-cut0ff_1.ply").write_bytes(b"ply\nformat binary")  # a cut write
                    return
                time.sleep(0.02)

    old = out / ".simplex_dual-older_12.ply"  # another run's, from before this one: kept
    old.write_text("")
    os.utime(old, (time.time() - 3600,) * 2)
    killer = threading.Thread(target=kill_halfway)
    killer.start()
    status, stdout, stderr, _ = driven(command="to-simplex", inputs=inputs, plan_output=planned(inputs, str(out)),
                                       argv_rest=OPTIONS, scheduler=fault_cluster.address,
                                       json_path=str(tmp_path / "summary.json"))
    killer.join()
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert killed, "the run ended before worker-1 could be killed"
    assert killed["after"] < len(inputs)
    assert status == 0, stderr
    assert digests(out) == {**digests(expected), old.name: digests(out)[old.name]}
    assert strays(out) == [old.name]
    assert summary["lost_workers"] == [victim]
    # The cut write planted above is removed; so may be the killed worker's own temporary, when the kill
    # came during its write (CI saw it once): anything else removed would be a file this run did not leave.
    removed = summary["stray_temporaries_removed"]
    assert str(out / ".simplex_dual-cut0ff_1.ply") in removed
    assert len(removed) <= 2 and all(os.path.dirname(path) == str(out) and TEMPORARY_NAME.match(os.path.basename(path))
                                     and path != str(old) for path in removed), removed
    assert stdout.count(" -> ") == len(inputs) and error_lines(stderr) == []


@pytest.mark.parametrize("fault_cluster", [1], indirect=True)
def test_a_scheduler_going_away_mid_run_is_one_line(fault_cluster, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    inputs = heavy_inputs(str(tmp_path), 10)

    def kill_scheduler_after_the_first_output():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not [n for n in os.listdir(out) if not n.startswith(".")]:
            time.sleep(0.02)
        fault_cluster.kill("scheduler")

    killer = threading.Thread(target=kill_scheduler_after_the_first_output)
    killer.start()
    status, stdout, stderr, seconds = driven(command="to-simplex", inputs=inputs,
                                             plan_output=planned(inputs, str(out)), argv_rest=OPTIONS,
                                             scheduler=fault_cluster.address, connect_timeout=2)
    killer.join()
    assert status == 1
    assert len(error_lines(stderr)) == 1, stderr and "Traceback" not in stderr
    assert error_lines(stderr)[0].startswith(f"simplex_dual: error: lost the Dask scheduler at "
                                             f"{fault_cluster.address} during the run (")
    assert [line for line in stderr.splitlines() if line not in error_lines(stderr)] == progress_lines(stderr)
    assert len(progress_lines(stderr)) < len(inputs)
    assert seconds < 30


def blender_version():
    import bpy

    return bpy.app.version


@pytest.mark.skipif("blender_version() < (4, 3)",
                    reason="bpy 4.2 as a module crashes in its own exit handlers once a class stayed registered "
                    "(Makefile, test-min): its workers' results are whole, their exit status is not")
def test_a_worker_process_that_ran_blender_ends_cleanly(cluster, tmp_path):
    """Blender's exit steps run in its own thread: SIGTERM ends a worker with status 0, not SIGSEGV at exit."""
    from simplex_dual.batch.cluster import run_command

    cluster.processes["solo"] = solo = cluster.start("solo", [
        "worker", cluster.address, "--no-nanny", "--nthreads", "1", "--host", "127.0.0.1", "--name", "solo",
        "--no-dashboard", "--dashboard-address", "127.0.0.1:0", "--local-directory", str(tmp_path / "solo")])
    ball = str(tmp_path / "ball.ply")
    write_ply(ball, *icosphere(1))
    with cluster.client() as client:
        client.wait_for_workers(3, timeout=30)
        (address,) = [a for a, info in client.scheduler_info()["workers"].items() if info["name"] == "solo"]
        result = client.submit(run_command, ENTRY, "to-simplex", ball, [ball, "-o", str(tmp_path / "sm.ply")],
                               workers=[address], pure=False).result()
    assert result.status == 0 and result.blender_loads == 1 and os.path.isfile(tmp_path / "sm.ply")
    solo.send_signal(signal.SIGTERM)
    assert solo.wait(timeout=30) == 0
