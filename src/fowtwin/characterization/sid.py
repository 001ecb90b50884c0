"""TMD system identification (paper: "TMD set-point characterization", eq. 10, Table 5
analogue): pink-noise force on each TMD, Welch FFT of force and stroke, least-squares fit of
``1/H = k - m w^2 + i w c`` per stiffness set-point, and the calibration ``f0 = a k^b`` per
TMD (fitted by :func:`fowtwin.tmd.fit_calibration`). Part of :mod:`fowtwin.characterization`.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pandas as pd
import xarray as xr

from fowtwin import tmd as tmd_rel
from fowtwin.engines import surrogate as sg
from fowtwin.engines.surrogate import modal as sg_modal

logger = logging.getLogger(__name__)


# --------------------------------------------------------------------------------------
# TMD system identification
# --------------------------------------------------------------------------------------
def pink_noise(n, dt, *, rms, band, rng):
    """Band-limited pink noise (PSD ~ 1/f) with random phases.

    Parameters
    ----------
    n : int
        Samples.
    dt : float
        Step [s].
    rms : float
        Standard deviation of the signal [signal units].
    band : (float, float)
        Frequency band [Hz].
    rng : numpy.random.Generator

    Returns
    -------
    numpy.ndarray, shape (n,)
    """
    f = np.fft.rfftfreq(n, dt)
    sel = (f >= band[0]) & (f <= band[1]) & (f > 0)
    amp = np.zeros(f.size)
    amp[sel] = 1.0 / np.sqrt(f[sel])
    spec = amp * np.exp(1j * rng.uniform(0, 2 * np.pi, f.size))
    x = np.fft.irfft(spec, n)
    return x * (rms / np.std(x))


def fit_sdof(force, stroke, dt, *, band, mass=None):
    """Fit a single-DOF transfer function to a periodic force-stroke record (FFT system ID).

    ``H(w) = FFT(stroke) / FFT(force)`` at the bins of ``band`` where the force has energy
    (the record must hold whole periods of a periodic force in steady state), then linear
    least squares of ``1/H = k - m w^2 + i w c`` weighted by ``|H|`` (m fixed when given).

    Parameters
    ----------
    force, stroke : array (n,)
        Applied force [N] and stroke [m].
    dt : float
        Sample step [s].
    band : (float, float)
        Fitted frequency band [Hz].
    mass : float, optional
        Known moving mass [kg]; fitted when None.

    Returns
    -------
    dict
        ``stiffness`` [N m-1], ``damping`` [N s m-1], ``mass`` [kg], ``frequency`` [Hz],
        ``zeta`` [-], and the FRF ``f`` [Hz], ``H`` [m N-1] on the fitted bins.

    Raises
    ------
    ValueError
        If fewer than three bins with force energy lie in the band.
    """
    f = np.fft.rfftfreq(len(force), dt)
    ff = np.fft.rfft(force)
    fu = np.fft.rfft(stroke)
    power = np.abs(ff) ** 2
    sel = (f >= band[0]) & (f <= band[1]) & (power > 1e-12 * power.max())
    if np.count_nonzero(sel) < 3:
        raise ValueError(f"fewer than 3 excited frequency bins in the band {band} Hz")
    h = fu[sel] / ff[sel]
    w = 2 * np.pi * f[sel]
    z = 1.0 / h
    wt = np.abs(h)  # weight by |H| so the stiff and mass-line tails do not dominate
    if mass is None:
        a_re = np.stack([np.ones_like(w), -(w**2)], axis=1) * wt[:, None]
        k, m = np.linalg.lstsq(a_re, z.real * wt, rcond=None)[0]
    else:
        m = float(mass)
        k = float(np.sum(wt**2 * (z.real + m * w**2)) / np.sum(wt**2))
    c = float(np.sum(wt**2 * w * z.imag) / np.sum(wt**2 * w**2))
    return {
        "stiffness": float(k),
        "damping": c,
        "mass": float(m),
        "frequency": float(np.sqrt(k / m) / (2 * np.pi)),
        "zeta": float(c / (2 * np.sqrt(k * m))),
        "f": f[sel],
        "H": h,
    }


def _sid_record(m, stiffness, damping, tmd_index, force, dt, hull):
    """Stroke of one TMD under a force between its mass and the hull."""
    if hull == "fixed":
        mt = float(m.m_tmd[tmd_index])
        a = np.array([[0.0, 1.0], [-stiffness / mt, -damping / mt]])
        b = np.array([[0.0], [1.0 / mt]])
        u = force[:, None]
        row = np.array([1.0, 0.0])
    else:
        k = np.full(3, stiffness)
        c = np.full(3, damping)
        a, b6 = sg_modal._state_space(m, k, c, np.zeros((3, 3)))
        b = b6[:, 3 + tmd_index : 4 + tmd_index]
        u = force[:, None]
        row = np.zeros(a.shape[0])
        row[3 + tmd_index] = 1.0
    modal = sg_modal._modal(a, b)
    sg_modal._check_dt(modal.omega_max, dt, f"tmd{tmd_index + 1}-sid")
    z = sg_modal._foh_filter(modal, u, dt, np.zeros(modal.lam.size, complex))
    cm = row @ modal.v_kept
    return (cm @ z).real


@dataclass(frozen=True)
class SIDSettings:
    """Settings of the TMD pink-noise system identification (config ``characterization.tmd_sid``).

    Parameters
    ----------
    periods : tuple of float
        Target natural periods of the set-points [s].
    zeta : float
        Damping ratio of the set-points [-].
    duration, dt : float
        Record length (one period of the periodic noise) and step [s].
    force_rms : float
        Standard deviation of the pink-noise force [N].
    band : (float, float)
        Frequency band of the noise [Hz]; the FRF is fitted in 0.4-2.5 x the target
        frequency within it.
    repeats : int
        The periodic noise record is applied this many times from rest and the last period
        is analysed (so the response is in steady state).
    hull : {"free", "fixed"}
        TMD on the floating hull (its heave/pitch feed back; roll is not modelled, so the
        roll moment of TMDs 2 and 3 is ignored) or on a fixed base (an exact SDOF).
    fit_mass : bool
        Fit the moving mass too (else it is the TMD mass).
    seed : int
        Seed of the noise (one generator per set-point, from ``seed``: every TMD gets the
        same excitation signal, so mirror-image TMDs 2 and 3 identify identically).

    Raises
    ------
    ValueError
        For an unknown ``hull``.
    """

    periods: tuple[float, ...]
    zeta: float
    duration: float
    dt: float
    force_rms: float
    band: tuple[float, float]
    repeats: int = 3
    hull: str = "free"
    fit_mass: bool = True
    seed: int = 0

    def __post_init__(self):
        if self.hull not in ("free", "fixed"):
            raise ValueError(f"hull must be 'free' or 'fixed', got {self.hull!r}")
        object.__setattr__(self, "periods", tuple(float(t) for t in self.periods))
        object.__setattr__(self, "band", tuple(float(f) for f in self.band))

    @classmethod
    def from_config(cls, section):
        """Settings from the config section ``characterization.tmd_sid`` (keys with units)."""
        p = dict(section)
        renamed = {
            "periods": p.pop("periods_s"),
            "duration": p.pop("duration_s"),
            "force_rms": p.pop("force_rms_N"),
            "band": p.pop("band_hz"),
        }
        return cls(**renamed, **p)


def _identify_setpoint(m, i, j, settings):
    """Set-point j of TMD i: commanded K, C (eqs 8-9 in fowtwin.tmd) and the SDOF fit."""
    mt = float(m.m_tmd[i])
    dt = settings.dt
    n = int(round(settings.duration / dt))
    k = float(tmd_rel.stiffness_from_period(settings.periods[j], mt))
    c = float(tmd_rel.damping_from_ratio(settings.zeta, k, mt))
    rng = np.random.default_rng([settings.seed, j])  # same signal for every TMD
    band = settings.band
    force = pink_noise(n, dt, rms=settings.force_rms, band=band, rng=rng)
    record = np.tile(force, settings.repeats)
    stroke = _sid_record(m, k, c, i, record, dt, settings.hull)[-n:]
    f_t = float(tmd_rel.natural_frequency(k, mt))
    fb = (max(band[0], 0.4 * f_t), min(band[1], 2.5 * f_t))
    fit = fit_sdof(force, stroke, dt, band=fb, mass=None if settings.fit_mass else mt)
    return {
        "k": k,
        "c": c,
        "f_t": f_t,
        "k_id": fit["stiffness"],
        "c_id": fit["damping"],
        "m_id": fit["mass"],
        "f_id": fit["frequency"],
        "z_id": fit["zeta"],
    }


def tmd_system_identification(model, settings):
    """Pink-noise system identification of each TMD over stiffness set-points (Table 5).

    For each set-point, k from its period (:func:`fowtwin.tmd.stiffness_from_period`, eq. 8)
    and c from the damping ratio (:func:`fowtwin.tmd.damping_from_ratio`, eq. 9), a
    pink-noise force acts between TMD i and the hull (all TMDs at the set-point, no waves);
    the force-stroke FRF gives the identified stiffness, damping, natural frequency and
    damping ratio; per TMD, the calibration of :func:`fowtwin.tmd.calibrated_frequency`
    (eq. 10) is fitted to the identified frequencies (:func:`fowtwin.tmd.fit_calibration`).

    Parameters
    ----------
    model : path, xarray.Dataset or SurrogateModel
    settings : SIDSettings
        Set-points, noise and fit settings.

    Returns
    -------
    xarray.Dataset
        On (``tmd``, ``setpoint``): ``stiffness_setpoint``, ``damping_setpoint``,
        ``frequency_target``, ``stiffness_identified``, ``damping_identified``,
        ``mass_identified``, ``frequency_identified``, ``zeta_identified``; on ``tmd``:
        ``calibration_a``, ``calibration_b``.

    Raises
    ------
    ValueError
        For a dt that aliases a set-point.
    """
    m = sg.load_model(model)
    periods = np.asarray(settings.periods, dtype=float)
    n_t = m.m_tmd.size
    fits = [
        [_identify_setpoint(m, i, j, settings) for j in range(periods.size)]
        for i in range(n_t)
    ]
    res = {key: np.array([[f[key] for f in row] for row in fits]) for key in fits[0][0]}
    cal = [tmd_rel.fit_calibration(res["k"][i], res["f_id"][i]) for i in range(n_t)]
    dims = ("tmd", "setpoint")
    logger.info(
        "TMD SID: %d TMDs x %d set-points (hull %s)", n_t, periods.size, settings.hull
    )
    return xr.Dataset(
        {
            "stiffness_setpoint": (dims, res["k"]),
            "damping_setpoint": (dims, res["c"]),
            "frequency_target": (dims, res["f_t"]),
            "stiffness_identified": (dims, res["k_id"]),
            "damping_identified": (dims, res["c_id"]),
            "mass_identified": (dims, res["m_id"]),
            "frequency_identified": (dims, res["f_id"]),
            "zeta_identified": (dims, res["z_id"]),
            "calibration_a": ("tmd", np.array([c["a"] for c in cal])),
            "calibration_b": ("tmd", np.array([c["b"] for c in cal])),
            "period_setpoint": (
                "setpoint",
                periods,
                {"units": "s", "long_name": "target period of the set-point"},
            ),
        },
        coords={"tmd": np.arange(1, n_t + 1), "setpoint": np.arange(periods.size)},
        attrs={
            "hull": settings.hull,
            "zeta_setpoint": float(settings.zeta),
            "force_rms_N": float(settings.force_rms),
            "method": "periodic pink noise, FFT ratio of the last period, LS fit of 1/H",
        },
    )


def calibration_table(sid):
    """Table 5 analogue from :func:`tmd_system_identification`: a and b per TMD."""
    return pd.DataFrame(
        {
            "TMD": sid["tmd"].values,
            "a": sid["calibration_a"].values,
            "b": sid["calibration_b"].values,
        }
    )
