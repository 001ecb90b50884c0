"""Benchmark of the detection stage (not run by CI).

Prints medians of
1. one objective evaluation (eq. 7 over every instant) of CSSC and FSSC on the real-config
   test trains,
2. one GA generation (population of the real config) through fowtwin.ga,
3. with ``--stage``: the whole detection stage (test trains, 4 GA chains, detections,
   Table 3, figures) through Snakemake on the real config with ``--cores 2`` in a scratch dir.

Usage: python benchmarks/bench_detection.py [--repeat 5] [--stage]
"""

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

import numpy as np
from _timing import median_time

from fowtwin import detection, ga
from fowtwin.config import load_config
from fowtwin.waves import test_train
from fowtwin.workflow import detection_problem
from fowtwin.workflow.run import run_snakemake

REPO = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument(
        "--stage", action="store_true", help="also time the Snakemake stage"
    )
    args = ap.parse_args()
    cfg = load_config(REPO / "config" / "config.yaml")
    dcfg = cfg["detection"]
    rng = np.random.default_rng(0)
    for test, spec in cfg["tests"].items():
        t0 = time.perf_counter()
        train = test_train(
            cfg["sea_states"],
            spec["sequence"],
            spec["block_s"],
            ramp_s=spec["ramp_s"],
            seed=spec["seed"],
            dt=cfg["waves"]["dt"],
            n_components=cfg["waves"]["n_components"],
        )
        print(f"{test}: train synthesis {time.perf_counter() - t0:.2f} s")
        for scheme, sspec in dcfg["schemes"].items():
            entry = detection_problem(cfg, scheme, test)
            opts = {k: v for k, v in entry.options.items() if k != "forecast"}
            t0 = time.perf_counter()
            obj = detection.DetectionObjective(
                train,
                scheme=opts["scheme"],
                gene_names=opts["gene_names"],
                update_interval=opts["update_interval_s"],
                past_max=opts["past_max_s"],
                future_max=opts["future_max_s"],
                min_waves=opts["min_waves"],
            )
            prep = time.perf_counter() - t0
            problem = ga.Problem.from_mapping(f"bench_{scheme}_{test}", entry.settings)
            x = rng.uniform(problem.low, problem.high, (1, len(problem.genes)))
            one = median_time(lambda: obj(x), args.repeat * 4)  # noqa: B023
            state = ga.initialize(problem, obj)
            gen = median_time(
                lambda: ga.advance(state, obj, until=1),  # noqa: B023
                args.repeat,
            )
            print(
                f"{test} {scheme}: prepare {prep * 1e3:.0f} ms, "
                f"{obj.instants.size} instants x {obj.windows.height.shape[1]} candidates; "
                f"median one evaluation {one * 1e3:.2f} ms; "
                f"median one generation (population {problem.population}) {gen:.3f} s; "
                f"{sspec['generations']} generations ~ {gen * sspec['generations']:.1f} s"
            )
    if args.stage:
        with tempfile.TemporaryDirectory(prefix="bench_detection_") as wd:
            load = os.getloadavg()[0]
            t0 = time.perf_counter()
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            run_snakemake(wd, "--cores", "2", "--quiet", "all", "--", "detection")
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
            print(
                "whole detection stage via Snakemake, --cores 2: "
                f"{time.perf_counter() - t0:.1f} s wall, {cpu:.1f} s CPU "
                f"(1-min load average at the start: {load:.1f})"
            )


if __name__ == "__main__":
    main()
