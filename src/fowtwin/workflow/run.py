"""Run Snakemake on this repository's workflow in a work dir (tests, benchmarks, CI)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

__all__ = ["REPO", "run_snakemake"]

#: Repository root (the folder of the Snakefile) of an editable install.
REPO = Path(__file__).resolve().parents[3]


def run_snakemake(workdir, *args, snakefile=None, timeout=1800, check=True, env=None):
    """Run ``python -m snakemake`` on a Snakefile in ``workdir``; return the process.

    Parameters
    ----------
    workdir : path-like
        Work dir (``-d``).
    *args : str
        Further command-line arguments.
    snakefile : path-like, optional
        Snakefile (default: the repository's).
    timeout : float
        Seconds before the run is killed. [s]
    check : bool
        Raise when Snakemake fails.
    env : Mapping, optional
        Extra environment variables (``PYTHONHASHSEED=0`` is always set).

    Returns
    -------
    subprocess.CompletedProcess

    Raises
    ------
    AssertionError
        If ``check`` and Snakemake exits non-zero (the message holds its output's tail).
    """
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(snakefile or REPO / "Snakefile"),
        "-d",
        str(workdir),
        "--show-failed-logs",
        *args,
    ]
    full_env = {**os.environ, "PYTHONHASHSEED": "0", **dict(env or {})}
    proc = subprocess.run(
        cmd, capture_output=True, text=True, timeout=timeout, env=full_env
    )
    if check and proc.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(map(str, args))} failed ({proc.returncode}):\n"
            f"{proc.stdout[-6000:]}\n{proc.stderr[-6000:]}"
        )
    return proc
