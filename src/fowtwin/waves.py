"""Irregular waves: JONSWAP spectra, random-frequency synthesis, ramped test trains, spectral
estimates and zero up-crossing statistics.

References
----------
.. [1] K. Hasselmann et al., "Measurements of wind-wave growth and swell decay during the Joint
   North Sea Wave Project (JONSWAP)", Ergänzungsheft zur Deutschen Hydrographischen
   Zeitschrift, Reihe A, no. 12, 1973.
.. [2] The reference study, "Digital Twin Model Development for Mitigating Floating Offshore
   Wind Turbine Motions Due to Wave Actions": Table 1, eqs. 1-2, "SS-Varying Test Description".
.. [3] Y. Goda, "Random Seas and Design of Maritime Structures", 3rd ed., World Scientific,
   2010, doi:10.1142/7425 (zero up-crossing definitions of H1/3, T1/3).
"""

from __future__ import annotations

import logging
import zlib

import numpy as np
import xarray as xr

from fowtwin.constants import GRAVITY

logger = logging.getLogger(__name__)

__all__ = [
    "cutoff_frequencies",
    "duration_convergence",
    "jonswap",
    "ramp_weights",
    "sea_state_train",
    "sea_state_trains",
    "significant_wave_statistics",
    "spectral_estimate",
    "synthesis_components",
    "synthesize",
    "test_train",
    "zero_upcrossing_waves",
]


# --- spectra -------------------------------------------------------------------------------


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


# --- synthesis -----------------------------------------------------------------------------


def _rng_for(seed, sea_state):
    """Generator for one (seed, sea-state name) pair, independent of the other pairs."""
    return np.random.default_rng([int(seed), zlib.crc32(str(sea_state).encode())])


def synthesis_components(
    hs,
    tp,
    gamma,
    f_low,
    f_high,
    *,
    n_components=500,
    alpha=320.0,
    amplitude_factor=1.0,
    rng,
):
    """Random frequencies, amplitudes and phases of a JONSWAP sea (eq. 1, d components).

    ``n_components`` frequencies are drawn uniformly at random between the cut-offs (the
    study's "random selection of frequencies ... with a discretization value of d = 500")
    and sorted. Each represents the band between the midpoints to its neighbours (the first
    and last band end at the cut-offs), so the bands tile [f_low, f_high] exactly and the
    amplitudes ``a_i = sqrt(2 S(f_i) Δf_i)`` carry the band's variance. Random frequencies
    keep the train from repeating itself (a uniform grid of 500 lines would repeat after
    1/Δf ≈ 30 min). Phases are uniform on [0, 2π).

    Parameters
    ----------
    hs, tp, gamma : float
        JONSWAP parameters. [m], [s], [-]
    f_low, f_high : float
        Cut-off frequencies. [Hz]
    n_components : int
        d, number of components. [-]
    alpha : float
        α of eq. 1 before scaling. [-]
    amplitude_factor : float
        Multiplies every amplitude (C_cal when the basin paddle command is wanted). [-]
    rng : numpy.random.Generator or int
        Random source (or a seed for ``numpy.random.default_rng``).

    Returns
    -------
    xarray.Dataset
        ``component_frequency`` [Hz], ``component_amplitude`` [m], ``component_phase`` [rad]
        on dim ``component``.
    """
    rng = np.random.default_rng(rng)
    f = np.sort(rng.uniform(f_low, f_high, n_components))
    phase = rng.uniform(0.0, 2 * np.pi, n_components)
    edges = np.concatenate([[f_low], 0.5 * (f[1:] + f[:-1]), [f_high]])
    df = np.diff(edges)
    amp = amplitude_factor * np.sqrt(2.0 * jonswap(f, hs, tp, gamma, alpha=alpha) * df)
    return xr.Dataset(
        {
            "component_frequency": ("component", f),
            "component_amplitude": ("component", amp),
            "component_phase": ("component", phase),
        },
        coords={"component": np.arange(n_components)},
    )


def synthesize(components, time, *, chunk=4096):
    """Wave elevation η(t) = Σ a_i cos(2π f_i t + φ_i) of harmonic components.

    For a uniform time grid the sum is evaluated block by block as
    Re[E_k · (a ⊙ exp(i(ω t_b + φ)))], with E_k = exp(iω k Δt) tabulated once for the
    offsets k of one block and t_b the block's first time: one complex matrix-vector product
    per block instead of a cosine per sample and component. Blocks start at multiples of
    ``chunk`` samples, so a record is exactly the prefix of any longer record of the same
    components. Non-uniform times fall back to the direct sum.

    Parameters
    ----------
    components : xarray.Dataset
        From :func:`synthesis_components`.
    time : array-like
        Sample times. [s]
    chunk : int
        Samples per block (bounds memory to chunk × components). [-]

    Returns
    -------
    xarray.DataArray
        ``Wave1Elev`` on dim ``time``. [m]
    """
    t = np.asarray(time, dtype=float)
    f = components["component_frequency"].values
    a = components["component_amplitude"].values
    ph = components["component_phase"].values
    w = 2 * np.pi * f
    eta = np.empty_like(t)
    dt = t[1] - t[0] if t.size > 1 else 0.0
    uniform = t.size > 1 and np.allclose(
        np.diff(t), dt, rtol=0, atol=1e-9 * max(1.0, dt)
    )
    if uniform:
        k = np.arange(min(chunk, t.size))
        rot = np.exp(1j * np.outer(k * dt, w))
        for i in range(0, t.size, chunk):
            n = min(chunk, t.size - i)
            base = a * np.exp(1j * (w * (t[0] + i * dt) + ph))
            eta[i : i + n] = (rot[:n] @ base).real
    else:
        for i in range(0, t.size, chunk):
            tt = t[i : i + chunk]
            eta[i : i + chunk] = np.cos(np.outer(tt, w) + ph) @ a
    return xr.DataArray(eta, coords={"time": t}, dims="time", name="Wave1Elev")


def sea_state_train(
    sea_state,
    spec,
    *,
    seed,
    duration,
    dt,
    n_components=500,
    alpha=320.0,
    cutoff="table",
    cutoff_fraction=0.001,
    apply_c_cal=False,
):
    """Wave train of one sea-state block for one seed.

    The components depend only on (seed, sea-state name, spectrum settings), never on the
    duration, so the 1 h train of a seed is exactly the first hour of its 3 h train.

    Parameters
    ----------
    sea_state : str
        Block name (enters the random stream).
    spec : Mapping
        ``Hs`` [m], ``Tp`` [s], ``gamma`` [-], ``f_low``/``f_high`` [Hz], ``c_cal`` [-].
    seed : int
        Wave seed. [-]
    duration, dt : float
        Record length and sample step; the record has ``round(duration/dt)`` samples from 0.
        [s]
    n_components, alpha, cutoff, cutoff_fraction, apply_c_cal
        See :func:`synthesis_components` and :func:`cutoff_frequencies`. ``cutoff`` is
        ``"table"`` (Table 1 values) or ``"rule"``. ``apply_c_cal`` multiplies amplitudes by
        ``c_cal`` (our reading: C_cal is the gain applied to the basin's paddle command so the
        measured sea reaches the target Hs; a numerical twin, which has no paddle losses, sees
        the target sea, hence the default False).

    Returns
    -------
    xarray.Dataset
        ``Wave1Elev`` on ``time`` plus the components and scalar ``f_low_used``,
        ``f_high_used``.
    """
    f_low, f_high = _cutoffs(spec, cutoff, cutoff_fraction, alpha)
    comps = synthesis_components(
        spec["Hs"],
        spec["Tp"],
        spec["gamma"],
        f_low,
        f_high,
        n_components=n_components,
        alpha=alpha,
        amplitude_factor=spec.get("c_cal", 1.0) if apply_c_cal else 1.0,
        rng=_rng_for(seed, sea_state),
    )
    n = int(round(duration / dt))
    time = np.arange(n) * dt
    ds = comps.assign(Wave1Elev=synthesize(comps, time))
    ds["f_low_used"] = f_low
    ds["f_high_used"] = f_high
    ds.attrs.update(sea_state=str(sea_state), seed=int(seed), dt=float(dt))
    return ds


def sea_state_trains(sea_state, spec, *, seed, durations, **synthesis):
    """The trains of one sea-state block and seed for several record lengths at once.

    The components depend only on (seed, sea-state name, spectrum settings), so each shorter
    train is exactly the leading part of the longest one: it is synthesised once and cut.

    Parameters
    ----------
    sea_state, spec, seed
        As for :func:`sea_state_train`.
    durations : Mapping
        Label (e.g. ``"1h"``) -> record length. [s]
    **synthesis
        ``dt`` and the other keywords of :func:`sea_state_train`.

    Returns
    -------
    dict
        Label -> train dataset, as :func:`sea_state_train` would return for that length.
    """
    dt = synthesis["dt"]
    longest = max(durations.values())
    full = sea_state_train(sea_state, spec, seed=seed, duration=longest, **synthesis)
    return {
        label: full.isel(time=slice(0, int(round(length / dt))))
        for label, length in durations.items()
    }


def _cutoffs(spec, cutoff, fraction, alpha):
    if cutoff == "table":
        return float(spec["f_low"]), float(spec["f_high"])
    if cutoff == "rule":
        return cutoff_frequencies(
            spec["Hs"], spec["Tp"], spec["gamma"], fraction=fraction, alpha=alpha
        )
    raise ValueError(f"cutoff must be 'table' or 'rule', got {cutoff!r}")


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


# --- spectral estimates of records ---------------------------------------------------------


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


# --- sea-state-varying tests ---------------------------------------------------------------


def ramp_weights(time, block_starts, ramp_s):
    """Shape-function weight of each block: 1 inside it, N1/N2 linear ramps between blocks.

    Block k is active from its start ``T_k`` to the next start ``T_{k+1}``. A ramp of length
    h = ``ramp_s`` begins at each block change t_i = T_{k+1}: the dying block has
    N1 = (t_i − t)/h + 1 and the newly born block N2 = (t − t_i)/h for t_i ≤ t ≤ t_i + h
    (the study's shape functions), so N1 + N2 = 1 everywhere and each weight is continuous.

    Parameters
    ----------
    time : array-like, shape (n,)
        Sample times. [s]
    block_starts : array-like, shape (m,)
        Start times of the blocks, the first 0. [s]
    ramp_s : float
        h, ramp length (0 = sudden change). [s]

    Returns
    -------
    numpy.ndarray, shape (m, n)
        Weights w_k(t). [-]
    """
    t = np.asarray(time, dtype=float)
    starts = np.asarray(block_starts, dtype=float)
    m = starts.size
    # ramp of block k up from its start (k ≥ 1), and down from the next block's start
    up = np.ones((m, t.size))
    for k in range(1, m):
        ti = starts[k]
        up[k] = (
            np.clip((t - ti) / ramp_s, 0, 1) if ramp_s > 0 else (t >= ti).astype(float)
        )
    w = up.copy()
    for k in range(m - 1):
        w[k] = up[k] * (1.0 - up[k + 1])
    return w


def test_train(
    sea_states,
    sequence,
    block_s,
    *,
    ramp_s,
    seed,
    dt,
    n_components=500,
    alpha=320.0,
    cutoff="table",
    cutoff_fraction=0.001,
    apply_c_cal=False,
):
    """A sea-state-varying test: blocks joined by linear N1/N2 ramps and superposed.

    Block k's own train (its sea state, the test's seed) runs from its start T_k to the end
    of the ramp into the next block, T_{k+1} + h; the test elevation is Σ_k w_k(t) η_k(t − T_k)
    with the weights of :func:`ramp_weights`. The designed Hs(t) and Tp(t) are blended with the
    same weights (linear in the ramps). The record's length is the sum of the block lengths.

    Parameters
    ----------
    sea_states : Mapping
        Name -> block (Table 1 keys).
    sequence : list of str
        Block names in order (no repeats).
    block_s : float or list of float
        Block lengths. [s]
    ramp_s : float
        h. [s]
    seed : int
        Wave seed of every block (each block's stream also depends on its sea-state name).
    dt : float
        Sample step. [s]
    n_components, alpha, cutoff, cutoff_fraction, apply_c_cal
        As for :func:`sea_state_train`.

    Returns
    -------
    xarray.Dataset
        ``Wave1Elev`` [m], ``Hs_target`` [m], ``Tp_target`` [s], ``block`` (index into
        ``sea_state``) and ``block_weight`` (sea_state, time) [-] on ``time``; ``block_start``
        and ``block_end`` [s] on ``sea_state``.
    """
    lengths = np.broadcast_to(np.asarray(block_s, dtype=float), (len(sequence),))
    starts = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
    ends = starts + lengths
    n = int(round(ends[-1] / dt))
    time = np.arange(n) * dt
    w = ramp_weights(time, starts, ramp_s)
    eta = np.zeros(n)
    for k, name in enumerate(sequence):
        i0 = int(round(starts[k] / dt))
        i1 = min(n, int(round((ends[k] + ramp_s) / dt)) + 1)
        train = sea_state_train(
            name,
            sea_states[name],
            seed=seed,
            duration=(i1 - i0) * dt,
            dt=dt,
            n_components=n_components,
            alpha=alpha,
            cutoff=cutoff,
            cutoff_fraction=cutoff_fraction,
            apply_c_cal=apply_c_cal,
        )
        eta[i0:i1] += w[k, i0:i1] * train["Wave1Elev"].values
    hs = np.array([sea_states[s]["Hs"] for s in sequence])
    tp = np.array([sea_states[s]["Tp"] for s in sequence])
    block = np.searchsorted(starts, time, side="right") - 1
    return xr.Dataset(
        {
            "Wave1Elev": ("time", eta),
            "Hs_target": ("time", hs @ w),
            "Tp_target": ("time", tp @ w),
            "block": (
                "time",
                block.astype(np.int32),
                {
                    "flag_values": np.arange(len(sequence), dtype=np.int32),
                    "flag_meanings": " ".join(sequence),
                },
            ),
            "block_weight": (("sea_state", "time"), w),
            "block_start": ("sea_state", starts),
            "block_end": ("sea_state", ends),
        },
        coords={"time": time, "sea_state": list(sequence)},
    )


# --- zero up-crossing statistics -----------------------------------------------------------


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
