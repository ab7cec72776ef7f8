# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Batches on a Dask cluster: ``--scheduler tcp://HOST:PORT`` (an existing cluster) or ``--workers N``.

Each input is one Dask task, and the task is the one-process command itself on that one
input: :func:`run_command` calls ``batch.cli.main([command, IN, "-o", OUT, …the same
options])`` on a worker, with its stdout and stderr captured, and returns a
:class:`TaskResult`. Outputs, exit statuses and the one-line errors are therefore those of
the one-process run. ``report``'s index spans every input, so its task
(:func:`report_part`) runs ``main(["report", IN, "-o", PART, …])`` into a folder of its
own, moves the input's folder into DIR and returns its report.json; the driver writes one
``report.json`` and ``index.html`` over all of them (:func:`_run_report`).

The driver (:func:`run_on_cluster`, called by ``batch.cli``):

* prints each task's stdout and stderr lines in input order, each as soon as every earlier
  input has finished, so stdout is line for line the one-process run's; progress lines
  ``[ k/N done] NAME: S s on HOST:PID`` go to stderr in completion order;
* exits 0 when every task succeeded, 1 when any failed or the scheduler cannot be reached
  or goes away (one line), 2 for usage errors found before anything is submitted;
* writes the ``--json`` summary: each input with its status, time and worker.

Workers: each worker process imports Blender once, on its first task, in one dedicated
thread that runs all of that process's Blender work (Blender binds its context to the
thread that imported it: ``bpy.ops`` from any other thread fails with "context is
incorrect"). Tasks of one process therefore run one at a time whatever ``--nthreads``,
and Blender's exit steps run in that thread too when the worker process ends.

Faults: tasks are submitted with ``retries=2``, and a killed worker's tasks are
rescheduled by Dask. Outputs are written to a temporary file and renamed
(``blender.file_io``), so a killed writer can leave only a temporary; when the scheduler
reports that a worker died while running a task of this run, the driver removes, at the
end, the temporaries (``.simplex_dual-XXXXXXXX.ext``) modified since the run started in the
run's own output folders (:func:`remove_stray_temporaries`). A report task's folder
(``DIR/.simplex_dual-part-RUN-K``) is named by the run, and removed by the driver in any case.

This module imports neither Dask nor Blender at import time: the extension zip does not
ship Dask, and a worker must import Blender in its Blender thread, not while unpickling.
"""

import atexit
import contextlib
import gc
import importlib
import io
import json
import os
import queue
import re
import socket
import sys
import tempfile
import threading
import time
import uuid
from typing import Any, NamedTuple

PROG = "simplex_dual"
COMMANDS = ("to-simplex", "to-triangles", "report")
CONNECT_TIMEOUT = 5.0  # seconds to reach a scheduler, and to get it back after losing it
RETRIES = 2            # reruns of a task that raised; a killed worker's tasks are rescheduled anyway
# The temporaries of blender.file_io's writes: tempfile.mkstemp(prefix=".simplex_dual-"),
# 8 random characters from [a-z0-9_], then the final file's extension.
TEMPORARY_NAME = re.compile(r"\.simplex_dual-[a-z0-9_]{8}\.[A-Za-z0-9]+\Z")


class TaskResult(NamedTuple):
    """What one task did: the one-process command's exit status and printed text for ``input``.

    ``seconds``: wall time on the worker. ``worker``: ``HOST:PID``. ``blender_loads``: how many
    times that worker process has imported Blender (1: once per worker). ``value``: the
    report entry for a ``report`` task, else None.
    """
    input: str
    status: int
    stdout: str
    stderr: str
    seconds: float
    worker: str
    blender_loads: int
    value: Any = None


# ---------------------------------------------------------------- worker side

class _BlenderThread:
    """The one thread of a worker process that imports and uses Blender.

    A daemon thread with a queue, not a thread pool: it must still be alive at interpreter
    exit, when Blender's own teardown has to run in it (see :func:`_blender_teardown`).
    """

    def __init__(self):
        self.jobs = queue.SimpleQueue()
        threading.Thread(target=self._serve, name="simplex_dual-blender", daemon=True).start()

    def _serve(self):
        while True:
            job, done, outcome = self.jobs.get()
            try:
                outcome.append((True, job()))
            except BaseException as error:  # handed to the caller's thread
                outcome.append((False, error))
            done.set()

    def call(self, job, timeout=None):
        """``job()`` in the Blender thread; its value, or its exception raised here."""
        done, outcome = threading.Event(), []
        self.jobs.put((job, done, outcome))
        if not done.wait(timeout):
            raise TimeoutError("the Blender thread is busy")
        ok, value = outcome[0]
        if not ok:
            raise value
        return value


_blender = None
_blender_lock = threading.Lock()
BLENDER_LOADS = 0  # imports of bpy by this process's Blender thread (1 after the first task: once per worker)


def _blender_thread():
    global _blender
    with _blender_lock:
        if _blender is None:
            _blender = _BlenderThread()
        return _blender


def entry_point(name):
    """The command-line function named ``"package.module:function"``, imported here (in the Blender thread).

    The driver names the command line it runs (``batch.cli`` passes its own ``main``) rather than
    this module importing it: the engine runs whatever command line it is given, and the
    import goes one way.
    """
    module, function = name.split(":")
    return getattr(importlib.import_module(module), function)


def _load_blender(entry):
    """Import bpy, then the command line ``entry``, in the calling (Blender) thread the first time; later
    calls find them in the module cache."""
    global BLENDER_LOADS
    if BLENDER_LOADS == 0:
        if "bpy" in sys.modules:
            raise RuntimeError("Blender was already imported by another thread of this worker process; "
                               "run simplex_dual tasks on workers of their own")
        import bpy  # noqa: F401

        entry_point(entry)  # the command's modules too: a task's time is then its own work
        BLENDER_LOADS += 1
        # Registered after bpy's own exit hooks, so it runs before them (atexit is last in, first out).
        atexit.register(_end_blender_in_its_thread)


def _blender_teardown():
    """Blender's exit steps, in its own thread: its add-ons disabled, then the bpy module's exit.

    Left to the interpreter's exit they run in the main thread, where Blender has no
    context: WM_exit_ex crashes (SIGSEGV) and every worker process ends with signal 11.
    The module's exit runs when its ``_bpy_detect_exit_singleton`` capsule is freed; both
    names are Blender's, so anything missing here just leaves the default exit.
    """
    import addon_utils

    atexit.unregister(addon_utils.disable_all)
    addon_utils.disable_all()
    for name in ("_bpy", "bpy.types"):
        module = sys.modules.get(name)
        if module is not None:
            module.__dict__.pop("_bpy_detect_exit_singleton", None)
    gc.collect()


def _end_blender_in_its_thread():
    with contextlib.suppress(Exception):
        _blender_thread().call(_blender_teardown, timeout=30)


def _flush_c_stdio():
    """Flush the C library's stdout buffer (Blender's own prints), where the platform allows."""
    try:
        import ctypes

        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError, TypeError):
        pass


@contextlib.contextmanager
def _captured_output():
    """Capture what is printed: stdout at the file-descriptor level, stderr as sys.stderr.

    stdout is captured as the one-process run's terminal receives it: Blender echoes operator
    reports ("Info: File exported successfully") into sys.stdout while ``file_io`` has fd 1
    silenced, so replacing sys.stdout by a string buffer would keep lines the one-process
    run never shows. stderr is the Python-level stream only: the worker's own log goes there.
    Yields a list that holds (stdout, stderr) after the block.
    """
    sys.stdout.flush()
    _flush_c_stdio()
    saved = os.dup(1)
    errors = io.StringIO()
    texts = []
    with tempfile.TemporaryFile() as capture:
        os.dup2(capture.fileno(), 1)
        try:
            with contextlib.redirect_stderr(errors):
                yield texts
        finally:
            sys.stdout.flush()
            _flush_c_stdio()
            os.dup2(saved, 1)
            os.close(saved)
            capture.seek(0)
            texts[:] = [capture.read().decode("utf-8", "replace"), errors.getvalue()]


def _in_blender_thread(entry, source, work, *args, drop_line=None):
    """Run ``work(*args) -> (status, value)`` in this process's Blender thread; returns a TaskResult.

    ``entry``: the command line's entry point (:func:`entry_point`), loaded with Blender.
    ``drop_line``: a stdout line to leave out (a report part's own index path).
    """
    def job():
        with _captured_output() as texts:
            start = time.perf_counter()
            try:
                _load_blender(entry)
                start = time.perf_counter()  # the time of the work, without the one Blender import
                status, value = work(*args)
            except Exception as error:  # never a traceback: one line, as batch.cli.main does
                print(f"{PROG}: error: {source}: internal error on a worker ({type(error).__name__}: {error})",
                      file=sys.stderr)
                status, value = 1, None
        stdout, stderr = texts
        if drop_line is not None:
            stdout = "".join(line for line in stdout.splitlines(keepends=True) if line.rstrip("\n") != drop_line)
        return TaskResult(source, status, stdout, stderr, time.perf_counter() - start,
                          f"{socket.gethostname()}:{os.getpid()}", BLENDER_LOADS, value)

    return _blender_thread().call(job)


def _main(entry, argv):
    return entry_point(entry)(argv), None  # loaded with Blender by _load_blender, in the Blender thread


def run_command(entry, command, source, argv):
    """The task of one input: ``entry([command, *argv])`` (the command line's ``main``) on this worker;
    a TaskResult for ``source``."""
    return _in_blender_thread(entry, source, _main, entry, [command, *argv])


def _report_part(entry, path, folder, part, argv):
    """``report`` on one input into a folder of its own (``part``), then its input's folder moved into ``folder``.

    Returns (exit status, the part's report.json dict or None). The report's index spans
    every input, so each task writes its own index in ``part`` and the driver merges them;
    the per-input folders (DIR/NAME/…) are moved file by file with os.replace.
    """
    import shutil

    try:
        status = entry_point(entry)(["report", path, "-o", part, *argv])
        report = None
        listing = os.path.join(part, "report.json")
        if os.path.isfile(listing):
            with open(listing) as stream:
                report = json.load(stream)
        for name in sorted(os.listdir(part)) if os.path.isdir(part) else []:
            if os.path.isdir(os.path.join(part, name)):
                _move_tree(os.path.join(part, name), os.path.join(folder, name))
    finally:
        shutil.rmtree(part, ignore_errors=True)
    return status, report


def _move_tree(source, target):
    """Move the files of folder ``source`` into ``target`` (created as needed), each one atomically."""
    for root, _, names in os.walk(source):
        destination = os.path.join(target, os.path.relpath(root, source))
        os.makedirs(destination, exist_ok=True)
        for name in names:
            os.replace(os.path.join(root, name), os.path.join(destination, name))


def report_part(entry, path, folder, part, argv):
    """Task: ``report`` on one input (see :func:`_report_part`); its index line is left out of its stdout."""
    index = os.path.join(os.path.abspath(part), "index.html")
    return _in_blender_thread(entry, path, _report_part, entry, path, folder, part, argv, drop_line=index)


def ping():
    """A trivial task: the per-task round trip of the engine alone (benchmarks)."""
    return os.getpid()


# ---------------------------------------------------------------- driver side


class ClusterError(Exception):
    """The cluster cannot be reached, or went away: one line, exit status 1."""


class SchedulerLostError(ClusterError):
    """The scheduler went away during the run."""


def say_error(message):
    print(f"{PROG}: error: {message}", file=sys.stderr, flush=True)


def remove_stray_temporaries(folders, since):
    """Remove the write temporaries a killed writer left in ``folders``; returns their paths.

    Only names ``.simplex_dual-XXXXXXXX.ext`` (``blender.file_io``'s mkstemp pattern), only
    files modified at or after ``since`` (epoch seconds, the run's start: older ones are not
    this run's), only directly in the given folders. A SIGKILLed writer cannot run its
    ``finally``; every other failure removes its own temporary.
    """
    removed = []
    for folder in sorted(set(folders)):
        try:
            names = os.listdir(folder)
        except OSError:
            continue
        for name in names:
            path = os.path.join(folder, name)
            if not TEMPORARY_NAME.match(name):
                continue
            try:
                if os.path.isfile(path) and os.stat(path).st_mtime >= since:
                    os.remove(path)
                    removed.append(path)
            except OSError:
                pass
    return removed


@contextlib.contextmanager
def _quiet_dask_logs():
    """No log records while the run talks to Dask: a lost worker or scheduler would add lines of
    Dask's own to stderr (and ``distributed.client`` has a level of its own, so muting the
    ``distributed`` logger is not enough); this run says what happened in one line."""
    import logging

    before = logging.root.manager.disable
    logging.disable(logging.CRITICAL)
    try:
        yield
    finally:
        logging.disable(before)


# Dask's nanny starts each worker process with MALLOC_TRIM_THRESHOLD_=65536, which turns off
# glibc's adaptive thresholds: every large numpy temporary is then mapped and unmapped anew,
# and a conversion takes 1.7-2 times as long as in one process (docs/cluster.md). Null
# unsets it (distributed.nanny: "allow unsetting a variable ... by setting its value to None").
WORKER_CONFIG = """\
# simplex_dual: glibc's own malloc thresholds in worker processes (see docs/cluster.md).
distributed:
  nanny:
    pre-spawn-environ:
      MALLOC_TRIM_THRESHOLD_: null
"""


def write_worker_config(folder):
    """Write :data:`WORKER_CONFIG` as ``folder``/simplex_dual.yaml; returns ``folder`` (for ``DASK_CONFIG``)."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "simplex_dual.yaml"), "w") as stream:
        stream.write(WORKER_CONFIG)
    return folder


def _package_parent():
    """The folder to put on a local worker's PYTHONPATH so that it imports this package by the same name."""
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _connect(scheduler, workers, connect_timeout):
    """(client, close_local or None, address). Raises ClusterError with the one-line reason."""
    from distributed import Client

    if scheduler is not None:
        try:
            _check_reachable(scheduler, connect_timeout)
            return Client(scheduler, timeout=connect_timeout, set_as_default=False), None, scheduler
        except Exception as error:  # OSError, TimeoutError; ValueError, TypeError for a malformed address
            raise ClusterError(f"cannot reach the Dask scheduler at {scheduler} ({_reason(error)})") from None
    return _local_cluster(workers)


def _check_reachable(address, timeout):
    """Open and close a TCP connection to a ``tcp://`` scheduler address: a refused or
    unroutable address fails at once, before a Client exists (a Client that failed to
    connect complains again when it is garbage-collected at exit)."""
    from distributed.comm.addressing import parse_address, parse_host_port

    scheme, location = parse_address(address)
    if scheme == "tcp":
        host, port = parse_host_port(location)
        socket.create_connection((host, port), timeout=timeout).close()


def _reason(error):
    if isinstance(error, OSError) and error.strerror:
        return error.strerror
    text = str(error).strip()
    return text.splitlines()[-1] if text else type(error).__name__


def _local_cluster(workers):
    """A scheduler in this process and ``dask worker --nworkers N`` in a subprocess, all on 127.0.0.1.

    The workers are a fresh interpreter rather than multiprocessing children of this one:
    a child inherits this process's sys.path, where Blender has put its own ``bpy``
    package (scripts/modules), which hides the bpy module in the child. They are the same
    ``dask worker`` a remote machine runs. Returns (client, close, address).
    """
    import logging
    import shutil
    import subprocess

    from distributed import Client, LocalCluster

    scratch = tempfile.mkdtemp(prefix="simplex_dual-dask-")
    cluster = process = None

    def close():
        if process is not None:
            _stop(process)
        if cluster is not None:
            with contextlib.suppress(Exception):
                cluster.close()
        shutil.rmtree(scratch, ignore_errors=True)

    try:
        cluster = LocalCluster(n_workers=0, processes=True, host="127.0.0.1", scheduler_port=0,
                               dashboard_address="127.0.0.1:0", silence_logs=logging.CRITICAL)
        address = cluster.scheduler_address
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (_package_parent(), env.get("PYTHONPATH")) if p)
        # Unbuffered, as on a terminal: Blender's C-level chatter then stays inside file_io's
        # silenced windows instead of surfacing later in a task's output.
        env["PYTHONUNBUFFERED"] = "1"
        env["DASK_CONFIG"] = write_worker_config(os.path.join(scratch, "config"))
        with open(os.path.join(scratch, "workers.log"), "w") as log:
            process = subprocess.Popen(
                [sys.executable, "-m", "dask", "worker", address, "--nworkers", str(workers), "--nthreads", "1",
                 "--host", "127.0.0.1", "--no-dashboard", "--dashboard-address", "127.0.0.1:0",
                 "--death-timeout", "30", "--local-directory", scratch],
                env=env, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                start_new_session=os.name == "posix")
        client = Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
        try:
            client.wait_for_workers(workers, timeout=60 + 5 * workers)
        except Exception:
            client.close()
            raise
    except Exception as error:
        close()
        raise ClusterError(f"cannot start a local Dask cluster of {workers} workers ({_reason(error)})") from None
    return client, close, address


def _stop(process, grace=5.0):
    """End a worker subprocess and its worker processes: SIGTERM (Dask closes cleanly), then SIGKILL."""
    import signal
    import subprocess

    def send(sig):
        with contextlib.suppress(ProcessLookupError, PermissionError):
            if os.name == "posix":
                os.killpg(process.pid, sig)
            else:
                process.kill()

    send(signal.SIGTERM)
    try:
        process.wait(timeout=grace)
    except subprocess.TimeoutExpired:
        send(getattr(signal, "SIGKILL", signal.SIGTERM))
        process.wait(timeout=grace)


def _lost_workers(client, keys, since):
    """Workers the scheduler removed, unexpectedly, while they ran a task of ``keys`` (since ``since``)."""
    try:
        events = client.get_events("all")
    except Exception:
        return []
    lost = []
    for stamp, message in events:
        if (isinstance(message, dict) and message.get("action") == "remove-worker" and stamp >= since - 60
                and not message.get("expected") and keys & set(message.get("processing-tasks") or ())):
            lost.append(message.get("worker"))
    return lost


class _OrderedPrinter:
    """Prints each input's captured lines in input order, as soon as every earlier input has finished."""

    def __init__(self, count, echo_stdout=True):
        self.results, self.next, self.echo_stdout = [None] * count, 0, echo_stdout

    def add(self, index, result):
        self.results[index] = result
        while self.next < len(self.results) and self.results[self.next] is not None:
            done = self.results[self.next]
            if self.echo_stdout and done.stdout:
                sys.stdout.write(done.stdout)
                sys.stdout.flush()
            if done.stderr:
                sys.stderr.write(done.stderr)
                sys.stderr.flush()
            self.next += 1


def _gather(client, futures, names, address, quiet, echo_stdout=True, shown=None):
    """Wait for every future; print as described in the module doc; returns [TaskResult] in input order.

    ``shown``: {absolute input: the input as the command line spelled it}; error lines name
    an input as the one-process run does (tasks get absolute paths: a worker has its own
    working folder).

    A task that failed on the engine's side (its worker died too often, its code raised) gets
    a TaskResult with status 1 and one error line. Raises ClusterError when the scheduler goes away.
    """
    from concurrent.futures import CancelledError

    from distributed import as_completed

    index_of = {future.key: k for k, future in enumerate(futures)}
    printer = _OrderedPrinter(len(futures), echo_stdout)
    finished = 0
    for future in as_completed(futures, loop=client.loop):
        k = index_of[future.key]
        try:
            result = future.result()
        except (CancelledError, OSError):  # not by this run: the connection to the scheduler is gone
            # (a task never raises: batch.cli.main and _in_blender_thread turn every error into a line)
            raise SchedulerLostError(f"lost the Dask scheduler at {address} during the run "
                                     f"({finished} of {len(futures)} inputs finished)") from None
        except Exception as error:  # the task's worker died too often, or the task could not start
            reason = str(error).strip().splitlines()[-1] if str(error).strip() else type(error).__name__
            result = TaskResult(names[k], 1, "", f"{PROG}: error: {names[k]}: the cluster could not run it "
                                f"({type(error).__name__}: {reason})\n", 0.0, "", 0)
        if shown and shown.get(result.input, result.input) != result.input:
            result = _respelled(result, shown[result.input])
        finished += 1
        if not quiet:
            where = f" on {result.worker}" if result.worker else ""
            print(f"[{finished:3d}/{len(futures)} done] {os.path.basename(names[k])}: "
                  f"{result.seconds:.2f} s{where}", file=sys.stderr, flush=True)
        printer.add(k, result)
    return printer.results


def _respelled(result, given):
    """``result`` with its input named ``given`` in its error lines and report entries."""
    before, after = f"{PROG}: error: {result.input}: ", f"{PROG}: error: {given}: "
    stderr = "".join(after + line[len(before):] if line.startswith(before) else line
                     for line in result.stderr.splitlines(keepends=True))
    value = result.value
    if isinstance(value, dict) and value.get("failed"):
        value = {**value, "failed": [{**failure, "input": given} if failure.get("input") == result.input else failure
                                     for failure in value["failed"]]}
    return result._replace(stderr=stderr, value=value)


def _check_json_target(json_path, inputs):
    if json_path and json_path != "-":
        target = os.path.abspath(json_path)
        if target in [os.path.abspath(p) for p in inputs]:
            return f"{json_path}: the output path is an input; refusing to overwrite it"
        if not os.path.isdir(os.path.dirname(target)):
            return f"{json_path}: the output folder does not exist"
    return None


def _write_json(json_path, summary):
    text = json.dumps(summary, indent=2) + "\n"
    if json_path == "-":
        sys.stdout.write(text)
        return
    from ..blender.file_io import write_text  # the atomic write every output uses

    write_text(json_path, text)


def run_on_cluster(command, inputs, plan_output, argv_rest, scheduler=None, workers=None, json_path=None,
                   connect_timeout=CONNECT_TIMEOUT, quiet=False, *, entry):
    """Run ``command`` with each input as one Dask task; returns the exit status (0, 1 or 2).

    ``entry``: the command line every task runs, named ``"package.module:function"``
    (``batch.cli`` passes its ``main``; see :func:`entry_point`).
    ``command``: 'to-simplex', 'to-triangles' or 'report'. ``inputs``: the input paths.
    ``plan_output``: for the conversions, the output path of each input, as the one-process
    plan names them (``batch.cli.plan_conversions``); for ``report``, the report folder.
    ``argv_rest``: the command's other options, passed to every task unchanged (conversions:
    ``--method M --w W [--object NAME]``; report: ``--methods M,M --cycles N [--quiet]``).
    ``scheduler``: address of an existing scheduler (``tcp://HOST:PORT``), or ``workers``: start
    a local cluster of that many worker processes (one thread each) for this run.
    ``json_path``: where to write the summary (``-``: stdout, instead of the tasks' lines).
    ``quiet``: no progress lines.
    """
    if command not in COMMANDS:
        raise ValueError(f"{command!r} does not run on a cluster; expected one of {COMMANDS}")
    if scheduler is not None and workers is not None:
        say_error("give --scheduler ADDRESS (an existing cluster) or --workers N (a local one), not both")
        return 2
    if scheduler is None and workers is None:
        raise ValueError("run_on_cluster needs either a scheduler address or a number of workers")
    if workers is not None and workers < 1:
        say_error(f"--workers must be at least 1, got {workers}")
        return 2
    if not __name__.startswith("simplex_dual."):
        say_error("--scheduler and --workers run in the project's Python (python -m simplex_dual …), "
                  "not inside Blender")
        return 2
    try:
        import distributed  # noqa: F401
    except ImportError:
        say_error("--scheduler and --workers need the dask and distributed packages "
                  "(pip install -r requirements.txt)")
        return 2
    problem = _check_json_target(json_path, inputs)
    if problem:
        say_error(problem)
        return 1
    if command == "report":
        quiet = quiet or "--quiet" in argv_rest
        folder = os.path.abspath(plan_output)
        outputs = [os.path.join(folder, os.path.splitext(os.path.basename(p))[0]) for p in inputs]
        folders = [folder]
    else:
        outputs = [os.path.abspath(p) for p in plan_output]
        if len(outputs) != len(inputs):
            raise ValueError(f"{len(inputs)} inputs but {len(outputs)} outputs")
        folders = [os.path.dirname(p) for p in outputs]
    folders += [os.path.realpath(f) for f in folders]  # file_io writes its temporary beside a symlink's target
    shown = {os.path.abspath(p): p for p in inputs}
    inputs = [os.path.abspath(p) for p in inputs]
    started = time.time()
    token = uuid.uuid4().hex[:12]
    with _quiet_dask_logs():
        try:
            client, close_local, address = _connect(scheduler, workers, connect_timeout)
        except ClusterError as error:
            say_error(error)
            return 1
        summary = {"command": command, "engine": "dask",
                   "scheduler": address if scheduler else f"local cluster of {workers} workers",
                   "workers": len(client.scheduler_info().get("workers", {})), "inputs": []}
        if not summary["workers"] and not quiet:
            print(f"[  0/{len(inputs)} done] the scheduler at {address} has no workers yet; the tasks wait for one",
                  file=sys.stderr, flush=True)
        keys, scheduler_lost = set(), False
        try:
            def submit(function, name, *args, phase):
                key = f"simplex_dual-{command}-{phase}-{name}-{token}"
                keys.add(key)
                return client.submit(function, *args, key=key, retries=RETRIES, pure=False)

            def gather(futures):
                return _gather(client, futures, inputs, address, quiet, echo_stdout=json_path != "-", shown=shown)

            if command == "report":
                results = _run_report(entry, submit, gather, inputs, folder, argv_rest, token,
                                      echo_stdout=json_path != "-", shown=shown)
            else:
                # Each task writes one file (-o FILE), which needs its folder; the one-process run
                # makes -o DIR/ at its first write, so a folder made here and left empty is removed.
                made = [f for f in dict.fromkeys(folders) if not os.path.isdir(f)]
                for new_folder in made:
                    os.makedirs(new_folder, exist_ok=True)
                try:
                    results = gather([submit(run_command, k, entry, command, source, [source, "-o", target, *argv_rest],
                                             phase="task")
                                      for k, (source, target) in enumerate(zip(inputs, outputs))])
                finally:
                    for new_folder in made:
                        with contextlib.suppress(OSError):
                            os.rmdir(new_folder)  # only if still empty
        except ClusterError as error:
            scheduler_lost = isinstance(error, SchedulerLostError)
            say_error(error)
            return 1
        finally:
            lost = _lost_workers(client, keys, started) if keys and not scheduler_lost else []
            removed = remove_stray_temporaries(folders, started) if lost else []
            with contextlib.suppress(Exception):
                client.close(timeout=connect_timeout)
            if close_local is not None:
                close_local()
    summary["seconds"] = time.time() - started
    for source, target, result in zip(inputs, outputs, results):
        error_lines = [line for line in result.stderr.splitlines() if line.startswith(f"{PROG}: error: ")]
        summary["inputs"].append({"input": source, "output": target,
                                  "status": "ok" if result.status == 0 else "failed",
                                  "exit_status": result.status, "seconds": result.seconds,
                                  "worker": result.worker, "blender_loads": result.blender_loads,
                                  "error": error_lines[-1] if error_lines else None})
    summary["failed"] = sum(1 for entry in summary["inputs"] if entry["status"] != "ok")
    summary["lost_workers"] = lost
    summary["stray_temporaries_removed"] = removed
    if json_path:
        _write_json(json_path, summary)
    return 1 if summary["failed"] else 0


PART_PREFIX = ".simplex_dual-part-"  # DIR/.simplex_dual-part-RUN-K: one report task's own folder


def _run_report(entry, submit, gather, inputs, folder, argv_rest, token, echo_stdout, shown):
    """``report`` as one task per input, then one index over all of them, as the one-process run writes it.

    The merged report.json is the one-process run's: the parts' ``meshes`` in input order,
    ``failed`` listing first the inputs refused before anything was written (from their
    error lines: ``{"input", "error"}``), then those that failed while the report was made.
    Returns the TaskResults in input order.
    """
    import shutil

    created = not os.path.isdir(folder)
    os.makedirs(folder, exist_ok=True)
    parts = [os.path.join(folder, f"{PART_PREFIX}{token}-{k}") for k in range(len(inputs))]
    try:
        futures = [submit(report_part, k, entry, path, folder, part, argv_rest, phase="part")
                   for k, (path, part) in enumerate(zip(inputs, parts))]
        results = gather(futures)
    finally:
        for part in parts:  # a killed task's folder; a finished task removed its own
            shutil.rmtree(part, ignore_errors=True)
    reports = [result.value for result in results if result.value]
    if not reports:  # every input refused: nothing written, as in the one-process run
        if created:
            with contextlib.suppress(OSError):
                os.rmdir(folder)
        return results
    refused = []
    for result in results:
        if result.value is None:
            given = shown.get(result.input, result.input)
            for line in result.stderr.splitlines():
                prefix = f"{PROG}: error: {given}: "
                if line.startswith(prefix):
                    refused.append({"input": given, "error": line[len(prefix):]})
    merged = dict(reports[0])
    merged["meshes"] = [mesh for report in reports for mesh in report.get("meshes", [])]
    if "failed" in merged:
        merged["failed"] = refused + [failure for report in reports for failure in report.get("failed", [])]
    from ..blender.file_io import write_text
    from .report import report_html

    write_text(os.path.join(folder, "report.json"), json.dumps(merged, indent=2) + "\n")
    write_text(os.path.join(folder, "index.html"), report_html(merged))
    if echo_stdout:
        print(os.path.join(folder, "index.html"))
    return results
