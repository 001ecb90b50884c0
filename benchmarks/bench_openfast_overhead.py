"""Runner overhead of the OpenFAST engine per case: deck writing + harvesting vs the run.

Prints medians of repeated deck writes and harvests of one case, the one-off cost of a fresh
process (importing openfast_io and reading the base deck, paid once per Snakemake job), the
per-job overhead (a fresh Python process that runs one case through
``get_engine("openfast", ...)`` with the fake OpenFAST of ``tests/test_openfast_runner.py``,
minus the fake's own run time; goal at most 1 s once the work folder's deck cache exists),
and, when an OpenFAST executable is found (``$FOWTWIN_OPENFAST`` or ``openfast`` on PATH),
the wall time of the OpenFAST run itself and the overhead as a percentage of it (goal: at
most 2 %). Without an executable, the harvest is timed on a synthetic output file of the same
size and no percentage is printed.

    python benchmarks/bench_openfast_overhead.py --duration 600 --fidelity full
"""

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr
from _timing import median_time

from fowtwin.engines import Case, case_to_dataset, get_engine, make_schedule
from fowtwin.engines import openfast as of
from fowtwin.engines.openfast_deck import (
    DeckSettings,
    base_deck,
    output_channels,
    write_case_deck,
)
from fowtwin.engines.openfast_run import UNIT_FACTORS, HarvestSpec, harvest
from fowtwin.io import variable_attrs, write_dataset

MASS = 686000.0

#: One Snakemake OpenFAST job: read the case file, build the engine, simulate, write.
JOB = """
import json, sys, time
t0 = time.perf_counter()
from fowtwin.engines import case_from_dataset, get_engine
from fowtwin.io import read_dataset, write_dataset
case = case_from_dataset(read_dataset(sys.argv[1]))
engine = get_engine("openfast", executable=sys.argv[2], work_dir=sys.argv[3],
                    tmd_mass=686000.0)
write_dataset(engine.simulate(case), sys.argv[4])
stamp = json.load(open(f"{sys.argv[3]}/{case.case_id}/fowtwin_done.json"))
print(time.perf_counter() - t0, stamp["wall_s"])
"""


def _fake_openfast(folder):
    """The fake OpenFAST executable of the runner tests (writes a valid .outb)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from test_openfast_runner import FAKE, UNITS

    Path(folder).mkdir(parents=True, exist_ok=True)
    path = Path(folder) / "fake_openfast"
    path.write_text(FAKE.format(python=sys.executable, mode="ok", units=UNITS))
    path.chmod(0o755)
    return path


def per_job_overhead(case, folder, repeat):
    """Median wall time of a fresh job process minus its OpenFAST run [s], the first job
    of a work folder (fills the deck cache) reported separately."""
    folder = Path(folder)
    exe = _fake_openfast(folder)
    case_file = folder / "case.nc"
    write_dataset(case_to_dataset(case), case_file)
    work = folder / "jobs"
    times = []
    for i in range(repeat + 1):
        shutil.rmtree(work / case.case_id, ignore_errors=True)  # a new run, same cache
        out = subprocess.run(
            [sys.executable, "-c", JOB, str(case_file), str(exe), str(work),
             str(folder / f"run{i}.nc")],
            capture_output=True, text=True, check=True,
        ).stdout.split()  # fmt: skip
        times.append(float(out[-2]) - float(out[-1]))
    return times[0], statistics.median(times[1:])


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
    settings = DeckSettings(tmd_mass=MASS)
    channels = list(output_channels(case.fidelity))

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        write_case_deck(case, tmp / "warm", settings)  # reads the base deck once
        counter = iter(range(10**6))
        deck_s = median_time(
            lambda: write_case_deck(case, tmp / f"d{next(counter)}", settings),
            args.repeat,
        )
        base_deck(None, None, tmp / ".deck_cache")
        start = (
            "import time; t=time.perf_counter(); "
            "from fowtwin.engines.openfast_deck import base_deck; "
            f"base_deck(None, None, {str(tmp / '.deck_cache')!r}); "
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
            engine = get_engine(
                "openfast", executable=str(exe), work_dir=str(work), tmd_mass=MASS
            )
            engine.simulate(case)
            stamp = (work / case.case_id / "fowtwin_done.json").read_text()
            run_s = float(stamp.split('"wall_s":')[1].split(",")[0])
            outb = work / case.case_id / "case.outb"
        else:
            outb = tmp / "fake.outb"
            _fake_outb(outb, channels, round(case.tmax / case.dt) + 1)
        spec = HarvestSpec(
            channels=tuple(channels),
            tmax=case.tmax,
            dt_out=case.dt,
            max_mean_heave_m=1e9,
        )
        harvest_s = median_time(lambda: harvest(outb, spec), args.repeat)
        first_job_s, job_s = per_job_overhead(case, tmp / "job", args.repeat)

    print(
        f"case: {case.tmax:g} s simulated, {case.fidelity} fidelity, output dt {case.dt} s"
    )
    print(f"deck writing (median of {args.repeat}): {deck_s:.3f} s")
    print(f"harvest      (median of {args.repeat}): {harvest_s:.3f} s")
    print(f"fresh process: import openfast_io + read base deck (median of 3): "
          f"{process_s:.2f} s")  # fmt: skip
    print(f"per-job overhead (fresh process, fake OpenFAST run excluded): first job of a "
          f"work folder {first_job_s:.2f} s, then median of {args.repeat}: {job_s:.2f} s")  # fmt: skip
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
