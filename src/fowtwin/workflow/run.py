"""Run Snakemake on a work dir in a subprocess: the one helper of the tests and benchmarks.

The package never imports Snakemake (STYLE 1.1): this module only builds the command line
``python -m snakemake -s <Snakefile> -d <workdir> --show-failed-logs ...`` and runs it with
``PYTHONHASHSEED=0`` (Snakemake's job order and a few set iterations depend on the hash seed;
a fixed one makes reruns comparable).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from fowtwin.errors import FowtwinError

__all__ = [
    "REPO",
    "SnakemakeError",
    "repository_snakefile",
    "run_snakemake",
    "snakemake_command",
]

#: Repository root (the folder of the Snakefile) when fowtwin is imported from a checkout.
REPO = Path(__file__).resolve().parents[3]

#: Seconds between the SIGTERM of ``timeout`` and its SIGKILL (a hung Snakemake ignores TERM).
KILL_AFTER_S = 20


class SnakemakeError(FowtwinError, RuntimeError):
    """A Snakemake run exited with a non-zero status (124: it hit its time limit)."""


def repository_snakefile():
    """The ``Snakefile`` of the checkout this package was imported from.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    FileNotFoundError
        If fowtwin runs from an installed copy, which has no Snakefile beside it.
    """
    path = REPO / "Snakefile"
    if not path.is_file():
        raise FileNotFoundError(
            f"no Snakefile at {path}: fowtwin is not imported from a checkout; "
            "pass snakefile= explicitly"
        )
    return path


def snakemake_command(workdir, *args, snakefile=None):
    """Command line that runs Snakemake on ``workdir``.

    Parameters
    ----------
    workdir : str or path-like
        Snakemake's working directory (``-d``).
    *args : str
        Further Snakemake arguments (targets, ``--cores``, ``--configfile`` ...).
    snakefile : str or path-like, optional
        The workflow; ``None`` = :func:`repository_snakefile`.

    Returns
    -------
    list of str
    """
    snakefile = repository_snakefile() if snakefile is None else Path(snakefile)
    return [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(snakefile),
        "-d",
        str(workdir),
        "--show-failed-logs",
        *map(str, args),
    ]


def run_snakemake(
    workdir, *args, snakefile=None, timeout=1800, check=True, env=None
) -> subprocess.CompletedProcess:
    """Run Snakemake on ``workdir`` and capture its output.

    Parameters
    ----------
    workdir : str or path-like
        Snakemake's working directory (created if missing; also the process's cwd).
    *args : str
        Further Snakemake arguments.
    snakefile : str or path-like, optional
        The workflow; ``None`` = :func:`repository_snakefile`.
    timeout : float, optional
        Time limit of the run. [s] The run is stopped with ``timeout -k`` (TERM, then KILL
        after :data:`KILL_AFTER_S`) where that command exists; ``None`` = no limit.
    check : bool, optional
        Raise :class:`SnakemakeError` on a non-zero exit status.
    env : Mapping, optional
        Variables set over this process's environment (``PYTHONHASHSEED=0`` is always set).

    Returns
    -------
    subprocess.CompletedProcess
        With ``stdout`` and ``stderr`` as text.

    Raises
    ------
    SnakemakeError
        If ``check`` and Snakemake failed; the message holds the end of its output.
    """
    workdir = Path(workdir).resolve()
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = snakemake_command(workdir, *args, snakefile=snakefile)
    limit = None
    if timeout is not None:
        limit = timeout + KILL_AFTER_S + 30
        if shutil.which("timeout"):
            cmd = ["timeout", "-k", str(KILL_AFTER_S), str(timeout), *cmd]
    env = {**os.environ, **dict(env or {}), "PYTHONHASHSEED": "0"}
    proc = subprocess.run(
        cmd,
        cwd=workdir,
        capture_output=True,
        text=True,
        timeout=limit,
        env=env,
        check=False,
    )
    if check and proc.returncode != 0:
        raise SnakemakeError(
            f"snakemake {' '.join(map(str, args))} failed ({proc.returncode}; "
            f"124 = timed out):\n{proc.stdout[-6000:]}\n{proc.stderr[-6000:]}"
        )
    return proc
