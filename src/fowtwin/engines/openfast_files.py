"""The plain files of an OpenFAST case that fowtwin writes itself (openfast-interface note).

* the WaveMod-5 elevation file ``case.Elev`` (SeaState), sized to the FFT grid OpenFAST
  uses so that it is neither padded nor cut (:func:`wave_steps`), and checked against every
  rule SeaState applies (:func:`validate_elevation_file`);
* ROSCO's open-loop file ``case_schedule.dat`` of the TMD K/C schedule and the avrSWAP
  records of the StC control groups (:func:`stc_group_index`).
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np

from fowtwin.engines import TMDS
from fowtwin.errors import DeckError

__all__ = [
    "STC_GROUP_BASE",
    "STC_GROUP_STRIDE",
    "elevation_file_rows",
    "read_elevation_file",
    "schedule_rows",
    "stc_group_index",
    "validate_elevation_file",
    "wave_steps",
    "write_elevation_file",
    "write_schedule_file",
]

logger = logging.getLogger(__name__)

#: avrSWAP layout of StC control groups in OpenFAST v5.0.0 (``BladedInterface_EX.f90``):
#: group g occupies records ``STC_GROUP_BASE + STC_GROUP_STRIDE (g - 1) + 1 ... + 25``.
STC_GROUP_BASE = 2800


STC_GROUP_STRIDE = 25

_STIFFNESS_Z, _DAMPING_Z = 9, 12  # record offsets of K_Z and C_Z inside a group

#: Small primes OpenFAST's PSF() uses to size its wave FFT (``NWTC_Num.f90``).
_PSF_PRIMES = (2, 3, 5, 7, 11, 13, 17, 19, 23)


def stc_group_index(groups=TMDS):
    """avrSWAP records ROSCO writes for the Z stiffness and damping of StC groups.

    Parameters
    ----------
    groups : iterable of int
        StC control groups (``StC_CChan``), 1-based.

    Returns
    -------
    list of int
        ``[K_Z(g1), C_Z(g1), K_Z(g2), C_Z(g2), ...]``, e.g. 2809 2812 2834 2837 2859 2862 for
        groups 1..3 (v5.0.0: 25 records per group after record 2800).
    """
    out = []
    for g in groups:
        base = STC_GROUP_BASE + STC_GROUP_STRIDE * (int(g) - 1)
        out += [base + _STIFFNESS_Z, base + _DAMPING_Z]
    return out


def _psf(n):
    """Smallest number >= n that factors into primes <= 23 (OpenFAST's ``PSF``)."""
    n = max(int(n), 1)
    while True:
        r = n
        for p in _PSF_PRIMES:
            while r % p == 0:
                r //= p
        if r == 1:
            return n
        n += 1


def wave_steps(tmax, wave_dt):
    """Number N of wave steps of the SeaState FFT grid for a run of ``tmax``.

    N is even, N/2 is a product of primes <= 23 (so OpenFAST keeps it unchanged), and
    (N - 0.5) WaveDT >= TMax, so that ``WaveTMax = (N - 0.5) WaveDT`` is at least ``TMax`` and
    OpenFAST's ``ceil(WaveTMax/WaveDT)`` gives back N while the file's last time N WaveDT
    exceeds WaveTMax by half a step (no single-precision round-off can make it shorter).

    Parameters
    ----------
    tmax : float
        Simulated time. [s]
    wave_dt : float
        Wave time step. [s]

    Returns
    -------
    int
        N; the elevation file holds N + 1 rows, t = 0 ... N WaveDT.
    """
    n_min = math.ceil(tmax / wave_dt + 0.5 - 1e-9)
    return 2 * _psf(math.ceil(n_min / 2))


def elevation_file_rows(elevation, tmax):
    """The (time, elevation) rows of a WaveMod-5 ``.Elev`` file for a run of ``tmax``.

    Parameters
    ----------
    elevation : xarray.DataArray
        Wave elevation on a uniform ``time`` coordinate starting at 0. [m]
    tmax : float
        Simulated time. [s]

    Returns
    -------
    rows : numpy.ndarray, shape (N + 1, 2)
        Time [s] and elevation [m]; samples past the record are 0 (they lie after TMax).
    wave_dt : float
        Step of the record. [s]
    wave_tmax : float
        ``WaveTMax`` for the SeaState file, (N - 0.5) WaveDT. [s]
    """
    t = np.asarray(elevation["time"].values, dtype=float)
    eta = np.asarray(elevation.values, dtype=float)
    wave_dt = float((t[-1] - t[0]) / (t.size - 1))
    n = wave_steps(tmax, wave_dt)
    values = np.zeros(n + 1)
    m = min(n + 1, eta.size)
    values[:m] = eta[:m]
    if eta.size < n + 1:
        logger.info(
            "wave record (%d samples) padded with %d zero samples after TMax = %g s to the "
            "FFT grid of OpenFAST (N = %d)",
            eta.size,
            n + 1 - eta.size,
            tmax,
            n,
        )
    rows = np.column_stack([np.arange(n + 1) * wave_dt, values])
    return rows, wave_dt, (n - 0.5) * wave_dt


def schedule_rows(schedule, *, tmax, hold):
    """Rows ``time K1 C1 K2 C2 K3 C3`` of a ROSCO open-loop file for a piecewise-constant schedule.

    ROSCO interpolates linearly between breakpoints and holds the last row. Each switch at
    t_i > 0 is therefore written as two breakpoints, (t_i - hold, old values) and
    (t_i, new values), so the commanded values are exactly piecewise constant at every
    controller call that is at least ``hold`` away from a switch.

    Parameters
    ----------
    schedule : xarray.Dataset
        ``stiffness`` [N m-1] and ``damping`` [N s m-1] on (``time``, ``tmd``).
    tmax : float
        Simulated time; switches after it are dropped. [s]
    hold : float
        Lead of the duplicated breakpoint, less than the controller step. [s]

    Returns
    -------
    numpy.ndarray, shape (n, 7)
    """
    t = np.asarray(schedule["time"].values, dtype=float)
    k = schedule["stiffness"].transpose("time", "tmd").values
    c = schedule["damping"].transpose("time", "tmd").values
    kc = np.stack([k, c], axis=-1).reshape(t.size, -1)  # K1 C1 K2 C2 K3 C3
    keep = t <= tmax
    t, kc = t[keep], kc[keep]
    if t.size > 1 and np.any(np.diff(t) <= hold):
        raise DeckError(
            f"schedule switches closer than {hold} s (the controller step) cannot be "
            "represented; coarsen the schedule"
        )
    rows = [np.concatenate([[t[0]], kc[0]])]
    for i in range(1, t.size):
        rows.append(np.concatenate([[t[i] - hold], kc[i - 1]]))
        rows.append(np.concatenate([[t[i]], kc[i]]))
    return np.array(rows)


def write_elevation_file(rows, path):
    """Write a WaveMod-5 ``.Elev`` file: a two-line header, two columns, no blank line.

    Parameters
    ----------
    rows : numpy.ndarray, shape (n, 2)
        Time [s] and elevation [m].
    path : str or path-like
        File name, ending in ``.Elev``.

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    body = "\n".join(f"{t:.6f} {e:.7e}" for t, e in rows)
    path.write_text("Time Elevation\n(s) (m)\n" + body + "\n", encoding="ascii")
    return path


def read_elevation_file(path):
    """Parse a ``.Elev`` file the way SeaState does and return its data rows.

    Header lines are the leading lines that contain a word that is not a number; after the
    first data line every line must hold exactly two numbers (a blank line counts as a data
    line with no column).

    Returns
    -------
    numpy.ndarray, shape (n, 2)

    Raises
    ------
    DeckError
        On a text or blank line among the data, a row without exactly two columns, or fewer
        than two rows.
    """
    path = Path(path)
    text = path.read_text(encoding="ascii")
    lines = text.split("\n")
    if text.endswith("\n"):
        lines = lines[:-1]  # the last line's terminator does not start another line
    rows, in_data = [], False
    for lineno, line in enumerate(lines, start=1):
        words = line.split()
        numeric = bool(words) and all(_is_number(w) for w in words)
        if not in_data and not numeric and words:
            continue  # header line
        if not in_data and not words:
            raise DeckError(f"{path}:{lineno}: blank line before the data")
        in_data = True
        if not numeric:
            raise DeckError(
                f"{path}:{lineno}: {'blank line' if not words else 'text line'} among the data "
                "(OpenFAST aborts: every data line needs exactly 2 columns)"
            )
        if len(words) != 2:
            raise DeckError(
                f"{path}:{lineno}: {len(words)} columns, OpenFAST needs exactly 2"
            )
        rows.append([float(w) for w in words])
    if len(rows) < 2:
        raise DeckError(f"{path}: needs at least 2 data rows, has {len(rows)}")
    return np.array(rows)


def _is_number(word):
    try:
        float(word.replace("D", "E").replace("d", "e"))
    except ValueError:
        return False
    return True


def validate_elevation_file(path, *, wave_dt, wave_tmax, tmax):
    """Check a ``.Elev`` file against every rule OpenFAST's SeaState applies (note §1).

    Parameters
    ----------
    path : str or path-like
        The file.
    wave_dt : float
        ``WaveDT`` of the SeaState file. [s]
    wave_tmax : float
        ``WaveTMax`` of the SeaState file. [s]
    tmax : float
        ``TMax`` of the run. [s]

    Returns
    -------
    numpy.ndarray, shape (n, 2)
        The data rows.

    Raises
    ------
    DeckError
        Naming the first rule broken: layout (see :func:`read_elevation_file`), file step vs
        WaveDT (0.001 s tolerance), file length vs WaveTMax, WaveTMax vs TMax, non-uniform or
        non-finite data, or a grid that OpenFAST would resize (it would pad with zeros or drop
        samples).
    """
    rows = read_elevation_file(path)
    t = rows[:, 0].astype(np.float32).astype(float)  # SeaState reads single precision
    if not np.all(np.isfinite(rows)):
        raise DeckError(f"{path}: NaN or Inf in the data")
    n_steps = rows.shape[0] - 1
    file_dt = (t[-1] - t[0]) / n_steps
    if abs(file_dt - wave_dt) > 0.001:
        raise DeckError(
            f"{path}: time step {file_dt:.6g} s differs from WaveDT = {wave_dt} s by more "
            "than 0.001 s"
        )
    if not np.allclose(np.diff(rows[:, 0]), wave_dt, rtol=0, atol=1e-5):
        raise DeckError(
            f"{path}: times are not uniform (OpenFAST assumes a uniform step)"
        )
    if wave_tmax > t[-1] - t[0]:
        raise DeckError(
            f"{path}: covers {t[-1] - t[0]:.6g} s, less than WaveTMax = {wave_tmax} s"
        )
    if tmax > wave_tmax:
        raise DeckError(f"WaveTMax = {wave_tmax} s is shorter than TMax = {tmax} s")
    n = math.ceil(np.float32(wave_tmax) / np.float32(wave_dt))
    n += n % 2
    n = 2 * _psf(n // 2)
    if n != n_steps:
        raise DeckError(
            f"{path}: {n_steps} steps, but OpenFAST resizes its wave grid to N = {n} "
            "(it would pad with zeros or drop samples); use wave_steps() to size the file"
        )
    return rows


def write_schedule_file(rows, path):
    """Write a ROSCO open-loop file: ``!`` comment lines, then ``time K1 C1 K2 C2 K3 C3``."""
    path = Path(path)
    header = (
        "! fowtwin hull-TMD schedule for ROSCO open-loop structural control (StC_Mode 2)\n"
        "! time [s], then stiffness K [N/m] and damping C [N s/m] of TMDs 1, 2, 3\n"
        "! Time K1 C1 K2 C2 K3 C3\n"
    )
    body = "\n".join(" ".join(f"{v:.10e}" for v in row) for row in rows)
    path.write_text(header + body + "\n", encoding="ascii")
    return path
