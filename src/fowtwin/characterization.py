"""Characterization tests of the model (paper: "Characterization tests", "TMD set-point
characterization"), run on the surrogate built from the base deck.

* :func:`static_table` - the static equilibrium (Table 6 analogue);
* :func:`mooring_offset_test` - quasi-static surge offsets with the fairlead tension of every
  line (fig 12), heave and pitch re-balanced at each offset;
* :func:`free_decay` / :func:`free_decay_dataset` - free decays in heave and pitch with the
  TMDs locked, HydroDyn's quadratic drag kept nonlinear, periods and damping ratio per cycle
  against cycle amplitude (fig 13);
* :func:`tmd_system_identification` - pink-noise force on each TMD, FFT (Welch) of force and
  stroke, least-squares fit of ``1/H = k - m w^2 + i w c`` per stiffness set-point, and the
  calibration ``f0 = a k^b`` per TMD (eq. 10, Table 5 analogue).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pandas as pd
import xarray as xr

from fowtwin import tmd as tmd_rel
from fowtwin.deck import read_deck
from fowtwin.engines import surrogate as sg
from fowtwin.engines.surrogate import modal as sg_modal
from fowtwin.model import DOFS
from fowtwin.model.mooring import fairlead_tensions, mooring_system
from fowtwin.model.mooring import static_equilibrium as _static_equilibrium

__all__ = [
    "SIDSettings",
    "calibration_table",
    "cycle_damping",
    "fit_sdof",
    "free_decay",
    "free_decay_dataset",
    "mooring_offset_test",
    "pink_noise",
    "static_table",
    "tmd_system_identification",
    "zero_upcrossing_period",
]

logger = logging.getLogger(__name__)


# --------------------------------------------------------------------------------------
# static position and mooring offset test
# --------------------------------------------------------------------------------------
def static_table(model):
    """Static equilibrium of the model as a Table 6 analogue.

    Parameters
    ----------
    model : xarray.Dataset
        The model dataset (``results/model/surrogate.nc``).

    Returns
    -------
    pandas.DataFrame
        Columns ``DOF`` (X, Y, Z, RX, RY, RZ), ``value``, ``unit``, ``modelled``. Y, RX, RZ are
        not degrees of freedom of the surrogate (head seas, symmetric platform) and are 0.
    """
    q0 = model["equilibrium"].values
    rows = [
        ("X", q0[0], "m", True),
        ("Y", 0.0, "m", False),
        ("Z", q0[1], "m", True),
        ("RX", 0.0, "deg", False),
        ("RY", np.rad2deg(q0[2]), "deg", True),
        ("RZ", 0.0, "deg", False),
    ]
    return pd.DataFrame(rows, columns=["DOF", "value", "unit", "modelled"])


def mooring_offset_test(model, offsets, *, deck_dir=None):
    """Quasi-static surge offset test: fairlead tensions and restoring force (fig 12).

    At each imposed surge offset, heave and pitch are balanced under weight, buoyancy,
    hydrostatics and the nonlinear MoorPy mooring of the deck.

    Parameters
    ----------
    model : xarray.Dataset
        The model dataset.
    offsets : array-like
        Surge offsets from the PRP's rest position [m].
    deck_dir : path-like, optional
        Deck folder (None = rosco's deck); must be the one the model was built from.

    Returns
    -------
    xarray.Dataset
        ``fairlead_tension`` (offset, line) [N], ``surge_force`` (offset) [N] (mooring
        restoring force, positive along +x), ``PtfmHeave`` [m], ``PtfmPitch`` [deg].
    """
    deck = read_deck(deck_dir)
    ms = mooring_system(deck["moordyn_file"], float(model["water_depth"]))
    offsets = np.asarray(offsets, dtype=float)
    x0 = float(model["equilibrium"][0])
    kw = {
        "c_hst": model["hydrostatic_stiffness"].values
        + model["additional_stiffness"].values,
        "buoyancy": float(model["buoyancy"]),
        "weight": float(model["weight"]),
        "first_moment_x": float(model["first_moment_x"]),
        "first_moment_z": float(model["first_moment_z"]),
        "g": float(model["gravity"]),
    }
    tension, force, heave, pitch = [], [], [], []
    for dx in offsets:
        q = _static_equilibrium(ms, fixed_surge=x0 + dx, **kw)
        tension.append(fairlead_tensions(ms, q))
        body = ms.bodyList[0]
        force.append(float(body.getForces(lines_only=True)[0]))
        heave.append(q[1])
        pitch.append(np.rad2deg(q[2]))
    logger.info("mooring offset test: %d offsets", offsets.size)
    return xr.Dataset(
        {
            "fairlead_tension": (("offset", "line"), np.array(tension)),
            "surge_force": ("offset", np.array(force)),
            "PtfmHeave": ("offset", np.array(heave)),
            "PtfmPitch": ("offset", np.array(pitch)),
        },
        coords={"offset": offsets, "line": np.arange(1, len(tension[0]) + 1)},
    )


# --------------------------------------------------------------------------------------
# free decay
# --------------------------------------------------------------------------------------
def free_decay(model, *, dof, amplitude, duration, dt=0.02, quadratic_drag=True):
    """Free decay of the hull with TMDs locked, from an initial offset in one DOF.

    Integrates ``M q'' + B_lin q' + BQ |q'| q' + K q + C_r xi = 0``,
    ``xi' = A_r xi + B_r q'`` with classical RK4 (M includes A_inf and the locked TMD
    masses; the drag is HydroDyn's ``AddBQuad`` kept nonlinear).

    Parameters
    ----------
    model : path, xarray.Dataset or SurrogateModel
        The surrogate model.
    dof : {"surge", "heave", "pitch"}
        Displaced DOF.
    amplitude : float
        Initial displacement [m, or deg for pitch].
    duration, dt : float
        Simulated time and step [s].
    quadratic_drag : bool
        Keep the quadratic drag (False: no viscous damping at all).

    Returns
    -------
    xarray.Dataset
        ``displacement`` and ``velocity`` on (``time``, ``dof``) [m, rad / m s-1, rad s-1],
        ``memory_force`` (time, dof) [N, N m] and the power terms ``power_linear``,
        ``power_quadratic``, ``power_memory``, ``power_antisymmetric`` (time) [W] plus
        ``energy`` (time) [J], for energy-balance checks.

    Raises
    ------
    KeyError
        For an unknown DOF.
    """
    m = sg.load_model(model)
    if dof not in DOFS:
        raise KeyError(f"unknown dof {dof!r}; known: {list(DOFS)}")
    mass = m.mass_hull
    minv = m.mass_locked_inv
    k = m.stiffness_hull
    b = m.damping_hull
    bq = m.bquad if quadratic_drag else np.zeros((3, 3))
    a_r, b_r, c_r = m.radiation
    nr = a_r.shape[0]
    q = np.zeros(3)
    i = DOFS.index(dof)
    q[i] = np.deg2rad(amplitude) if dof == "pitch" else amplitude
    s = np.concatenate([q, np.zeros(3), np.zeros(nr)])
    n = int(round(duration / dt)) + 1

    def rhs(s):
        q, v, xi = s[:3], s[3:6], s[6:]
        mu = c_r @ xi
        f = -k @ q - b @ v - bq @ (np.abs(v) * v) - mu
        return np.concatenate([v, minv @ f, a_r @ xi + b_r @ v])

    out = np.empty((n, s.size))
    out[0] = s
    for j in range(1, n):
        k1 = rhs(s)
        k2 = rhs(s + 0.5 * dt * k1)
        k3 = rhs(s + 0.5 * dt * k2)
        k4 = rhs(s + dt * k3)
        s = s + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        out[j] = s
    qq, vv, xi = out[:, :3], out[:, 3:6], out[:, 6:]
    mu = xi @ c_r.T
    k_sym = 0.5 * (k + k.T)
    k_anti = 0.5 * (k - k.T)
    energy = 0.5 * np.einsum("ti,ij,tj->t", vv, mass, vv) + 0.5 * np.einsum(
        "ti,ij,tj->t", qq, k_sym, qq
    )
    time = np.arange(n) * dt
    return xr.Dataset(
        {
            "displacement": (("time", "dof"), qq, _a("m or rad", "hull displacement")),
            "velocity": (("time", "dof"), vv, _a("m s-1 or rad s-1", "hull velocity")),
            "memory_force": (
                ("time", "dof"),
                mu,
                _a("N or N m", "radiation memory force"),
            ),
            "power_linear": (
                "time",
                np.einsum("ti,ij,tj->t", vv, b, vv),
                _a("W", "power of the linear damping"),
            ),
            "power_quadratic": (
                "time",
                np.einsum("ti,ij,tj->t", vv, bq, np.abs(vv) * vv),
                _a("W", "power of the quadratic drag"),
            ),
            "power_memory": (
                "time",
                np.einsum("ti,ti->t", vv, mu),
                _a("W", "power of the radiation memory force"),
            ),
            "power_antisymmetric": (
                "time",
                np.einsum("ti,ij,tj->t", vv, k_anti, qq),
                _a("W", "power of the antisymmetric stiffness part"),
            ),
            "energy": (
                "time",
                energy,
                _a("J", "kinetic + potential energy of the hull"),
            ),
        },
        coords={"time": time, "dof": list(DOFS)},
        attrs={"decay_dof": dof, "initial_amplitude": float(amplitude)},
    )


def _a(units, long_name):
    return {"units": units, "long_name": long_name}


def zero_upcrossing_period(x, dt):
    """Mean period between zero up-crossings of a signal (linear interpolation) [s]."""
    x = np.asarray(x, dtype=float)
    idx = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    if idx.size < 2:
        return np.nan
    t = (idx + (-x[idx]) / (x[idx + 1] - x[idx])) * dt
    return float(np.mean(np.diff(t)))


def cycle_damping(x):
    """Damping ratio per cycle from the logarithmic decrement of successive positive peaks.

    ``delta = ln(x_n / x_{n+1})``, ``zeta = delta / sqrt(4 pi^2 + delta^2)``; the amplitude of
    a cycle is the mean of its two peaks.

    Parameters
    ----------
    x : array
        Decaying oscillation about zero.

    Returns
    -------
    (amplitude, zeta) : numpy arrays
        Per cycle.
    """
    x = np.asarray(x, dtype=float)
    peaks = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]) & (x[1:-1] > 0)) + 1
    p = x[peaks]
    if p.size < 2:
        return np.array([]), np.array([])
    delta = np.log(p[:-1] / p[1:])
    return 0.5 * (p[:-1] + p[1:]), delta / np.sqrt(4 * np.pi**2 + delta**2)


def free_decay_dataset(model, *, heave_amplitude, pitch_amplitude, duration, dt=0.02):
    """Heave and pitch free decays with periods and damping against amplitude (fig 13).

    Parameters
    ----------
    model : path, xarray.Dataset or SurrogateModel
    heave_amplitude : float
        Initial heave offset [m].
    pitch_amplitude : float
        Initial pitch offset [deg].
    duration, dt : float
        Length and step of each decay [s].

    Returns
    -------
    xarray.Dataset
        ``period`` (dof = heave, pitch) [s] from zero up-crossings, ``period_eigen`` [s]
        from the frequency-dependent eigenproblem of the model, ``decay_amplitude`` and
        ``decay_damping_ratio`` on (dof, cycle) (NaN-padded; amplitude in m for heave and deg
        for pitch), and the records ``heave_decay`` [m] and ``pitch_decay`` [deg] on time.
    """
    m = sg.load_model(model)
    recs = {
        "heave": free_decay(
            m, dof="heave", amplitude=heave_amplitude, duration=duration, dt=dt
        ),
        "pitch": free_decay(
            m, dof="pitch", amplitude=pitch_amplitude, duration=duration, dt=dt
        ),
    }
    x_h = recs["heave"]["displacement"].sel(dof="heave").values
    x_p = np.rad2deg(recs["pitch"]["displacement"].sel(dof="pitch").values)
    periods, amps, zetas = [], [], []
    for x in (x_h, x_p):
        periods.append(zero_upcrossing_period(x, dt))
        a, z = cycle_damping(x)
        amps.append(a)
        zetas.append(z)
    n_c = max(1, max(a.size for a in amps))

    def pad(v):
        return np.concatenate([v, np.full(n_c - v.size, np.nan)])

    eig = m.ds["natural_period_locked"]
    time = recs["heave"]["time"].values
    logger.info("free decay periods: heave %.3f s, pitch %.3f s", *periods)
    return xr.Dataset(
        {
            "period": ("dof", np.array(periods)),
            "period_eigen": (
                "dof",
                [float(eig.sel(dof=d)) for d in ("heave", "pitch")],
                _a("s", "natural period of the linear eigenproblem with A(w)"),
            ),
            "decay_amplitude": (("dof", "cycle"), np.stack([pad(a) for a in amps])),
            "decay_damping_ratio": (
                ("dof", "cycle"),
                np.stack([pad(z) for z in zetas]),
            ),
            "initial_amplitude": (
                "dof",
                [heave_amplitude, pitch_amplitude],
                _a("m or deg", "initial offset of the decay"),
            ),
            "heave_decay": ("time", x_h, _a("m", "heave in the heave free decay")),
            "pitch_decay": ("time", x_p, _a("degree", "pitch in the pitch free decay")),
        },
        coords={"dof": ["heave", "pitch"], "cycle": np.arange(n_c), "time": time},
        attrs={"tmd": "locked", "drag": "AddBQuad kept quadratic", "integrator": "RK4"},
    )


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
                _a("s", "target period of the set-point"),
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
