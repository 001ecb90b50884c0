"""The detectors and their objective: weights (eqs 3-6), windowed candidate waves, PSSC/CSSC/FSSC
estimates and eq. 7, and the GA evaluator. Part of :mod:`fowtwin.detection` (see its docstring
for the equations and references).
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping

import numpy as np
import xarray as xr

from fowtwin.detection.blocks import RowBlock, block_estimates
from fowtwin.io import read_dataset
from fowtwin.waves import zero_upcrossing_waves

logger = logging.getLogger(__name__)


#: Detector name -> its parameters (genes), in order.
SCHEMES = {
    "pssc": ("P1",),
    "cssc": ("P1", "P2"),
    "fssc": ("P1", "P2", "P3", "P4"),
}


def _check_scheme(scheme):
    if scheme not in SCHEMES:
        raise ValueError(
            f"scheme {scheme!r} is not known; choose one of {list(SCHEMES)}"
        )
    return scheme


# --- weights, instants, forecast ----------------------------------------------------------


def polynomial_weight(tau, window, p2):
    """Past weight of the CSSC/FSSC, eqs 3-6: ``w = a τ² + b τ`` with c = 0.

    Parameters
    ----------
    tau : array-like
        Time since the window start, 0 ≤ τ ≤ window (0 = start, window = now). [s]
    window : float or array-like
        P1 = Δt_p, window length. [s]
    p2 : float or array-like
        P2 in [0, 1]: b = 2 P2 / Δt_p (eq. 6), a = (1 − b Δt_p) / Δt_p² (eq. 5).
        P2 = 1/2 gives the linear weight τ / Δt_p; P2 = 0 the quadratic (τ/Δt_p)²;
        P2 = 1 the concave 2τ/Δt_p − (τ/Δt_p)². [-]

    Returns
    -------
    numpy.ndarray
        w(τ), 0 at τ = 0 and 1 at τ = Δt_p. [-]
    """
    tau = np.asarray(tau, dtype=float)
    window = np.asarray(window, dtype=float)
    b = 2.0 * np.asarray(p2, dtype=float) / window
    a = (1.0 - b * window) / window**2
    return a * tau**2 + b * tau


def evaluation_instants(time, update_interval):
    """Detector update instants t_k = t_0 + k Δu, k = 1, 2, ..., within the record.

    Parameters
    ----------
    time : array-like
        Sample times of the record. [s]
    update_interval : float
        Δu, time between detector updates. [s]

    Returns
    -------
    numpy.ndarray
        The instants. [s]
    """
    t = np.asarray(time, dtype=float)
    if update_interval <= 0:
        raise ValueError(f"update_interval = {update_interval!r} s must be > 0")
    n = int(np.floor((t[-1] - t[0]) / update_interval + 1e-9))
    return t[0] + update_interval * np.arange(1, n + 1)


def designed_forecast(waves, instants):
    """The study's forecast: the future waves are the designed train's own waves.

    A forecast is a callable ``forecast(waves, instants) -> Dataset`` returning the predicted
    zero up-crossing waves (``height`` [m], ``period`` [s], ``end`` [s]) either on dim
    ``wave`` (one forecast valid for every instant) or on dims (``time``, ``wave``) with one
    row per instant (a forecast issued at each t_k; pad with NaN). Only the forecast waves
    with t_k < end ≤ t_k + P3 are used at instant t_k.

    Parameters
    ----------
    waves : xarray.Dataset
        Measured waves of the record (:func:`fowtwin.waves.zero_upcrossing_waves`).
    instants : numpy.ndarray
        Evaluation instants. [s]

    Returns
    -------
    xarray.Dataset
        ``waves`` itself (a perfect forecast).
    """
    return waves


#: Forecast models by name (config ``detection.schemes.<name>.forecast``; ``dswp`` is the
#: callable :class:`fowtwin.forecast.fssc.DswpForecast`, built from a forecast record).
FORECASTS: Mapping[str, Callable] = {"designed": designed_forecast}


# --- windowed candidate waves ---------------------------------------------------------------

#: Instants per :class:`RowBlock` of the GA objective (its work arrays stay in the cache).
BLOCK_INSTANTS = 128
#: Ratio of successive past-window levels of the GA objective's compact layouts, and the
#: deepest level (0.8^40 ≈ 1e-4 of the widest window).
WINDOW_LEVEL_RATIO = 0.8
MAX_WINDOW_LEVEL = 40


class WindowedWaves:
    """Candidate waves of every instant, ranked by height once, for fast detection.

    Row k holds the measured waves with t_k − past_max < end ≤ t_k and the forecast waves
    with t_k < end ≤ t_k + future_max, sorted by decreasing height (ties in record order),
    padded with zero-height, never-weighted entries.

    Parameters
    ----------
    waves : xarray.Dataset
        Measured waves (``height``, ``period``, ``end`` on ``wave``).
    instants : array-like, shape (K,)
        Evaluation instants. [s]
    past_max : float
        Longest past window any detector will use. [s]
    future_max : float
        Longest future window (0 = none). [s]
    forecast : callable, optional
        See :func:`designed_forecast` (the default).
    """

    def __init__(self, waves, instants, *, past_max, future_max=0.0, forecast=None):
        t = np.asarray(instants, dtype=float)[:, None]
        self.instants = t[:, 0]
        self.past_max = float(past_max)
        self.future_max = float(future_max)
        e = waves["end"].values[None, :]
        h = waves["height"].values[None, :]
        p = waves["period"].values[None, :]
        in_past = (e > t - past_max) & (e <= t)
        parts_e, parts_h, parts_p, parts_src, parts_in = [e], [h], [p], [0], [in_past]
        if future_max > 0:
            fc = (forecast or designed_forecast)(waves, self.instants)
            fe, fh, fp = (
                np.asarray(fc[v].values, dtype=float)
                for v in ("end", "height", "period")
            )
            if fe.ndim == 1:
                fe, fh, fp = fe[None, :], fh[None, :], fp[None, :]
            in_future = np.isfinite(fe) & (fe > t) & (fe <= t + future_max)
            parts_e.append(fe)
            parts_h.append(fh)
            parts_p.append(fp)
            parts_src.append(1)
            parts_in.append(in_future)
        shape = (t.shape[0], sum(x.shape[1] for x in parts_e))
        e_all = np.concatenate(
            [np.broadcast_to(x, (shape[0], x.shape[1])) for x in parts_e], 1
        )
        h_all = np.concatenate(
            [np.broadcast_to(x, (shape[0], x.shape[1])) for x in parts_h], 1
        )
        p_all = np.concatenate(
            [np.broadcast_to(x, (shape[0], x.shape[1])) for x in parts_p], 1
        )
        src = np.concatenate(
            [
                np.full((shape[0], x.shape[1]), s, dtype=np.int8)
                for x, s in zip(parts_e, parts_src, strict=True)
            ],
            1,
        )
        inside = np.concatenate(
            [np.broadcast_to(x, (shape[0], x.shape[1])) for x in parts_in], 1
        )
        key = np.where(inside, -h_all, np.inf)
        order = np.argsort(key, axis=1, kind="stable")
        m = max(int(inside.sum(1).max(initial=0)), 1)
        order = order[:, :m]
        take = lambda a: np.take_along_axis(a, order, 1)  # noqa: E731
        self.inside = take(inside)
        self.end = np.where(self.inside, take(e_all), np.nan)
        self.height = np.where(self.inside, take(h_all), 0.0)
        self.period = np.where(self.inside, take(p_all), 0.0)
        self.future = self.inside & (take(src) == 1)
        self.past = self.inside & ~self.future
        # padding: a finite age older than any past window (never weighted, no inf maths)
        self.age = np.where(self.inside, self.end - t, -2.0 * self.past_max - 1.0)

    def check_windows(self, P1, P3=0.0):
        """Reject windows wider than the prepared ones.

        Raises
        ------
        ValueError
            If P1 > ``past_max`` or P3 > ``future_max``.
        """
        if P1 > self.past_max + 1e-9:
            raise ValueError(
                f"P1 = {P1} s exceeds the prepared past window {self.past_max} s"
            )
        if P3 > self.future_max + 1e-9:
            raise ValueError(
                f"P3 = {P3} s exceeds the prepared future window {self.future_max} s"
            )

    def blocks(self, size=None, *, past_window=None):
        """The rows in blocks of ``size`` instants (all in one block by default).

        Parameters
        ----------
        size : int, optional
        past_window : float, optional
            Longest P1 the blocks serve (see :class:`RowBlock`). [s]

        Returns
        -------
        list of RowBlock
        """
        n = self.height.shape[0]
        size = n if size is None else max(int(size), 1)
        return [
            RowBlock(self, k, min(k + size, n), past_window=past_window)
            for k in range(0, max(n, 1), size)
        ]

    def weights(self, scheme, P1, P2=0.5, P3=0.0, P4=1.0):
        """Weight of every candidate wave at every instant, shape (K, M). [-]"""
        _check_scheme(scheme)
        block = RowBlock(self, 0, self.height.shape[0], full_width=True)
        return block.weights(scheme, P1, P2, P3, P4)

    def statistics(self, w, *, min_waves=3):
        """Weighted H1/3 and T1/3 per instant from weights on the ranked candidates.

        Same definition as :func:`fowtwin.waves.significant_wave_statistics`, computed on
        the pre-ranked rows (no sorting), then the fallback for sparse windows.

        Returns
        -------
        tuple of numpy.ndarray
            ``(Hs [m], Te [s], n_waves, held)`` per instant.
        """
        block = RowBlock(self, 0, self.height.shape[0], full_width=True)
        return block_estimates(
            *block.sums(np.asarray(w, dtype=float)), min_waves=min_waves
        )


# --- detectors and objective ------------------------------------------------------------------


def detect(
    waves,
    instants,
    *,
    scheme,
    P1,
    P2=0.5,
    P3=0.0,
    P4=1.0,
    forecast=None,
    min_waves=3,
):
    """Estimated Hs(t) and Te(t) of one detector at every instant.

    Parameters
    ----------
    waves : xarray.Dataset
        Zero up-crossing waves of the whole record
        (:func:`fowtwin.waves.zero_upcrossing_waves`, computed once).
    instants : array-like
        Evaluation instants. [s]
    scheme : {"pssc", "cssc", "fssc"}
    P1 : float
        Δt_p, past window. [s]
    P2 : float
        Past-weight shape (eq. 6), CSSC/FSSC only. [-]
    P3 : float
        Δt_F, future window, FSSC only. [s]
    P4 : float
        w_F, weight of the forecast waves, FSSC only. [-]
    forecast : callable, optional
        Forecast model (default :func:`designed_forecast`).
    min_waves : int
        Fewer waves with positive weight: hold the previous estimate. [-]

    Returns
    -------
    xarray.Dataset
        On dim ``time`` (the instants): ``Hs_detected`` [m], ``Te_detected`` [s],
        ``n_waves_window`` and ``estimate_held``.
    """
    _check_scheme(scheme)
    future = P3 if scheme == "fssc" else 0.0
    ww = WindowedWaves(
        waves, instants, past_max=P1, future_max=future, forecast=forecast
    )
    w = ww.weights(scheme, P1, P2, P3, P4)
    hs, te, n, held = ww.statistics(w, min_waves=min_waves)
    return xr.Dataset(
        {
            "Hs_detected": ("time", hs),
            "Te_detected": ("time", te),
            "n_waves_window": ("time", n.astype(np.int32)),
            "estimate_held": ("time", held.astype(np.int8)),
        },
        coords={"time": ww.instants},
    )


def objective(hs, te, hs_target, tp_target):
    """Objective of eq. 7: mean over instants of ½(|ΔHs| + |ΔT|).

    Parameters
    ----------
    hs, te : array-like
        Estimated significant height [m] and period [s]; NaN instants are left out.
    hs_target, tp_target : array-like
        Designed Hs [m] and Tp [s] at the same instants.

    Returns
    -------
    float
        C of eq. 7 (m and s added as numbers, as in the study). [-]

    Raises
    ------
    ValueError
        If no instant has an estimate.
    """
    err = 0.5 * (
        np.abs(np.asarray(hs, float) - np.asarray(hs_target, float))
        + np.abs(np.asarray(te, float) - np.asarray(tp_target, float))
    )
    ok = np.isfinite(err)
    if not ok.any():
        raise ValueError("eq. 7: no evaluation instant has an estimate")
    return float(err[ok].mean())


def _targets(train, instants):
    t = train["time"].values
    return (
        np.interp(instants, t, train["Hs_target"].values),
        np.interp(instants, t, train["Tp_target"].values),
    )


class DetectionObjective:
    """Batch evaluator of eq. 7 for one detector and one test train (for :mod:`fowtwin.ga`).

    The zero up-crossings are computed once and the candidate waves ranked once, for the
    widest windows of the search; each call then evaluates many parameter sets.

    Parameters
    ----------
    train : xarray.Dataset
        Test train: ``Wave1Elev``, ``Hs_target``, ``Tp_target`` on ``time``.
    scheme : {"pssc", "cssc", "fssc"}
    gene_names : sequence of str
        Names of the columns of the genes passed to ``__call__`` (a subset of P1..P4 that
        contains the scheme's parameters; others take their neutral values P2 = 1/2,
        P3 = 0, P4 = 1).
    update_interval : float
        Δu. [s]
    past_max, future_max : float
        Widest P1 and P3 of the search. [s]
    forecast : callable, optional
    min_waves : int
    fixed : Mapping, optional
        Parameters held fixed (not genes), e.g. ``{"P3": 60.0}``.
    """

    def __init__(
        self,
        train,
        *,
        scheme,
        gene_names,
        update_interval,
        past_max,
        future_max=0.0,
        forecast=None,
        min_waves=3,
        fixed=None,
    ):
        self.scheme = _check_scheme(scheme)
        self.gene_names = list(gene_names)
        self.fixed = {k: float(v) for k, v in dict(fixed or {}).items()}
        given = self.gene_names + list(self.fixed)
        missing = [g for g in SCHEMES[scheme] if g not in given]
        unknown = [g for g in given if g not in SCHEMES["fssc"]]
        if missing or unknown:
            raise ValueError(
                f"{scheme} needs genes {list(SCHEMES[scheme])}; got {self.gene_names}"
            )
        self.min_waves = int(min_waves)
        self.waves = zero_upcrossing_waves(
            train["Wave1Elev"].values, train["time"].values
        )
        self.instants = evaluation_instants(train["time"].values, update_interval)
        self.hs_target, self.tp_target = _targets(train, self.instants)
        self.windows = WindowedWaves(
            self.waves,
            self.instants,
            past_max=past_max,
            future_max=future_max if scheme == "fssc" else 0.0,
            forecast=forecast,
        )
        self._blocks = {}
        logger.info(
            "%s objective: %d waves, %d instants, %d candidates per instant",
            scheme,
            self.waves.sizes["wave"],
            self.instants.size,
            self.windows.height.shape[1],
        )

    def parameters(self, genes):
        """One gene row as a {P1, P2, P3, P4} dict (neutral values for absent genes)."""
        p = {"P1": np.nan, "P2": 0.5, "P3": 0.0, "P4": 1.0, **self.fixed}
        p.update(zip(self.gene_names, map(float, genes), strict=True))
        return p

    def blocks(self, P1):
        """The row blocks serving a past window P1 (built once per window level).

        Levels are ``past_max · r^k`` (r = :data:`WINDOW_LEVEL_RATIO`, k ≥ 1) below the
        widest window; P1 uses the narrowest level ≥ P1, so at most 1/r of the candidates
        it keeps weigh 0.

        Returns
        -------
        list of RowBlock
        """
        k = 0
        while (
            k < MAX_WINDOW_LEVEL
            and self.windows.past_max * WINDOW_LEVEL_RATIO ** (k + 1) >= P1
        ):
            k += 1
        if k not in self._blocks:
            level = self.windows.past_max * WINDOW_LEVEL_RATIO**k if k else None
            self._blocks[k] = self.windows.blocks(BLOCK_INSTANTS, past_window=level)
        return self._blocks[k]

    def estimates(self, genes):
        """``(Hs, Te, n_waves, held)`` per instant for one gene row."""
        p = self.parameters(genes)
        blocks = self.blocks(p["P1"])
        sums = [b.sums(b.weights(self.scheme, **p, out=b.work)) for b in blocks]
        return block_estimates(
            *(np.concatenate(x) for x in zip(*sums, strict=True)),
            min_waves=self.min_waves,
        )

    def __call__(self, genes):
        genes = np.atleast_2d(np.asarray(genes, dtype=float))
        out = np.empty(len(genes))
        for i, row in enumerate(genes):
            hs, te, _, _ = self.estimates(row)
            out[i] = objective(hs, te, self.hs_target, self.tp_target)
        return out


def ga_evaluator(
    inputs,
    *,
    scheme,
    gene_names,
    update_interval_s,
    past_max_s,
    future_max_s=0.0,
    forecast="designed",
    min_waves=3,
    fixed_genes=None,
):
    """Evaluator factory of the detection GAs (``"fowtwin.detection:ga_evaluator"``).

    Parameters
    ----------
    inputs : Mapping
        ``train``: path of the test train (``results/waves/test_{test}.nc``).
    scheme, gene_names, min_waves
        See :class:`DetectionObjective`.
    update_interval_s, past_max_s, future_max_s : float
        Δu and the widest P1, P3. [s]
    forecast : str
        Name in :data:`FORECASTS`.
    fixed_genes : Mapping, optional
        Parameters held fixed (``detection.future_window_s``: P3).

    Returns
    -------
    DetectionObjective
    """
    train = read_dataset(
        inputs["train"], required=["Wave1Elev", "Hs_target", "Tp_target"]
    )
    return DetectionObjective(
        train,
        scheme=scheme,
        gene_names=gene_names,
        update_interval=update_interval_s,
        past_max=past_max_s,
        future_max=future_max_s,
        forecast=_forecast(forecast),
        min_waves=min_waves,
        fixed=fixed_genes,
    )


#: Units of the detector parameters.
PARAMETER_UNITS = {"P1": "s", "P2": "1", "P3": "s", "P4": "1"}


def _forecast(name):
    if callable(name):  # a forecast model object (e.g. fowtwin.forecast.DswpForecast)
        return name
    try:
        return FORECASTS[name]
    except KeyError:
        raise ValueError(
            f"forecast {name!r} is not known; choose one of {list(FORECASTS)}"
        ) from None
