"""The surrogate's time-domain path for one case, with the checks every path shares.

:class:`Record` is an elevation record on the output grid; :func:`_simulate_one` runs one
:class:`~fowtwin.engines.Case`: wave forces, the stochastic drag linearisation at the mean
TMD setting (per window for records whose sea changes), and the exact modal stepping of
each interval of constant K and C (:mod:`.modal`).

Locked TMDs (:func:`fowtwin.engines.locked_schedule`) are simulated exactly: the hull rows
carry the TMD masses (:attr:`SurrogateModel.mass_hull`, the base deck) and the TMD rows are
decoupled from the hull (:class:`_LockedModel`), so no hull force reaches them and their
strokes stay 0; no spring stands in for the lock.

The surrogate has no end stops (a stop is nonlinear): with a ``stroke_limit`` every
excursion of a stroke past ±limit is counted, stored in the attrs (``stroke_excursions``,
``stroke_max_m``) and logged as a warning (:func:`flag_strokes`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import xarray as xr

from fowtwin.engines import FIDELITIES, TMDS, check_gains
from fowtwin.engines.surrogate.channels import (
    VELOCITY_ROWS,
    _mirror,
    assemble,
    row_plan,
)
from fowtwin.engines.surrogate.forces import _fine_n, _forces_on_grid, tmd_second_order
from fowtwin.engines.surrogate.frequency import (
    _solve_fd,
    band_drag,
    equivalent_damping,
    record_band,
)
from fowtwin.engines.surrogate.modal import (
    Intervals,
    Systems,
    _prepare,
    fastest_mode,
    run_intervals,
)
from fowtwin.engines.surrogate.model import N_Q, N_TMD, SurrogateModel

logger = logging.getLogger(__name__)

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


def _check_gain_sets(k, c, case_id="?", times=None):
    """K, C (n, 3) of a schedule or batch: shape, signs (:func:`check_gains`: K > 0, C >= 0,
    any damping ratio) and the shared setting of TMDs 2 and 3."""
    if k.ndim != 2 or k.shape[1] != N_TMD:
        raise ValueError(
            f"case {case_id}: schedule stiffness must have shape (n, 3), got {k.shape}"
        )
    check_gains(k, c, f"case {case_id}: ")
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


def _check_schedule(schedule, case_id):
    return _check_gain_sets(
        np.asarray(schedule["stiffness"].values, float),
        np.asarray(schedule["damping"].values, float),
        case_id,
        schedule["time"].values,
    )


class _LockedModel(SurrogateModel):
    """The model with its TMDs locked to the hull: the hull rows hold the hull mass with the
    TMD masses riding along (the base deck), the TMD rows are decoupled from it (no mass
    coupling, no hull force reaches them), so from rest their strokes stay exactly 0."""

    @cached_property
    def mass(self):
        m = np.zeros((N_Q, N_Q))
        m[:3, :3] = self.mass_hull
        m[3:, 3:] = np.diag(self.m_tmd)
        return m


#: Period [s] and damping ratio [-] of the decoupled, unforced TMD rows of a locked model
#: (any stable, non-aliasing values: those states stay 0).
_LOCKED_ROW_PERIOD, _LOCKED_ROW_ZETA = 30.0, 0.5


def _locked_model(m):
    """The :class:`_LockedModel` of ``m`` (cached on ``m``) and the K, C (1, 3) of its
    decoupled TMD rows."""
    view = m.lru("locked", m.hash, lambda: _LockedModel(m.ds), size=1)
    w = 2 * np.pi / _LOCKED_ROW_PERIOD
    k = (m.m_tmd * w**2)[None, :]
    c = (2 * _LOCKED_ROW_ZETA * m.m_tmd * w)[None, :]
    return view, k, c


def flag_strokes(ds, limit, case_id):
    """Count the strokes' excursions past ±``limit`` [m], record them in ``ds.attrs``
    (``stroke_limit_m``, ``stroke_excursions`` per TMD, ``stroke_max_m``) and warn if any.

    The surrogate has no end stops: beyond the limit its linear strokes are not physical.
    """
    from fowtwin.control_cost import stroke_excursions

    names = [f"SStC{n}_ZQ" for n in TMDS]
    if limit is None or not all(n in ds for n in names):
        return ds
    x = np.stack([ds[n].values for n in names])
    count = stroke_excursions(x, float(limit))
    peak = np.abs(x).max(axis=-1)
    ds.attrs.update(
        stroke_limit_m=float(limit),
        stroke_excursions=[int(v) for v in count],
        stroke_max_m=[float(v) for v in peak],
    )
    if count.sum():
        logger.warning(
            "case %s: TMD strokes pass the stroke limit +-%g m %d time(s) (per TMD %s, "
            "max |stroke| %.3g m); the surrogate has no end stops, so its response beyond "
            "the limit is not physical",
            case_id,
            limit,
            int(count.sum()),
            count.tolist(),
            float(peak.max()),
        )
    return ds


# --------------------------------------------------------------------------------------
# one case, time domain
# --------------------------------------------------------------------------------------
def _mean_setting(iv):
    """Time-weighted mean K and C (1, 3) of the intervals."""
    wts = iv.lengths / max(iv.lengths.sum(), 1)
    k_mean = (wts[:, None] * iv.stiffness).sum(0, keepdims=True)
    c_mean = (wts[:, None] * iv.damping).sum(0, keepdims=True)
    return k_mean, c_mean


def _windowed_drag(m, rec, band, iv, window, locked=False, vel=None):
    """The intervals split at drag windows, each piece with its window's B_eq.

    sigma_v per window is the standard deviation, within the window, of the hull velocity
    response at the mean TMD setting and the record-wide B_eq (a first-order correction
    for records whose sea state changes); ``iv.drag`` is that record-wide B_eq (3, 3).
    ``vel`` (3, n_steps), if given, is the hull velocity to take it from instead (the
    time-domain response of a start away from the equilibrium, transient included).
    """
    if vel is None:
        k_mean, c_mean = _mean_setting(iv)
        q, _u = _solve_fd(m, band.w, band.spec, k_mean, c_mean, iv.drag[None], locked)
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


def _RESPONSE_ROWS(m):  # noqa: N802
    """Rows of the hull displacements, velocities and accelerations and of the (mirrored)
    TMD strokes and their rates: (q, q', q'', u, u', u'') of
    :func:`~fowtwin.engines.surrogate.forces.tmd_second_order`, 3 rows each."""
    tmds = (0, 1, _mirror(m)[2])
    return [
        *((kind, d) for kind in ("q", "qd", "qdd") for d in range(3)),
        *((kind, i) for kind in ("u", "ud", "udd") for i in tmds),
    ]


#: Largest step of the first-order pass that feeds the TMDs' second-order loads [s]: exact
#: FOH stepping of forces linear between samples, the loads from the exact rates of the
#: response (velocity and acceleration rows), interpolated linearly back to the output
#: grid. Against a feed on a 0.05 s grid (SS2 and SS4, 2400 s, TMDs tuned to Tp) it changes
#: the pitch std by < 1e-4 and the pitch change from zeta 0.1 to 0.8 by < 0.01 percentage
#: points. At dt = 0.05 s the pass costs a sixth of an output-grid pass.
SECOND_ORDER_STEP = 0.3


def _coarse_factor(rec, initial, omega_max):
    """Output steps per step of the second-order feed pass: at most
    :data:`SECOND_ORDER_STEP` and half the aliasing step of the fastest mode
    ``omega_max`` [rad s-1]; a periodic start needs a whole number of coarse steps per
    record period."""
    step = min(SECOND_ORDER_STEP, 0.5 * np.pi / omega_max)
    k = max(1, int(np.floor(step / rec.dt + 1e-9)))
    if initial == "periodic":
        while rec.n_f % k:
            k -= 1
    return k


def prepare_second_order(m, iv, rec, cid, cache, initial):
    """Decompose, in one batch per feed step, the first-order feed systems of
    :func:`with_tmd_second_order` for every system of ``iv`` (each then found in
    ``cache``): the population path's many one-interval cases."""
    idx = np.flatnonzero(np.asarray(iv.lengths) > 0)
    steps = np.array(
        [_coarse_factor(rec, initial, fastest_mode(m, _one(iv, i), cache)) for i in idx]
    )
    for k in np.unique(steps):
        sub = idx[steps == k]
        group = Intervals(
            np.zeros(sub.size, int),
            np.ones(sub.size, int),
            iv.stiffness[sub],
            iv.damping[sub],
            np.broadcast_to(iv.drag, (len(iv.stiffness), 3, 3))[sub],
        )
        _prepare(
            m,
            group,
            np.ones(sub.size, bool),
            Systems(_RESPONSE_ROWS(m), rec.dt * k, cid, cache),
        )


def _one(iv, i):
    """Interval i of ``iv`` alone."""
    drag = np.broadcast_to(iv.drag, (len(iv.stiffness), 3, 3))[i]
    return Intervals([0], [1], iv.stiffness[i : i + 1], iv.damping[i : i + 1], drag)


def with_tmd_second_order(m, f, iv, rec, cid, cache, initial):
    """The hull forces ``f`` plus the TMDs' second-order loads
    (:func:`~fowtwin.engines.surrogate.forces.tmd_second_order`) of the first-order
    response to ``f`` on the intervals ``iv``: one extra pass of the recursion, on a grid of
    step <= :data:`SECOND_ORDER_STEP` (the interval boundaries rounded to it), the loads
    interpolated linearly back to the output grid."""
    k = _coarse_factor(rec, initial, fastest_mode(m, iv, cache))
    n_c = (rec.n_steps - 1) // k + 1
    starts = np.minimum(np.rint(np.asarray(iv.starts) / k).astype(int), n_c)
    coarse = Intervals(
        starts, np.diff(np.append(starts, n_c)), iv.stiffness, iv.damping, iv.drag
    )
    f_c = f[::k] if initial == "periodic" else f[: (n_c - 1) * k + 1 : k]
    first = Systems(_RESPONSE_ROWS(m), rec.dt * k, cid, cache)
    r1 = run_intervals(m, f_c, coarse, first, initial)
    q, q_d, q_dd, u, u_d, u_dd = np.split(r1, 6, axis=1)
    loads = tmd_second_order(m, q, u, rates=(q_d, q_dd, u_d, u_dd))
    out = f.copy()
    if k == 1:
        out[: rec.n_steps] += loads
    else:
        t_c = np.arange(n_c) * k
        t = np.arange(rec.n_steps)
        for j in (0, 2):  # surge and pitch (no heave load)
            out[: rec.n_steps, j] += np.interp(t, t_c, loads[:, j])
    return out


def _simulate_one(m, case, names, options, cache):
    """One case; ``options`` = (second_order, initial_state, drag_window, stroke_limit),
    ``cache`` the propagators shared by the cases of a batch."""
    so, initial_state, drag_window, stroke_limit = options
    cid = case.case_id
    locked = case.locked
    if locked:
        m_run, k_s, c_s = _locked_model(m)
    else:
        m_run = m
        k_s, c_s = _check_schedule(case.schedule, cid)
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
    b_eq = band_drag(m, rec, band, *_mean_setting(iv), locked)[0]
    iv = Intervals(starts, lengths, k_s, c_s, b_eq)
    note = "stochastic, per case, at the time-weighted mean TMD setting"
    windowed = drag_window is not None and initial_state in ("rest", "deck")
    if windowed and rec.n_steps * rec.dt > 1.5 * drag_window:
        vel = None
        if initial_state == "deck":  # the start transient raises the early velocities
            probe = Systems(VELOCITY_ROWS, rec.dt, cid, {} if locked else cache)
            vel = run_intervals(m_run, f, iv, probe, initial_state).T
        iv = _windowed_drag(m, rec, band, iv, drag_window, locked, vel)
        note = (
            f"stochastic, per {drag_window:g} s window (sigma_v of the response at the "
            "mean TMD setting in each window; one correction pass)"
        )
    if so and not locked:  # second order: the QTF wave loads and the TMDs' own
        f = with_tmd_second_order(m, f, iv, rec, cid, cache, initial_state)
    sy = Systems(row_plan(m, names), rec.dt, cid, {} if locked else cache)
    y = run_intervals(m_run, f, iv, sy, initial_state)
    k_t = np.repeat(iv.stiffness, iv.lengths, axis=0)
    c_t = np.repeat(iv.damping, iv.lengths, axis=0)
    eta_t = np.interp(rec.time, rec.t_e, rec.eta) if "Wave1Elev" in names else None
    data = assemble(m, sy.rows, y, names, k_t, c_t, eta_t)
    if locked:  # strokes and spring-damper forces of locked TMDs are exactly 0
        for n in names:
            if n.startswith("SStC"):
                data[n] = np.zeros(rec.n_steps)
    ds = xr.Dataset({n: ("time", data[n]) for n in names}, coords={"time": rec.time})
    ds.attrs.update(_attrs(m, case.fidelity, cid, so, initial_state))
    ds.attrs["drag_linearisation"] = note
    ds.attrs["drag_damping_diagonal"] = np.diagonal(b_eq).tolist()
    ds.attrs["tmd_locked"] = int(locked)
    return flag_strokes(ds, stroke_limit, cid)
