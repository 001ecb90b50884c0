"""Frequency-domain solution of the surrogate and the stochastic drag linearisation.

For constant TMD stiffness and damping the linear model (:mod:`fowtwin.engines.surrogate`)
is solved per frequency: the TMD rows are condensed into a 3x3 hull impedance, which is
solved in closed form (:func:`_solve3`). HydroDyn's quadratic drag ``AddBQuad`` is replaced
by the equivalent linear damping of a Gaussian response, iterated to a fixed point on the
record's spectrum.

References
----------
.. [1] Cummins, W. E. (1962). The impulse response function and ship motions.
   Schiffstechnik 9, 101-109. (Radiation memory, here through its ERA state space.)
.. [2] Roberts, J. B. and Spanos, P. D. (2003). Random Vibration and Statistical
   Linearization. Dover.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

from fowtwin.engines.surrogate.forces import _spectrum_cached
from fowtwin.engines.surrogate.model import N_HULL, N_TMD, load_model

__all__ = ["DRAG_GAIN", "Band", "band_drag", "drag_matrix", "rao", "record_band"]


def _base_impedance(m, w):
    """Hull impedance without drag and TMD springs, cached per frequency grid."""

    def make():
        kr = m.radiation_kernel(w)  # (nw, 3, 3)
        return (
            -(w**2)[:, None, None] * m.mass_hull
            + 1j * w[:, None, None] * (m.damping_hull + kr)
            + m.stiffness_hull
        )

    key = hashlib.sha1(np.ascontiguousarray(w).tobytes()).hexdigest()
    return m.lru("impedance", key, make, size=8)


def _hull_impedance(m, w, stiffness, damping, b_drag, locked=False):
    """Condensed hull impedance Z (P, nw, 3, 3) and TMD factors r = u / (v q) (P, nw, 3).

    The TMD rows are eliminated: ``u_i = r_i v_i.q`` with ``r_i = w^2 m_i / (K_i - w^2 m_i
    + i w C_i)`` and ``v_i = (0, 1, -x_i)``, which adds ``-w^2 m_i r_i v_i v_i^T`` to Z.
    ``locked``: TMDs rigidly fixed to the hull (their mass is in the hull mass), r = 0.
    """
    w2 = w**2
    z0 = _base_impedance(m, w)
    z = np.broadcast_to(z0, (stiffness.shape[0],) + z0.shape).copy()
    z += 1j * w[None, :, None, None] * b_drag[:, None, :, :]
    if locked:
        return z, np.zeros(z.shape[:2] + (N_TMD,))
    zt = (
        stiffness[:, None, :]
        - w2[None, :, None] * m.m_tmd
        + 1j * w[None, :, None] * damping[:, None, :]
    )
    r = w2[None, :, None] * m.m_tmd / zt
    g = r * (w2[:, None] * m.m_tmd)[None]
    x = m.x_tmd
    z[..., 1, 1] -= g.sum(-1)
    z[..., 1, 2] += g @ x
    z[..., 2, 1] += g @ x
    z[..., 2, 2] -= g @ (x**2)
    return z, r


def _solve3(z, f):
    """Solve batched 3x3 systems ``z q = f`` by cofactors; z (..., 3, 3), f (..., 3)."""
    a, b, c = z[..., 0, 0], z[..., 0, 1], z[..., 0, 2]
    d, e, h = z[..., 1, 0], z[..., 1, 1], z[..., 1, 2]
    g, k, i = z[..., 2, 0], z[..., 2, 1], z[..., 2, 2]
    c00, c01, c02 = e * i - h * k, h * g - d * i, d * k - e * g
    det = a * c00 + b * c01 + c * c02
    f0, f1, f2 = f[..., 0], f[..., 1], f[..., 2]
    q0 = c00 * f0 + (c * k - b * i) * f1 + (b * h - c * e) * f2
    q1 = c01 * f0 + (a * i - c * g) * f1 + (c * d - a * h) * f2
    q2 = c02 * f0 + (b * g - a * k) * f1 + (a * e - b * d) * f2
    return np.stack([q0, q1, q2], axis=-1) / det[..., None]


def _solve_fd(m, w, spec, stiffness, damping, b_drag, locked=False):
    z, r = _hull_impedance(m, w, stiffness, damping, b_drag, locked)
    q = _solve3(z, np.broadcast_to(spec, z.shape[:2] + (3,)))
    u = r * (q[..., 1, None] - q[..., 2, None] * m.x_tmd)
    return q, u


def _linearise_drag(
    m, w, spec, n, stiffness, damping, *, locked=False, n_iter=30, rtol=1e-4
):
    """Stochastic linearisation of AddBQuad for each parameter set: B_eq (P, 3, 3) [1]_.

    Fixed-point iteration on the velocity standard deviations ``sigma_v`` from zero drag
    (the map is a contraction here: typically 5-8 iterations to ``rtol``); a component whose
    correction grows is relaxed (geometric mean). Each set stops at its own convergence, so
    its result does not depend on the other sets of the batch.

    References
    ----------
    .. [1] Roberts, J. B. and Spanos, P. D. (2003). Random Vibration and Statistical
       Linearization. Dover. (Borgman's linearisation of Morison drag,
       ``B_eq = sqrt(8/pi) sigma_v BQ``.)
    """
    p = stiffness.shape[0]
    if not np.any(m.bquad):
        return np.zeros((p, 3, 3)), np.zeros((p, 3))
    z_base, _r = _hull_impedance(m, w, stiffness, damping, np.zeros((p, 3, 3)), locked)
    f = np.broadcast_to(spec, z_base.shape[:2] + (3,))
    iw = 1j * w[None, :, None, None]
    sigma = np.zeros((p, 3))
    step = np.full((p, 3), np.inf)
    active = np.arange(p)
    for it in range(n_iter):
        b_eq = drag_matrix(m, sigma[active])
        q = _solve3(z_base[active] + iw * b_eq[:, None, :, :], f[active])
        s_new = np.sqrt(2.0 * np.sum(np.abs(w[None, :, None] * q) ** 2, axis=1)) / n
        new_step = s_new - sigma[active]
        grow = np.abs(new_step) > np.abs(step[active])
        upd = np.where(grow & (it > 0), np.sqrt(sigma[active] * s_new), s_new)
        done = np.all(np.abs(new_step) <= rtol * np.maximum(s_new, 1e-12), axis=1)
        sigma[active] = upd
        step[active] = new_step
        active = active[~done]
        if active.size == 0:
            break
    return drag_matrix(m, sigma), sigma


def rao(omega, stiffness, damping, *, model, drag_damping=None, locked=False):
    """Frequency-domain response per unit wave amplitude (first order) of the linear model.

    Parameters
    ----------
    omega : array (n,)
        Wave frequencies [rad s-1], > 0.
    stiffness, damping : array (3,)
        Constant TMD K [N m-1] and C [N s m-1].
    model : path, Dataset or SurrogateModel
    drag_damping : array (3, 3), optional
        Linearised AddBQuad damping (default none).
    locked : bool
        TMDs locked to the hull.

    Returns
    -------
    (hull, stroke) : complex arrays (n, 3)
        Surge [m/m], heave [m/m], pitch [rad/m] and TMD strokes [m/m], convention
        ``Re{RAO e^{i w t}}`` relative to the elevation at the PRP.
    """
    m = load_model(model)
    w = np.atleast_1d(np.asarray(omega, float))
    w_x, x = m.excitation
    xi = np.stack(
        [
            np.interp(w, w_x, x[:, d].real) + 1j * np.interp(w, w_x, x[:, d].imag)
            for d in range(N_HULL)
        ],
        axis=1,
    )
    k = np.asarray(stiffness, float)[None]
    c = np.asarray(damping, float)[None]
    b = np.zeros((1, 3, 3)) if drag_damping is None else np.asarray(drag_damping)[None]
    q, u = _solve_fd(m, w, xi, k, c, b, locked)
    return q[0], u[0]


#: Gain of the stochastic linearisation of a quadratic damper for a Gaussian velocity:
#: ``E[v |v|] -> sqrt(8/pi) sigma_v v``.
DRAG_GAIN = np.sqrt(8.0 / np.pi)


def drag_matrix(m, sigma):
    """Linearised AddBQuad damping ``B_eq = sqrt(8/pi) BQ diag(sigma_v)`` [N s m-1 etc.].

    Parameters
    ----------
    m : SurrogateModel
    sigma : numpy.ndarray, shape (..., 3)
        Standard deviations of the surge, heave and pitch velocities. [m s-1, rad s-1]

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
    """
    return DRAG_GAIN * m.bquad * sigma[..., None, :]


@dataclass(frozen=True)
class Band:
    """The record's force spectrum on the bins that carry power (the drag and
    frequency-domain solves run on these only)."""

    w: np.ndarray  # (nb,) bin frequencies [rad s-1]
    spec: np.ndarray  # (nb, 3) rfft-scaled hull force spectrum
    index: np.ndarray  # (nb,) rfft bin numbers


def record_band(m, rec, second_order):
    """The :class:`Band` of a record (see :class:`fowtwin.engines.surrogate.Record`)."""
    spec = _spectrum_cached(m, rec.eta, rec.dt_e, rec.dt, second_order)
    w = 2 * np.pi * np.fft.rfftfreq(rec.n, rec.dt_e)
    power = np.abs(spec) ** 2
    keep = (power > 1e-14 * power.max(axis=0)).any(axis=1)
    band = np.flatnonzero(keep & (w <= m.excitation[0][-1] + 1e-9))
    return Band(w[band], spec[band], band)


def band_drag(m, rec, band, k, c, locked=False):
    """Linearised drag B_eq (P, 3, 3) of each K/C set on a record's band."""
    return _linearise_drag(m, band.w, band.spec, rec.n, k, c, locked=locked)[0]
