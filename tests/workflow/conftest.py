"""Workflow-level fixtures: run the Snakemake DAG on the tiny config once per session."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
TINY = REPO / "config" / "test.yaml"


def run_snakemake(workdir, *args, timeout=1800, check=True):
    """Run Snakemake on this repository's Snakefile in ``workdir``; return the process."""
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(REPO / "Snakefile"),
        "-d",
        str(workdir),
        "--show-failed-logs",
        *args,
    ]
    env = {**os.environ, "PYTHONHASHSEED": "0"}
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    if check and proc.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(args)} failed ({proc.returncode}):\n"
            f"{proc.stdout[-6000:]}\n{proc.stderr[-6000:]}"
        )
    return proc


@pytest.fixture(scope="session")
def smoke_workdir(tmp_path_factory):
    """Work dir in which the whole DAG ran on config/test.yaml with --cores 2."""
    wd = tmp_path_factory.mktemp("smoke2")
    run_snakemake(wd, "--configfile", str(TINY), "--cores", "2")
    return wd
