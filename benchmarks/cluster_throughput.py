# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Cluster throughput: the 20-mesh folder of batch_throughput.py on Dask with 1 and 2 workers.

* one process: ``to-simplex`` on the folder in this process (the baseline: one core);
* a running cluster (``--scheduler``): ``dask scheduler`` with 1 worker, one with 2
  workers, and one with 2 workers on Dask's default nanny environment
  (MALLOC_TRIM_THRESHOLD_=65536, see cluster.WORKER_CONFIG), on 127.0.0.1, each warmed by
  one pass (every worker has imported Blender); these and the one-process run are timed in
  rounds, each round in another order (the load of a shared machine varies), and the
  medians are reported, with the medians of the ratios within a round;
* a cold ``--workers 2`` run: the local cluster started, used and stopped by the run;
* the per-task overhead: the round trip of a trivial Dask task (``cluster.ping``), and of
  a trivial command through the task wrapper (``to-simplex --help``: capture, Blender
  thread, result), medians.

Triangles per second count the input triangles (after triangulation) over the wall time of
the whole command: reading, converting and writing every file.

    .venv/bin/python benchmarks/cluster_throughput.py [--rounds 5]
"""

import argparse
import contextlib
import io
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="simplex_dual_bench_"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from batch_throughput import inputs as folder_inputs  # noqa: E402  (the same 20 meshes)

from simplex_dual.batch.cli import ENTRY  # noqa: E402
from simplex_dual.batch.cluster import ping, run_command, run_on_cluster, write_worker_config  # noqa: E402

OPTIONS = ["--method", "tangent-planes", "--w", repr(1 / 6)]


def start_cluster(folder, workers, dask_defaults=False):
    """``dask scheduler`` and ``dask worker --nworkers N`` on 127.0.0.1; returns (address, processes).

    The workers use cluster.WORKER_CONFIG (glibc's malloc thresholds), as docs/cluster.md
    advises and ``--workers`` does, unless ``dask_defaults``.
    """
    scheduler_file = os.path.join(folder, "scheduler.json")
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    if not dask_defaults:
        env["DASK_CONFIG"] = write_worker_config(os.path.join(folder, "config"))
    loopback = ["--host", "127.0.0.1", "--no-dashboard", "--dashboard-address", "127.0.0.1:0"]
    log = open(os.path.join(folder, "dask.log"), "w")
    scheduler = subprocess.Popen([sys.executable, "-m", "dask", "scheduler", "--port", "0", *loopback,
                                  "--scheduler-file", scheduler_file], env=env, stdout=log, stderr=log,
                                 start_new_session=True)
    while not os.path.exists(scheduler_file):
        time.sleep(0.05)
    time.sleep(0.1)
    address = json.load(open(scheduler_file))["address"]
    worker = subprocess.Popen([sys.executable, "-m", "dask", "worker", address, "--nworkers", str(workers),
                               "--nthreads", "1", *loopback, "--local-directory", folder], env=env, stdout=log,
                              stderr=log, start_new_session=True)
    from distributed import Client

    with Client(address, timeout=30, set_as_default=False) as client:
        client.wait_for_workers(workers, timeout=60)
    return address, [scheduler, worker]


def stop(processes):
    for process in processes:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)
        process.wait()


def timed_run(paths, out, **engine):
    """Wall seconds of one to-simplex run of ``paths`` into ``out`` (emptied first), and its exit status."""
    for name in os.listdir(out):
        os.remove(os.path.join(out, name))
    targets = [os.path.join(out, os.path.basename(p)) for p in paths]
    sink = io.StringIO()
    start = time.perf_counter()
    with contextlib.redirect_stdout(sink), contextlib.redirect_stderr(sink):
        if engine:
            status = run_on_cluster("to-simplex", paths, targets, OPTIONS, entry=ENTRY, **engine)
        else:
            from simplex_dual.batch.cli import main

            status = main(["to-simplex", *paths, "-o", out + "/", *OPTIONS])
    elapsed = time.perf_counter() - start
    assert status == 0 and len(os.listdir(out)) == len(paths), sink.getvalue()[-2000:]
    return elapsed


def round_trip_ms(address, call, repeats):
    from distributed import Client

    with Client(address, timeout=30, set_as_default=False) as client:
        client.submit(call, pure=False).result()  # warm
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            client.submit(call, pure=False).result()
            times.append(time.perf_counter() - start)
    return 1000 * float(np.median(times))


def trivial_command():
    return run_command(ENTRY, "to-simplex", "--help", ["--help"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5, help="timed rounds of every engine (default 5)")
    args = parser.parse_args()
    from simplex_dual.batch.cli import read_arrays

    with tempfile.TemporaryDirectory() as work:
        source, out = os.path.join(work, "in"), os.path.join(work, "out")
        os.makedirs(source)
        os.makedirs(out)
        paths = folder_inputs(source)
        triangles = sum(len(read_arrays(p, triangulate=True)[3]) for p in paths)
        print(f"{len(paths)} meshes, {triangles:,} triangles; {os.cpu_count()} cores; "
              f"load average {os.getloadavg()[0]:.2f} at the start")
        clusters = {}
        kinds = {1: (1, False), 2: (2, False), "2, Dask's default": (2, True)}
        try:
            for kind, (workers, dask_defaults) in kinds.items():
                folder = os.path.join(work, f"dask{len(clusters)}")
                os.makedirs(folder)
                clusters[kind] = start_cluster(folder, workers, dask_defaults)
                timed_run(paths, out, scheduler=clusters[kind][0])  # warm: Blender imported on every worker
            timed_run(paths, out)  # warm: Blender imported in this process
            engines = ["one process", *kinds]
            seconds = {engine: [] for engine in engines}
            for round_ in range(args.rounds):  # each round in another order: the load of a shared machine varies
                for engine in engines[round_ % len(engines):] + engines[:round_ % len(engines)]:
                    cluster = {} if engine == "one process" else {"scheduler": clusters[engine][0]}
                    seconds[engine].append(timed_run(paths, out, **cluster))
            ping_ms = round_trip_ms(clusters[1][0], ping, 50)
            command_ms = round_trip_ms(clusters[1][0], trivial_command, 30)
        finally:
            for _, processes in clusters.values():
                stop(processes)
        cold = timed_run(paths, out, workers=2)
    names = {"one process": "one process (no Dask)", 1: "running cluster, 1 worker", 2: "running cluster, 2 workers",
             "2, Dask's default": "running cluster, 2 workers, Dask's default malloc trim"}
    rows = [(names[engine], float(np.median(times)), f"median of {args.rounds}") for engine, times in seconds.items()]
    rows.append(("--workers 2, cold (cluster start and Blender imports included)", cold, "one run"))
    print(f"{'engine':64s} {'seconds':>8s} {'M triangles/s':>14s}")
    for name, wall, note in rows:
        print(f"{name:64s} {wall:8.2f} {triangles / wall / 1e6:14.3f}   ({note})")
    for a, b in ((1, 2), ("one process", 1), ("one process", 2)):
        ratio = np.median(np.array(seconds[a]) / np.array(seconds[b]))
        print(f"time of {names[a]} / {names[b]}, median over the rounds: {ratio:.2f}")
    print(f"per-task overhead: trivial Dask task round trip {ping_ms:.1f} ms; "
          f"trivial command through the task wrapper {command_ms:.1f} ms (medians)")
    print(f"load average {os.getloadavg()[0]:.2f} at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
