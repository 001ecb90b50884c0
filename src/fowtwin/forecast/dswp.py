"""Linear deterministic sea-wave prediction (DSWP) from an upstream probe ([1]_, [2]_).

A sliding window of probe samples is fitted, by ridge-regularised least squares, with
cosine and sine amplitudes on a frequency grid over the sea's band; each fitted component
is then propagated to the hull (phase shift k L, i.e. a time shift L / c_p) and summed at
the requested horizons. The design matrix depends only on the window's times relative to
its newest sample, so the whole chain window → prediction is one precomputed linear
operator: an update costs a matrix-vector product.

References
----------
.. [1] P. Naaijen, K. Trulsen and E. Blondel-Couprie, "Limits to the extent of the
   spatio-temporal domain for deterministic wave prediction", International
   Shipbuilding Progress 61(3-4), 203-223, 2014, doi:10.3233/ISP-130103.
.. [2] E. F. Morris, H. K. Zienkiewicz and M. R. Belmont, "Short term forecasting of the
   sea surface shape", International Shipbuilding Progress 45(444), 383-400, 1998.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from fowtwin.forecast.dispersion import group_velocity, wavenumber

__all__ = [
    "DEFAULT_DISTANCE_M",
    "DEFAULT_WINDOW_S",
    "LinearWavePredictor",
    "WavePrediction",
    "forecast_error",
    "predict_record",
    "predictable_zone",
    "significant_band",
]

#: Default probe distance upstream [m] (config ``forecast.probe.distance_m``): the zone of
#: every test reaches τ_max ≥ 120 s, the FSSC's P3 upper bound (Table 2), at h = 200 m
#: (SS4's fastest significant group velocity, 18.3 m/s at 0.048 Hz, sets it).
DEFAULT_DISTANCE_M = 2200.0

#: Default probe window [s]: L / c_g,min of SS1's slowest significant waves (0.335 Hz at
#: 2.33 m/s, 944 s) rounded up to 10 s, so every zone includes the nowcast τ = 0 (config
#: ``forecast.predictor.window_s: null`` computes it per test). Zones at the defaults
#: (99.5 % band, h = 200 m, test 1's blocks): SS1 [−6, 213] s, SS2 [−222, 164] s,
#: SS3 [−284, 141] s, SS4 [−299, 121] s.
DEFAULT_WINDOW_S = 950.0

#: Operators M(τ) kept per predictor (oldest dropped first).
_CACHE_SIZE = 8

#: Windows per block of :func:`predict_record`.
_BATCH = 128

#: What a prediction holds outside the predictable zone (values are never extrapolated).
OUTSIDE_FALLBACKS = {"nan": np.nan, "zero": 0.0}


def significant_band(frequency, variance, *, energy_fraction=0.995):
    """Frequency band holding the central ``energy_fraction`` of a sea's variance.

    Parameters
    ----------
    frequency : array-like
        Frequencies of the components or of a tabulated spectrum. [Hz]
    variance : array-like
        Variance per entry: a_i²/2 for components, S(f) Δf for a spectrum. [m2]
    energy_fraction : float
        Share of the variance inside the band, in (0, 1); the band leaves (1 − fraction)/2
        below and above. [-]

    Returns
    -------
    tuple of float
        (f_1, f_2), the band's edges. [Hz]

    Raises
    ------
    ValueError
        If ``energy_fraction`` is not in (0, 1) or the variance is not positive.
    """
    if not 0 < energy_fraction < 1:
        raise ValueError(f"energy_fraction = {energy_fraction!r} must be in (0, 1)")
    f = np.asarray(frequency, dtype=float)
    v = np.asarray(variance, dtype=float)
    order = np.argsort(f)
    f, v = f[order], v[order]
    total = v.sum()
    if not total > 0:
        raise ValueError(f"variance must sum to > 0 m2, got {total!r}")
    cum = np.cumsum(v) / total
    lo = (1.0 - energy_fraction) / 2.0
    return float(np.interp(lo, cum, f)), float(np.interp(1.0 - lo, cum, f))


def predictable_zone(band, depth_m, distance_m, window_s):
    """Bounds of the horizons at which a probe window predicts the hull elevation.

    Parameters
    ----------
    band : tuple of float
        (f_1, f_2), the significant band (:func:`significant_band`). [Hz]
    depth_m : float
        h, water depth. [m]
    distance_m : float
        L, probe distance upstream of the hull, > 0. [m]
    window_s : float
        T, length of the probe window [t − T, t]. [s]

    Returns
    -------
    tuple of float
        (τ_min, τ_max): the hull elevation at t + τ is predictable for
        τ_min ≤ τ ≤ τ_max (empty when τ_min > τ_max). [s]

    Raises
    ------
    ValueError
        If the band is not 0 < f_1 < f_2, or L, T are not > 0.

    Notes
    -----
    Energy of frequency f travels from probe to hull at c_g(f) and needs L / c_g. The hull
    at t + τ is fed by what crossed the probe at t + τ − L / c_g, which must lie in the
    window: t − T ≤ t + τ − L / c_g ≤ t for every significant c_g [1]_, hence

        τ_max = L / c_g,max,   τ_min = L / c_g,min − T,

    and the zone includes τ = 0 (a nowcast) when T ≥ L / c_g,min, and is not empty when
    T ≥ L / c_g,min − L / c_g,max. c_g,max belongs to f_1 and c_g,min to f_2 (c_g falls with
    f for gravity waves at any depth).

    References
    ----------
    .. [1] P. Naaijen, K. Trulsen and E. Blondel-Couprie, "Limits to the extent of the
       spatio-temporal domain for deterministic wave prediction", International
       Shipbuilding Progress 61(3-4), 203-223, 2014, doi:10.3233/ISP-130103.
    """
    f1, f2 = (float(x) for x in band)
    if not 0 < f1 < f2:
        raise ValueError(f"band = {band!r} Hz must satisfy 0 < f_1 < f_2")
    if not distance_m > 0 or not window_s > 0:
        raise ValueError(
            f"distance_m = {distance_m!r} m and window_s = {window_s!r} s must be > 0"
        )
    cg = np.asarray(group_velocity(np.array([f1, f2]), depth_m))
    return float(distance_m / cg.min() - window_s), float(distance_m / cg.max())


@dataclass(frozen=True)
class WavePrediction:
    """Predicted hull elevation at the horizons of one update.

    Attributes
    ----------
    issued : float
        Time of the newest probe sample used (the update instant t). [s]
    horizon : numpy.ndarray
        τ, horizons. [s]
    time : numpy.ndarray
        t + τ. [s]
    elevation : numpy.ndarray
        Predicted hull elevation; the fallback (NaN or 0) where not ``valid``. [m]
    valid : numpy.ndarray of bool
        True inside the predictable zone with a full window.
    """

    issued: float
    horizon: np.ndarray
    time: np.ndarray
    elevation: np.ndarray
    valid: np.ndarray


class LinearWavePredictor:
    """Causal, streaming linear DSWP of the hull elevation from an upstream probe.

    Parameters
    ----------
    distance_m : float
        L, probe distance upstream of the hull along the wave heading, > 0. [m]
    depth_m : float
        h, water depth. [m]
    window_s : float
        T, length of the fitted probe window. [s]
    dt : float
        Sample step of the probe record fed to :meth:`update`. [s]
    band : tuple of float
        (f_low, f_high), band of the fitted frequency grid (the spectrum's cut-offs). [Hz]
    zone_band : tuple of float, optional
        Significant band that sets the predictable zone (:func:`significant_band`);
        default ``band``. [Hz]
    frequency_step : float, optional
        Step of the fitted frequency grid; default 1 / (2 T), half the window's
        resolution (the ridge term keeps the finer grid well posed). [Hz]
    fit_step : float, optional
        Step between fitted window values, a multiple of ``dt``: each value is the mean of
        the ``fit_step / dt`` samples ending at it (a boxcar anti-alias filter, whose
        response is part of the design matrix); default the largest multiple of ``dt``
        that keeps 4 values per period of f_high. [s]
    regularisation : float
        λ of the ridge term, relative to the mean diagonal of AᵀA. [-]
    outside : str
        Fallback outside the zone: ``"nan"`` or ``"zero"``; such samples are flagged
        not ``valid``.
    horizon : array-like, optional
        Default horizons τ of :meth:`predict`, whose operator is precomputed (e.g. the
        detector's (0, P3] at the sample step). [s]

    Raises
    ------
    ValueError
        If a length, step or band is not positive, ``fit_step`` is not a multiple of ``dt``
        or ``outside`` is not a known fallback.

    Notes
    -----
    Probe model over the window, with s = time − t (t the newest sample, s ∈ [−T, 0]):
    η_p(t + s) = Σ_j A_j cos(ω_j s) + B_j sin(ω_j s). The fitted data y are block means
    of ``fit_step / dt`` samples (the design matrix A holds the same means of the cosines
    and sines), so white measurement noise outside the band is averaged out rather than
    aliased into it. The ridge solution c = (AᵀA + λ I)⁻¹ Aᵀ y and the propagation to
    the hull,
    η_h(t + τ) = Σ_j A_j cos(ω_j τ − k_j L) + B_j sin(ω_j τ − k_j L), combine into one
    operator M(τ) = G(τ) (AᵀA + λ I)⁻¹ Aᵀ, computed once per horizon set (cached).
    Valid horizons are those of :func:`predictable_zone` for ``zone_band`` and the
    window's span; until the window is full no horizon is valid.
    """

    def __init__(
        self,
        distance_m,
        depth_m,
        *,
        window_s,
        dt,
        band,
        zone_band=None,
        frequency_step=None,
        fit_step=None,
        regularisation=1e-3,
        outside="nan",
        horizon=None,
    ):
        f_lo, f_hi = (float(x) for x in band)
        if not 0 < f_lo < f_hi:
            raise ValueError(f"band = {band!r} Hz must satisfy 0 < f_low < f_high")
        for name, value in (
            ("distance_m", distance_m),
            ("window_s", window_s),
            ("dt", dt),
        ):
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name} = {value!r} must be finite and > 0")
        if outside not in OUTSIDE_FALLBACKS:
            raise ValueError(
                f"outside = {outside!r} is not known; choose one of {list(OUTSIDE_FALLBACKS)}"
            )
        if fit_step is None:
            stride = max(1, int(np.floor(1.0 / (4.0 * f_hi * dt))))
        else:
            stride = int(round(fit_step / dt))
            if stride < 1 or abs(stride * dt - fit_step) > 1e-9 * fit_step:
                raise ValueError(
                    f"fit_step = {fit_step!r} s must be a positive multiple of dt = {dt!r} s"
                )
        self.distance_m = float(distance_m)
        self.depth_m = float(depth_m)
        self.dt = float(dt)
        self.stride = stride
        self.n_fit = max(2, int(np.floor(window_s / (stride * dt) + 1e-9)))
        self.buffer_len = self.n_fit * stride
        self.window_s = (self.buffer_len - 1) * dt
        df = 0.5 / self.window_s if frequency_step is None else float(frequency_step)
        if not df > 0:
            raise ValueError(f"frequency_step = {frequency_step!r} Hz must be > 0")
        nf = int(np.floor((f_hi - f_lo) / df + 1e-9)) + 1
        self.frequency = f_lo + df * np.arange(nf)
        self._zone_band = band if zone_band is None else tuple(zone_band)
        self.zone = predictable_zone(
            self._zone_band, depth_m, distance_m, self.window_s
        )
        self.outside = outside
        omega = 2 * np.pi * self.frequency
        self._omega = omega
        self._kl = np.asarray(wavenumber(self.frequency, depth_m)) * self.distance_m
        # block j = mean of the stride samples ending at s_j (an anti-alias boxcar)
        s = -(self.n_fit - 1 - np.arange(self.n_fit)) * stride * dt
        lag = np.arange(stride) * dt
        gain = np.exp(-1j * np.outer(lag, omega)).mean(0)  # boxcar response per ω
        rot = np.exp(1j * np.outer(s, omega)) * gain
        design = np.hstack([rot.real, rot.imag])
        gram = design.T @ design
        lam = regularisation * np.trace(gram) / gram.shape[0]
        # (AᵀA + λI)⁻¹ Aᵀ via Cholesky: the fit operator, shape (2 nf, n_fit)
        chol = np.linalg.cholesky(gram + lam * np.eye(gram.shape[0]))
        self._fit = np.linalg.solve(chol.T, np.linalg.solve(chol, design.T))
        self._cache = {}
        self.horizon = None
        if horizon is not None:
            self.horizon = np.atleast_1d(np.asarray(horizon, dtype=float))
            self.operator(self.horizon)
        self.reset()

    # --- streaming ---------------------------------------------------------------------
    def update(self, time, samples):
        """Append probe samples as they arrive (uniform step ``dt``, in time order).

        Parameters
        ----------
        time : float or array-like
            Times of the samples; the first must follow the last update by ``dt``. [s]
        samples : float or array-like
            Probe elevations at those times. [m]

        Raises
        ------
        ValueError
            If shapes differ or the times do not continue the record at step ``dt``.
        """
        t = np.atleast_1d(np.asarray(time, dtype=float))
        y = np.atleast_1d(np.asarray(samples, dtype=float))
        if t.shape != y.shape or t.ndim != 1:
            raise ValueError(f"time {t.shape} and samples {y.shape} must be equal 1-D")
        if t.size == 0:
            return
        start = t[0] if self._last_time is None else self._last_time + self.dt
        expect = start + self.dt * np.arange(t.size)
        if not np.allclose(t, expect, rtol=0, atol=1e-6 * self.dt):
            raise ValueError(
                f"time must continue the record at dt = {self.dt} s from {start!r} s; "
                f"got {t[:3]!r}..."
            )
        m = min(t.size, self.buffer_len)
        self._buf = np.concatenate([self._buf[m:], y[-m:]])
        self._count += t.size
        self._last_time = float(t[-1])

    def reset(self):
        """Forget all samples (start a new record); the precomputed operators are kept."""
        self._buf = np.zeros(self.buffer_len)
        self._count = 0
        self._last_time = None

    @property
    def ready(self):
        """True once a full window has arrived."""
        return self._count >= self.buffer_len

    def operator(self, horizon):
        """M(τ): the linear map from the fitted window samples to the hull prediction.

        Parameters
        ----------
        horizon : array-like
            τ, horizons after the newest sample. [s]

        Returns
        -------
        numpy.ndarray, shape (n_horizon, n_fit)
            Multiplies the window's block means (oldest first). [-]
        """
        tau = np.atleast_1d(np.asarray(horizon, dtype=float))
        key = tau.tobytes()
        if key not in self._cache:
            if len(self._cache) >= _CACHE_SIZE:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = self._propagator(tau) @ self._fit
        return self._cache[key]

    def _window(self, samples):
        """Block means (rows of ``stride`` samples) of windows, shape (..., n_fit)."""
        shape = samples.shape[:-1] + (self.n_fit, self.stride)
        return samples.reshape(shape).mean(-1)

    def _propagator(self, tau):
        """G(τ): fitted cos/sin amplitudes → hull elevation at t + τ."""
        arg = np.outer(tau, self._omega) - self._kl
        return np.hstack([np.cos(arg), np.sin(arg)])

    def valid(self, horizon):
        """True where τ lies in the predictable zone (:func:`predictable_zone`)."""
        tau = np.asarray(horizon, dtype=float)
        return (tau >= self.zone[0]) & (tau <= self.zone[1])

    def predict(self, horizon=None):
        """Hull elevation at t + τ, t the newest probe sample, cut to the zone.

        Horizons whose operator is cached (the constructor's ``horizon``, or any passed
        to :meth:`operator`) cost one matrix-vector product; others go through the fitted
        amplitudes (fit, then propagate) and are not cached.

        Parameters
        ----------
        horizon : array-like, optional
            τ, horizons; default the constructor's ``horizon``. [s]

        Returns
        -------
        WavePrediction
            Outside the zone, or before the window is full, ``elevation`` holds the
            ``outside`` fallback and ``valid`` is False: nothing is extrapolated.
        """
        if horizon is None:
            if self.horizon is None:
                raise ValueError(
                    "predict() needs horizon= (no default horizon was set)"
                )
            horizon = self.horizon
        tau = np.atleast_1d(np.asarray(horizon, dtype=float))
        ok = self.valid(tau) & self.ready
        window = self._window(self._buf[None, :])[0]
        if self.ready and tau.tobytes() in self._cache:
            eta = self._cache[tau.tobytes()] @ window
        elif self.ready:
            eta = self._propagator(tau) @ (self._fit @ window)
        else:
            eta = np.zeros(tau.shape)
        eta = np.where(ok, eta, OUTSIDE_FALLBACKS[self.outside])
        issued = np.nan if self._last_time is None else self._last_time
        return WavePrediction(issued, tau, issued + tau, eta, ok)

    def predict_at(self, times):
        """Hull elevation at absolute times, cut to the zone as :meth:`predict` does.

        Parameters
        ----------
        times : array-like
            Absolute times t + τ. [s]

        Returns
        -------
        WavePrediction
            As :meth:`predict` (all invalid before the first update).
        """
        issued = np.nan if self._last_time is None else self._last_time
        return self.predict(np.asarray(times, dtype=float) - issued)


def predict_record(predictor, time, probe, issue_times, horizon, *, cut=True):
    """Predictions of a whole probe record, issued at given instants (batch, causal).

    Equivalent to feeding ``predictor`` sample by sample and calling
    :meth:`LinearWavePredictor.predict` at each issue time, but as one matrix product.

    Parameters
    ----------
    predictor : LinearWavePredictor
        Sets the window, grid and zone (its streaming state is not used or changed).
    time : array-like
        Uniform probe sample times, step ``predictor.dt``. [s]
    probe : array-like
        Probe elevation. [m]
    issue_times : array-like
        Update instants; each uses the samples up to the newest one ≤ the instant. [s]
    horizon : array-like
        τ, horizons. [s]
    cut : bool
        True (default): outside the zone the elevation is the predictor's fallback. False,
        for diagnostics only (error vs horizon beyond the zone): the raw linear
        prediction everywhere, still flagged by ``forecast_valid``.

    Returns
    -------
    xarray.Dataset
        ``forecast_elevation`` [m] and ``forecast_valid`` on (``issue_time``, ``horizon``),
        ``forecast_time`` = issue + τ [s].

    Raises
    ------
    ValueError
        If the record's step differs from ``predictor.dt``.
    """
    t = np.asarray(time, dtype=float)
    y = np.asarray(probe, dtype=float)
    if t.size > 1 and not np.allclose(np.diff(t), predictor.dt, rtol=1e-6):
        raise ValueError(f"probe step must be predictor.dt = {predictor.dt} s")
    tau = np.atleast_1d(np.asarray(horizon, dtype=float))
    issue = np.atleast_1d(np.asarray(issue_times, dtype=float))
    last = np.searchsorted(t, issue + 1e-9 * predictor.dt, side="right") - 1
    ready = last >= predictor.buffer_len - 1
    offsets = np.arange(1 - predictor.buffer_len, 1)
    op = predictor.operator(tau).T
    eta = np.empty((issue.size, tau.size))
    for i in range(0, issue.size, _BATCH):  # bounds memory to _BATCH windows
        rows = np.clip(last[i : i + _BATCH, None] + offsets, 0, max(t.size - 1, 0))
        eta[i : i + _BATCH] = predictor._window(y[rows]) @ op
    ok = predictor.valid(tau)[None, :] & ready[:, None]
    if cut:
        eta = np.where(ok, eta, OUTSIDE_FALLBACKS[predictor.outside])
    issued = np.where(last >= 0, t[np.maximum(last, 0)], np.nan)
    return xr.Dataset(
        {
            "forecast_elevation": (("issue_time", "horizon"), eta),
            "forecast_valid": (("issue_time", "horizon"), ok),
            "forecast_time": (
                ("issue_time", "horizon"),
                issued[:, None] + tau[None, :],
            ),
        },
        coords={"issue_time": issued, "horizon": tau},
        attrs={
            "probe_distance_m": predictor.distance_m,
            "water_depth_m": predictor.depth_m,
            "window_s": predictor.window_s,
            "zone_min_s": predictor.zone[0],
            "zone_max_s": predictor.zone[1],
            "fallback_outside_zone": predictor.outside if cut else "none (uncut)",
        },
    )


def forecast_error(forecast, time, elevation):
    """Error of a forecast record against the true hull elevation, per horizon.

    Parameters
    ----------
    forecast : xarray.Dataset
        From :func:`predict_record` (``forecast_elevation``, ``forecast_time``).
    time : array-like
        Times of the true hull record (increasing). [s]
    elevation : array-like
        True hull elevation (``Wave1Elev``). [m]

    Returns
    -------
    xarray.Dataset
        ``true_elevation`` and ``forecast_error`` (forecast − truth) [m] on
        (``issue_time``, ``horizon``), NaN where either is missing (outside the record or
        the zone of a cut forecast); ``forecast_nrms_error`` [-] on ``horizon``: the RMS
        error over the issue times divided by the standard deviation of the truth there.
    """
    ft = forecast["forecast_time"].values
    truth = np.interp(
        ft.ravel(),
        np.asarray(time, float),
        np.asarray(elevation, float),
        left=np.nan,
        right=np.nan,
    ).reshape(ft.shape)
    err = forecast["forecast_elevation"].values - truth
    with np.errstate(invalid="ignore", divide="ignore"):
        ok = np.isfinite(err)
        n = ok.sum(0)
        rms = np.sqrt(np.where(ok, err**2, 0.0).sum(0) / n)
        tv = np.where(ok, truth, np.nan)
        nrms = np.where(n > 1, rms / np.nanstd(tv, axis=0), np.nan)
    dims = ("issue_time", "horizon")
    return xr.Dataset(
        {
            "true_elevation": (dims, truth),
            "forecast_error": (dims, np.where(ok, err, np.nan)),
            "forecast_nrms_error": ("horizon", nrms),
        },
        coords={"issue_time": forecast["issue_time"], "horizon": forecast["horizon"]},
    )
