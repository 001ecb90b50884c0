"""Statistics of wave records: Welch spectral estimates, band moments, the record-length
convergence of eq. 2 of [1]_ (figs 1-3), and zero up-crossing waves with their significant
height and period [2]_.

References
----------
.. [1] "Digital Twin Model Development for Mitigating Floating Offshore Wind Turbine
   Motions Due to Wave Actions", the reference study (model tests in the W2 basin of the
   Advanced Structures and Composites Center, University of Maine): eq. 2, figs 1-3.
.. [2] Y. Goda, "Random Seas and Design of Maritime Structures", 3rd ed., World
   Scientific, 2010, doi:10.1142/7425 (zero up-crossing definitions of H1/3, T1/3).
.. [3] P. D. Welch, "The use of fast Fourier transform for the estimation of power
   spectra: a method based on time averaging over short, modified periodograms", IEEE
   Transactions on Audio and Electroacoustics 15(2), 70-73, 1967, doi:10.1109/TAU.1967.1161901.
"""

from __future__ import annotations

import logging

import numpy as np
import xarray as xr

logger = logging.getLogger(__name__)

__all__ = [
    "band_moment",
    "convergence_dataset",
    "duration_convergence",
    "peak_period",
    "significant_wave_statistics",
    "spectral_estimate",
    "zero_upcrossing_waves",
]


def spectral_estimate(elevation, dt, *, segment_s=600.0):
    """One-sided PSD of a record by Welch's method (Hann window, 50 % overlap, mean detrend).

    Parameters
    ----------
    elevation : array-like, shape (..., n)
        Record(s) along the last axis. [m]
    dt : float
        Sample step. [s]
    segment_s : float
        Segment length; shortened to the record length for short records. [s]

    Returns
    -------
    tuple of numpy.ndarray
        ``(frequency [Hz], variance density [m2 s])``.
    """
    from scipy import signal  # deferred: scipy.signal costs ~0.7 s to import

    x = np.asarray(elevation, dtype=float)
    nper = min(x.shape[-1], int(round(segment_s / dt)))
    return signal.welch(
        x,
        fs=1.0 / dt,
        window="hann",
        nperseg=nper,
        noverlap=nper // 2,
        detrend="constant",
        axis=-1,
    )


def band_moment(frequency, density, f_low, f_high):
    """m0 = ∫ S df between two frequencies (trapezoid on the estimate's grid). [m2]"""
    f = np.asarray(frequency)
    sel = (f >= f_low) & (f <= f_high)
    return np.trapezoid(np.asarray(density)[..., sel], f[sel], axis=-1)


def peak_period(frequency, density, *, smooth_bins=5):
    """Peak period of a spectral estimate smoothed by a moving average of ``smooth_bins``. [s]"""
    s = np.asarray(density, dtype=float)
    if smooth_bins > 1:
        kernel = np.ones(smooth_bins) / smooth_bins
        s = np.apply_along_axis(lambda v: np.convolve(v, kernel, mode="same"), -1, s)
    return 1.0 / np.asarray(frequency)[np.argmax(s, axis=-1)]


def duration_convergence(elevation, dt, f_low, f_high, *, lengths_s, segment_s=600.0):
    """Relative error of m0 of the leading part of a record against the whole record (eq. 2).

    e(t) = (m0^t − m0^ref) / m0^ref, with m0 = ∫_{f_low}^{f_high} S df and S the Welch
    estimate of the first t seconds (``segment_s`` capped at t) and of the whole record.

    Parameters
    ----------
    elevation : array-like, shape (..., n)
        Reference record(s) (3 h in the study). [m]
    dt : float
        Sample step. [s]
    f_low, f_high : float
        Integration band. [Hz]
    lengths_s : array-like
        Leading-record lengths t. [s]
    segment_s : float
        Welch segment length. [s]

    Returns
    -------
    numpy.ndarray, shape (..., len(lengths_s))
        e(t). [-]
    """
    x = np.asarray(elevation, dtype=float)
    f, s = spectral_estimate(x, dt, segment_s=segment_s)
    m0_ref = band_moment(f, s, f_low, f_high)
    out = []
    for t in np.asarray(lengths_s, dtype=float):
        n = int(round(t / dt))
        ft, st = spectral_estimate(x[..., :n], dt, segment_s=segment_s)
        out.append((band_moment(ft, st, f_low, f_high) - m0_ref) / m0_ref)
    return np.stack(out, axis=-1)


def zero_upcrossing_waves(elevation, time):
    """Individual waves of a record by the zero up-crossing method.

    A wave runs from one zero up-crossing to the next. Crossing instants are interpolated
    linearly between samples; the height is crest (max) minus trough (min) of the samples in
    between, the period the time between the two crossings. Samples before the first and
    after the last up-crossing are not part of any wave. The mean is removed first.

    Parameters
    ----------
    elevation : array-like, shape (n,)
        Surface elevation. [m]
    time : array-like, shape (n,)
        Sample times, increasing. [s]

    Returns
    -------
    xarray.Dataset
        On dim ``wave``: ``start`` and ``end`` (crossing times) [s], ``height`` [m],
        ``period`` [s], ``crest_time`` [s] (time of the wave's maximum). Empty when the record
        has fewer than two up-crossings.
    """
    eta = np.asarray(elevation, dtype=float)
    t = np.asarray(time, dtype=float)
    eta = eta - eta.mean()
    up = np.flatnonzero((eta[:-1] < 0) & (eta[1:] >= 0))
    tc = t[up] - eta[up] * (t[up + 1] - t[up]) / (eta[up + 1] - eta[up])
    if up.size < 2:
        empty = np.empty(0)
        return _waves_dataset(empty, empty, empty, empty, empty)
    seg = up + 1  # first sample of each wave (at or after the crossing)
    crest = np.maximum.reduceat(eta, seg)[:-1]
    trough = np.minimum.reduceat(eta, seg)[:-1]
    inner = np.arange(seg[0], seg[-1])
    wave_id = np.searchsorted(seg, inner, side="right") - 1
    at_crest = eta[inner] == crest[wave_id]
    _, first = np.unique(wave_id[at_crest], return_index=True)
    arg_crest = inner[at_crest][first]
    return _waves_dataset(
        tc[:-1], tc[1:], crest - trough, tc[1:] - tc[:-1], t[arg_crest]
    )


def _waves_dataset(start, end, height, period, crest_time):
    return xr.Dataset(
        {
            "start": (
                "wave",
                start,
                {"units": "s", "long_name": "zero up-crossing time starting the wave"},
            ),
            "end": (
                "wave",
                end,
                {"units": "s", "long_name": "zero up-crossing time ending the wave"},
            ),
            "height": (
                "wave",
                height,
                {"units": "m", "long_name": "zero up-crossing wave height"},
            ),
            "period": (
                "wave",
                period,
                {"units": "s", "long_name": "zero up-crossing wave period"},
            ),
            "crest_time": (
                "wave",
                crest_time,
                {"units": "s", "long_name": "time of the wave crest"},
            ),
        },
        coords={"wave": np.arange(len(start))},
    )


def significant_wave_statistics(height, period, weights=None):
    """H1/3, T1/3 and Hmax of a set of zero up-crossing waves, optionally weighted.

    Waves are ranked by height; H1/3 is the mean height and T1/3 the mean period of the
    highest third [3]_. With weights w_i ≥ 0 the "highest third" is the highest waves whose
    cumulative weight reaches one third of the total weight (the wave straddling the
    boundary counts with the fraction that fills it), and the means are weighted means. Equal
    weights give the unweighted definition; with N not divisible by 3 the boundary wave
    enters fractionally (N/3 waves exactly).

    Parameters
    ----------
    height, period : array-like, shape (..., n)
        Wave heights [m] and periods [s]; NaN entries are ignored (weight 0).
    weights : array-like, shape (..., n), optional
        Weight of each wave. [-]

    Returns
    -------
    tuple of numpy.ndarray
        ``(H13 [m], T13 [s], Hmax [m])``; NaN where no wave has positive weight.
    """
    h = np.asarray(height, dtype=float)
    p = np.asarray(period, dtype=float)
    w = (
        np.ones_like(h)
        if weights is None
        else np.broadcast_to(np.asarray(weights, float), h.shape)
    )
    valid = np.isfinite(h) & np.isfinite(p) & (w > 0)
    w = np.where(valid, w, 0.0)
    hh = np.where(valid, h, -np.inf)
    order = np.argsort(-hh, axis=-1, kind="stable")
    hs_ = np.take_along_axis(np.where(valid, h, 0.0), order, -1)
    ps_ = np.take_along_axis(np.where(valid, p, 0.0), order, -1)
    ws_ = np.take_along_axis(w, order, -1)
    total = ws_.sum(-1, keepdims=True)
    third = total / 3.0
    cum = np.cumsum(ws_, -1)
    prev = cum - ws_
    eff = np.clip(
        np.minimum(cum, third) - prev, 0.0, None
    )  # weight inside the top third
    with np.errstate(invalid="ignore", divide="ignore"):
        h13 = (eff * hs_).sum(-1) / eff.sum(-1)
        t13 = (eff * ps_).sum(-1) / eff.sum(-1)
        hmax = np.where(
            total[..., 0] > 0, np.max(np.where(w > 0, h, -np.inf), -1), np.nan
        )
    return h13, t13, hmax


def convergence_dataset(
    records,
    f_low,
    f_high,
    *,
    dt,
    lengths_s,
    short_s,
    segment_s=600.0,
    labels=("1h", "3h"),
):
    """Duration check of the study (eq. 2, figs 1-3) for records of several sea states/seeds.

    Parameters
    ----------
    records : xarray.DataArray
        Reference records ``Wave1Elev`` on dims (``sea_state``, ``seed``, ``time``). [m]
    f_low, f_high : xarray.DataArray
        Integration band per ``sea_state``. [Hz]
    dt : float
        Sample step. [s]
    lengths_s : array-like
        Leading-record lengths t of e(t). [s]
    short_s : float
        Length of the short record compared with the whole one (1 h). [s]
    segment_s : float
        Welch segment length. [s]
    labels : tuple of str
        ``duration`` labels of the short and the whole record.

    Returns
    -------
    xarray.Dataset
        ``relative_error`` (sea_state, seed, record_length) [-]; ``Hs_estimated`` = 4 sqrt(m0)
        in the band [m] and ``Tp_estimated`` (peak of the smoothed Welch estimate) [s] on
        (sea_state, seed, duration).
    """
    rec = records.transpose("sea_state", "seed", "time")
    x = rec.values
    n_short = int(round(short_s / dt))
    err = np.empty((x.shape[0], x.shape[1], len(lengths_s)))
    hs = np.empty((x.shape[0], x.shape[1], 2))
    tp = np.empty_like(hs)
    for i, ss in enumerate(rec["sea_state"].values):
        lo = float(f_low.sel(sea_state=ss))
        hi = float(f_high.sel(sea_state=ss))
        err[i] = duration_convergence(
            x[i], dt, lo, hi, lengths_s=lengths_s, segment_s=segment_s
        )
        for j, part in enumerate((x[i, :, :n_short], x[i])):
            f, s = spectral_estimate(part, dt, segment_s=segment_s)
            hs[i, :, j] = 4.0 * np.sqrt(band_moment(f, s, lo, hi))
            tp[i, :, j] = peak_period(f, s)
    coords = {
        "sea_state": rec["sea_state"].values,
        "seed": rec["seed"].values,
        "record_length": np.asarray(lengths_s, dtype=float),
        "duration": list(labels),
    }
    logger.info("duration convergence for %d sea states x %d seeds", *x.shape[:2])
    return xr.Dataset(
        {
            "relative_error": (("sea_state", "seed", "record_length"), err),
            "Hs_estimated": (("sea_state", "seed", "duration"), hs),
            "Tp_estimated": (("sea_state", "seed", "duration"), tp),
        },
        coords=coords,
    )
