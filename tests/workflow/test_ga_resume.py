"""Snakemake-level GA resume: kill the workflow mid-chain, rerun, get the same bytes.

A small CSSC problem (8 individuals, 6 generations, 2 per step: checkpoints 0, 2, 4, 6) on the
tiny storm test. Run A goes straight through. Run B is killed with SIGKILL while its second
step (gen002 -> gen004) runs (with --cores 1 the first step is then complete), then unlocked
and rerun: it must keep the finished checkpoints gen000 and gen002, redo only what was lost,
and end with a best.nc (and last checkpoint) byte-identical to run A's.
"""

import hashlib
import os
import signal
import subprocess
import time

import pytest
import xarray as xr

from fowtwin.workflow.run import snakemake_command

from .conftest import TINY, run_snakemake

pytestmark = pytest.mark.slow

PROBLEM = "detection_cssc_storm"
TARGET = f"results/ga/{PROBLEM}/best.nc"
EXTRA = """\
detection:
  schemes:
    cssc: {generations: 6, genes: {P1: [100, 600], P2: [0, 1]}}
  ga: {population: 8, gens_per_step: 2}
"""


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _args(extra):
    return ["--configfile", str(TINY), str(extra), "--cores", "1", TARGET]


def test_killed_chain_resumes_bit_identical(tmp_path):
    extra = tmp_path / "ga_resume.yaml"
    extra.write_text(EXTRA)
    wd_a, wd_b = tmp_path / "a", tmp_path / "b"
    run_snakemake(wd_a, *_args(extra))
    ga_a = wd_a / "results" / "ga" / PROBLEM
    assert sorted(p.name for p in ga_a.glob("gen*.nc")) == [
        "gen000.nc",
        "gen002.nc",
        "gen004.nc",
        "gen006.nc",
    ]

    wd_b.mkdir()
    env = {**os.environ, "PYTHONHASHSEED": "0"}
    proc = subprocess.Popen(
        snakemake_command(wd_b, *_args(extra)),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
        start_new_session=True,  # its own process group, killed as a whole below
    )
    ga_b = wd_b / "results" / "ga" / PROBLEM
    deadline = time.monotonic() + 300
    try:
        # the log of the gen004 job appears when that job starts
        running = wd_b / "logs" / "ga" / "ga_step" / PROBLEM / "gen004.log"
        while not running.exists():
            assert proc.poll() is None, "snakemake ended before the kill"
            assert time.monotonic() < deadline, "no checkpoint within 300 s"
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert not (ga_b / "best.nc").exists(), "the kill came too late to test a resume"
    done = {n: (ga_b / n).stat().st_mtime_ns for n in ("gen000.nc", "gen002.nc")}

    run_snakemake(wd_b, "--unlock", *_args(extra))
    run_snakemake(wd_b, "--rerun-incomplete", *_args(extra))
    # finished checkpoints are not recomputed
    for name, mtime in done.items():
        assert (ga_b / name).stat().st_mtime_ns == mtime, f"{name} was recomputed"
    for name in ("gen006.nc", "best.nc"):
        assert _sha(ga_b / name) == _sha(ga_a / name), (
            f"{name} differs after the resume"
        )


SCATTER = """\
detection:
  schemes:
    cssc: {{generations: 2, genes: {{P1: [100, 600], P2: [0, 1]}}}}
  ga: {{population: 4, gens_per_step: 2, mode: {mode}}}
"""


def test_scatter_mode_equals_batch_mode(tmp_path):
    """One job per individual (scatter/gather) gives the batch run's GA state exactly."""
    results = {}
    for mode in ("batch", "scatter"):
        extra = tmp_path / f"{mode}.yaml"
        extra.write_text(SCATTER.format(mode=mode))
        wd = tmp_path / mode
        run_snakemake(wd, "--configfile", str(TINY), str(extra), "--cores", "2", TARGET)
        results[mode] = xr.load_dataset(wd / TARGET)
    ga_dir = tmp_path / "scatter" / "results" / "ga" / PROBLEM
    assert len(list(ga_dir.glob("gen001/ind*.nc"))) == 4  # one file per individual
    batch, scatter = results["batch"], results["scatter"]
    # provenance differs (the config section names the mode); the GA state must not
    for ds in (batch, scatter):
        ds.attrs = {k: v for k, v in ds.attrs.items() if k.startswith("ga_")}
    xr.testing.assert_identical(batch, scatter)
