"""Benchmark of the wave stage: synthesis kernels and the whole stage through Snakemake.

Run: python benchmarks/bench_waves.py [--stage]   (prints medians; not part of CI)
"""

import argparse
import tempfile
import time

import numpy as np
from _timing import median_time

from fowtwin import waves
from fowtwin.workflow.run import run_snakemake

SS2 = {"Hs": 6.3, "Tp": 11.46, "gamma": 2.75, "f_low": 0.0514, "f_high": 0.2752}


def kernels():
    comps = waves.synthesis_components(6.3, 11.46, 2.75, 0.0514, 0.2752, rng=1)
    t = np.arange(108_000) * 0.1
    w = 2 * np.pi * comps["component_frequency"].values

    def direct():
        for i in range(0, t.size, 8192):
            np.cos(
                np.outer(t[i : i + 8192], w) + comps["component_phase"].values
            ) @ comps["component_amplitude"].values

    fast = median_time(lambda: waves.synthesize(comps, t), 5)
    slow = median_time(direct, 3)
    print(
        f"3 h train, 500 components, dt 0.1 s: block synthesis {fast:.3f} s, "
        f"direct cosine sum {slow:.3f} s (x{slow / fast:.1f})"
    )
    eta = waves.synthesize(comps, t).values
    zc = median_time(lambda: waves.zero_upcrossing_waves(eta, t), 5)
    print(f"zero up-crossing of a 3 h train: {zc * 1e3:.1f} ms")


def stage():
    with tempfile.TemporaryDirectory() as wd:
        t0 = time.perf_counter()
        run_snakemake(wd, "--cores", "2", "-q", "progress", "waves", timeout=None)
        print(
            f"wave stage of the real config, --cores 2: {time.perf_counter() - t0:.1f} s wall"
        )


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument(
        "--stage", action="store_true", help="also time the whole wave stage"
    )
    args = ap.parse_args()
    kernels()
    if args.stage:
        stage()
