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

__all__ = [
    "DRAG_GAIN",
    "Band",
    "band_drag",
    "drag_matrix",
    "equivalent_damping",
    "line_damping_in_waves",
    "rao",
    "record_band",
]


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


def _adjugate3(z):
    """Adjugate and determinant of batched 3x3 matrices z (..., 3, 3) by cofactors, so that
    ``z^-1 = adj / det`` (see :func:`_solve3`)."""
    a, b, c = z[..., 0, 0], z[..., 0, 1], z[..., 0, 2]
    d, e, h = z[..., 1, 0], z[..., 1, 1], z[..., 1, 2]
    g, k, i = z[..., 2, 0], z[..., 2, 1], z[..., 2, 2]
    adj = (
        (e * i - h * k, c * k - b * i, b * h - c * e),
        (h * g - d * i, a * i - c * g, c * d - a * h),
        (d * k - e * g, b * g - a * k, a * e - b * d),
    )
    det = a * adj[0][0] + b * adj[1][0] + c * adj[2][0]
    return adj, det


def _solve3(z, f, adjugate=None):
    """Solve batched 3x3 systems ``z q = f``; z (..., 3, 3), f (..., 3). ``adjugate``: the
    :func:`_adjugate3` of z, when it solves several right-hand sides."""
    adj, det = _adjugate3(z) if adjugate is None else adjugate
    f0, f1, f2 = f[..., 0], f[..., 1], f[..., 2]
    return (
        np.stack([r[0] * f0 + r[1] * f1 + r[2] * f2 for r in adj], axis=-1)
        / det[..., None]
    )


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
    if not np.any(m.bquad) and m.line_wave_damping is None:
        return np.zeros((p, 3, 3)), np.zeros((p, 3))
    z_base, _r = _hull_impedance(m, w, stiffness, damping, np.zeros((p, 3, 3)), locked)
    f = np.broadcast_to(spec, z_base.shape[:2] + (3,))
    iw = 1j * w[None, :, None, None]
    cov = np.zeros((p, 3, 3))
    sigma = np.zeros((p, 3))
    step = np.full((p, 3), np.inf)
    active = np.arange(p)
    for it in range(n_iter):
        b_eq = equivalent_damping(m, cov[active])
        q = _solve3(z_base[active] + iw * b_eq[:, None, :, :], f[active])
        v = w[None, :, None] * q  # |velocity| spectrum, up to the phase i
        c_new = 2.0 * np.matmul(np.swapaxes(v, 1, 2), v.conj()).real / n**2
        s_new = np.sqrt(np.diagonal(c_new, axis1=1, axis2=2))
        new_step = s_new - sigma[active]
        grow = np.abs(new_step) > np.abs(step[active])
        relax = (grow & (it > 0)).any(axis=1)
        done = np.all(np.abs(new_step) <= rtol * np.maximum(s_new, 1e-12), axis=1)
        # a set whose correction grows is relaxed (geometric mean of the covariances)
        cov[active] = np.where(
            relax[:, None, None],
            np.sign(c_new) * np.sqrt(np.abs(cov[active] * c_new)),
            c_new,
        )
        sigma[active] = np.sqrt(np.diagonal(cov[active], axis1=1, axis2=2))
        step[active] = new_step
        active = active[~done]
        if active.size == 0:
            break
    return equivalent_damping(m, cov), sigma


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


def line_damping_in_waves(m, covariance):
    """Mooring-line damping added by the waves' fairlead motion (3x3 per set) [SI].

    The line drag is quadratic in the line's velocity relative to the water; its
    equivalent linear damping for the slow motion grows with the total rms velocity of the
    line, which in waves is dominated by the wave-frequency fairlead motion. With
    ``s`` the rms fairlead velocity (:func:`fowtwin.model.mooring.fairlead_velocity_rms`),
    ``s_c`` that of the calm identification's own forcing and ``s_ref`` that of the
    in-wave identification (both MoorDyn, :func:`fowtwin.model.lines.line_dynamics`)::

        B_lines(s) = B_calm + dB_ref * (sqrt(s^2 + s_c^2) - s_c) / (sqrt(s_ref^2 + s_c^2) - s_c)

    exact at s = 0 and s = s_ref, and shaped between as the Gaussian linearisation of a
    quadratic damper, ``~ sqrt(sigma_slow^2 + sigma_wave^2)`` [1]_.

    Parameters
    ----------
    m : SurrogateModel
    covariance : numpy.ndarray, shape (..., 3, 3)
        Covariance of the hull velocities (surge, heave, pitch). [SI]

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        The increment over the calm line damping (zero without in-wave identification).

    References
    ----------
    .. [1] Roberts, J. B. and Spanos, P. D. (2003). Random Vibration and Statistical
       Linearization. Dover.
    """
    from fowtwin.model.mooring import fairlead_velocity_rms

    cov = np.asarray(covariance, float)
    if m.line_wave_damping is None:
        return np.zeros(cov.shape)
    d_ref, s_ref, s_c, fair = m.line_wave_damping
    s = fairlead_velocity_rms(fair, cov)
    shape = (np.sqrt(s**2 + s_c**2) - s_c) / (np.sqrt(s_ref**2 + s_c**2) - s_c)
    return shape[..., None, None] * d_ref


def equivalent_damping(m, covariance):
    """Amplitude-dependent damping of the hull at a velocity covariance (..., 3, 3) [SI]:
    AddBQuad drag (:func:`drag_matrix`) plus the in-wave line damping
    (:func:`line_damping_in_waves`)."""
    cov = np.asarray(covariance, float)
    sigma = np.sqrt(np.maximum(np.diagonal(cov, axis1=-2, axis2=-1), 0.0))
    return drag_matrix(m, sigma) + line_damping_in_waves(m, cov)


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
