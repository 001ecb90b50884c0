"""Runner overhead of the OpenFAST engine per case: deck writing + harvesting vs the run.

Prints medians of repeated deck writes and harvests of one case, the one-off cost of a fresh
process (importing openfast_io/rosco and reading the base deck, paid once per Snakemake job),
and, when an OpenFAST executable is found (``$FOWTWIN_OPENFAST`` or ``openfast`` on PATH),
the wall time of the OpenFAST run itself and the overhead as a percentage of it (goal: at
most 2 %). Without an executable, the harvest is timed on a synthetic output file of the same
size and no percentage is printed.

    python benchmarks/bench_openfast_overhead.py --duration 600 --fidelity full
"""

import argparse
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr
from _timing import median_time

from fowtwin.engines import Case, make_schedule
from fowtwin.engines import openfast as of
from fowtwin.engines.openfast_deck import DeckSettings, output_channels, write_case_deck
from fowtwin.engines.openfast_run import UNIT_FACTORS, harvest
from fowtwin.io import variable_attrs


def _case(duration, fidelity, dt):
    rng = np.random.default_rng(1)
    t = np.arange(0.0, duration + 0.05, 0.1)
    f = rng.uniform(0.05, 0.2, 200)
    p = rng.uniform(0, 2 * np.pi, 200)
    eta = 0.2 * np.cos(2 * np.pi * f[:, None] * t + p[:, None]).sum(axis=0)
    sched = make_schedule(
        [0.0, duration / 3, 2 * duration / 3],
        [[3.3e4] * 3, [1.9e5] * 3, [6.8e4] * 3],
        [[4.5e4] * 3, [7.2e4] * 3, [4.3e4] * 3],
    )
    elevation = xr.DataArray(eta, coords={"time": t}, dims="time")
    return Case(elevation, sched, fidelity=fidelity, dt=dt, name="bench")


def _openfast_unit(channel):
    """An OpenFAST unit that the harvest converts to the channel's registry unit."""
    target = variable_attrs(channel)["units"]
    return next(u for (u, t) in UNIT_FACTORS if t == target)


def _fake_outb(path, channels, n):
    """An uncompressed float64 .outb (FileID 3) with n rows of the channels."""
    names = ["Time", *channels]
    with open(path, "wb") as fh:
        fh.write(np.int16(3).tobytes())
        fh.write(np.array([len(channels), n], dtype="<i4").tobytes())
        fh.write(np.array([0.0, 0.05], dtype="<f8").tobytes())
        fh.write(np.int32(4).tobytes() + b"fake")
        fh.write(b"".join(s.ljust(10)[:10].encode() for s in names))
        units = ["(s)"] + [f"({_openfast_unit(c)})" for c in channels]
        fh.write(b"".join(s.ljust(10)[:10].encode() for s in units))
        fh.write(np.zeros((n, len(channels)), dtype="<f8").tobytes())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=600.0, help="simulated time [s]")
    ap.add_argument("--fidelity", choices=["full", "simplified"], default="full")
    ap.add_argument("--dt", type=float, default=0.05, help="output step [s]")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    case = _case(args.duration, args.fidelity, args.dt)
    settings = DeckSettings()
    channels = list(output_channels(case.fidelity))

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        write_case_deck(case, tmp / "warm", settings)  # reads the base deck once
        counter = iter(range(10**6))
        deck_s = median_time(
            lambda: write_case_deck(case, tmp / f"d{next(counter)}", settings),
            args.repeat,
        )
        start = (
            "import time; t=time.perf_counter(); "
            "from fowtwin.engines.openfast_deck import _base_deck; _base_deck(None, None); "
            "print(time.perf_counter()-t)"
        )
        cold = [
            float(subprocess.run([sys.executable, "-c", start], capture_output=True,
                                 text=True, check=True).stdout.split()[-1])
            for _ in range(3)
        ]  # fmt: skip
        process_s = statistics.median(cold)

        exe = of.find_executable(None)
        run_s = None
        if exe is not None:
            work = tmp / "runs"
            of.simulate(case, executable=str(exe), work_dir=str(work), timeout_s=7200)
            stamp = (work / case.case_id / "fowtwin_done.json").read_text()
            run_s = float(stamp.split('"wall_s":')[1].split(",")[0])
            outb = work / case.case_id / "case.outb"
        else:
            outb = tmp / "fake.outb"
            _fake_outb(outb, channels, round(case.tmax / case.dt) + 1)
        harvest_s = median_time(
            lambda: harvest(
                outb,
                channels=channels,
                tmax=case.tmax,
                dt_out=case.dt,
                max_mean_heave_m=1e9,
            ),
            args.repeat,
        )

    print(
        f"case: {case.tmax:g} s simulated, {case.fidelity} fidelity, output dt {case.dt} s"
    )
    print(f"deck writing (median of {args.repeat}): {deck_s:.3f} s")
    print(f"harvest      (median of {args.repeat}): {harvest_s:.3f} s")
    print(f"fresh process: import openfast_io/rosco + read base deck (median of 3): "
          f"{process_s:.2f} s")  # fmt: skip
    if run_s is None:
        print("no OpenFAST executable found: run time and overhead ratio not measured")
        return
    per_case = deck_s + harvest_s
    print(f"OpenFAST run (wall): {run_s:.1f} s with {exe}")
    print(
        f"overhead per case (deck + harvest): {100 * per_case / run_s:.2f} % of the run"
    )
    print(
        "overhead incl. a fresh process per case (one Snakemake job): "
        f"{100 * (per_case + process_s) / run_s:.2f} %"
    )


if __name__ == "__main__":
    main()
