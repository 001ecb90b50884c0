"""FSSC on the real forecast: the probe predictor of a test, its forecast record, and the
future waves the FSSC takes from it (``detection.schemes.<name>.forecast: dswp``) ([1]_, [2]_).

* :func:`record_predictor`: one :class:`~fowtwin.forecast.LinearWavePredictor` for a whole
  sea-state-varying test: the fitted band spans every block's cut-offs, the predictable
  zone is that of the union of the blocks' significant bands (the most restrictive zone).
* :func:`forecast_record`: the forecast issued at every detector update instant, cut to the
  zone, with its error against the true hull elevation (``results/forecast/{test}.nc``).
* :class:`DswpForecast`: the forecast callable of :mod:`fowtwin.detection` (see
  :func:`fowtwin.detection.designed_forecast`): at each instant t_k, the zero up-crossing
  waves of the measured hull elevation up to t_k spliced with the valid forecast after t_k.

**Outside the predictable zone** the forecast is not used: the future waves of an instant
come only from its valid horizons (0, τ_valid], τ_valid the end of the valid run that starts
at the first horizon after t_k. Waves that would end later are not forecast, so the FSSC's
future window is cut to min(P3, τ_valid) (the documented fallback); before the probe window
is full (τ_valid = 0) the FSSC uses its weighted past waves only, as a CSSC does. The valid
horizon of every instant is in the detection dataset (``forecast_valid_horizon``).

References
----------
.. [1] The reference study, "SS detection scheme and optimization" (FSSC, eqs 3-7).
.. [2] P. Naaijen, K. Trulsen and E. Blondel-Couprie, "Limits to the extent of the
   spatio-temporal domain for deterministic wave prediction", International
   Shipbuilding Progress 61(3-4), 203-223, 2014, doi:10.3233/ISP-130103.
"""

from __future__ import annotations

import warnings

import numpy as np
import xarray as xr

from fowtwin.forecast.dispersion import group_velocity
from fowtwin.forecast.dswp import (
    LinearWavePredictor,
    forecast_error,
    predict_record,
    predictable_zone,
    significant_band,
)
from fowtwin.io import read_dataset
from fowtwin.waves import sea_state_train

__all__ = [
    "DswpForecast",
    "block_bands",
    "dswp_source",
    "forecast_record",
    "forecast_source",
    "ga_evaluator",
    "record_predictor",
]

#: Rounding step of the automatic probe window (``forecast.predictor.window_s: null``). [s]
_WINDOW_STEP_S = 10.0

#: Measured hull elevation before t_k spliced in front of the forecast, so that the wave
#: running at t_k is complete (longer than any wave period of the study). [s]
PAST_PAD_S = 60.0


def block_bands(sea_states, sequence, *, seed, energy_fraction=0.995, **synthesis):
    """Significant band of each block of a test, from the block's own components.

    Parameters
    ----------
    sea_states : Mapping
        Sea-state name -> spec (``Hs``, ``Tp``, ``gamma``, ``f_low``, ``f_high``, ...).
    sequence : sequence of str
        The test's blocks.
    seed : int
        The test's wave seed.
    energy_fraction : float
        See :func:`fowtwin.forecast.significant_band`. [-]
    **synthesis
        Wave-synthesis settings (``waves.dt``, ``n_components``, ...).

    Returns
    -------
    dict
        Sea-state name -> (f_1, f_2). [Hz]
    """
    dt = synthesis.pop("dt")
    out = {}
    for name in dict.fromkeys(sequence):
        comps = sea_state_train(
            name, sea_states[name], seed=seed, duration=dt, dt=dt, **synthesis
        )
        out[name] = significant_band(
            comps["component_frequency"].values,
            comps["component_amplitude"].values ** 2 / 2,
            energy_fraction=energy_fraction,
        )
    return out


def record_predictor(bands, sea_states, *, distance_m, depth_m, dt, predictor, horizon):
    """The linear DSWP of one test: fitted band = the blocks' cut-offs, zone = their union.

    Parameters
    ----------
    bands : Mapping
        Block name -> significant band (:func:`block_bands`). [Hz]
    sea_states : Mapping
        Sea-state specs (``f_low``, ``f_high`` of each block). [Hz]
    distance_m, depth_m : float
        L and h. [m]
    dt : float
        Probe sample step. [s]
    predictor : Mapping
        ``window_s`` [s], ``regularisation`` [-], ``fallback`` (config
        ``forecast.predictor``; ``energy_fraction`` is used by :func:`block_bands`).
        ``window_s`` None: L / c_g,min of the zone band rounded up to 10 s, the shortest
        window whose zone starts at the nowcast (:func:`fowtwin.forecast.predictable_zone`).
    horizon : array-like
        Default horizons (their operator is precomputed). [s]

    Returns
    -------
    LinearWavePredictor
    """
    names = list(bands)
    band = (
        min(sea_states[n]["f_low"] for n in names),
        max(sea_states[n]["f_high"] for n in names),
    )
    zone_band = (min(b[0] for b in bands.values()), max(b[1] for b in bands.values()))
    window = predictor["window_s"]
    if window is None:  # the shortest window whose zone includes the nowcast τ = 0
        slowest = float(group_velocity(zone_band[1], depth_m))
        window = _WINDOW_STEP_S * np.ceil(distance_m / slowest / _WINDOW_STEP_S)
    return LinearWavePredictor(
        distance_m,
        depth_m,
        window_s=window,
        dt=dt,
        band=band,
        zone_band=zone_band,
        regularisation=predictor["regularisation"],
        outside=predictor["fallback"],
        horizon=horizon,
    )


def _block_nrms(raw, train, issue, horizon, window_s, names):
    """Uncut normalised RMS error per block, over the issue times well inside it."""
    out = np.full((len(names), horizon.size), np.nan)
    for i, name in enumerate(names):
        t0 = float(train["block_start"].sel(sea_state=name))
        t1 = float(train["block_end"].sel(sea_state=name))
        inside = (issue - window_s >= t0) & (issue + horizon[-1] <= t1)
        if inside.sum() < 2:
            continue
        err = raw["forecast_error"].values[inside]
        truth = raw["true_elevation"].values[inside]
        ok = np.isfinite(err)
        rms = np.sqrt(np.where(ok, err**2, 0).sum(0) / np.maximum(ok.sum(0), 1))
        out[i] = rms / np.nanstd(np.where(ok, truth, np.nan), axis=0)
    return out


def forecast_record(predictor, probe, train, instants, horizon, bands):
    """The forecast of a test at the detector's instants and its error (``forecast/{test}.nc``).

    Parameters
    ----------
    predictor : LinearWavePredictor
        From :func:`record_predictor`.
    probe : xarray.Dataset
        ``probe_elevation`` on ``time`` (``results/waves/probes/{test}.nc``).
    train : xarray.Dataset
        The test train (``Wave1Elev``, ``block_start``, ``block_end``).
    instants : array-like
        Issue times (the detector's update instants). [s]
    horizon : array-like
        τ, horizons. [s]
    bands : Mapping
        Block name -> significant band (:func:`block_bands`), for the per-block zones. [Hz]

    Returns
    -------
    xarray.Dataset
        ``forecast_elevation`` (cut to the zone), ``forecast_valid``, ``true_elevation``,
        ``forecast_error`` on (``issue_time``, ``horizon``); ``forecast_nrms_error`` on
        ``horizon`` (cut); ``block_nrms_error`` on (``sea_state``, ``horizon``), the uncut
        prediction's error over each block's issue times (a diagnostic beyond the zone);
        ``zone_min``/``zone_max`` on ``sea_state`` (each block's own zone) and the
        predictor's zone in attrs.
    """
    t = probe["time"].values
    y = probe["probe_elevation"].values
    hull_t, hull = train["time"].values, train["Wave1Elev"].values
    fc = predict_record(predictor, t, y, instants, horizon)
    with warnings.catch_warnings():  # all-NaN horizons (outside the zone) give NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        err = forecast_error(fc, hull_t, hull)
        raw = forecast_error(
            predict_record(predictor, t, y, instants, horizon, cut=False), hull_t, hull
        )
    names = list(bands)
    zones = np.array(
        [
            predictable_zone(
                bands[n], predictor.depth_m, predictor.distance_m, predictor.window_s
            )
            for n in names
        ]
    )
    issue = fc["issue_time"].values
    out = xr.Dataset(
        {
            "forecast_elevation": fc["forecast_elevation"].astype(np.float32),
            "forecast_valid": fc["forecast_valid"].astype(np.int8),
            "true_elevation": err["true_elevation"].astype(np.float32),
            "forecast_error": err["forecast_error"].astype(np.float32),
            "forecast_nrms_error": err["forecast_nrms_error"],
            "block_nrms_error": (
                ("sea_state", "horizon"),
                _block_nrms(
                    raw, train, issue, fc["horizon"].values, predictor.window_s, names
                ),
            ),
            "zone_min": ("sea_state", zones[:, 0]),
            "zone_max": ("sea_state", zones[:, 1]),
        },
        coords={"sea_state": names},
        attrs=dict(fc.attrs),
    )
    return out


def _upcrossings(t, eta):
    """Zero up-crossing waves (end [s], height [m], period [s]) of one record, no mean removal."""
    up = np.flatnonzero((eta[:-1] < 0) & (eta[1:] >= 0))
    if up.size < 2:
        return np.empty(0), np.empty(0), np.empty(0)
    tc = t[up] - eta[up] * (t[up + 1] - t[up]) / (eta[up + 1] - eta[up])
    seg = up + 1
    height = (np.maximum.reduceat(eta, seg) - np.minimum.reduceat(eta, seg))[:-1]
    return tc[1:], height, np.diff(tc)


class DswpForecast:
    """Future waves of the FSSC from a DSWP forecast record (a forecast callable).

    Parameters
    ----------
    forecast : xarray.Dataset
        :func:`forecast_record` output (``forecast_elevation``, ``forecast_valid``).
    time, elevation : array-like
        The measured hull record (``Wave1Elev``): only samples at or before each instant
        are used. [s], [m]

    Notes
    -----
    Called as ``forecast(waves, instants)`` by :class:`fowtwin.detection.WindowedWaves`; the
    instants must be the forecast's issue times. After a call, :attr:`valid_horizon` holds
    τ_valid per instant [s] (0: no valid forecast).
    """

    name = "dswp"

    def __init__(self, forecast, time, elevation):
        self.issue = forecast["issue_time"].values.astype(float)
        self.horizon = forecast["horizon"].values.astype(float)
        self.elevation = forecast["forecast_elevation"].values.astype(float)
        self.ok = forecast["forecast_valid"].values.astype(bool)
        self.time = np.asarray(time, dtype=float)
        self.hull = np.asarray(elevation, dtype=float)
        self.valid_horizon = None

    def _valid_until(self, k, t_k):
        """Index one past the valid run of horizons after t_k (0: none)."""
        after = np.flatnonzero(self.issue[k] + self.horizon > t_k + 1e-9)
        if after.size == 0 or not self.ok[k, after[0]]:
            return after[0] if after.size else 0, 0
        bad = np.flatnonzero(~self.ok[k, after[0] :])
        return after[0], after[0] + (
            bad[0] if bad.size else self.horizon.size - after[0]
        )

    def __call__(self, waves, instants):
        t_all = np.asarray(instants, dtype=float)
        if t_all.shape != self.issue.shape or not np.allclose(
            t_all, self.issue, atol=0.5 * np.diff(self.horizon[:2]).max(initial=1e-6)
        ):
            raise ValueError(
                f"the forecast record's {self.issue.size} issue times do not match the "
                f"detector's {t_all.size} instants; rebuild results/forecast/ with the same "
                "detection.update_interval_s"
            )
        rows, self.valid_horizon = [], np.zeros(t_all.size)
        for k, t_k in enumerate(t_all):
            i0, i1 = self._valid_until(k, t_k)
            if i1 <= i0:
                rows.append((np.empty(0),) * 3)
                continue
            past = (self.time > t_k - PAST_PAD_S) & (self.time <= t_k)
            ft = self.issue[k] + self.horizon[i0:i1]
            t = np.concatenate([self.time[past], ft])
            eta = np.concatenate([self.hull[past], self.elevation[k, i0:i1]])
            end, h, p = _upcrossings(t, eta)
            keep = end > t_k
            rows.append((end[keep], h[keep], p[keep]))
            self.valid_horizon[k] = ft[-1] - t_k
        m = max([r[0].size for r in rows] + [1])
        pad = np.full((t_all.size, m), np.nan)
        data = {}
        for j, var in enumerate(("end", "height", "period")):
            a = pad.copy()
            for k, r in enumerate(rows):
                a[k, : r[j].size] = r[j]
            data[var] = (("time", "wave"), a)
        return xr.Dataset(data, coords={"time": t_all})


def dswp_source(forecast_path, train):
    """The :class:`DswpForecast` of a forecast file and its test train. (DswpForecast)"""
    fc = read_dataset(forecast_path, required=["forecast_elevation", "forecast_valid"])
    return DswpForecast(fc, train["time"].values, train["Wave1Elev"].values)


def forecast_source(name, forecast_paths, train_path):
    """The forecast argument of a detector run for a scheme's ``forecast`` setting.

    Parameters
    ----------
    name : {"designed", "dswp", None}
        The scheme's forecast source (None: a detector without forecast).
    forecast_paths : sequence of path-like
        The test's forecast record (one file; needed for ``dswp``).
    train_path : path-like
        The test train (the measured hull elevation).

    Returns
    -------
    str or DswpForecast

    Raises
    ------
    ValueError
        For ``dswp`` without exactly one forecast record, or an unknown name.
    """
    if name in (None, "designed"):
        return "designed"
    if name != "dswp":
        raise ValueError(f"forecast {name!r} is not known; choose designed or dswp")
    if len(forecast_paths) != 1:
        raise ValueError(
            f"forecast dswp needs one forecast record, got {forecast_paths}"
        )
    train = read_dataset(train_path, required=["Wave1Elev"])
    return dswp_source(forecast_paths[0], train)


def ga_evaluator(inputs, *, fixed_genes=None, **options):
    """Evaluator factory of the FSSC-dswp GAs (``"fowtwin.forecast.fssc:ga_evaluator"``).

    As :func:`fowtwin.detection.ga_evaluator`, with the future waves of
    :class:`DswpForecast`.

    Parameters
    ----------
    inputs : Mapping
        ``train``: the test train; ``forecast``: its ``results/forecast/{test}.nc``.
    fixed_genes : Mapping, optional
        Parameters held fixed (``detection.future_window_s``: P3). [s]
    **options
        ``scheme``, ``gene_names``, ``update_interval_s``, ``past_max_s``,
        ``future_max_s``, ``min_waves`` of :func:`fowtwin.detection.ga_evaluator`.

    Returns
    -------
    fowtwin.detection.DetectionObjective
    """
    from fowtwin.detection import DetectionObjective

    train = read_dataset(
        inputs["train"], required=["Wave1Elev", "Hs_target", "Tp_target"]
    )
    return DetectionObjective(
        train,
        scheme=options["scheme"],
        gene_names=options["gene_names"],
        update_interval=options["update_interval_s"],
        past_max=options["past_max_s"],
        future_max=options["future_max_s"],
        forecast=dswp_source(inputs["forecast"], train),
        min_waves=options["min_waves"],
        fixed=fixed_genes,
    )
