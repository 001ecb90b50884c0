"""OpenFAST decks per case: the base deck plus fowtwin's fragments in ``openfast_templates/``.

One case becomes one self-contained folder (DESIGN §3, the openfast-interface note §1, §5, §6
and §9)::

    <case_dir>/case.fst, case_ElastoDyn.dat, case_ServoDyn.dat, case_SeaState.dat, ...
    <case_dir>/case.Elev              wave elevation at the platform reference point (WaveMod 5)
    <case_dir>/case_SStC{1,2,3}.dat   the three vertical hull TMDs (ServoDyn SStC)
    <case_dir>/case_schedule.dat      ROSCO open-loop K/C schedule (scheduled TMDs only)
    <case_dir>/HydroData -> <base deck>/HydroData   (symbolic link; WAMIT files are not copied)

The deck is read once with ``openfast_io``'s reader and written per case with its writer; the
values fowtwin changes are applied as plain ``fst_vt`` edits from the YAML fragments and from
the case (time step, duration, wave file, TMD masses, K and C).

TMD mass bookkeeping (surrogate-design note §2, option A): the TMD masses are taken out of the
platform ballast so that, with the TMDs locked, the system is exactly the base deck
(:func:`ballast_without_tmds`). The TMD weight then acts on the hull through the StC load
(``StC_Z_PreLd = "gravity"``).
"""

from __future__ import annotations

import contextlib
import copy
import functools
import hashlib
import importlib.resources
import io
import json
import logging
import math
import os
import threading
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import yaml

from fowtwin.deck import base_deck_dir, deck_file, failing_file, rosco_discon_library
from fowtwin.engines import CHANNELS, TMDS
from fowtwin.errors import DeckError

__all__ = [
    "DECK_ROOT",
    "STC_GROUP_BASE",
    "STC_GROUP_STRIDE",
    "TEMPLATES_DIR",
    "DEFAULT_STC_FILES",
    "DeckSettings",
    "ballast_without_tmds",
    "deck_gravity",
    "elevation_file_rows",
    "output_channels",
    "read_elevation_file",
    "schedule_rows",
    "stc_group_index",
    "tmd_positions",
    "validate_elevation_file",
    "wave_steps",
    "write_case_deck",
    "write_elevation_file",
    "write_schedule_file",
]

logger = logging.getLogger(__name__)

#: openfast_io prints; its output is captured with redirect_stdout, which swaps the global
#: sys.stdout, so concurrent deck writers (simulate_batch workers) take turns.
_STDOUT_LOCK = threading.Lock()

#: fowtwin's OpenFAST fragments, package data (the repository's ``openfast_templates/`` links here).
TEMPLATES_DIR = Path(str(importlib.resources.files("fowtwin") / "openfast_templates"))

#: Root name of every generated case's files (``case.fst``, ``case.outb``, ...).
DECK_ROOT = "case"

#: The deck's hull StC files whose at-rest positions place TMDs 1..3 (rosco ships them next
#: to the UMaineSemi folder; the surrogate reads the same files, surrogate-design note §6).
DEFAULT_STC_FILES = tuple(f"StC-Force-Col{n}.dat" for n in TMDS)

#: avrSWAP layout of StC control groups in OpenFAST v5.0.0 (``BladedInterface_EX.f90``):
#: group g occupies records ``STC_GROUP_BASE + STC_GROUP_STRIDE (g - 1) + 1 ... + 25``.
STC_GROUP_BASE = 2800
STC_GROUP_STRIDE = 25
_STIFFNESS_Z, _DAMPING_Z = 9, 12  # record offsets of K_Z and C_Z inside a group

#: OpenFAST module that owns each harvested channel (OutList placement).
_CHANNEL_MODULE = {
    "Wave1Elev": "SeaState",
    "PtfmSurge": "ElastoDyn",
    "PtfmSway": "ElastoDyn",
    "PtfmHeave": "ElastoDyn",
    "PtfmRoll": "ElastoDyn",
    "PtfmPitch": "ElastoDyn",
    "PtfmYaw": "ElastoDyn",
    "TwrBsMyt": "ElastoDyn",
    **{f"SStC{n}_{q}": "ServoDyn" for n in TMDS for q in ("ZQ", "ZQD", "Fzi", "Fzl")},
}

#: Channels OpenFAST writes beyond CHANNELS at both fidelities: the TMD force along the
#: TMD's own axis (StC local z), which is exactly K u + C u' - m g, whereas the global
#: ``SStCn_Fzi`` also holds the projection of the local x reaction m (g sin(pitch) - a_x).
_TMD_AXIS_CHANNELS = tuple(f"SStC{n}_Fzl" for n in TMDS)

#: Extra channels written at full fidelity (the simplified model writes only CHANNELS).
_FULL_EXTRA_CHANNELS = ("PtfmSway", "PtfmRoll", "PtfmYaw")

#: OutFileFmt codes (openfast-interface note §2): 1 text .out, 2 compressed .outb (16-bit),
#: 4 uncompressed float64 .outb (channel names cut at 10 characters).
OUTPUT_FORMATS = {"text": 1, "compressed": 2, "binary": 4}

#: Small primes OpenFAST's PSF() uses to size its wave FFT (``NWTC_Num.f90``).
_PSF_PRIMES = (2, 3, 5, 7, 11, 13, 17, 19, 23)


@dataclass(frozen=True)
class DeckSettings:
    """Everything besides the case that determines a generated deck.

    Parameters
    ----------
    dt_full, dt_simplified : float
        Glue-code integration step of each fidelity; the case's output step must be a whole
        multiple of it. [s]
    second_order : bool
        Keep HydroDyn's second-order difference-frequency loads (``DiffQTF = 12`` of the
        deck); ``False`` switches every second-order term off.
    wind : bool
        Keep the deck's AeroDyn/InflowWind (steady 15 m/s); ``False`` = waves only.
    output_format : {"binary", "compressed", "text"}
        OpenFAST output file kind (``OutFileFmt`` 4, 2 or 1).
    wave_low_cutoff, wave_high_cutoff : float or None
        SeaState ``WvLowCOff``/``WvHiCOff`` applied to the supplied elevation; ``None`` for the
        high cut-off means the Nyquist frequency pi/WaveDT. [rad s-1]
    tmd_mass : float
        Mass of each hull TMD (taken out of the platform ballast). [kg]
    stc_files : tuple of str or None
        StC files that give the TMD positions (see :func:`tmd_positions`).
    deck_dir : str or None
        Base deck folder; ``None`` = rosco's IEA-15-240-RWT-UMaineSemi deck.
    templates_dir : str or None
        Folder of the YAML/StC fragments; ``None`` = :data:`TEMPLATES_DIR`.
    """

    dt_full: float = 0.025
    dt_simplified: float = 0.05
    second_order: bool = True
    wind: bool = False
    output_format: str = "binary"
    wave_low_cutoff: float = 0.0
    wave_high_cutoff: float | None = None
    tmd_mass: float = 686000.0
    stc_files: tuple[str, ...] | None = None
    deck_dir: str | None = None
    templates_dir: str | None = None

    def __post_init__(self):
        for name in ("dt_full", "dt_simplified", "tmd_mass"):
            value = getattr(self, name)
            if not (
                isinstance(value, (int, float)) and math.isfinite(value) and value > 0
            ):
                raise DeckError(
                    f"OpenFAST setting {name} must be a positive number, got {value!r}"
                )
        if self.output_format not in OUTPUT_FORMATS:
            raise DeckError(
                f"OpenFAST setting output_format must be one of {sorted(OUTPUT_FORMATS)}, "
                f"got {self.output_format!r}"
            )
        if not self.wave_low_cutoff >= 0:
            raise DeckError(
                f"OpenFAST setting wave_low_cutoff must be >= 0 [rad s-1], got "
                f"{self.wave_low_cutoff!r}"
            )
        if self.wave_high_cutoff is not None and not (
            self.wave_high_cutoff > self.wave_low_cutoff
        ):
            raise DeckError(
                f"OpenFAST setting wave_high_cutoff ({self.wave_high_cutoff!r} rad s-1) must "
                f"exceed wave_low_cutoff ({self.wave_low_cutoff!r} rad s-1)"
            )

    def glue_dt(self, fidelity):
        """Integration step of ``fidelity`` [s]."""
        return self.dt_full if fidelity == "full" else self.dt_simplified

    def digest(self):
        """SHA-256 of the settings and the template files (part of a finished case's stamp)."""
        h = hashlib.sha256(json.dumps(asdict(self), sort_keys=True).encode())
        for path in sorted(_templates_dir(self.templates_dir).iterdir()):
            if path.is_file():
                h.update(path.name.encode() + path.read_bytes())
        return h.hexdigest()


# --- pure helpers ----------------------------------------------------------------------------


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


def ballast_without_tmds(
    mass, cm, inertia, *, tmd_mass, positions, products=(0.0, 0.0, 0.0)
):
    """Platform mass properties with the TMD masses taken out of the ballast.

    The platform plus the (locked) TMDs keeps the base deck's mass, centre of mass and inertia,
    so the TMD-equipped model with rigid TMDs equals the deck (surrogate-design note §2,
    option A).

    Parameters
    ----------
    mass : float
        Base-deck platform mass ``PtfmMass``. [kg]
    cm : array-like, shape (3,)
        Platform centre of mass ``PtfmCMxt, PtfmCMyt, PtfmCMzt``. [m]
    inertia : array-like, shape (3,)
        ``PtfmRIner, PtfmPIner, PtfmYIner`` about the platform CM. [kg m2]
    tmd_mass : float
        Mass of each TMD. [kg]
    positions : array-like, shape (n, 3)
        At-rest TMD positions from the platform reference point. [m]
    products : array-like, shape (3,)
        ``PtfmXYIner, PtfmYZIner, PtfmXZIner`` of the deck. [kg m2]

    Returns
    -------
    dict
        ``PtfmMass`` [kg], ``PtfmCMxt/yt/zt`` [m], ``PtfmRIner/PIner/YIner`` [kg m2].

    Raises
    ------
    DeckError
        If the TMDs weigh as much as the platform, or the layout would change the platform's
        products of inertia (ElastoDyn's cross terms are then no longer exact).

    Notes
    -----
    With total TMD mass m_T = n m and the new platform mass M' = M - m_T, the new centre of
    mass is c' = (M c - m sum p_i)/M'. The inertia about the new CM follows from the parallel
    axis theorem: I'_xx = I_xx - m sum[(y_i-y_c)^2 + (z_i-z_c)^2] - M'[(y'-y_c)^2 + (z'-z_c)^2],
    and likewise for yy and zz.
    """
    p = np.asarray(positions, dtype=float)
    c = np.asarray(cm, dtype=float)
    i_base = np.asarray(inertia, dtype=float)
    m_total = tmd_mass * len(p)
    m_new = mass - m_total
    if not m_new > 0:
        raise DeckError(
            f"TMD masses ({len(p)} x {tmd_mass} kg) are not lighter than the platform "
            f"({mass} kg); reduce tmd.mass"
        )
    c_new = (mass * c - tmd_mass * p.sum(axis=0)) / m_new
    d_tmd = p - c  # TMD offsets from the old CM
    d_new = c_new - c
    out = {"PtfmMass": m_new}
    for k, axis in enumerate("xyz"):
        out[f"PtfmCM{axis}t"] = float(c_new[k])
    for k, name in enumerate(("PtfmRIner", "PtfmPIner", "PtfmYIner")):
        a, b = [j for j in range(3) if j != k]
        tmd_part = tmd_mass * np.sum(d_tmd[:, a] ** 2 + d_tmd[:, b] ** 2)
        shift = m_new * (d_new[a] ** 2 + d_new[b] ** 2)
        out[name] = float(i_base[k] - tmd_part - shift)
        if not out[name] > 0:
            raise DeckError(
                f"{name} would become {out[name]:.4g} kg m2 after removing the TMDs"
            )
    for (a, b), base in zip(((0, 1), (1, 2), (0, 2)), products, strict=True):
        change = (
            tmd_mass * np.sum(d_tmd[:, a] * d_tmd[:, b]) + m_new * d_new[a] * d_new[b]
        )
        if abs(change) > 1e-9 * max(abs(i_base).max(), 1.0):
            raise DeckError(
                "the TMD layout changes the platform products of inertia (ElastoDyn cross "
                f"terms, base {base}); only layouts symmetric about the CM are supported"
            )
    return out


def tmd_positions(stc_files=None, deck_dir=None):
    """At-rest positions of the hull TMDs, read from StC input files.

    Parameters
    ----------
    stc_files : sequence of path-like, optional
        One StC file per TMD (``StC_P_X/Y/Z`` are read). ``None`` = the deck's
        ``StC-Force-Col{1,2,3}.dat`` in the deck folder or its parent (the three outer column
        centres, 10 m below the still-water line).
    deck_dir : str, optional
        Base deck folder (``None`` = rosco's deck).

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        x, y, z of TMDs 1..3 from the platform reference point. [m]

    Raises
    ------
    DeckError
        If the files are missing, not one per TMD, or lack a position key.
    """
    if stc_files is None:
        folder = base_deck_dir(deck_dir)
        for base in (folder, folder.parent):
            files = [base / name for name in DEFAULT_STC_FILES]
            if all(f.is_file() for f in files):
                break
        else:
            raise DeckError(
                f"no {list(DEFAULT_STC_FILES)} next to the deck {folder}; set tmd.stc_files"
            )
    else:
        files = [Path(f) for f in stc_files]
    if len(files) != len(TMDS):
        raise DeckError(f"need one StC file per TMD ({len(TMDS)}), got {len(files)}")
    out = []
    for path in files:
        if not path.is_file():
            raise DeckError(f"StC file {str(path)!r} does not exist")
        values = {}
        for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
            parts = line.split()
            if len(parts) >= 2 and parts[1] in ("StC_P_X", "StC_P_Y", "StC_P_Z"):
                values[parts[1]] = float(parts[0])
        missing = sorted({"StC_P_X", "StC_P_Y", "StC_P_Z"} - set(values))
        if missing:
            raise DeckError(f"StC file {str(path)!r} lacks {missing}")
        out.append([values["StC_P_X"], values["StC_P_Y"], values["StC_P_Z"]])
    return np.array(out)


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


def output_channels(fidelity):
    """Channels a case of ``fidelity`` writes.

    CHANNELS, the TMD forces along their axes ``SStCn_Fzl``, and at full fidelity also
    ``PtfmSway``, ``PtfmRoll`` and ``PtfmYaw``.
    """
    extra = _FULL_EXTRA_CHANNELS if fidelity == "full" else ()
    return CHANNELS + _TMD_AXIS_CHANNELS + extra


# --- files -----------------------------------------------------------------------------------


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


# --- base deck and templates -----------------------------------------------------------------


def _templates_dir(templates_dir):
    folder = Path(templates_dir) if templates_dir is not None else TEMPLATES_DIR
    if not folder.is_dir():
        raise DeckError(f"OpenFAST template folder {str(folder)!r} does not exist")
    return folder


@functools.cache
def _template(templates_dir, name):
    path = _templates_dir(templates_dir) / name
    if not path.is_file():
        raise DeckError(f"OpenFAST template {str(path)!r} is missing")
    data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    if not isinstance(data, dict):
        raise DeckError(f"{path}: must map module names to {{key: value}} overrides")
    return data


@functools.cache
def _base_deck(deck_dir, templates_dir):
    """(fst_vt, StC template vt) of the base deck, read once per process."""
    from openfast_io.FAST_reader import InputReader_OpenFAST

    fst = deck_file(deck_dir)
    reader = InputReader_OpenFAST()
    reader.FAST_InputFile = fst.name
    reader.FAST_directory = str(fst.parent)
    reader.path2dll = str(rosco_discon_library())
    chatter = io.StringIO()
    try:
        with _STDOUT_LOCK, contextlib.redirect_stdout(chatter):
            reader.execute()
            stc = reader.read_StC(
                str(_templates_dir(templates_dir) / "hull_tmd_StC.dat")
            )
    except (OSError, ValueError, IndexError, KeyError, TypeError) as err:
        where = failing_file(err) or fst
        raise DeckError(
            f"{where}: truncated or malformed deck file, openfast_io cannot read it "
            f"({type(err).__name__}: {err}) (base deck {fst})"
        ) from err
    if chatter.getvalue().strip():
        logger.debug("openfast_io: %s", chatter.getvalue().strip())
    if "DISCON_in" not in reader.fst_vt or not reader.fst_vt["DISCON_in"]:
        raise DeckError(
            f"{fst}: the ROSCO DISCON file could not be read (is rosco installed?)"
        )
    return reader.fst_vt, stc


def deck_gravity(settings=None):
    """Gravitational acceleration of the base deck's ``.fst`` (``Gravity``). [m s-2]"""
    settings = settings or DeckSettings()
    vt, _ = _base_deck(settings.deck_dir, settings.templates_dir)
    return float(vt["Fst"]["Gravity"])


def _apply(vt, overrides, source):
    for module, values in overrides.items():
        if module not in vt or not isinstance(vt[module], dict):
            raise DeckError(f"{source}: unknown OpenFAST module {module!r}")
        for key, value in values.items():
            if key not in vt[module]:
                raise DeckError(f"{source}: {module} has no input {key!r}")
            vt[module][key] = copy.deepcopy(value)


def _set_outlist(vt, channels):
    from openfast_io.FAST_vars_out import FstOutput

    for flags in vt["outlist"].values():
        if isinstance(flags, dict):
            for name in flags:
                flags[name] = False
    for name in channels:
        module = _CHANNEL_MODULE[name]
        if name not in FstOutput[module]:
            raise DeckError(f"{name} is not an OpenFAST {module} output channel")
        vt["outlist"].setdefault(module, {})[name] = True


def write_case_deck(case, case_dir, settings=None):
    """Write the OpenFAST deck of one case into ``case_dir``.

    Parameters
    ----------
    case : fowtwin.engines.Case
        The case (elevation, TMD schedule, fidelity, output step, duration).
    case_dir : str or path-like
        Folder for the deck (created).
    settings : DeckSettings, optional
        Engine settings; defaults to :class:`DeckSettings()`.

    Returns
    -------
    pathlib.Path
        The ``.fst`` file.

    Raises
    ------
    DeckError
        If the case's output step is not a whole multiple of the fidelity's integration step,
        a template is malformed, or a generated file breaks an OpenFAST rule.
    """
    from openfast_io.FAST_writer import InputWriter_OpenFAST

    settings = settings or DeckSettings()
    case_dir = Path(case_dir)
    case_dir.mkdir(parents=True, exist_ok=True)
    base_vt, stc_template = _base_deck(settings.deck_dir, settings.templates_dir)
    vt = copy.deepcopy(base_vt)
    tdir = settings.templates_dir

    dt = settings.glue_dt(case.fidelity)
    ratio = case.dt / dt
    if not (ratio >= 1 - 1e-9 and abs(ratio - round(ratio)) < 1e-6):
        raise DeckError(
            f"case {case.name}: output step dt = {case.dt} s must be a whole multiple of the "
            f"{case.fidelity} integration step {dt} s (engine.openfast.{case.fidelity}.dt)"
        )
    tmax = case.tmax
    steps = tmax / case.dt
    if abs(steps - round(steps)) > 1e-6:
        raise DeckError(
            f"case {case.name}: duration {tmax} s must be a whole multiple of the output step "
            f"dt = {case.dt} s (OpenFAST's last output would fall short of TMax)"
        )

    _apply(vt, _template(tdir, "common.yaml"), "common.yaml")
    if not settings.wind:
        _apply(vt, _template(tdir, "waves_only.yaml"), "waves_only.yaml")
    if case.fidelity == "simplified":
        _apply(vt, _template(tdir, "simplified.yaml"), "simplified.yaml")
    _apply(vt, _template(tdir, "external_waves.yaml"), "external_waves.yaml")

    fst = vt["Fst"]
    fst.update(
        TMax=tmax,
        DT=dt,
        DT_Out=case.dt,
        OutFileFmt=OUTPUT_FORMATS[settings.output_format],
    )

    # waves: WaveMod 5 file next to the SeaState file
    rows, wave_dt, wave_tmax = elevation_file_rows(case.elevation, tmax)
    high = settings.wave_high_cutoff
    vt["SeaState"].update(
        WvKinFile=DECK_ROOT,
        WaveDT=wave_dt,
        WaveTMax=wave_tmax,
        WvLowCOff=settings.wave_low_cutoff,
        WvHiCOff=math.pi / wave_dt if high is None else high,
    )
    if not settings.second_order:
        vt["HydroDyn"].update(MnDrift=0, NewmanApp=0, DiffQTF=0, SumQTF=0)

    # hydrodynamic data: linked, not copied
    pot = [Path(p) for p in vt["HydroDyn"]["PotFile"]]
    link = case_dir / "HydroData"
    target = base_deck_dir(settings.deck_dir) / "HydroData"
    if link.is_symlink() or link.exists():
        if not (link.is_symlink() and Path(os.readlink(link)) == target):
            raise DeckError(f"{link} exists and is not a link to {target}")
    else:
        link.symlink_to(target, target_is_directory=True)
    vt["HydroDyn"]["PotFile"] = [f"HydroData/{p.name}" for p in pot]

    # ballast: the TMD masses come out of the platform (option A)
    positions = tmd_positions(settings.stc_files, settings.deck_dir)
    ed = vt["ElastoDyn"]
    ed.update(
        ballast_without_tmds(
            ed["PtfmMass"],
            (ed["PtfmCMxt"], ed["PtfmCMyt"], ed["PtfmCMzt"]),
            (ed["PtfmRIner"], ed["PtfmPIner"], ed["PtfmYIner"]),
            tmd_mass=settings.tmd_mass,
            positions=positions,
            products=(ed["PtfmXYIner"], ed["PtfmYZIner"], ed["PtfmXZIner"]),
        )
    )

    # hull TMDs
    sched = case.schedule
    scheduled = sched.sizes["time"] > 1
    k0 = sched["stiffness"].isel(time=0).sel(tmd=list(TMDS)).values
    c0 = sched["damping"].isel(time=0).sel(tmd=list(TMDS)).values
    stcs, names = [], []
    for i, n in enumerate(TMDS):
        stc = copy.deepcopy(stc_template)
        x, y, z = positions[i]
        stc.update(
            StC_P_X=float(x),
            StC_P_Y=float(y),
            StC_P_Z=float(z),
            StC_Z_M=float(settings.tmd_mass),
            StC_Z_K=float(k0[i]),
            StC_Z_C=float(c0[i]),
            StC_CMODE=5 if scheduled else 0,
            StC_CChan=n if scheduled else 0,
            PrescribedForcesFile='"unused"',
        )
        stcs.append(stc)
        names.append(f"{DECK_ROOT}_SStC{n}.dat")
    vt["SStC"] = stcs
    vt["ServoDyn"].update(NumSStC=len(stcs), SStCfiles=names)
    vt["ServoDyn"]["DLL_FileName"] = str(rosco_discon_library())
    if scheduled:
        _apply(vt, _template(tdir, "discon_open_loop.yaml"), "discon_open_loop.yaml")
        vt["DISCON_in"].update(
            OL_Filename=f"{DECK_ROOT}_schedule.dat",
            Ind_StructControl=list(range(2, 2 + 2 * len(TMDS))),
            StC_Group_N=2 * len(TMDS),
            StC_GroupIndex=stc_group_index(TMDS),
        )
        write_schedule_file(
            schedule_rows(sched, tmax=tmax, hold=dt / 2),
            case_dir / f"{DECK_ROOT}_schedule.dat",
        )

    _set_outlist(vt, output_channels(case.fidelity))

    writer = InputWriter_OpenFAST()
    writer.fst_vt = vt
    writer.FAST_runDirectory = str(case_dir)
    writer.FAST_namingOut = DECK_ROOT
    chatter = io.StringIO()
    with _STDOUT_LOCK, contextlib.redirect_stdout(chatter):
        writer.execute()
    elev = write_elevation_file(rows, case_dir / f"{DECK_ROOT}.Elev")
    validate_elevation_file(elev, wave_dt=wave_dt, wave_tmax=wave_tmax, tmax=tmax)
    return case_dir / f"{DECK_ROOT}.fst"
