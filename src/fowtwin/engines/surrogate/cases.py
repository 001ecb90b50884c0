"""The surrogate's time-domain path for one case, with the checks every path shares.

:class:`Record` is an elevation record on the output grid; :func:`_simulate_one` runs one
:class:`~fowtwin.engines.Case`: wave forces, the stochastic drag linearisation at the mean
TMD setting (per window for records whose sea changes), and the exact modal stepping of
each interval of constant K and C (:mod:`.modal`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import xarray as xr

from fowtwin.engines import FIDELITIES, check_gains
from fowtwin.engines.surrogate.channels import VELOCITY_ROWS, assemble, row_plan
from fowtwin.engines.surrogate.forces import _fine_n, _forces_on_grid
from fowtwin.engines.surrogate.frequency import (
    _solve_fd,
    band_drag,
    equivalent_damping,
    record_band,
)
from fowtwin.engines.surrogate.modal import Intervals, Systems, run_intervals
from fowtwin.engines.surrogate.model import N_TMD
from fowtwin.tmd import damping_ratio

ENGINE = "surrogate"

#: What each fidelity means for the surrogate (stored in the output attrs): the same
#: equations, which are the simplified model's DOF set (module docstring).
FIDELITY_NOTES = {
    "full": "rigid 3-DOF hull + 3 TMDs, first- and second-order wave forces",
    "simplified": (
        "same equations as full (the surrogate is already the rigid-body model that the "
        "study's simplified OpenFAST model reduces to; second-order forces are kept because "
        "they set the pitch resonance the lookup optimises)"
    ),
}

_INITIAL_STATES = ("rest", "periodic", "deck")


@dataclass(frozen=True)
class Record:
    """An elevation record and the output grid of step ``dt`` [s] over ``n_steps``."""

    t_e: np.ndarray  # record times [s]
    eta: np.ndarray  # elevation [m]
    dt_e: float  # record step [s]
    dt: float
    n_steps: int

    @classmethod
    def of(cls, elevation, dt, duration=None):
        t_e = elevation["time"].values
        tmax = float(t_e[-1] if duration is None else duration)
        return cls(
            t_e=t_e,
            eta=np.asarray(elevation.values, float),
            dt_e=float(t_e[1] - t_e[0]),
            dt=float(dt),
            n_steps=int(np.floor(tmax / dt + 1e-9)) + 1,
        )

    @property
    def n(self):
        """Record samples."""
        return self.eta.size

    @cached_property
    def n_f(self):
        """Samples of one record period on the output grid."""
        return _fine_n(self.n, self.dt_e, self.dt)

    @property
    def time(self):
        """Output times [s]."""
        return np.arange(self.n_steps) * self.dt


# --------------------------------------------------------------------------------------
# checks
# --------------------------------------------------------------------------------------
def _check_fidelity(fidelity):
    if fidelity not in FIDELITIES:
        raise ValueError(
            f"fidelity must be one of {FIDELITIES}, got {fidelity!r}; the surrogate has "
            "one model (the simplified DOF set) for both"
        )
    return fidelity


def _check_initial(initial_state):
    if initial_state not in _INITIAL_STATES:
        raise ValueError(
            "initial_state must be 'rest' (at the static equilibrium), 'deck' (at the "
            "deck's initial platform pose, as OpenFAST starts) or 'periodic', got "
            f"{initial_state!r}"
        )


def _check_gain_sets(k, c, case_id="?", m_tmd=None, times=None):
    """K, C (n, 3) of a schedule or batch: shape, signs (:func:`check_gains`), zeta <= 1
    (eq. 9) and the shared setting of TMDs 2 and 3."""
    if k.ndim != 2 or k.shape[1] != N_TMD:
        raise ValueError(
            f"case {case_id}: schedule stiffness must have shape (n, 3), got {k.shape}"
        )
    check_gains(k, c, f"case {case_id}: ")
    if m_tmd is not None:
        zeta = damping_ratio(c, k, np.broadcast_to(np.asarray(m_tmd, float), k.shape))
        if np.any(zeta > 1.0 + 1e-9):
            i, j = np.unravel_index(int(np.argmax(zeta)), zeta.shape)
            raise ValueError(
                f"case {case_id}: TMD {j + 1} damping ratio zeta = C/(2 sqrt(K m)) = "
                f"{zeta[i, j]:.6g} (K = {k[i, j]:.6g} N m-1, C = {c[i, j]:.6g} N s m-1, "
                f"m = {np.asarray(m_tmd, float)[j]:.6g} kg) is outside [0, 1]; allowed: "
                "underdamped TMDs, C <= 2 sqrt(K m) (eq. 9)"
            )
    bad = ~(
        np.isclose(k[:, 1], k[:, 2], rtol=1e-9)
        & np.isclose(c[:, 1], c[:, 2], rtol=1e-9)
    )
    if np.any(bad):
        i = int(np.argmax(bad))
        at = "" if times is None else f" at t = {float(times[i])} s"
        raise ValueError(
            f"case {case_id}: TMDs 2 and 3 must share K and C (the surrogate has no roll DOF; "
            f"columns at y = +-44.8 m would make a roll moment), but{at} "
            f"K = {k[i, 1]:.6g} / {k[i, 2]:.6g} N m-1, "
            f"C = {c[i, 1]:.6g} / {c[i, 2]:.6g} N s m-1"
        )
    return k, c


def _check_schedule(schedule, case_id, m_tmd):
    return _check_gain_sets(
        np.asarray(schedule["stiffness"].values, float),
        np.asarray(schedule["damping"].values, float),
        case_id,
        m_tmd,
        schedule["time"].values,
    )


# --------------------------------------------------------------------------------------
# one case, time domain
# --------------------------------------------------------------------------------------
def _mean_setting(iv):
    """Time-weighted mean K and C (1, 3) of the intervals."""
    wts = iv.lengths / max(iv.lengths.sum(), 1)
    k_mean = (wts[:, None] * iv.stiffness).sum(0, keepdims=True)
    c_mean = (wts[:, None] * iv.damping).sum(0, keepdims=True)
    return k_mean, c_mean


def _windowed_drag(m, rec, band, iv, window, vel=None):
    """The intervals split at drag windows, each piece with its window's B_eq.

    sigma_v per window is the standard deviation, within the window, of the hull velocity
    response at the mean TMD setting and the record-wide B_eq (a first-order correction
    for records whose sea state changes); ``iv.drag`` is that record-wide B_eq (3, 3).
    ``vel`` (3, n_steps), if given, is the hull velocity to take it from instead (the
    time-domain response of a start away from the equilibrium, transient included).
    """
    if vel is None:
        k_mean, c_mean = _mean_setting(iv)
        q, _u = _solve_fd(m, band.w, band.spec, k_mean, c_mean, iv.drag[None])
        full = np.zeros((3, rec.n_f // 2 + 1), complex)
        full[:, band.index] = 1j * band.w[None, :] * q[0].T
        vel = np.fft.irfft(full, n=rec.n_f, axis=1)[:, : rec.n_steps]
        vel = vel * (rec.n_f / rec.n)
    w_len = max(1, int(round(window / rec.dt)))
    w_starts = np.arange(0, rec.n_steps, w_len)
    b_win = np.stack(
        [
            equivalent_damping(m, np.cov(vel[:, i : i + w_len], bias=True))
            for i in w_starts
        ]
    )
    cuts = np.union1d(iv.starts[iv.lengths > 0], w_starts)
    sched_idx = np.searchsorted(iv.starts, cuts, side="right") - 1
    win_idx = np.searchsorted(w_starts, cuts, side="right") - 1
    return Intervals(
        starts=cuts,
        lengths=np.diff(np.append(cuts, rec.n_steps)),
        stiffness=iv.stiffness[sched_idx],
        damping=iv.damping[sched_idx],
        drag=b_win[win_idx],
    )


def _attrs(m, fidelity, case_id, second_order, initial):
    return {
        "engine": ENGINE,
        "engine_version": m.version,
        "fidelity": fidelity,
        "fidelity_note": FIDELITY_NOTES[fidelity],
        "case_id": case_id,
        "wave_forces": "first + second order (difference QTF)"
        if second_order
        else "first order",
        "drag_linearisation": "stochastic, per case, at the time-weighted mean TMD setting",
        "initial_state": initial,
        "model_hash": m.hash,
    }


def _simulate_one(m, case, names, options, cache):
    """One case; ``options`` = (second_order, initial_state, drag_window), ``cache`` the
    propagators shared by the cases of a batch."""
    so, initial_state, drag_window = options
    cid = case.case_id
    k_s, c_s = _check_schedule(case.schedule, cid, m.m_tmd)
    rec = Record.of(case.elevation, float(case.dt), case.tmax)
    f = _forces_on_grid(m, rec.eta, rec.dt_e, rec.dt, so)
    st = case.schedule["time"].values
    starts = np.clip(np.rint(st / rec.dt).astype(int), 0, rec.n_steps)
    lengths = np.diff(np.append(starts, rec.n_steps))
    if initial_state == "periodic" and np.count_nonzero(lengths) > 1:
        raise ValueError(
            f"case {cid}: initial_state='periodic' needs a constant schedule; this one has "
            f"{np.count_nonzero(lengths)} intervals"
        )
    iv = Intervals(starts, lengths, k_s, c_s, None)
    # drag linearisation at the time-weighted mean setting, from the record's forces
    band = record_band(m, rec, so)
    b_eq = band_drag(m, rec, band, *_mean_setting(iv))[0]
    iv = Intervals(starts, lengths, k_s, c_s, b_eq)
    note = "stochastic, per case, at the time-weighted mean TMD setting"
    windowed = drag_window is not None and initial_state in ("rest", "deck")
    if windowed and rec.n_steps * rec.dt > 1.5 * drag_window:
        vel = None
        if initial_state == "deck":  # the start transient raises the early velocities
            probe = Systems(VELOCITY_ROWS, rec.dt, cid, cache)
            vel = run_intervals(m, f, iv, probe, initial_state).T
        iv = _windowed_drag(m, rec, band, iv, drag_window, vel)
        note = (
            f"stochastic, per {drag_window:g} s window (sigma_v of the response at the "
            "mean TMD setting in each window; one correction pass)"
        )
    sy = Systems(row_plan(m, names), rec.dt, cid, cache)
    y = run_intervals(m, f, iv, sy, initial_state)
    k_t = np.repeat(iv.stiffness, iv.lengths, axis=0)
    c_t = np.repeat(iv.damping, iv.lengths, axis=0)
    eta_t = np.interp(rec.time, rec.t_e, rec.eta) if "Wave1Elev" in names else None
    data = assemble(m, sy.rows, y, names, k_t, c_t, eta_t)
    ds = xr.Dataset({n: ("time", data[n]) for n in names}, coords={"time": rec.time})
    ds.attrs.update(_attrs(m, case.fidelity, cid, so, initial_state))
    ds.attrs["drag_linearisation"] = note
    ds.attrs["drag_damping_diagonal"] = np.diagonal(b_eq).tolist()
    return ds
