"""Benchmark of the FSSC on the real forecast (issue #14): what the dswp source adds to the
detection of the 4 h test 1 (forecast record, future waves, one GA generation), against the
FSSC-perfect (designed) detector.

Run: python benchmarks/bench_fssc_dswp.py [--repeat 5]
(prints CPU and wall medians; not part of CI)
"""

# ruff: noqa: E402  (the BLAS thread count must be set before numpy is imported)

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # as a `threads: 1` job

import argparse
import time
from pathlib import Path

import numpy as np
import yaml
from _timing import median_times

from fowtwin import waves
from fowtwin.detection import DetectionObjective
from fowtwin.forecast import probe_test_train
from fowtwin.forecast.fssc import DswpForecast
from fowtwin.workflow import forecast_dataset, forecast_settings, synthesis

ROOT = Path(__file__).parents[1]
DEPTH = 200.0  # results/model/surrogate.nc water_depth [m]


def _timed(label, fn):
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f"  {label:46s} {cpu:7.2f} s CPU {wall:7.2f} s wall")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5, help="GA-generation repeats")
    ap.add_argument("--test", default="gradual")
    args = ap.parse_args()
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text(encoding="utf-8"))
    cfg["forecast"]["probe"].setdefault("records", {})
    spec, ss, syn = cfg["tests"][args.test], cfg["sea_states"], synthesis(cfg)
    fc_cfg = forecast_settings(cfg)
    det = cfg["detection"]
    print(
        f"test {args.test}, probe L = {fc_cfg['probe']['distance_m']} m, h = {DEPTH} m"
    )
    kw = dict(ramp_s=spec["ramp_s"], seed=spec["seed"])
    train = _timed(
        "hull test train (not part of the added cost)",
        lambda: waves.test_train(ss, spec["sequence"], spec["block_s"], **kw, **syn),
    )
    rest = {k: v for k, v in syn.items() if k != "dt"}
    probe = _timed(
        "virtual probe record (probe_record job)",
        lambda: probe_test_train(
            ss,
            spec["sequence"],
            spec["block_s"],
            **kw,
            dt=fc_cfg["probe"]["dt"],
            distance_m=fc_cfg["probe"]["distance_m"],
            depth_m=DEPTH,
            **rest,
        ),
    )

    def record():
        return forecast_dataset(
            train,
            probe,
            spec=spec,
            sea_states=ss,
            synthesis=syn,
            settings=fc_cfg,
            update_interval_s=det["update_interval_s"],
        )

    fc = _timed("forecast record (forecast_record job)", record)
    genes = det["schemes"]["fssc"]["genes"]
    okw = dict(
        scheme="fssc",
        gene_names=list(genes),
        update_interval=det["update_interval_s"],
        past_max=genes["P1"][1],
        future_max=genes["P3"][1],
    )
    perfect = _timed(
        "FSSC-perfect objective set-up", lambda: DetectionObjective(train, **okw)
    )
    real = _timed(
        "FSSC-dswp objective set-up (future waves)",
        lambda: DetectionObjective(
            train,
            forecast=DswpForecast(fc, train["time"].values, train["Wave1Elev"].values),
            **okw,
        ),
    )
    rng = np.random.default_rng(0)
    lo = np.array([g[0] for g in genes.values()])
    hi = np.array([g[1] for g in genes.values()])
    pop = lo + (hi - lo) * rng.random((det["ga"]["population"], len(genes)))
    wall, cpu = median_times([lambda: perfect(pop), lambda: real(pop)], args.repeat)
    print(f"one GA generation ({len(pop)} individuals), median of {args.repeat}:")
    print(f"  FSSC-perfect {cpu[0]:.3f} s CPU ({wall[0]:.3f} s wall)")
    print(f"  FSSC-dswp    {cpu[1]:.3f} s CPU ({wall[1]:.3f} s wall)")
    print(
        f"candidates per instant: perfect {perfect.windows.height.shape[1]}, "
        f"dswp {real.windows.height.shape[1]}"
    )


if __name__ == "__main__":
    main()
