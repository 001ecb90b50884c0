"""The SLURM profile on a real single-node Slurm (Debian's slurmctld/slurmd/munge packages).

The cluster is started outside pytest by ``.ci/slurm_up.sh`` (apt install, ``slurm.conf``,
munged/slurmctld/slurmd, a smoke job) and stopped by ``.ci/slurm_down.sh``; ``.ci/run`` does
both around ``pytest -m slurm``. Without a Slurm that answers, the test skips and says how to
start one. It runs the tiny config's sweep through ``workflow/profiles/slurm`` and the same
target locally, and compares the results bit for bit.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess

import pytest
import yaml

from fowtwin.workflow.run import run_snakemake

from .conftest import REPO, TINY

pytestmark = [pytest.mark.slurm, pytest.mark.slow]

SLURM_TIMEOUT_S = (
    600  # hard limit of the Snakemake call (`timeout -k`); a run takes ~1-2 min
)


def _run(cmd, *, timeout=60, env=None, check=True):
    proc = subprocess.run(
        cmd, capture_output=True, text=True, timeout=timeout, env=env, check=False
    )
    if check and proc.returncode != 0:
        raise RuntimeError(
            f"{' '.join(map(str, cmd))} failed ({proc.returncode}):\n"
            f"{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
        )
    return proc


@pytest.fixture(scope="module")
def slurm_cluster():
    """The running Slurm (from ``.ci/slurm_up.sh``); yields the environment for its clients."""
    how = "start one with `bash .ci/slurm_up.sh` (as root; .ci/run does this)"
    if not shutil.which("sinfo"):
        pytest.skip(f"no Slurm client (sinfo) on this machine: {how}")
    try:
        probe = _run(["sinfo", "-h", "-o", "%T"], timeout=30, check=False)
    except subprocess.TimeoutExpired:
        pytest.skip(f"sinfo did not answer within 30 s: {how}")
    states = probe.stdout.split()
    if probe.returncode != 0 or "idle" not in states:
        pytest.skip(
            f"no idle Slurm node answers (sinfo: {probe.stdout.strip() or probe.stderr.strip()}): {how}"
        )
    yield dict(os.environ)


def _small_sweep(path):
    """Config over the tiny one: its sweep with one seed (two points), to keep the test short."""
    sweep = yaml.safe_load(TINY.read_text())["sweeps"]["ramp_seed"]
    seed = sweep["parameters"]["seed"]["values"][:1]
    path.write_text(
        yaml.safe_dump(
            {"sweeps": {"ramp_seed": {"parameters": {"seed": {"values": seed}}}}}
        )
    )
    return len(sweep["parameters"]["ramp_s"]["values"]) * len(seed)


def _snakemake(workdir, *args, env):
    """Snakemake on the tiny config plus the small sweep; returns its output."""
    configs = ("--configfile", TINY, workdir.parent / "small_sweep.yaml")
    proc = run_snakemake(workdir, *configs, *args, env=env, timeout=SLURM_TIMEOUT_S)
    return proc.stdout + proc.stderr


def _digests(root):
    return {
        str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted((root / "results").rglob("*"))
        if p.is_file()
    }


def test_sweep_through_slurm_equals_local_run(slurm_cluster, tmp_path):
    env = slurm_cluster
    wd_slurm, wd_local = tmp_path / "slurm", tmp_path / "local"
    points = _small_sweep(tmp_path / "small_sweep.yaml")
    log = _snakemake(
        wd_slurm,
        "--profile",
        str(REPO / "workflow" / "profiles" / "slurm"),
        "--slurm-status-command",
        "squeue",
        "--slurm-init-seconds-before-status-checks",
        "5",
        "--jobs",
        "4",
        "sweeps",
        env=env,
    )
    ids = re.findall(r"has been submitted with SLURM jobid (\d+)", log)
    # one job per sweep point (its test train), then the aggregate and the figure, which the
    # profile groups into one job
    assert len(ids) == points + 1, log[-4000:]
    assert len(set(ids)) == len(ids)
    for jobid in ids:
        show = _run(["scontrol", "show", "job", jobid], env=env).stdout
        assert "JobState=COMPLETED" in show, show
        assert list((wd_slurm / "logs" / "slurm").rglob(f"{jobid}.log")), jobid

    _snakemake(
        wd_local,
        "--profile",
        str(REPO / "workflow" / "profiles" / "local"),
        "--cores",
        "2",
        "sweeps",
        env=env,
    )
    a, b = _digests(wd_slurm), _digests(wd_local)
    assert "results/sweeps/ramp_seed.nc" in a
    assert a.keys() == b.keys()
    differing = [k for k in a if a[k] != b[k]]
    assert not differing, f"Slurm and local results differ: {differing}"
