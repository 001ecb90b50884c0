"""Linear finite-depth dispersion: wavenumber, phase and group velocity ([1]_, [2]_).

References
----------
.. [1] J. D. Fenton and W. D. McKee, "On calculating the lengths of water waves",
   Coastal Engineering 14(6), 499-513, 1990, doi:10.1016/0378-3839(90)90032-R.
.. [2] R. G. Dean and R. A. Dalrymple, "Water Wave Mechanics for Engineers and
   Scientists", World Scientific, 1991, doi:10.1142/1232 (ch. 4, group velocity).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from fowtwin.constants import GRAVITY

__all__ = ["group_velocity", "phase_velocity", "wavenumber"]

#: Newton iterations after the Fenton-McKee start (2 already reach ~1e-12 relative).
_NEWTON_MAX = 8


def _check_depth(depth):
    h = np.asarray(depth, dtype=float)
    if np.any(~(h > 0)):
        raise ValueError(f"depth = {depth!r} m must be > 0 (np.inf for deep water)")
    return h


def _wrap(result, like, name, attrs):
    """Return ``result`` as a DataArray shaped like ``like`` when that is one."""
    if isinstance(like, xr.DataArray):
        return (
            like.copy(data=np.broadcast_to(result, like.shape).copy())
            .rename(name)
            .assign_attrs(attrs)
        )
    return result if np.ndim(result) else float(result)


def _kh(frequency, depth, g):
    """k [rad/m] and kh [-] of frequencies [Hz] (arrays, broadcast)."""
    f = np.asarray(frequency, dtype=float)
    if np.any(~(f >= 0)):
        raise ValueError(f"frequency must be finite and >= 0 Hz, got {frequency!r}")
    h = _check_depth(depth)
    omega = 2.0 * np.pi * f
    k0 = omega**2 / g  # deep-water wavenumber
    finite = np.isfinite(h)
    hh = np.where(finite, h, 1.0)
    y = k0 * hh  # ω² h / g = x tanh x, x = kh
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # explicit start of Fenton & McKee (1990): kh ≈ y coth(y^{3/4})^{2/3}
        x = np.where(y > 0, y / np.tanh(y**0.75) ** (2.0 / 3.0), 0.0)
        for _ in range(_NEWTON_MAX):
            t = np.tanh(x)
            fx = x * t - y
            dfx = t + x * (1.0 - t**2)
            step = np.where(dfx > 0, fx / dfx, 0.0)
            x = x - step
            if np.all(np.abs(step) <= 1e-15 * np.maximum(x, 1e-300)):
                break
    k = np.where(finite, x / hh, k0)
    kh = np.where(finite, x, np.inf)
    return k, kh, omega


def wavenumber(frequency, depth, *, g=GRAVITY):
    """Wavenumber of linear gravity waves in water of finite depth.

    Solves the dispersion relation ω² = g k tanh(k h) for k, vectorised: the explicit
    Fenton-McKee approximation [1]_ as the start, then Newton iterations on
    x tanh x = ω² h / g (x = k h), which converge quadratically (two iterations already
    give ~1e-12 relative accuracy over the whole range of k h).

    Parameters
    ----------
    frequency : float, array-like or xarray.DataArray
        f = ω / 2π, wave frequency, ≥ 0. [Hz]
    depth : float or array-like
        h, water depth (``numpy.inf`` for deep water); broadcasts with ``frequency``. [m]
    g : float
        Gravitational acceleration. [m s-2]

    Returns
    -------
    float, numpy.ndarray or xarray.DataArray
        k, of the same kind as ``frequency``. [rad m-1]

    Raises
    ------
    ValueError
        If a frequency is negative or not finite, or a depth is not > 0.

    Notes
    -----
    Limits: deep water (k h ≫ 1) k = ω²/g; shallow water (k h ≪ 1) k = ω / sqrt(g h).

    References
    ----------
    .. [1] J. D. Fenton and W. D. McKee, "On calculating the lengths of water waves",
       Coastal Engineering 14(6), 499-513, 1990, doi:10.1016/0378-3839(90)90032-R.
    """
    k, _, _ = _kh(frequency, depth, g)
    return _wrap(
        k, frequency, "wavenumber", {"units": "rad m-1", "long_name": "wavenumber"}
    )


def _phase_velocity(frequency, depth, g):
    """c_p [m/s] and kh [-], one dispersion solve."""
    k, kh, omega = _kh(frequency, depth, g)
    h = np.broadcast_to(_check_depth(depth), np.shape(k))
    if np.any((k == 0) & ~np.isfinite(h)):
        raise ValueError("phase velocity of f = 0 Hz in deep water is unbounded")
    with np.errstate(divide="ignore", invalid="ignore"):
        c = np.where(k > 0, omega / np.where(k > 0, k, 1.0), np.sqrt(g * h))
    return c, kh


def phase_velocity(frequency, depth, *, g=GRAVITY):
    """Phase velocity c_p = ω / k of linear waves in water of finite depth.

    Parameters
    ----------
    frequency : float, array-like or xarray.DataArray
        Wave frequency, ≥ 0 (f = 0 gives the shallow-water limit sqrt(g h)). [Hz]
    depth : float or array-like
        Water depth (``numpy.inf`` for deep water). [m]
    g : float
        Gravitational acceleration. [m s-2]

    Returns
    -------
    float, numpy.ndarray or xarray.DataArray
        c_p, of the same kind as ``frequency``. [m s-1]

    Raises
    ------
    ValueError
        As for :func:`wavenumber`; also f = 0 in deep water (c_p unbounded).

    Notes
    -----
    c_p = sqrt(g tanh(k h) / k); deep water g / ω, shallow water sqrt(g h).
    """
    c, _ = _phase_velocity(frequency, depth, g)
    return _wrap(
        c,
        frequency,
        "phase_velocity",
        {"units": "m s-1", "long_name": "phase velocity"},
    )


def group_velocity(frequency, depth, *, g=GRAVITY):
    """Group velocity c_g = dω/dk of linear waves in water of finite depth.

    Parameters
    ----------
    frequency, depth, g
        As for :func:`phase_velocity`: [Hz], [m], [m s-2].

    Returns
    -------
    float, numpy.ndarray or xarray.DataArray
        c_g, of the same kind as ``frequency``. [m s-1]

    Raises
    ------
    ValueError
        As for :func:`phase_velocity`.

    Notes
    -----
    c_g = n c_p with n = (1 + 2 k h / sinh(2 k h)) / 2: n → 1/2 in deep water (c_g = g / 2ω)
    and n → 1 in shallow water (c_g = sqrt(g h)) [2]_.

    References
    ----------
    .. [2] R. G. Dean and R. A. Dalrymple, "Water Wave Mechanics for Engineers and
       Scientists", World Scientific, 1991, doi:10.1142/1232.
    """
    cp, kh = _phase_velocity(frequency, depth, g)
    two = 2.0 * np.asarray(kh)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        ratio = np.where(two < 700, two / np.sinh(np.where(two < 700, two, 1.0)), 0.0)
    ratio = np.where(two == 0, 1.0, ratio)
    cg = 0.5 * (1.0 + ratio) * cp
    return _wrap(
        cg,
        frequency,
        "group_velocity",
        {"units": "m s-1", "long_name": "group velocity"},
    )
