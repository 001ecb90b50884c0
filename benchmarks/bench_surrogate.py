"""Speed of the surrogate engine (issue 4 acceptance), medians of repeats.

* one 1 h case at dt 0.05 s with a time-varying K/C schedule (``simulate``): "fresh model"
  (a new model object, so its derived matrices are recomputed too, and no caches: the first
  case of a process after reading ``surrogate.nc``), cold (wave forces and the QTF plan
  computed; the model's derived matrices kept) and warm (the record's wave forces cached,
  as in repeated evaluations of one record);
* 60 one-hour cases with their own constant K/C (the lookup GA's population) through
  ``simulate_constant``: frequency domain (``initial_state="periodic"``) and time domain
  from rest (``initial_state="rest"``); and the lookup GA's own call, 20 sets from rest at
  dt 0.1 s;
* cost against duration and against batch size, plotted to
  ``benchmarks/bench_surrogate.png``.

Run: ``python benchmarks/bench_surrogate.py [--model results/model/surrogate.nc]`` (without
``--model`` the model is built from the deck first). Not run by CI.
"""

from __future__ import annotations

import os

# The engine's matrices are small (40 x 40, 8 x 72 000): a multi-threaded BLAS only adds
# synchronisation, which on a loaded 2-core machine costs up to 50x. One thread per process
# (set before NumPy loads; workflow jobs get it from their `threads:`) is the fast setting.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
from pathlib import Path  # noqa: E402

import _timing  # noqa: E402
import numpy as np  # noqa: E402

from fowtwin import tmd  # noqa: E402
from fowtwin.engines import Case, make_schedule  # noqa: E402
from fowtwin.engines import surrogate as sg  # noqa: E402
from fowtwin.waves import sea_state_train  # noqa: E402

SS2 = {"Hs": 6.3, "Tp": 11.46, "gamma": 2.75, "f_low": 0.0514, "f_high": 0.2752}
M_TMD = 686000.0


CPU = []  # (label, median CPU time) of the last measurements, printed with the wall times


def median_time(fn, repeats):
    """Median wall time [s] of ``repeats`` calls; the median CPU time goes to ``CPU``."""
    return median_times([fn], repeats)[0]


def median_times(fns, repeats):
    """Median wall times [s] of several variants, interleaved (``_timing``); their median
    CPU times go to ``CPU``."""
    wall, cpu = _timing.median_times(fns, repeats)
    CPU.extend(cpu)
    return wall


def cpu_note(n=1):
    """The last n median CPU times as text (the machine is shared: CPU time is fairer)."""
    return "CPU " + " / ".join(f"{c:.3f}" for c in CPU[-n:]) + " s"


def clear_caches(model):
    """Forget the wave forces, QTF plans and impedances cached on ``model``."""
    model._caches.clear()


def train(duration, seed=1):
    return sea_state_train("SS2", SS2, seed=seed, duration=duration, dt=0.1)[
        "Wave1Elev"
    ]


def varying_schedule(duration, n_intervals, rng):
    t = np.linspace(0.0, duration, n_intervals, endpoint=False)
    periods = rng.uniform(8.0, 30.0, n_intervals)
    k = tmd.stiffness_from_period(periods, M_TMD)
    c = tmd.damping_from_ratio(rng.uniform(0.02, 0.9, n_intervals), k, M_TMD)
    return make_schedule(t, np.repeat(k[:, None], 3, 1), np.repeat(c[:, None], 3, 1))


def population(p, rng):
    k = tmd.stiffness_from_period(rng.uniform(8.0, 30.0, p), M_TMD)
    c = tmd.damping_from_ratio(rng.uniform(0.0, 1.0, p), k, M_TMD)
    return np.repeat(k[:, None], 3, 1), np.repeat(c[:, None], 3, 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--model", default=None, help="surrogate.nc (default: build from deck)"
    )
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    if args.model:
        model = sg.load_model(args.model)
    else:
        from fowtwin.model.build import build_model

        model = sg.load_model(build_model(tmd_mass=M_TMD))
    rng = np.random.default_rng(0)
    dt = 0.05
    eta = train(3600.0)
    for n_int in (1, 60, 360):
        case = Case(elevation=eta, schedule=varying_schedule(3600.0, n_int, rng), dt=dt)

        def fresh(case=case):
            sg.simulate(case, model=sg.SurrogateModel(model.ds))

        def cold(case=case):
            clear_caches(model)
            sg.simulate(case, model=model)

        def warm(case=case):
            sg.simulate(case, model=model)

        sg.simulate(case, model=model)
        t_fresh, t_cold, t_warm = median_times((fresh, cold, warm), 3 * args.repeats)
        print(
            f"1 case x 1 h, dt {dt} s, {n_int:3d} K/C intervals: "
            f"fresh model {t_fresh:.3f} s, cold {t_cold:.3f} s, warm {t_warm:.3f} s "
            f"(medians of {3 * args.repeats}, interleaved; {cpu_note(3)})"
        )
    k, c = population(60, rng)
    for channels in (None, ["PtfmPitch"]):
        label = "all channels" if channels is None else "PtfmPitch only"

        def fd(channels=channels):
            sg.simulate_constant(
                eta,
                k,
                c,
                model=model,
                dt=dt,
                channels=channels,
                initial_state="periodic",
            )

        def td(channels=channels):
            sg.simulate_constant(eta, k, c, model=model, dt=dt, channels=channels)

        fd()
        print(
            f"60 cases x 1 h, constant K/C, {label}: frequency domain "
            f"{median_time(fd, args.repeats):.3f} s, time domain from rest "
            f"{median_time(td, max(1, args.repeats // 2)):.3f} s"
        )

    # the lookup GA's own call: a population of 20 from rest at its step dt = 0.1 s
    k20, c20 = population(20, rng)

    def lookup_call():
        sg.simulate_constant(eta, k20, c20, model=model, dt=0.1, channels=["PtfmPitch"])

    lookup_call()
    print(
        f"20 cases x 1 h, constant K/C, PtfmPitch only, dt 0.1 s, from rest (the lookup "
        f"GA's call): {median_time(lookup_call, args.repeats):.3f} s ({cpu_note()})"
    )

    # scaling
    durations = [600.0, 1200.0, 1800.0, 3600.0, 7200.0]
    t_single, t_batch = [], []
    for d in durations:
        e = train(d, seed=2)
        case = Case(elevation=e, schedule=varying_schedule(d, 60, rng), dt=dt)
        sg.simulate(case, model=model)
        t_single.append(
            median_time(lambda case=case: sg.simulate(case, model=model), 3)
        )
        kk, cc = population(60, rng)
        t_batch.append(
            median_time(
                lambda e=e, kk=kk, cc=cc: sg.simulate_constant(
                    e,
                    kk,
                    cc,
                    model=model,
                    dt=dt,
                    initial_state="periodic",
                    channels=["PtfmPitch"],
                ),
                3,
            )
        )
    sizes = [1, 10, 30, 60, 120, 240]
    t_size = []
    for p in sizes:
        kk, cc = population(p, rng)
        t_size.append(
            median_time(
                lambda kk=kk, cc=cc: sg.simulate_constant(
                    eta,
                    kk,
                    cc,
                    model=model,
                    dt=dt,
                    initial_state="periodic",
                    channels=["PtfmPitch"],
                ),
                3,
            )
        )
    for d, a, b in zip(durations, t_single, t_batch, strict=True):
        print(
            f"duration {d:6.0f} s: 1 case (60 intervals) {a:.3f} s, 60-set FD batch (pitch) {b:.3f} s"
        )
    for p, t in zip(sizes, t_size, strict=True):
        print(
            f"batch of {p:3d} constant sets x 1 h (FD, pitch): {t:.3f} s ({1e3 * t / p:.1f} ms/set)"
        )

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    ax1.plot(
        np.array(durations) / 3600,
        t_single,
        "o-",
        label="1 case, 60 K/C intervals (TD)",
    )
    ax1.plot(
        np.array(durations) / 3600, t_batch, "s-", label="60 constant sets (FD, pitch)"
    )
    ax1.axhline(0.1, ls="--", color="grey", lw=1, label="target: 1 case of 1 h")
    ax1.set_xlabel("simulated duration [h]")
    ax1.set_ylabel("wall time [s]")
    ax1.set_title(f"cost vs duration, dt {dt} s (warm wave forces)")
    ax1.legend()
    ax1.grid(alpha=0.3)
    ax2.plot(sizes, t_size, "o-")
    ax2.plot([60], [1.0], "x", color="grey", label="target: 60 sets in 1 s")
    ax2.legend()
    ax2.set_xlabel("parameter sets in the batch")
    ax2.set_ylabel("wall time [s]")
    ax2.set_title("cost vs batch size, 1 h, dt 0.05 s (FD, PtfmPitch output)")
    ax2.grid(alpha=0.3)
    out = Path(__file__).with_name("bench_surrogate.png")
    fig.savefig(out, dpi=110, metadata={"Software": None})
    print(f"plot: {out}")


if __name__ == "__main__":
    main()
