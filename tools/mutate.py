# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later
"""Mutation testing with mutmut (``make mutate``): the score of the fast tests on core/ and on the
command line's error paths, and the surviving mutants, for docs/mutation.md.

    python tools/mutate.py                       # both suites, into build/mutation/
    python tools/mutate.py --suite core --only core/tangent_planes.py core/geometry.py
    python tools/mutate.py --suite cli --report  # summarise a finished run again
    python tools/mutate.py --suite core --keep --tests tests/core/test_x.py --mutants NAME...  # after a new test

Why a staging copy: mutmut 3 names a mutant after its file's module path, and the package
is imported as ``simplex_dual`` (tests/conftest.py links the source tree under that name).
So the source tree is copied to WORK/SUITE/src/simplex_dual (mutmut strips ``src.``) and
mutated there; the tests travel inside it, so conftest links the mutated copy. The working
tree is never touched, and other people's runs are not disturbed.

Suites (tools/mutation/SUITE.cfg is mutmut's setup.cfg for each):

* ``core``: every core/*.py but nearest.py and refine.py against tests/core, with Blender's
  modules blocked (SIMPLEX_DUAL_NO_BPY=1, as ``make test-core``);
* ``nearest``, ``refine``: core/nearest.py and core/refine.py against their own (slower) tests;
* ``cli``: batch/cli.py's error paths (argument checks, planning, refusals, ``main``'s
  handlers: CLI_ERROR_PATHS) against tests/batch/test_cli.py, test_fault_injection.py and
  test_strict_input.py, in-process.

One worker (``--max-children 1``: the machine's 2 cores are shared) and hypothesis with a
fixed seed, so two runs of the same tree give the same verdicts. Writes WORK/SUITE/summary.md
(score per file, killed counting timeouts as mutmut does) and WORK/SUITE/survivors.md (the
diff of every mutant that no test killed).
"""

import argparse
import fnmatch
import json
import os
import pathlib
import shutil
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "tools" / "mutation"
# Per suite: environment, and the mutants to run (mutmut name patterns; all of only_mutate's when empty).
# The command line's suite runs the functions on its error paths: argument checks, planning,
# refusals, main's handlers (the commands' happy paths are the report and paper tests' job).
CLI_ERROR_PATHS = ("main", "about", "check_inputs", "refuse_input_targets", "check_folder_target",
                   "plan_conversions", "read_arrays", "write_json", "check_json_target")
SUITES = {"core": {"env": {"SIMPLEX_DUAL_NO_BPY": "1"}, "mutants": ()},
          # The local nearest-point search against its own tests (left out of core: they take 3 s).
          "nearest": {"env": {"SIMPLEX_DUAL_NO_BPY": "1"}, "mutants": ()},
          # The refined inverse against its own tests (left out of core: they take 9 s).
          "refine": {"env": {"SIMPLEX_DUAL_NO_BPY": "1"}, "mutants": ()},
          "cli": {"env": {}, "mutants": tuple(f"simplex_dual.batch.cli.x_{name}__mutmut_*" for name in CLI_ERROR_PATHS)
                  + ("simplex_dual.batch.cli.xǁParserǁerror__mutmut_*",)}}
SKIPPED = {".git", ".venv", ".venv-min", "build", "dist", "out", "docs", "benchmarks", "mutants",
           ".pytest_cache", ".hypothesis", ".ruff_cache", "__pycache__"}
KILLED = {1, 3, 36, 24, -24, 152, 255}  # mutmut: failed tests (1, 3) and timeouts count as killed
SURVIVED, NO_TESTS = {0}, {5, 33}


def stage(work, suite, only):
    """A copy of the source tree at WORK/SUITE/src/simplex_dual and mutmut's setup.cfg beside it."""
    target = work / suite
    shutil.rmtree(target, ignore_errors=True)
    package = target / "src" / "simplex_dual"
    shutil.copytree(ROOT, package, ignore=lambda folder, names: [n for n in names if n in SKIPPED])
    config = (CONFIGS / f"{suite}.cfg").read_text()
    if only:
        files = "\n".join(f"    src/simplex_dual/{path}" for path in only)
        lines, out, skipping = config.splitlines(), [], False
        for line in lines:
            if line.startswith(("only_mutate", "do_not_mutate")):   # --only names exactly what is mutated
                out += ["only_mutate =", files] if line.startswith("only_mutate") else []
                skipping = True
                continue
            if skipping and line.startswith(" "):
                continue
            skipping = False
            out.append(line)
        config = "\n".join(out) + "\n"
    (target / "setup.cfg").write_text(config)
    (target / "staged.json").write_text(json.dumps(tree_state()))
    return target


def tree_state():
    """{commit, dirty, time} of the working tree now: what a staging copy holds (the report names it)."""
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain"], capture_output=True,
                           text=True).stdout.strip()
    return {"commit": commit, "dirty": bool(dirty), "time": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}


def refresh_tests(target, files=None):
    """Copy the working tree's tests over the staged ones (mutmut's mutants/ keeps the mutated sources),
    and drop mutmut's record of which tests reach which function, so that new tests count.

    files: only these test files (paths from the root), e.g. the ones just written: other tests
    in the working tree may already need source newer than the staged copy."""
    (target / "mutants" / "mutmut-stats.json").unlink(missing_ok=True)
    staged = target / "staged.json"
    state = json.loads(staged.read_text()) if staged.exists() else {}
    state["tests"] = tree_state()["time"]
    staged.write_text(json.dumps(state))
    for folder in (target / "src" / "simplex_dual", target / "mutants" / "src" / "simplex_dual"):
        if files is None:
            shutil.copytree(ROOT / "tests", folder / "tests", dirs_exist_ok=True,
                            ignore=lambda folder, names: [n for n in names if n in SKIPPED])
        for name in files or ():
            shutil.copy2(ROOT / name, folder / name)


def mutmut_command():
    found = shutil.which("mutmut", path=os.path.dirname(sys.executable)) or shutil.which("mutmut")
    if not found:
        raise SystemExit("mutmut is not installed: make mutate installs requirements-dev.txt")
    return found


def run(target, suite, mutants=None):
    env = dict(os.environ, **SUITES[suite]["env"], PYTHONDONTWRITEBYTECODE="1")
    started = time.perf_counter()
    with open(target / "mutmut.log", "w") as log:
        status = subprocess.call([mutmut_command(), "run", "--max-children", "1",
                                  *(mutants or SUITES[suite]["mutants"])],
                                 cwd=target, env=env, stdout=log, stderr=subprocess.STDOUT)
    if status:
        tail = (target / "mutmut.log").read_text(errors="replace").replace("\r", "\n").splitlines()[-15:]
        raise SystemExit(f"mutmut run failed with status {status} in {target}:\n" + "\n".join(tail))
    return time.perf_counter() - started


def verdicts(target, patterns=()):
    """{file (relative to the package): {mutant name: exit code}} from mutmut's .meta files,
    the mutants matching ``patterns`` only when given."""
    out = {}
    for meta in sorted((target / "mutants" / "src" / "simplex_dual").rglob("*.py.meta")):
        relative = meta.relative_to(target / "mutants" / "src" / "simplex_dual").as_posix()[:-len(".meta")]
        codes = json.loads(meta.read_text())["exit_code_by_key"]
        if patterns:
            codes = {k: v for k, v in codes.items() if any(fnmatch.fnmatchcase(k, p) for p in patterns)}
        if codes:
            out[relative] = codes
    return out


def diffs(target, names):
    """{mutant name: unified diff}, through mutmut's own diff (run inside the staging folder)."""
    code = ("import json, sys\nfrom mutmut.mutation.diff_apply import get_diff_for_mutant\n"
            "names = json.load(sys.stdin)\n"
            "print(json.dumps({n: get_diff_for_mutant(n) for n in names}))\n")
    done = subprocess.run([sys.executable, "-c", code], cwd=target, input=json.dumps(names), text=True,
                          capture_output=True)
    if done.returncode:
        return {name: f"(no diff: {done.stderr.strip().splitlines()[-1:]})" for name in names}
    return json.loads(done.stdout)


def report(target, suite, seconds=None):
    results = verdicts(target, SUITES.get(suite, {}).get("mutants", ()))
    rows, survivors = [], []
    totals = dict(total=0, killed=0, survived=0, no_tests=0, other=0)
    for path, codes in results.items():
        count = dict(total=len(codes), killed=sum(c in KILLED for c in codes.values()),
                     survived=sum(c in SURVIVED for c in codes.values()),
                     no_tests=sum(c in NO_TESTS for c in codes.values()))
        count["other"] = count["total"] - count["killed"] - count["survived"] - count["no_tests"]
        for key in totals:
            totals[key] += count[key]
        rows.append((path, count))
        survivors += [(path, name, code) for name, code in codes.items() if code not in KILLED]
    score = 100.0 * totals["killed"] / max(totals["total"], 1)
    staged = target / "staged.json"
    state = json.loads(staged.read_text()) if staged.exists() else {}
    tree = (f"staged from {state['commit']}{' with uncommitted changes' if state['dirty'] else ''} at {state['time']}"
            if "commit" in state else "staging time unknown")
    tree += f", tests as of {state['tests']}" if "tests" in state else ""
    lines = [f"# mutmut, suite {suite}: {score:.1f} % killed ({totals['killed']} of {totals['total']})", "",
             f"Tree: {tree}; reported {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}"
             + (f", {seconds / 60:.0f} min" if seconds else ""), "",
             "| file | mutants | killed | survived | no tests | other | score |", "|---|---|---|---|---|---|---|"]
    for path, c in rows:
        lines.append(f"| {path} | {c['total']} | {c['killed']} | {c['survived']} | {c['no_tests']} | {c['other']} | "
                     f"{100.0 * c['killed'] / max(c['total'], 1):.1f} % |")
    lines.append(f"| **all** | {totals['total']} | {totals['killed']} | {totals['survived']} | {totals['no_tests']} | "
                 f"{totals['other']} | **{score:.1f} %** |")
    (target / "summary.md").write_text("\n".join(lines) + "\n")
    shown = diffs(target, [name for _, name, _ in survivors])
    text = [f"# Surviving mutants, suite {suite} ({len(survivors)})", ""]
    for _, name, code in survivors:
        text += [f"## {name} (exit {code})", "", "```diff", shown.get(name, ""), "```", ""]
    (target / "survivors.md").write_text("\n".join(text))
    print("\n".join(lines))
    print(f"survivors: {target / 'survivors.md'}")
    return score


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--suite", choices=[*SUITES, "all"], default="all")
    parser.add_argument("--work", type=pathlib.Path, default=ROOT / "build" / "mutation")
    parser.add_argument("--only", nargs="+", metavar="FILE", help="mutate these files only (relative to the root)")
    parser.add_argument("--mutants", nargs="+", metavar="PATTERN",
                        help="run these mutants only (mutmut names, * wildcards), e.g. after adding a test")
    parser.add_argument("--keep", action="store_true",
                        help="reuse the staged tree and mutmut's results (with --mutants: rerun survivors only)")
    parser.add_argument("--tests", nargs="+", metavar="FILE",
                        help="with --keep: refresh only these test files (others may need newer source)")
    parser.add_argument("--report", action="store_true", help="summarise the last run again, run nothing")
    args = parser.parse_args(argv)
    for suite in SUITES if args.suite == "all" else [args.suite]:
        target = args.work.resolve() / suite
        seconds = None
        if not args.report:
            if args.keep and (target / "mutants").is_dir():
                refresh_tests(target, args.tests)
            else:
                target = stage(args.work.resolve(), suite, args.only)
            seconds = run(target, suite, args.mutants)
        report(target, suite, seconds)


if __name__ == "__main__":
    main()
