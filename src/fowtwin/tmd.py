"""Tuned-mass-damper relations of the study (eqs. 8-10): the one home of these equations.

* eq. 8: stiffness from a target period, ``K = (2 pi / T)^2 m`` (:func:`stiffness_from_period`);
* eq. 9: damping from a damping ratio, ``C = 2 zeta sqrt(K m)`` (:func:`damping_from_ratio`);
* the inverses: natural frequency, period and damping ratio from K, C and m;
* eq. 10: the set-point calibration ``f0 = a k^b`` of the TMD characterisation
  (:func:`calibrated_frequency`), its least-squares fit in log-log space
  (:func:`fit_calibration`), its inverse ``k = (f0 / a)^(1/b)`` (:func:`stiffness_for_frequency`,
  per TMD :func:`stiffness_command`) and the calibration of an ideal spring-mass TMD
  (:func:`ideal_calibration`).

Every other module (lookup, schedules, characterization, the engines) calls these functions
instead of writing the relations again. All functions are pure and vectorised (NumPy
broadcasting); they accept scalars or arrays.

References
----------
.. [1] The reference study, "Digital Twin Model Development for Mitigating Floating Offshore
   Wind Turbine Motions Due to Wave Actions": eqs. 8-9 ("Damping Coefficient Lookup Table
   Interpolation"), eq. 10 and Table 5 ("TMD set-point characterization").
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "calibrated_frequency",
    "damping_from_ratio",
    "damping_ratio",
    "fit_calibration",
    "ideal_calibration",
    "natural_frequency",
    "natural_period",
    "stiffness_command",
    "stiffness_for_frequency",
    "stiffness_from_period",
]


def _positive(name, value, unit):
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name} must be positive and finite [{unit}], got {value!r}")
    return arr


def stiffness_from_period(period, mass):
    """Spring stiffness that tunes a TMD to a period, ``K = (2 pi / T)^2 m`` (eq. 8).

    Parameters
    ----------
    period : float or array
        Target natural period T_e [s], > 0.
    mass : float or array
        TMD mass m [kg], > 0.

    Returns
    -------
    float or numpy.ndarray
        K [N m-1].

    Raises
    ------
    ValueError
        If a period or mass is not positive and finite.
    """
    t = _positive("period", period, "s")
    m = _positive("mass", mass, "kg")
    return (2 * np.pi / t) ** 2 * m


def damping_from_ratio(zeta, stiffness, mass):
    """Damping coefficient ``C = 2 zeta sqrt(K m)`` (eq. 9).

    Parameters
    ----------
    zeta : float or array
        Damping ratio [-], >= 0 (the study bounds it to [0, 1]).
    stiffness : float or array
        K [N m-1], > 0.
    mass : float or array
        m [kg], > 0.

    Returns
    -------
    float or numpy.ndarray
        C [N s m-1].

    Raises
    ------
    ValueError
        If zeta is negative or not finite, or K or m not positive.
    """
    z = np.asarray(zeta, dtype=float)
    if not np.all(np.isfinite(z)) or np.any(z < 0):
        raise ValueError(
            f"damping ratio zeta must be >= 0 and finite [-], got {zeta!r}"
        )
    k = _positive("stiffness", stiffness, "N m-1")
    m = _positive("mass", mass, "kg")
    return 2 * z * np.sqrt(k * m)


def natural_frequency(stiffness, mass):
    """Undamped natural frequency ``f_n = sqrt(K / m) / (2 pi)`` [Hz] (inverse of
    :func:`stiffness_from_period`)."""
    k = _positive("stiffness", stiffness, "N m-1")
    m = _positive("mass", mass, "kg")
    return np.sqrt(k / m) / (2 * np.pi)


def natural_period(stiffness, mass):
    """Undamped natural period ``T_n = 2 pi sqrt(m / K)`` [s]."""
    return 1.0 / natural_frequency(stiffness, mass)


def damping_ratio(damping, stiffness, mass):
    """Damping ratio ``zeta = C / (2 sqrt(K m))`` [-] (inverse of :func:`damping_from_ratio`)."""
    c = np.asarray(damping, dtype=float)
    if not np.all(np.isfinite(c)) or np.any(c < 0):
        raise ValueError(f"damping must be >= 0 and finite [N s m-1], got {damping!r}")
    k = _positive("stiffness", stiffness, "N m-1")
    m = _positive("mass", mass, "kg")
    return c / (2 * np.sqrt(k * m))


def fit_calibration(stiffness, frequency):
    """Least-squares fit of the set-point calibration of :func:`calibrated_frequency`.

    The fit is linear in ``log f0 = log a + b log k``.

    Parameters
    ----------
    stiffness : array (n,)
        Commanded stiffness k of each set-point [N m-1], > 0, at least two distinct values.
    frequency : array (n,)
        Identified natural frequency f0 at each set-point [Hz], > 0.

    Returns
    -------
    dict
        ``a`` [Hz (N m-1)^-b], ``b`` [-] and ``rms_log_residual`` [-] (rms of
        ``log f0 - log(a k^b)``).

    Raises
    ------
    ValueError
        If the arrays differ in length, hold non-positive values or fewer than two distinct
        stiffness values.
    """
    k = _positive("stiffness", stiffness, "N m-1").ravel()
    f = _positive("frequency", frequency, "Hz").ravel()
    if k.size != f.size:
        raise ValueError(
            f"stiffness ({k.size}) and frequency ({f.size}) differ in length"
        )
    if np.unique(k).size < 2:
        raise ValueError(
            "the calibration fit needs at least two distinct stiffness values"
        )
    x, y = np.log(k), np.log(f)
    b, log_a = np.polyfit(x, y, 1)
    resid = y - (log_a + b * x)
    return {
        "a": float(np.exp(log_a)),
        "b": float(b),
        "rms_log_residual": float(np.sqrt(np.mean(resid**2))),
    }


def calibrated_frequency(stiffness, a, b):
    """Natural frequency of a set-point from the calibration ``f0 = a k^b`` (eq. 10).

    Parameters
    ----------
    stiffness : float or array
        Commanded stiffness k [N m-1], > 0.
    a, b : float
        Calibration factor [Hz (N m-1)^-b] (> 0) and exponent [-] of the TMD.

    Returns
    -------
    float or numpy.ndarray
        f0 [Hz].

    Raises
    ------
    ValueError
        If k or a is not positive and finite.
    """
    k = _positive("stiffness", stiffness, "N m-1")
    _positive("a", a, "Hz (N m-1)^-b")
    return a * k**b


def stiffness_for_frequency(frequency, a, b):
    """Stiffness to command for a target frequency, ``k = (f0 / a)^(1/b)``.

    The inverse of the calibration of :func:`calibrated_frequency`.

    Parameters
    ----------
    frequency : float or array
        Target natural frequency f0 [Hz], > 0.
    a, b : float
        Calibration parameters of :func:`fit_calibration` (b != 0).

    Returns
    -------
    float or numpy.ndarray
        k [N m-1].

    Raises
    ------
    ValueError
        If f0 or a is not positive, or b is 0.
    """
    f = _positive("frequency", frequency, "Hz")
    _positive("a", a, "Hz (N m-1)^-b")
    if b == 0 or not np.isfinite(b):
        raise ValueError(
            f"calibration exponent b must be finite and non-zero, got {b!r}"
        )
    return (f / a) ** (1.0 / b)


def stiffness_command(frequency, a, b):
    """Stiffness command of each TMD for a target natural frequency.

    :func:`stiffness_for_frequency` with each TMD's own calibration.

    Parameters
    ----------
    frequency : array-like, shape (n,)
        Target TMD natural frequency f0. [Hz]
    a, b : array-like, shape (n_tmd,)
        Calibration of each TMD (:func:`calibrated_frequency`). [Hz (N m-1)^-b], [-]

    Returns
    -------
    numpy.ndarray, shape (n, n_tmd)
        Stiffness k_i = (f0 / a_i)^(1/b_i). [N m-1]

    Raises
    ------
    ValueError
        If a frequency or a coefficient is invalid, or ``a`` and ``b`` differ in length.
    """
    f = np.asarray(frequency, dtype=float)
    return np.column_stack(
        [
            stiffness_for_frequency(f, float(ai), float(bi))
            for ai, bi in zip(a, b, strict=True)
        ]
    )


def ideal_calibration(mass):
    """Calibration of an ideal spring-mass TMD, ``a = 1/(2 pi sqrt(m))``, ``b = 1/2``.

    With it, :func:`calibrated_frequency` is ``f0 = sqrt(k / m) / (2 pi)``, so the stiffness
    command equals :func:`stiffness_from_period` at ``T = 1 / f0``.

    Parameters
    ----------
    mass : float or array
        TMD mass m [kg], > 0.

    Returns
    -------
    dict
        ``a`` [Hz (N m-1)^-b] (shaped like ``mass``) and ``b`` [-].

    Raises
    ------
    ValueError
        If the mass is not positive and finite.
    """
    m = _positive("mass", mass, "kg")
    return {"a": 1.0 / (2 * np.pi * np.sqrt(m)), "b": 0.5}
