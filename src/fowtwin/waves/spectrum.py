"""JONSWAP spectra of the sea states (eq. 1 of [1]_, Table 1) and their cut-off frequencies.

References
----------
.. [1] "Digital Twin Model Development for Mitigating Floating Offshore Wind Turbine
   Motions Due to Wave Actions", the reference study (model tests in the W2 basin of the
   Advanced Structures and Composites Center, University of Maine): eq. 1, Table 1.
.. [2] K. Hasselmann et al., "Measurements of wind-wave growth and swell decay during the
   Joint North Sea Wave Project (JONSWAP)", Ergänzungsheft zur Deutschen Hydrographischen
   Zeitschrift, Reihe A, no. 12, 1973.
"""

from __future__ import annotations

import logging

import numpy as np
import xarray as xr

from fowtwin.constants import GRAVITY

logger = logging.getLogger(__name__)

__all__ = [
    "cutoff_frequencies",
    "jonswap",
    "jonswap_alpha",
    "spectra_dataset",
]


def _jonswap_shape(frequency, tp, gamma, alpha):
    """Eq. 1 of the reference study in angular frequency, per unit of ω (unscaled)."""
    f = np.asarray(frequency, dtype=float)
    omega = 2 * np.pi * f
    omega_p = 2 * np.pi / tp
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        sigma = np.where(omega <= omega_p, 0.07, 0.09)
        r = np.exp(-((omega - omega_p) ** 2) / (2 * sigma**2 * omega_p**2))
        s = (
            alpha
            * GRAVITY**2
            / omega**5
            * np.exp(-1.25 * (omega_p / omega) ** 4)
            * gamma**r
        )
    return np.where(f > 0, s, 0.0)


def jonswap(frequency, hs, tp, gamma, *, alpha=320.0, n_norm=20000):
    """JONSWAP variance density S(f), eq. 1, scaled so that its m0 gives the target Hs.

    The unscaled shape of eq. 1 (with the study's α = 320) is evaluated in angular frequency,
    converted to a density per Hz (S(f) = 2π S(ω)), and multiplied by one factor so that
    ``m0 = ∫ S df`` over ``(0, ∞)`` equals ``Hs² / 16``. The factor is reported as the scaled
    alpha by :func:`jonswap_alpha`.

    Parameters
    ----------
    frequency : array-like
        Frequencies. [Hz]
    hs : float
        Significant wave height. [m]
    tp : float
        Peak period. [s]
    gamma : float
        Peak-enhancement factor (≥ 1). [-]
    alpha : float
        α of eq. 1 before scaling (the study keeps 320; it cancels in the scaling). [-]
    n_norm : int
        Points of the normalisation quadrature over 0.02/Tp .. 40/Tp. [-]

    Returns
    -------
    numpy.ndarray
        Variance density at ``frequency``. [m2 s]

    Notes
    -----
    σ = 0.07 for ω ≤ ω_p and 0.09 above; r = exp(-(ω-ω_p)² / (2σ²ω_p²)); S(ω) =
    α g² ω⁻⁵ exp(-5/4 (ω_p/ω)⁴) γ^r (eq. 1 of [2]_, after [1]_).
    """
    return (
        _jonswap_scale(hs, tp, gamma, alpha, n_norm)
        * _jonswap_shape(frequency, tp, gamma, alpha)
        * (2 * np.pi)
    )


def _jonswap_scale(hs, tp, gamma, alpha, n_norm=20000):
    f = np.linspace(0.02 / tp, 40.0 / tp, n_norm)
    m0_unscaled = np.trapezoid(_jonswap_shape(f, tp, gamma, alpha) * 2 * np.pi, f)
    return hs**2 / 16.0 / m0_unscaled


def jonswap_alpha(hs, tp, gamma, *, alpha=320.0):
    """The α that makes eq. 1 give the target Hs (α · scale). [-]"""
    return alpha * _jonswap_scale(hs, tp, gamma, alpha)


def cutoff_frequencies(hs, tp, gamma, *, fraction=0.001, alpha=320.0):
    """Cut-off frequencies where the JONSWAP density falls to ``fraction`` of its peak.

    The study cuts "waves at frequencies with energy less than 0.1 % of the peak"; this
    returns the lowest and highest frequency with S(f) ≥ fraction · max S, found on a fine grid
    and refined by linear interpolation.

    Parameters
    ----------
    hs, tp, gamma : float
        JONSWAP parameters. [m], [s], [-]
    fraction : float
        Relative threshold (0.001 = 0.1 %). [-]
    alpha : float
        α of eq. 1. [-]

    Returns
    -------
    tuple of float
        ``(f_low, f_high)``. [Hz]
    """
    f = np.linspace(0.05 / tp, 30.0 / tp, 200_001)
    s = jonswap(f, hs, tp, gamma, alpha=alpha)
    above = s >= fraction * s.max()
    i0 = np.argmax(above)
    i1 = len(above) - 1 - np.argmax(above[::-1])
    thr = fraction * s.max()
    f_low = np.interp(thr, [s[i0 - 1], s[i0]], [f[i0 - 1], f[i0]])
    f_high = np.interp(thr, [s[i1 + 1], s[i1]], [f[i1 + 1], f[i1]])
    return float(f_low), float(f_high)


def spectra_dataset(
    sea_states, *, df=0.0005, f_max=0.5, alpha=320.0, cutoff_fraction=0.001
):
    """Tabulated JONSWAP spectra of every sea-state block, with both kinds of cut-off.

    Parameters
    ----------
    sea_states : Mapping
        Name -> block (``Hs``, ``Tp``, ``gamma``, ``f_low``, ``f_high``, ``c_cal``).
    df : float
        Frequency step of the table. [Hz]
    f_max : float
        Highest tabulated frequency. [Hz]
    alpha, cutoff_fraction : float
        See :func:`jonswap` and :func:`cutoff_frequencies`.

    Returns
    -------
    xarray.Dataset
        ``variance_density`` (sea_state, frequency) [m2 s]; per sea state ``Hs``, ``Tp``,
        ``gamma``, ``c_cal``, ``f_low``, ``f_high`` (Table 1), ``f_low_rule``,
        ``f_high_rule``, ``alpha_scaled``, ``m0``, ``m0_band`` (between the table cut-offs).
    """
    names = list(sea_states)
    f = np.arange(1, int(round(f_max / df)) + 1) * df
    rows = {
        k: []
        for k in (
            "S",
            "Hs",
            "Tp",
            "gamma",
            "c_cal",
            "f_low",
            "f_high",
            "f_low_rule",
            "f_high_rule",
            "alpha_scaled",
            "m0",
            "m0_band",
        )
    }
    for name in names:
        ss = sea_states[name]
        s = jonswap(f, ss["Hs"], ss["Tp"], ss["gamma"], alpha=alpha)
        lo, hi = cutoff_frequencies(
            ss["Hs"], ss["Tp"], ss["gamma"], fraction=cutoff_fraction, alpha=alpha
        )
        fb = np.linspace(ss["f_low"], ss["f_high"], 4001)
        rows["S"].append(s)
        for k in ("Hs", "Tp", "gamma", "f_low", "f_high"):
            rows[k].append(float(ss[k]))
        rows["c_cal"].append(float(ss.get("c_cal", 1.0)))
        rows["f_low_rule"].append(lo)
        rows["f_high_rule"].append(hi)
        rows["alpha_scaled"].append(
            jonswap_alpha(ss["Hs"], ss["Tp"], ss["gamma"], alpha=alpha)
        )
        rows["m0"].append(ss["Hs"] ** 2 / 16.0)
        rows["m0_band"].append(
            float(
                np.trapezoid(
                    jonswap(fb, ss["Hs"], ss["Tp"], ss["gamma"], alpha=alpha), fb
                )
            )
        )
    data = {"variance_density": (("sea_state", "frequency"), np.array(rows.pop("S")))}
    data.update({k: ("sea_state", np.array(v)) for k, v in rows.items()})
    logger.info("JONSWAP for %d sea states x %d frequencies", len(names), f.size)
    return xr.Dataset(data, coords={"sea_state": names, "frequency": f})
