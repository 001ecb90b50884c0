"""Benchmark of fowtwin.forecast: cost of one streaming update + predict, and the linear DSWP
error vs horizon per sea state at the default probe distance and window (issue #14).

Run: python benchmarks/bench_forecast.py [--noise 0.05] [--test storm]
(prints medians and tables; not part of CI)
"""

# ruff: noqa: E402  (the BLAS thread count must be set before numpy is imported)

import os

# One BLAS thread, as in a `threads: 1` Snakemake job: on this shared 2-core machine a
# multi-threaded mat-vec of this size spins against the other jobs (medians of ~8 ms
# instead of < 1 ms). Override by setting the variables before running.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import time
from functools import partial
from pathlib import Path

import numpy as np
import yaml
from _timing import median_time

from fowtwin import waves
from fowtwin.forecast import (
    DEFAULT_DISTANCE_M,
    DEFAULT_WINDOW_S,
    LinearWavePredictor,
    forecast_error,
    predict_record,
    probe_elevation,
    probe_test_train,
    significant_band,
)

ROOT = Path(__file__).parents[1]
DEPTH = 200.0  # results/model/surrogate.nc water_depth of the deck [m]
DT = 0.1  # config waves.dt [s]
HORIZONS = np.array([0, 15, 30, 60, 90, 120, 150, 200, 250, 300], dtype=float)


def _config():
    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text(encoding="utf-8"))


REGULARISATION = {"value": 1e-3}


def _predictor(band, zone_band):
    return LinearWavePredictor(
        DEFAULT_DISTANCE_M,
        DEPTH,
        window_s=DEFAULT_WINDOW_S,
        dt=DT,
        band=band,
        zone_band=zone_band,
        regularisation=REGULARISATION["value"],
    )


def _nrms(pred, t, probe, truth_fn, issue):
    ds = predict_record(pred, t, probe, issue, HORIZONS, cut=False)
    ft = ds["forecast_time"].values
    truth = truth_fn(ft.ravel()).reshape(ft.shape)
    err = ds["forecast_elevation"].values - truth
    return np.sqrt(np.mean(err**2, 0)) / truth.std()


def _synth(comps, x):
    return waves.synthesize(comps, x).values


def _row(name, zone, err):
    cells = " ".join(
        f"{e:5.2f}{'*' if zone[0] <= h <= zone[1] else ' '}"
        for h, e in zip(HORIZONS, err, strict=True)
    )
    return f"{name:6s} {zone[0]:7.0f} {zone[1]:7.0f}  {cells}"


def sea_states(noise, seed, timing=True):
    cfg = _config()
    print(
        f"L = {DEFAULT_DISTANCE_M:.0f} m upstream, window {DEFAULT_WINDOW_S:.0f} s, "
        f"h = {DEPTH:.0f} m, dt = {DT} s, noise {noise:g} Hs; zone from the 99.5 % band"
    )
    print("normalised RMS error vs horizon [s] (* = inside the predictable zone)")
    print(
        f"{'sea':6s} {'τ_min':>7s} {'τ_max':>7s}  "
        + " ".join(f"{h:5.0f} " for h in HORIZONS)
    )
    timings = []
    for name, s in cfg["sea_states"].items():
        comps = waves.synthesis_components(
            s["Hs"], s["Tp"], s["gamma"], s["f_low"], s["f_high"], rng=seed
        )
        band = significant_band(
            comps["component_frequency"].values,
            comps["component_amplitude"].values ** 2 / 2,
        )
        t0 = time.perf_counter()
        pred = _predictor((s["f_low"], s["f_high"]), band)
        build = time.perf_counter() - t0
        t = np.arange(0.0, 3600.0, DT)
        probe = probe_elevation(
            comps,
            t,
            distance_m=DEFAULT_DISTANCE_M,
            depth_m=DEPTH,
            noise_fraction=noise,
            rng=seed,
        ).values
        issue = np.arange(DEFAULT_WINDOW_S + 1.0, 3600.0 - 1.0, 17.3)
        err = _nrms(pred, t, probe, partial(_synth, comps), issue)
        print(_row(name, pred.zone, err))
        timings.append((name, pred, build, t, probe))
    if not timing:
        return
    print()
    print("one update (30 s of samples) + predict, median of 200 [ms]:")
    for name, pred, build, t, probe in timings:
        ms = _time_stream(pred, t, probe)
        print(
            f"  {name}: {ms[0]:.2f} ms for 1200 horizons (0.1 s step), "
            f"{ms[1]:.2f} ms for 120 horizons (1 s step), "
            f"{ms[2]:.2f} ms for 120 uncached horizons; "
            f"operator build {build * 1e3:.0f} ms "
            f"({pred.frequency.size} frequencies, {pred.n_fit} window values)"
        )


def _time_stream(pred, t, probe):
    """Median [ms] of update(30 s) + predict for fine, coarse and uncached horizons."""
    n0 = pred.buffer_len
    chunk = int(round(30.0 / DT))
    fine = np.arange(DT, 120.0 + 1e-9, DT)  # (0, P3] at the sample step, P3 = 120 s
    coarse = np.arange(1.0, 121.0)
    pred.operator(fine)
    pred.operator(coarse)
    pred.reset()
    pred.update(t[:n0], probe[:n0])
    state = {"i": n0}

    def step(horizon):
        # a continuous stream: times run on, samples cycle through the record
        i = state["i"]
        j = n0 + (i - n0) % (t.size - n0 - chunk)
        pred.update((i + np.arange(chunk)) * DT, probe[j : j + chunk])
        state["i"] += chunk
        return pred.predict(horizon)

    return (
        median_time(lambda: step(fine), 200) * 1e3,
        median_time(lambda: step(coarse), 200) * 1e3,
        # horizons not precomputed (e.g. predict_at absolute times): fit, then propagate
        median_time(lambda: step(coarse + 0.01 * (state["i"] % 7)), 200) * 1e3,
    )


def test_record(test, noise, seed):
    cfg = _config()
    spec = cfg["tests"][test]
    ss = cfg["sea_states"]
    names = spec["sequence"]
    band = (min(ss[n]["f_low"] for n in names), max(ss[n]["f_high"] for n in names))
    zones = []
    for n in names:
        comps = waves.sea_state_train(n, ss[n], seed=spec["seed"], duration=DT, dt=DT)
        zones.append(
            significant_band(
                comps["component_frequency"].values,
                comps["component_amplitude"].values ** 2 / 2,
            )
        )
    zone_band = (min(z[0] for z in zones), max(z[1] for z in zones))
    pred = _predictor(band, zone_band)
    kw = dict(ramp_s=spec["ramp_s"], seed=spec["seed"], dt=DT)
    hull = waves.test_train(ss, names, spec["block_s"], **kw)
    probe = probe_test_train(
        ss,
        names,
        spec["block_s"],
        distance_m=DEFAULT_DISTANCE_M,
        depth_m=DEPTH,
        noise_fraction=noise,
        rng=seed,
        **kw,
    )
    t = hull["time"].values
    eta = hull["Wave1Elev"].values
    issue = np.arange(DEFAULT_WINDOW_S + 1.0, t[-1] - HORIZONS[-1] - 1.0, 30.0)
    fc = predict_record(
        pred, t, probe["probe_elevation"].values, issue, HORIZONS, cut=False
    )
    err = forecast_error(fc, t, eta)["forecast_nrms_error"].values
    print(f"\ntest '{test}' (ramped blocks {names}), one predictor for all blocks:")
    print(_row(test[:6], pred.zone, err))


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--noise", type=float, default=0.0, help="noise std / Hs [-]")
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--test", default=None, help="also a ramped test, e.g. storm")
    ap.add_argument("--regularisation", type=float, default=1e-3, help="ridge λ [-]")
    ap.add_argument("--no-timing", action="store_true")
    args = ap.parse_args()
    REGULARISATION["value"] = args.regularisation
    sea_states(args.noise, args.seed, timing=not args.no_timing)
    if args.test:
        test_record(args.test, args.noise, args.seed)
