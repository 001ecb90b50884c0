"""Benchmark of the whole reproduction (all stages, surrogate engine, real config), and of
the start-up cost of one job, for one or more source trees side by side.

Each ``--source DIR`` is a checkout (its ``Snakefile``, ``scripts/`` and ``src/``, which goes
first on ``PYTHONPATH``), e.g. the tree before a refactor and the tree after it. For each
source the benchmark reports, as medians over ``--repeat`` runs interleaved round by round
(so machine noise hits the sources alike):

* the whole study: ``snakemake --cores N`` in a fresh work dir, its wall time, the CPU time of
  all its processes (user + system of the children), the number of jobs, and whether a second
  run has nothing to do (first round only);
* the start-up of one job: a fresh interpreter that imports what Snakemake's script preamble
  imports (``snakemake.logging``, ``snakemake.iocontainers``, the unpickled job object's
  classes) and then the top-level imports of one script, measured with
  ``python -X importtime`` (sum of the top-level modules' cumulative import times, one
  thread) and as wall and CPU time of the whole process; the preamble alone and the median
  over the scripts are printed, and ``--per-script`` lists every script;
* with ``--per-rule``, where the CPU goes: every Python process of the study records its own
  CPU time and rule (``benchmarks/_jobcpu/sitecustomize.py``), and per rule the benchmark
  prints the jobs' CPU, their start-up (each job's script's measured start-up CPU, above) and
  the difference, the computation; their totals, Snakemake's own CPU, and the computation
  divided by the cores: the wall time the study could not go below even with no start-up and
  no Snakemake at all. A script's start-up is its top-level imports; what a job imports
  later (``simulate_test.py`` and ``validation_compare.py`` import lazily) counts as
  computation, so the floor is an upper estimate by a few seconds.

Run:  python benchmarks/bench_study.py --source /path/to/before --source . [--repeat 3]
      [--imports-only] [--per-script] [--per-rule] [--configfile extra.yaml]   (not in CI)

The study-speed target (issue #13: the real config in <= 60 s wall on 2 cores), before vs the
working tree, on a quiet machine (CPU time is the fairer measure on a loaded one):

    git clone -q <repo> /tmp/before && git -C /tmp/before checkout <commit before>
    python benchmarks/bench_study.py --source /tmp/before --source . --repeat 3
"""

import argparse
import ast
import json
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fowtwin.workflow.run import run_snakemake

REPO = Path(__file__).resolve().parents[1]

#: The sitecustomize that records every process's CPU for ``--per-rule``.
JOBCPU = Path(__file__).resolve().parent / "_jobcpu"

#: What Snakemake's Python-script preamble imports before the script's first line
#: (snakemake/script/__init__.py, PythonScript.generate_preamble; pickle.loads of the job's
#: ``Snakemake`` object imports snakemake.io for its Namedlist containers).
PREAMBLE = (
    "import pickle\n"
    "import snakemake.io\n"
    "from snakemake.logging import logger\n"
    "from snakemake.iocontainers import Snakemake\n"
)


def _env(source):
    return {**os.environ, "PYTHONPATH": str(source / "src"), "PYTHONHASHSEED": "0"}


def _children_cpu():
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def study_run(source, *, cores, extra, check_rerun, per_rule=False):
    """One whole-study run of ``source`` in a fresh work dir.

    Returns
    -------
    dict
        ``wall`` [s], ``cpu`` [s] (all child processes), ``jobs`` and, when asked,
        ``nothing_to_do`` for a dry run right after and (``per_rule``) ``processes``: one
        ``{script, rule, cpu}`` per Python process of the run (see :data:`JOBCPU`).
    """
    with tempfile.TemporaryDirectory(prefix="bench_study_") as wd:
        args = ["--cores", str(cores), "-q", "progress", *extra]
        env = _env(source)
        record = Path(wd) / ".bench_jobs.jsonl"
        if per_rule:
            env["PYTHONPATH"] = f"{JOBCPU}{os.pathsep}{env['PYTHONPATH']}"
            env["FOWTWIN_BENCH_JOBS"] = str(record)
        cpu0, t0 = _children_cpu(), time.perf_counter()
        proc = run_snakemake(
            wd, *args, snakefile=source / "Snakefile", env=env, timeout=None
        )
        out = {"wall": time.perf_counter() - t0, "cpu": _children_cpu() - cpu0}
        if per_rule:
            lines = record.read_text(encoding="utf-8").splitlines()
            out["processes"] = [json.loads(line) for line in lines]
        # one "rule NAME:" / "localrule NAME:" / "checkpoint NAME:" header per started job
        started = r"^(?:local)?(?:rule|checkpoint) \S+:$"
        out["jobs"] = len(re.findall(started, proc.stdout + proc.stderr, re.M))
        if check_rerun:
            again = run_snakemake(
                wd, *args, "-n", snakefile=source / "Snakefile", env=_env(source)
            )
            out["nothing_to_do"] = "Nothing to be done" in again.stdout + again.stderr
    return out


def script_imports(path):
    """The top-level ``import``/``from ... import`` statements of a script, as source."""
    tree = ast.parse(path.read_text())
    nodes = [n for n in tree.body if isinstance(n, ast.Import | ast.ImportFrom)]
    return "\n".join(ast.unparse(n) for n in nodes)


def import_cost(source, code):
    """Start-up cost of a fresh interpreter that runs ``code`` with ``source`` on the path.

    Returns
    -------
    dict
        ``importtime`` [s]: sum of the top-level modules' cumulative times reported by
        ``-X importtime``; ``wall`` and ``cpu`` [s] of the whole process.
    """
    cpu0, t0 = _children_cpu(), time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", code],
        capture_output=True,
        text=True,
        env=_env(source),
        cwd=tempfile.gettempdir(),
        check=True,
    )
    wall, cpu = time.perf_counter() - t0, _children_cpu() - cpu0
    total_us = 0
    for line in proc.stderr.splitlines():
        m = re.match(r"import time:\s+\d+ \|\s+(\d+) \| (\s*)(\S+)", line)
        if m and not m.group(
            2
        ):  # a module imported directly by the code, not a nested one
            total_us += int(m.group(1))
    return {"importtime": total_us / 1e6, "wall": wall, "cpu": cpu}


def rule_breakdown(processes, startup):
    """Where a study's CPU went, per rule: jobs' CPU, their start-up and the computation.

    Parameters
    ----------
    processes : list of dict
        ``{script, rule, cpu}`` per Python process (:func:`study_run` with ``per_rule``).
    startup : dict
        Script file name -> start-up CPU of one job of it [s] (:func:`import_cost`).

    Returns
    -------
    tuple
        ``({rule: (jobs, cpu, start-up)}, snakemake_cpu)`` [s]; processes that are neither a
        job nor Snakemake (none in a plain run) count as Snakemake's.
    """
    rules, snakemake = {}, 0.0
    for p in processes:
        if p["rule"] is None:
            snakemake += p["cpu"]
            continue
        # Snakemake runs a job's script as .snakemake/scripts/tmpXXXXXXXX.<script>.py
        script = p["script"].split(".", 1)[-1]
        jobs, cpu, start = rules.get(p["rule"], (0, 0.0, 0.0))
        rules[p["rule"]] = (jobs + 1, cpu + p["cpu"], start + startup.get(script, 0.0))
    return rules, snakemake


def _median(rows, key):
    values = [r[key] for r in rows if r.get(key) is not None]
    return statistics.median(values) if values else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--source",
        action="append",
        type=Path,
        help="source tree to benchmark (repeatable; default: this checkout)",
    )
    ap.add_argument("--repeat", type=int, default=3, help="rounds (default 3)")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--configfile", nargs="*", default=[], help="extra config files")
    ap.add_argument(
        "--imports-only", action="store_true", help="skip the whole-study runs"
    )
    ap.add_argument(
        "--per-script", action="store_true", help="print every script's import cost"
    )
    ap.add_argument(
        "--per-rule",
        action="store_true",
        help="record every job's CPU and print, per rule, its start-up and computation",
    )
    args = ap.parse_args()
    sources = [s.resolve() for s in (args.source or [REPO])]
    extra = ["--configfile", *args.configfile] if args.configfile else []
    scripts = {s: sorted((s / "scripts").glob("*.py")) for s in sources}

    print(f"load average at the start: {os.getloadavg()[0]:.2f}")
    preamble = {s: [] for s in sources}
    per_script = {s: {p.name: [] for p in scripts[s]} for s in sources}
    runs = {s: [] for s in sources}
    for rnd in range(args.repeat):
        for s in sources:
            preamble[s].append(import_cost(s, PREAMBLE))
            for p in scripts[s]:
                cost = import_cost(s, PREAMBLE + script_imports(p))
                per_script[s][p.name].append(cost)
        if args.imports_only:
            continue
        for s in sources:
            runs[s].append(
                study_run(
                    s,
                    cores=args.cores,
                    extra=extra,
                    check_rerun=rnd == 0,
                    per_rule=args.per_rule,
                )
            )
            r = runs[s][-1]
            print(
                f"  round {rnd + 1}, {s}: {r['wall']:.1f} s wall, {r['cpu']:.1f} s CPU, "
                f"{r['jobs']} jobs",
                flush=True,
            )

    print(
        f"\nmedians over {args.repeat} round(s); load average now "
        f"{os.getloadavg()[0]:.2f}"
    )
    for s in sources:
        pre = {k: _median(preamble[s], k) for k in ("importtime", "wall", "cpu")}
        med = {
            name: {k: _median(rows, k) for k in ("importtime", "wall", "cpu")}
            for name, rows in per_script[s].items()
        }
        print(f"\n{s}")
        print(
            f"  one job's start-up, Snakemake preamble only: {pre['importtime']:.2f} s "
            f"importtime, {pre['wall']:.2f} s wall, {pre['cpu']:.2f} s CPU"
        )
        for key in ("importtime", "wall", "cpu"):
            values = [m[key] for m in med.values()]
            print(
                f"  one job's start-up, preamble + script imports, {key}: median "
                f"{statistics.median(values):.2f} s, max {max(values):.2f} s "
                f"over {len(values)} scripts"
            )
        if args.per_script:
            for name, m in sorted(med.items(), key=lambda kv: -kv[1]["cpu"]):
                print(
                    f"    {name:32s} {m['importtime']:.2f} s importtime, "
                    f"{m['wall']:.2f} s wall, {m['cpu']:.2f} s CPU"
                )
        if runs[s]:
            first = runs[s][0]
            print(
                f"  whole study, --cores {args.cores}: {_median(runs[s], 'wall'):.1f} s "
                f"wall, {_median(runs[s], 'cpu'):.1f} s CPU of the jobs, "
                f"{first['jobs']} jobs; second run: "
                + (
                    "nothing to be done"
                    if first["nothing_to_do"]
                    else "WOULD RERUN JOBS"
                )
            )
        if runs[s] and args.per_rule:
            _print_breakdown(runs[s], {n: m["cpu"] for n, m in med.items()}, args.cores)


def _print_breakdown(runs, startup, cores):
    """The per-rule table of the median round (by the computation's total)."""
    rounds = [rule_breakdown(r["processes"], startup) for r in runs]
    totals = [sum(c - st for _, c, st in rules.values()) for rules, _ in rounds]
    rules, snakemake = rounds[totals.index(statistics.median_low(totals))]
    print(
        "  per rule (the median round): jobs, CPU, start-up, computation = CPU - start-up"
    )
    for name, (jobs, cpu, start) in sorted(rules.items(), key=lambda kv: -kv[1][1]):
        print(
            f"    {name:40s} {jobs:3d} {cpu:7.1f} s {start:6.1f} s {cpu - start:7.1f} s"
        )
    cpu = sum(c for _, c, _ in rules.values())
    start = sum(st for _, _, st in rules.values())
    jobs = sum(j for j, _, _ in rules.values())
    print(
        f"    {'all jobs':40s} {jobs:3d} {cpu:7.1f} s {start:6.1f} s {cpu - start:7.1f} s"
    )
    print(f"    Snakemake itself: {snakemake:.1f} s CPU")
    print(
        f"  computation / {cores} cores: {(cpu - start) / cores:.1f} s, the wall time "
        "with no start-up and no Snakemake"
    )


if __name__ == "__main__":
    main()
