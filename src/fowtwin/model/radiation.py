"""Radiation memory of the hull and coupled natural periods.

The radiation force of Cummins' equation is a convolution of the hull velocity with the
impulse-response function (IRF) ``K(t) = 2/pi int_0^inf B(w) cos(w t) dw`` of the WAMIT
radiation damping B(w) (:func:`radiation_irf`). The surrogate replaces the convolution by a
state space fitted to the sampled IRF with the Eigensystem Realisation Algorithm
(:func:`era_fit`, :func:`radiation_state_space`), and checks the fit against WAMIT's
``B + i w (A - A_inf)`` (:func:`radiation_fit_error`). :func:`natural_periods` solves the
coupled eigenproblem with frequency-dependent added mass.

References
----------
.. [1] W. E. Cummins, "The impulse response function and ship motions", Schiffstechnik 9,
   pp. 101-109, 1962 (David Taylor Model Basin report 1661).
.. [2] T. F. Ogilvie, "Recent progress toward the understanding and prediction of ship
   motions", 5th Symposium on Naval Hydrodynamics, 1964 (A(w) from K(t)).
.. [3] J.-N. Juang and R. S. Pappa, "An eigensystem realization algorithm for modal parameter
   identification and model reduction", Journal of Guidance, Control, and Dynamics 8(5),
   pp. 620-627, 1985, doi:10.2514/3.20031.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

__all__ = [
    "era_fit",
    "natural_periods",
    "radiation_fit_error",
    "radiation_irf",
    "radiation_state_space",
    "radiation_transfer",
]


def radiation_irf(omega, b, t):
    """Radiation impulse-response function ``K(t) = 2/pi int_0^inf B(w) cos(w t) dw``.

    Parameters
    ----------
    omega : array (n,)
        Frequencies of B, increasing, > 0 [rad s-1]; B(0) = 0 is added.
    b : array (n, ...)
        Radiation damping on ``omega``.
    t : array (m,)
        Times [s].

    Returns
    -------
    numpy.ndarray, shape (m, ...)
        K(t) [units of B per s].
    """
    w = np.concatenate([[0.0], omega])
    bb = np.concatenate([np.zeros((1,) + b.shape[1:]), b])
    wf = np.linspace(0.0, w[-1], int(round(w[-1] / 0.002)) + 1)
    flat = bb.reshape(bb.shape[0], -1)
    bf = np.stack([np.interp(wf, w, flat[:, k]) for k in range(flat.shape[1])], axis=1)
    kern = np.cos(np.outer(t, wf))
    out = (2 / np.pi) * np.trapezoid(kern[:, :, None] * bf[None, :, :], wf, axis=1)
    return out.reshape((t.size,) + b.shape[1:])


def era_fit(markov, dt, order):
    """Eigensystem Realisation of sampled impulse responses as a continuous state space.

    Parameters
    ----------
    markov : array (n, p, q)
        Impulse response ``K(k dt)``, k = 0..n-1, of p outputs to q inputs.
    dt : float
        Sample step [s].
    order : int
        Number of states.

    Returns
    -------
    (A, B, C) : numpy arrays
        ``K(t) ~ C expm(A t) B`` with A (order, order), B (order, q), C (p, order).
    """
    n, p, q = markov.shape
    rows = (n - 1) // 2
    cols = n - 1 - rows
    h0 = np.block([[markov[i + j] for j in range(cols)] for i in range(rows)])
    h1 = np.block([[markov[i + j + 1] for j in range(cols)] for i in range(rows)])
    u, s, vt = np.linalg.svd(h0, full_matrices=False)
    u, s, vt = u[:, :order], s[:order], vt[:order]
    sq = np.sqrt(s)
    ad = (u / sq).T @ h1 @ (vt.T / sq)
    b = (sq[:, None] * vt)[:, :q]
    c = (u * sq)[:p, :]
    lam, vec = np.linalg.eig(ad)
    ac = (vec @ np.diag(np.log(lam.astype(complex)) / dt) @ np.linalg.inv(vec)).real
    return ac, b, c


def radiation_state_space(
    omega, b, *, dt=0.2, tmax=60.0, heave_order=8, surge_pitch_order=20
):
    """Project-fitted radiation memory (ERA): heave SISO plus a 2x2 surge-pitch block.

    Parameters
    ----------
    omega : array (n,)
        WAMIT frequencies [rad s-1].
    b : array (n, 3, 3)
        Radiation damping of the hull DOFs (surge, heave, pitch).
    dt, tmax : float
        Sampling of the impulse response [s].
    heave_order, surge_pitch_order : int
        States of the two blocks.

    Returns
    -------
    (A, B, C) : numpy arrays
        Memory force ``mu = C xi``, ``xi' = A xi + B qdot`` (hull velocities).
    """
    t = np.arange(0.0, tmax + dt / 2, dt)
    k = radiation_irf(omega, b, t)
    ah, bh, ch = era_fit(k[:, 1:2, 1:2], dt, heave_order)
    scale = np.sqrt(abs(k[0, 2, 2] / k[0, 0, 0]))
    d = np.diag([1.0, 1.0 / scale])
    ksp = k[:, [0, 2]][:, :, [0, 2]]
    ksp = np.einsum("ij,tjk,kl->til", d, ksp, d)
    asp, bsp, csp = era_fit(ksp, dt, surge_pitch_order)
    dinv = np.linalg.inv(d)
    bsp, csp = bsp @ dinv, dinv @ csp
    n = heave_order + surge_pitch_order
    a = scipy.linalg.block_diag(ah, asp)
    bb = np.zeros((n, 3))
    cc = np.zeros((3, n))
    bb[:heave_order, 1] = bh[:, 0]
    cc[1, :heave_order] = ch[0]
    bb[heave_order:, [0, 2]] = bsp
    cc[[0, 2], heave_order:] = csp
    return a, bb, cc


def radiation_transfer(a, b, c, omega):
    """``K(i w) = C (i w I - A)^-1 B`` of the memory state space, shape (n, 3, 3)."""
    eye = np.eye(a.shape[0])
    return np.stack(
        [c @ np.linalg.solve(1j * w * eye - a, b) for w in np.atleast_1d(omega)]
    )


def radiation_fit_error(omega, a_w, b_w, ainf, ss, band=(0.15, 2.0)):
    """Max error of the fitted K(iw) against WAMIT's ``B + i w (A - Ainf)`` in a band.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        Max |error| over the band divided by ``sqrt(max|K_ii| max|K_jj|)``. [-]
    """
    sel = (omega >= band[0]) & (omega <= band[1])
    w = omega[sel]
    target = b_w[sel] + 1j * w[:, None, None] * (a_w[sel] - ainf[None])
    fit = radiation_transfer(*ss, w)
    peak = np.abs(target).max(axis=0)
    scale = np.sqrt(np.outer(np.diag(peak), np.diag(peak)))
    return np.abs(fit - target).max(axis=0) / scale


def natural_periods(mass, stiffness, omega, added_mass, *, n_iter=30):
    """Coupled natural periods with frequency-dependent added mass.

    Solves ``det(K - w^2 (M + A(w))) = 0`` mode by mode: ``w_{n+1}`` = k-th eigenfrequency of
    ``(K, M + A(w_n))``, starting from the highest-frequency A.

    Parameters
    ----------
    mass, stiffness : array (n, n)
        Structural mass and restoring (same DOF order as ``added_mass``).
    omega : array (m,)
        Frequencies of ``added_mass`` [rad s-1].
    added_mass : array (m, n, n)
        A(w); interpolated linearly, held constant outside ``omega``.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Natural period of the mode dominated (in kinetic energy) by each DOF. [s]
    """
    n = mass.shape[0]

    def a_at(w):
        flat = added_mass.reshape(added_mass.shape[0], -1)
        return np.array(
            [np.interp(w, omega, flat[:, k]) for k in range(flat.shape[1])]
        ).reshape(n, n)

    periods = np.full(n, np.inf)
    for mode in range(n):
        w = omega[-1]
        for _ in range(n_iter):
            lam, vec = scipy.linalg.eig(stiffness, mass + a_at(w))
            order = np.argsort(lam.real)
            lam, vec = lam.real[order], vec[:, order].real
            w_new = np.sqrt(max(lam[mode], 0.0))
            if abs(w_new - w) < 1e-10:
                break
            w = w_new
        v = vec[:, mode]
        energy = np.abs(v * ((mass + a_at(w)) @ v))
        periods[int(np.argmax(energy))] = 2 * np.pi / w if w > 0 else np.inf
    return periods
