"""Free decays in heave and pitch with the TMDs locked (fig 13): HydroDyn's quadratic drag
kept nonlinear, periods and damping ratio per cycle against cycle amplitude. Part of
:mod:`fowtwin.characterization`.
"""

from __future__ import annotations

import logging

import numpy as np
import xarray as xr

from fowtwin.engines import surrogate as sg
from fowtwin.model import DOFS

logger = logging.getLogger(__name__)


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
