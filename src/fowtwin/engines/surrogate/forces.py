"""Wave forces of the surrogate: first order by FFT, second order from the full QTF.

``F1 = IFFT(X(w) FFT(eta))`` with WAMIT's first-order excitation X (``.3`` file) and
``F2`` the difference-frequency sum over the bilinearly interpolated full QTF (``.12d``
file), evaluated as cross-correlations by FFT (:func:`_difference_sum`). Both are cached per
record on the model (:meth:`SurrogateModel.lru`).

References
----------
.. [1] WAMIT, Inc. (2020). WAMIT User Manual, version 7.4, chapters 4 (first-order
   exciting forces) and 11 (second-order difference-frequency QTFs).
   https://www.wamit.com/manual.htm
.. [2] Newman, J. N. (1974). Second-order, slowly-varying forces on vessels in irregular
   waves. Proc. Int. Symp. Dynamics of Marine Vehicles and Structures in Waves, 182-186.
"""

from __future__ import annotations

import hashlib

import numpy as np
import scipy.fft
import xarray as xr

from fowtwin.engines.surrogate.model import N_HULL, load_model

__all__ = ["wave_forces"]


def _hat_basis(nodes, x):
    """Linear-interpolation weights (len(nodes), len(x)): ``f(x) = sum_a f_a phi_a(x)``."""
    phi = np.zeros((nodes.size, x.size))
    i = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
    t = (x - nodes[i]) / (nodes[i + 1] - nodes[i])
    cols = np.arange(x.size)
    phi[i, cols] = 1.0 - t
    phi[i + 1, cols] = t
    return phi


def _qtf_plan(m, n, dt):
    """Record-grid data of the difference-frequency sum, cached by (model, n, dt).

    Bins ``k_lo..k_hi`` of the record inside the QTF's frequency range, the largest
    difference bin ``j_max`` (``WvHiCOffD``), the difference bins kept (``WvLowCOffD``)
    and the hat basis of the QTF's frequency nodes on those bins.
    """

    def make():
        dw = 2 * np.pi / (n * dt)
        w_q, _ = m.qtf
        lo, hi = m.diff_cutoff
        k_lo = max(1, int(np.ceil(w_q[0] / dw - 1e-9)))
        k_hi = min(n // 2 - 1, int(np.floor(w_q[-1] / dw + 1e-9)))
        if k_hi <= k_lo:
            return None
        j_max = min(int(np.floor(min(hi, w_q[-1] - w_q[0]) / dw + 1e-9)), k_hi - k_lo)
        j = np.arange(j_max + 1)
        keep = (j * dw >= lo) | (j == 0)
        phi = _hat_basis(w_q, np.arange(k_lo, k_hi + 1) * dw)
        n_fft = scipy.fft.next_fast_len(k_hi - k_lo + 1 + j_max)
        return k_lo, k_hi, j_max, keep, phi, n_fft

    return m.lru("qtf", (n, round(dt, 12)), make, size=4)


def _difference_sum(m, a, plan):
    """``H_J = sum_K A_{J+K} A_K* T(w_{J+K}, w_K)`` for J = 0..j_max, (j_max + 1, 3).

    T is the QTF interpolated bilinearly between its nodes, ``T(w1, w2) = sum_ab
    phi_a(w1) T_ab phi_b(w2)``, so ``H_J = sum_ab T_ab sum_K P_a[J+K] P_b[K]*`` with
    ``P_a[K] = phi_a(w_K) A_K``: cross-correlations, evaluated by FFT. Equal to summing
    over the interpolated (J, K) grid, at a fraction of the cost.
    """
    k_lo, k_hi, j_max, keep, phi, n_fft = plan
    _w, t = m.qtf
    p = phi * a[k_lo : k_hi + 1][None, :]
    f = scipy.fft.fft(p, n=n_fft, axis=1)  # (nodes, n_fft)
    fc = np.conj(f)
    h = np.empty((j_max + 1, N_HULL), complex)
    for d in range(N_HULL):
        g = np.ascontiguousarray(t[:, :, d]) @ fc
        h[:, d] = scipy.fft.ifft((f * g).sum(axis=0))[: j_max + 1]
    return h * keep[:, None]


def _force_spectrum(m, eta, dt, second_order):
    """rfft-scaled spectrum (n//2+1, 3) of the hull wave forces of a record."""
    n = eta.size
    y = np.fft.rfft(eta)
    w = 2 * np.pi * np.fft.rfftfreq(n, dt)
    w_x, x = m.excitation
    xi = np.empty((w.size, N_HULL), complex)
    for d in range(N_HULL):
        xi[:, d] = np.interp(w, w_x, x[:, d].real) + 1j * np.interp(
            w, w_x, x[:, d].imag
        )
    xi[w > w_x[-1]] = 0.0
    spec = xi * y[:, None]
    if second_order:
        plan = _qtf_plan(m, n, dt)
        if plan is not None:
            j_max = plan[2]
            h = _difference_sum(m, 2.0 * y / n, plan)
            spec2 = np.zeros_like(spec)
            spec2[0] = n * h[0].real  # mean drift: sum |A_k|^2 Re T_kk
            spec2[1 : j_max + 1] = n * h[1:]
            spec = spec + spec2
    return spec


def wave_forces(elevation, *, model, dt=None, second_order=True):
    """Hull wave forces (surge force, heave force, pitch moment) from an elevation record.

    ``F1 = IFFT(X(w) FFT(eta))`` with X interpolated linearly (zero above WAMIT's highest
    frequency, held at the lowest below it), plus ``F2(t) = sum_k |A_k|^2 Re T_kk
    + 2 Re sum_J H_J e^{i mu_J t}``, ``H_J = sum_K A_{J+K} A_K* T(w_{J+K}, w_K)``,
    ``A_k = 2 rfft(eta)_k / n``, with difference frequencies up to ``WvHiCOffD``.

    Parameters
    ----------
    elevation : xarray.DataArray
        ``Wave1Elev`` on a uniform ``time`` from 0. [m]
    model : path, Dataset or SurrogateModel
        The surrogate model.
    dt : float, optional
        Output step [s] (spectral evaluation); default the record's step.
    second_order : bool
        Include the difference-frequency force.

    Returns
    -------
    xarray.DataArray
        ``wave_force`` on (``time``, ``dof``) [N, N, N m].
    """
    m = load_model(model)
    t = elevation["time"].values
    dt_e = float(t[1] - t[0])
    dt = dt_e if dt is None else float(dt)
    f = _forces_on_grid(m, np.asarray(elevation.values, float), dt_e, dt, second_order)
    time = np.arange(f.shape[0]) * dt
    keep = time <= t[-1] + 1e-9
    return xr.DataArray(
        f[keep],
        dims=("time", "dof"),
        coords={"time": time[keep], "dof": ["surge", "heave", "pitch"]},
        name="wave_force",
        attrs={
            "units": "N or N m",
            "long_name": "hull wave force (surge, heave, pitch)",
        },
    )


def _fine_n(n, dt_e, dt):
    """Samples of the output grid of step ``dt`` over a record of n steps of ``dt_e``."""
    ratio = n * dt_e / dt
    n_f = int(round(ratio))
    if abs(ratio - n_f) > 1e-6 * max(1.0, ratio):
        raise ValueError(
            f"case dt = {dt} s must divide the elevation record length {n * dt_e} s "
            f"(record step {dt_e} s) into whole steps"
        )
    return n_f


def _record_key(eta, dt_e, dt, second_order):
    h = hashlib.sha1(np.ascontiguousarray(eta).tobytes()).hexdigest()
    return (h, eta.size, round(dt_e, 12), round(dt, 12), bool(second_order))


def _forces_on_grid(m, eta, dt_e, dt, second_order):
    """Hull forces (n_f, 3) on the output grid of step ``dt`` and the record's force
    spectrum, cached per record on the model."""

    def make():
        spec = _force_spectrum(m, eta, dt_e, second_order)
        n_f = _fine_n(eta.size, dt_e, dt)
        return np.fft.irfft(spec, n=n_f, axis=0) * (n_f / eta.size), spec

    return m.lru("forces", _record_key(eta, dt_e, dt, second_order), make, size=6)[0]


def _spectrum_cached(m, eta, dt_e, dt, second_order):
    _forces_on_grid(m, eta, dt_e, dt, second_order)
    return m.lru("forces", _record_key(eta, dt_e, dt, second_order), None, size=6)[1]


def tmd_second_order_terms(m, theta, x_dd, th_dd, u):
    """Second-order hull loads of the TMD masses moving along their strokes.

    A TMD mass rides ``u_i`` above its column point (x_i, z_t): its horizontal inertia and
    the along-x component of gravity in the pitched hull frame act at the displaced height,
    and its vertical stroke turns with the hull. From the Lagrangian of the mass (and the
    same terms as ServoDyn's StC, whose pitch moment is ``-F_Z_P(1) u``) the generalised
    forces beyond first order are::

        Q_surge = -sum m_i (u_i'' theta + 2 u_i' theta' + u_i theta'') = -s''
        Q_pitch =  sum m_i u_i (g theta - x'' - z_t theta'')

    with theta the total pitch (the static tilt included) and ``s = sum m_i u_i theta`` the
    horizontal mass offset of the TMDs. They are products of wave-frequency signals, so
    they carry difference-frequency (slow) and sum-frequency content: a light damping's
    large strokes make a slow pitch moment of up to a quarter of the wave drift moment
    (SS2). The engine evaluates them on its first-order response and adds them to the hull
    forces of a second pass (a perturbation step): in the time domain
    (:func:`tmd_second_order`, from exact rates) and in the frequency domain, where
    ``Q_surge = w^2 S(w)``.

    Parameters
    ----------
    m : SurrogateModel
    theta : numpy.ndarray, shape (..., n)
        Total pitch [rad].
    x_dd, th_dd : numpy.ndarray, shape (..., n)
        Surge acceleration [m s-2] and pitch acceleration [rad s-2].
    u : numpy.ndarray, shape (..., n, 3)
        TMD strokes [m].

    Returns
    -------
    s : numpy.ndarray, shape (..., n)
        ``sum m_i u_i theta`` [kg m rad] (``Q_surge = -s''``).
    q_pitch : numpy.ndarray, shape (..., n)
        Pitch moment [N m].
    """
    mu = u @ m.m_tmd
    s = mu * theta
    q_pitch = mu * (m.g * theta - x_dd) - (u @ (m.m_tmd * m.z_tmd)) * th_dd
    return s, q_pitch


def tmd_second_order(m, q, u, rates):
    """The TMDs' second-order hull loads (:func:`tmd_second_order_terms`) of a response and
    its exact rates, ``Q_surge = -s''`` by the product rule
    ``-sum m_i (u_i'' theta + 2 u_i' theta' + u_i theta'')``.

    Parameters
    ----------
    m : SurrogateModel
    q : numpy.ndarray, shape (n, 3)
        Hull displacement from the equilibrium (surge [m], heave [m], pitch [rad]).
    u : numpy.ndarray, shape (n, 3)
        TMD strokes [m].
    rates : tuple of arrays
        ``(q', q'', u', u'')`` shaped as ``q`` and ``u`` [SI s-1, SI s-2] (the feed pass's
        velocity and acceleration rows).

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        Surge force [N], heave force (0) [N], pitch moment [N m].
    """
    q = np.asarray(q, float)
    u = np.asarray(u, float)
    q_d, q_dd, u_d, u_dd = rates
    theta = q[:, 2] + m.equilibrium[2]
    out = np.zeros(q.shape)
    _s, out[:, 2] = tmd_second_order_terms(m, theta, q_dd[:, 0], q_dd[:, 2], u)
    out[:, 0] = -(
        (u_dd @ m.m_tmd) * theta
        + 2 * (u_d @ m.m_tmd) * q_d[:, 2]
        + (u @ m.m_tmd) * q_dd[:, 2]
    )
    return out
