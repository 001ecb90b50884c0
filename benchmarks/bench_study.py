"""Benchmark of the whole reproduction (all stages, surrogate engine, real config).

Runs `snakemake --cores 2` in a fresh work dir, reports wall time, CPU time of the jobs and
the machine's load, then checks that a second run has nothing to do.

Run: python benchmarks/bench_study.py [--configfile extra.yaml]   (not part of CI)
"""

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--configfile", nargs="*", default=[], help="extra config files")
    ap.add_argument("--cores", type=int, default=2)
    args = ap.parse_args()
    extra = ["--configfile", *args.configfile] if args.configfile else []
    with tempfile.TemporaryDirectory() as wd:
        cmd = [
            sys.executable,
            "-m",
            "snakemake",
            "-s",
            str(REPO / "Snakefile"),
            "-d",
            wd,
            "--cores",
            str(args.cores),
            "-q",
            "progress",
            *extra,
        ]
        load0 = os.getloadavg()[0]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True)
        wall = time.perf_counter() - t0
        ru = resource.getrusage(resource.RUSAGE_CHILDREN)
        print(
            f"whole study, --cores {args.cores}: {wall:.1f} s wall, "
            f"{ru.ru_utime + ru.ru_stime:.1f} s CPU of the jobs; "
            f"load average before {load0:.2f}, after {os.getloadavg()[0]:.2f}"
        )
        n_files = sum(1 for _ in (Path(wd) / "results").rglob("*") if _.is_file())
        print(f"results files: {n_files}")
        again = subprocess.run([*cmd, "-n"], capture_output=True, text=True)
        nothing = "Nothing to be done" in again.stdout + again.stderr
        print(f"second run: {'nothing to be done' if nothing else 'WOULD RERUN JOBS'}")


if __name__ == "__main__":
    main()
