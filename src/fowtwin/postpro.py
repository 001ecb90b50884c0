"""Post-processing of simulated responses (paper: "Irregular Wave Sea-State Varying Tests",
"CSSC/FSSC v. fix", "CSSC v. FSSC", figs 14-18, eqs 11-14, Table 7).

* :func:`split_by_block` divides a response among the sea-state blocks of a test with the
  test's shape-function weights, so that the parts sum to the whole (fig. 14).
* :func:`response_operator` is the response PSD over the wave PSD of the same part, with the
  frequencies where the wave PSD is at or below a fraction (5 %) of its peak erased (fig. 15).
* :func:`bin_areas` integrates a spectral curve over frequency bins (dA), and
  :func:`bin_ratio` compares two controllers bin by bin (figs 16, 18).
* :func:`wave_steepness`, :func:`height_period_fit` check the constant-steepness assumption
  (fig. 17); :func:`energy_weighted_mean` weights bin ratios by E ∝ T⁴ (eqs 11-14, Table 7).

Frequencies are in Hz throughout; periods are 1/f of bin centres.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from fowtwin.constants import GRAVITY
from fowtwin.waves import spectral_estimate

__all__ = [
    "bin_areas",
    "bin_ratio",
    "block_spans",
    "energy_weighted_mean",
    "height_period_fit",
    "moving_average",
    "response_operator",
    "split_by_block",
    "wave_steepness",
]


def split_by_block(response, block_weight):
    """Split a response among sea-state blocks with the test's shape-function weights.

    part_k(t) = w_k(t) · x(t), with w_k = 1 inside block k and the linear N1/N2 weights in
    the ramps (:func:`fowtwin.waves.ramp_weights`); since Σ_k w_k = 1 the parts sum to the
    whole response, as the study requires of its fig. 14.

    Parameters
    ----------
    response : xarray.DataArray
        Response on dim ``time`` (any unit).
    block_weight : xarray.DataArray
        Weights on (``sea_state``, ``time``) [-], summing to 1 over ``sea_state``.

    Returns
    -------
    xarray.DataArray
        Parts on (``sea_state``, ``time``), same unit and name as ``response``.

    Raises
    ------
    ValueError
        If the weights do not sum to 1 or the time axes differ.
    """
    w = block_weight.transpose("sea_state", "time")
    if w.sizes["time"] != response.sizes["time"] or not np.allclose(
        w["time"].values, response["time"].values
    ):
        raise ValueError("response and block weights must share the same time axis")
    if not np.allclose(w.sum("sea_state").values, 1.0, atol=1e-9):
        raise ValueError("block weights must sum to 1 at every time")
    parts = w.values * response.values[None, :]
    return xr.DataArray(
        parts,
        dims=("sea_state", "time"),
        coords={"sea_state": w["sea_state"].values, "time": response["time"].values},
        name=response.name,
        attrs=dict(response.attrs),
    )


def block_spans(block_weight):
    """First and last time at which each block has a positive weight.

    Parameters
    ----------
    block_weight : xarray.DataArray
        Weights on (``sea_state``, ``time``). [-]

    Returns
    -------
    dict
        sea-state name -> (t_start, t_end) [s].
    """
    t = block_weight["time"].values
    spans = {}
    for ss in block_weight["sea_state"].values:
        on = np.flatnonzero(block_weight.sel(sea_state=ss).values > 0)
        spans[str(ss)] = (float(t[on[0]]), float(t[on[-1]]))
    return spans


def response_operator(response, wave, dt, *, segment_s=600.0, threshold=0.05):
    """Response PSD over wave PSD, erased where the wave carries too little energy.

    RAO(f) = S_x(f) / S_η(f) (the response spectrum normalised by the input spectrum, as the
    study defines its RAO), set to NaN wherever S_η(f) ≤ threshold · max S_η ("a filter is
    applied to erase output data corresponding to wave spectra that is below or equal to 5 %
    of the spectral peak").

    Parameters
    ----------
    response, wave : array-like, shape (..., n)
        Response and wave elevation records on the same time grid. [unit], [m]
    dt : float
        Sample step. [s]
    segment_s : float
        Welch segment length. [s]
    threshold : float
        Relative level of the input filter (0.05 = 5 %). [-]

    Returns
    -------
    tuple of numpy.ndarray
        ``(frequency [Hz], rao [unit² m-2], wave_psd [m2 s])``; ``rao`` is NaN outside the
        band the filter keeps.
    """
    f, sx = spectral_estimate(response, dt, segment_s=segment_s)
    _, se = spectral_estimate(wave, dt, segment_s=segment_s)
    keep = se > threshold * np.max(se, axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        rao = np.where(keep, sx / se, np.nan)
    return f, rao, se


def bin_areas(frequency, curve, edges):
    """Area under a spectral curve in each frequency bin, dA_j = ∫_bin curve df.

    Each grid point inside the bin [e_j, e_{j+1}) contributes curve · Δf (the rectangle rule
    on the uniform grid of a Welch estimate, so the bins add up exactly to the total area).
    NaN points (erased by the input filter) contribute nothing; a bin without any finite point
    is NaN. Two controllers driven by the same wave train share the same erased points, so
    their partial edge bins compare like with like.

    Parameters
    ----------
    frequency : array-like, shape (n,)
        Frequency grid, increasing. [Hz]
    curve : array-like, shape (..., n)
        Values on that grid (RAO or PSD). [unit Hz-1]
    edges : array-like, shape (m + 1,)
        Bin edges. [Hz]

    Returns
    -------
    numpy.ndarray, shape (..., m)
        Bin areas. [unit]
    """
    f = np.asarray(frequency, dtype=float)
    y = np.asarray(curve, dtype=float)
    e = np.asarray(edges, dtype=float)
    out = np.full((*y.shape[:-1], e.size - 1), np.nan)
    df = f[1] - f[0]
    # bin of each grid point, robust to edges that are rounded multiples of the grid step
    which = np.searchsorted(e, f + 1e-9 * df, side="right") - 1
    for j in range(e.size - 1):
        sel = which == j
        if not np.any(sel):
            continue
        seg = y[..., sel]
        finite = np.isfinite(seg)
        area = np.where(finite, seg, 0.0).sum(-1) * df
        out[..., j] = np.where(finite.any(-1), area, np.nan)
    return out


def bin_ratio(area_1, area_2):
    """Ratio dA₁/dA₂ of two bin-area arrays (< 1: controller 1 responds less). [-]"""
    a1 = np.asarray(area_1, dtype=float)
    a2 = np.asarray(area_2, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(a2 > 0, a1 / a2, np.nan)


def wave_steepness(height, period):
    """Deep-water steepness ε = H / L of zero-crossed waves, L = g T² / (2π) (eq. 11). [-]"""
    h = np.asarray(height, dtype=float)
    t = np.asarray(period, dtype=float)
    return h / (GRAVITY * t**2 / (2 * np.pi))


def moving_average(x, n):
    """Centred moving average over ``n`` samples (shorter windows at the ends). [unit of x]"""
    x = np.asarray(x, dtype=float)
    n = max(1, int(n))
    c = np.concatenate([[0.0], np.cumsum(x)])
    i = np.arange(x.size)
    lo = np.clip(i - n // 2, 0, x.size)
    hi = np.clip(i - n // 2 + n, 0, x.size)
    return (c[hi] - c[lo]) / (hi - lo)


def height_period_fit(height, period, *, degree=2):
    """Least-squares polynomial H(T) of zero-crossed waves (fig. 17, right).

    Returns
    -------
    numpy.ndarray
        Coefficients, highest power first (``numpy.polyval`` order). [m s^-k]
    """
    return np.polyfit(np.asarray(period, float), np.asarray(height, float), degree)


def energy_weighted_mean(ratio, period, *, axis=-1):
    """Average of bin ratios weighted by wave energy E ∝ T⁴ (eqs 11-14).

    With deep-water dispersion L ∝ T² (eq. 11) and constant steepness H ∝ T² (eq. 12), the
    wave energy E = ρ g H² / 8 (eq. 13) grows as T⁴ (eq. 14); each bin's ratio is weighted by
    T⁴ of its centre period. NaN ratios (bins outside the valid band) carry no weight.

    Parameters
    ----------
    ratio : array-like
        Bin ratios dA₁/dA₂. [-]
    period : array-like
        Bin-centre periods, broadcastable to ``ratio``. [s]
    axis : int
        Axis of the bins.

    Returns
    -------
    numpy.ndarray
        Weighted means; NaN where no bin is valid. [-]
    """
    r = np.asarray(ratio, dtype=float)
    w = np.broadcast_to(np.asarray(period, dtype=float) ** 4, r.shape)
    valid = np.isfinite(r)
    num = np.where(valid, w * r, 0.0).sum(axis)
    den = np.where(valid, w, 0.0).sum(axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, num / den, np.nan)
