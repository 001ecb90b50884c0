"""Interruption (issue 8): SIGKILL the whole Snakemake process group, resume, same bytes.

Two interruptions, each compared with an uninterrupted run of the same targets:

* in the middle of two GA chains running side by side (``--cores 2``: the CSSC and FSSC
  detection chains of the tiny storm test, killed when the first of them starts its second
  step, the other one running too);
* in the middle of a batch of engine runs (``engine.name: openfast`` with the fake executable
  of tests/workflow/test_faults.py, killed while the second of two runs is in OpenFAST).

After each kill, every netCDF under a final name must open (outputs are written to a hidden
temporary file and renamed), Snakemake is unlocked (``--unlock``) and rerun with
``--rerun-incomplete``; the resumed outputs must be byte-identical to the uninterrupted ones
and the outputs finished before the kill must not be rewritten.
(tests/workflow/test_ga_resume.py covers a single chain killed with ``--cores 1``.)
"""

import hashlib
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from fowtwin.io import read_dataset

from .conftest import REPO, TINY, run_snakemake
from .test_faults import fake_openfast, openfast_config, write_cases

pytestmark = pytest.mark.slow

GA = """\
detection:
  schemes:
    cssc: {generations: 4, genes: {P1: [100, 600], P2: [0, 1]}}
    fssc: {generations: 4, genes: {P1: [100, 600], P2: [0, 1], P3: [30, 120], P4: [1, 5]}}
  ga: {population: 8, gens_per_step: 2}
"""
PROBLEMS = ("detection_cssc_storm", "detection_fssc_storm")


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _start(wd, args):
    wd.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"), "-d"]
    return subprocess.Popen(
        [*cmd, str(wd), *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env={**os.environ, "PYTHONHASHSEED": "0"},
        start_new_session=True,  # its own process group: the kill takes every child
    )


def _kill_when(proc, ready, timeout=600):
    deadline = time.monotonic() + timeout
    try:
        while not ready():
            assert proc.poll() is None, "snakemake ended before the kill"
            assert time.monotonic() < deadline, "the kill point was never reached"
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


def assert_no_half_written_netcdf(root):
    """Every ``*.nc`` under a final name opens and reads (no truncated file is left)."""
    finals = [p for p in root.rglob("*.nc") if not p.name.startswith(".")]
    for path in finals:
        read_dataset(path).load()  # DatasetError names the file if it is damaged
    return finals


def _planned_outputs(wd, args):
    """Outputs the resume will (re)create, with Snakemake's reason, from its dry run.

    A job killed after its output was renamed into place but before Snakemake recorded it
    as finished is incomplete: Snakemake reruns it (same bytes), so only the other outputs
    must survive the resume untouched.
    """
    proc = run_snakemake(wd, "-n", "--rerun-incomplete", *args)
    planned, outputs = {}, []
    for line in proc.stdout.splitlines():
        key, _, value = line.strip().partition(":")
        if key == "output":
            outputs = [(wd / out.strip()).resolve() for out in value.split(",")]
        elif key == "reason":
            planned.update(dict.fromkeys(outputs, value.strip()))
    return planned


def _resume(wd, args):
    run_snakemake(wd, "--unlock", *args)
    run_snakemake(wd, "--rerun-incomplete", *args)


def test_kill_during_two_ga_chains_resumes_bit_identical(tmp_path):
    extra = tmp_path / "ga.yaml"
    extra.write_text(GA)
    targets = [f"results/ga/{p}/best.nc" for p in PROBLEMS]
    args = ["--configfile", str(TINY), str(extra), "--cores", "2", *targets]
    ref, wd = tmp_path / "reference", tmp_path / "killed"
    run_snakemake(ref, *args)

    def a_second_step_running():
        logs = wd / "logs" / "ga" / "ga_step"
        return any((logs / p / "gen004.log").exists() for p in PROBLEMS)

    _kill_when(_start(wd, args), a_second_step_running)
    for p in PROBLEMS:
        assert not (wd / "results" / "ga" / p / "best.nc").exists(), (
            "kill came too late"
        )
    assert_no_half_written_netcdf(wd / "results")
    # checkpoints of the steps Snakemake recorded as done before the kill
    run_snakemake(wd, "--unlock", *args)
    planned = _planned_outputs(wd, args)
    done = {}
    for path in wd.glob("results/ga/*/gen00[02].nc"):
        reason = planned.get(path.resolve())
        if reason is None:
            done[path] = path.stat().st_mtime_ns
        else:  # an existing checkpoint is rerun only when Snakemake saw it unfinished:
            # --rerun-incomplete forces the incomplete files (no --force flag is given)
            assert reason.startswith(("Forced execution", "Incomplete output files")), (
                path,
                reason,
            )
    assert any(path.name == "gen002.nc" for path in done), sorted(done)

    _resume(wd, args)
    for path, mtime in done.items():
        assert path.stat().st_mtime_ns == mtime, f"{path} was recomputed"
    for p in PROBLEMS:
        for name in ("gen004.nc", "best.nc"):
            a = ref / "results" / "ga" / p / name
            b = wd / "results" / "ga" / p / name
            assert _sha(a) == _sha(b), f"{p}/{name} differs after the resume"
    assert_no_half_written_netcdf(wd / "results")


def test_kill_during_a_batch_of_runs_resumes_bit_identical(tmp_path):
    exe = fake_openfast(tmp_path)
    names = ["first", "second"]
    extra = openfast_config(tmp_path / "openfast.yaml", exe, timeout_s=600)
    targets = [f"results/runs/{n}.nc" for n in names]
    args = ["--configfile", str(TINY), str(extra), "--cores", "1", *targets]
    ref, wd = tmp_path / "reference", tmp_path / "killed"
    write_cases(ref, names)
    ids = write_cases(wd, names)
    run_snakemake(ref, *args)
    ran = tmp_path / "runs.txt"  # the fake appends a line when a run starts
    n_ref = ran.read_text().count("run")
    assert n_ref == 2

    def second_run_in_openfast():
        return ran.read_text().count("run") - n_ref >= 2

    # the first case to run finishes; the fake OpenFAST of the next one sleeps (the "hang"
    # fault with a long timeout), and the workflow is killed while it does
    modes = tmp_path / "modes.json"
    modes.write_text("{}")
    proc = _start(wd, args)
    try:
        while ran.read_text().count("run") - n_ref < 1:
            assert proc.poll() is None, "snakemake ended before the first run"
            time.sleep(0.05)
        modes.write_text(json.dumps(dict.fromkeys(ids.values(), "hang")))
    except BaseException:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        raise
    _kill_when(proc, second_run_in_openfast)
    modes.unlink()

    runs = wd / "results" / "runs"
    finished = sorted(p.name for p in runs.glob("*.nc"))
    assert len(finished) == 1, f"expected one finished run at the kill, got {finished}"
    assert_no_half_written_netcdf(wd / "results")
    first = runs / finished[0]
    mtime = first.stat().st_mtime_ns

    _resume(wd, args)
    assert first.stat().st_mtime_ns == mtime, "the finished run was recomputed"
    assert ran.read_text().count("run") - n_ref == 3  # 1 + killed + 1 after the resume
    for n in names:
        a, b = ref / "results" / "runs" / f"{n}.nc", runs / f"{n}.nc"
        assert _sha(a) == _sha(b), f"{n}.nc differs after the resume"
    assert_no_half_written_netcdf(wd / "results")
