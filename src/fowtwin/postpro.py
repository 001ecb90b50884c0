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

References
----------
.. [1] "Digital Twin Model Development for Mitigating Floating Offshore Wind Turbine
   Motions Due to Wave Actions", the reference study (model tests in the W2 basin of the
   Advanced Structures and Composites Center, University of Maine): eqs 11-14, Table 7,
   figs 14-18.
.. [2] P. D. Welch, "The use of fast Fourier transform for the estimation of power
   spectra: a method based on time averaging over short, modified periodograms", IEEE
   Transactions on Audio and Electroacoustics 15(2), 70-73, 1967,
   doi:10.1109/TAU.1967.1161901 (the PSDs of :func:`response_operator`).
"""

from __future__ import annotations

import re

import numpy as np
import xarray as xr

from fowtwin.constants import GRAVITY
from fowtwin.waves import spectral_estimate

__all__ = [
    "bin_areas",
    "bin_ratio",
    "comparisons",
    "block_spans",
    "comparisons",
    "energy_weighted_mean",
    "height_period_fit",
    "moving_average",
    "response_operator",
    "split_by_block",
    "wave_steepness",
    "weighted_ratio",
    "weighted_tables",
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


#: Degrees of freedom compared in figs 15-18 and Table 7 (OpenFAST channel names).
DOFS = ("PtfmHeave", "PtfmPitch", "TwrBsMyt")

#: Baselines every other controller is compared with ("v. locked", "v. passive").
BASELINES = ("locked", "passive")


def comparisons(controllers):
    """Controller comparisons of figs 16, 18 and Table 7: (name, numerator, denominator).

    Every controller against each baseline of :data:`BASELINES` that is run (``passive``
    also against ``locked``), then every forecasting controller (neither a baseline nor
    ``cssc``/``pssc``) against ``cssc`` (the study's ``fssc/cssc``, ``fssc_dswp/cssc``,
    ...); generic over the controllers, so a new detection scheme gets its rows.

    Parameters
    ----------
    controllers : sequence of str

    Returns
    -------
    list of tuple
        ``("cssc/locked", "cssc", "locked")``, ...
    """
    out = []
    for base in BASELINES:
        if base not in controllers:
            continue
        out += [
            (f"{c}/{base}", c, base)
            for c in controllers
            if c not in (base, *BASELINES[: BASELINES.index(base)])
        ]
    if "cssc" in controllers:
        out += [
            (f"{c}/cssc", c, "cssc")
            for c in controllers
            if c not in (*BASELINES, "cssc", "pssc")
        ]
    return out


def response_dataset(
    runs,
    test,
    *,
    dofs=DOFS,
    segment_s=600.0,
    threshold=0.05,
    bin_width=0.005,
    skip_s=0.0,
):
    """RAOs, bin areas and controller ratios per sea-state block of one test (figs 15-16, 18).

    Each response is split among the blocks with :func:`split_by_block`; for each block the
    weighted response and the equally weighted wave elevation are analysed over the span where
    the block's weight is positive (after ``skip_s`` of start-up transient), giving the RAO of
    :func:`response_operator`, the bin areas of :func:`bin_areas` on bins of ``bin_width``, and
    the ratios of :func:`comparisons` of the controllers present.

    Parameters
    ----------
    runs : Mapping
        Controller name -> engine result dataset (``Wave1Elev`` and the ``dofs`` on ``time``).
    test : xarray.Dataset
        The test train dataset (``block_weight`` on (sea_state, time)).
    dofs : sequence of str
        Channels to analyse.
    segment_s : float
        Welch segment length. [s]
    threshold : float
        Input filter level (5 %). [-]
    bin_width : float
        Frequency-bin width. [Hz]
    skip_s : float
        Start-up time left out of the analysis. [s]

    Returns
    -------
    xarray.Dataset
        One RAO and one bin-area variable per DOF, since each DOF has its own units:
        ``rao_{dof}`` (controller, sea_state, frequency) [dof units² m⁻²] and
        ``bin_area_{dof}`` (controller, sea_state, bin) [dof units² m⁻² Hz]; and
        ``wave_psd`` (sea_state, frequency), ``bin_ratio`` (comparison, dof, sea_state, bin);
        coordinates ``controller``, ``dof``, ``sea_state``, ``frequency``, ``comparison``,
        ``bin`` (centre frequency [Hz]) and ``bin_period`` [s]; attributes
        ``bin_width_hz``, ``threshold`` and ``segment_s``.
    """
    controllers = list(runs)
    first = runs[controllers[0]]
    weight = test["block_weight"].interp(time=first["time"].values, method="linear")
    weight = weight / weight.sum("sea_state")
    names = [str(s) for s in weight["sea_state"].values]
    freq, r, psd = _block_raos(
        runs, weight, dofs, segment_s=segment_s, threshold=threshold, skip_s=skip_s
    )
    edges = np.arange(0.0, freq[-1] + bin_width, bin_width)
    centres = 0.5 * (edges[1:] + edges[:-1])
    areas = bin_areas(freq, r, edges)
    present = comparisons(controllers)
    ratios = np.array(
        [
            bin_ratio(areas[controllers.index(a)], areas[controllers.index(b)])
            for _, a, b in present
        ]
    ).reshape(len(present), len(dofs), len(names), centres.size)
    with np.errstate(divide="ignore"):
        period = np.where(centres > 0, 1.0 / centres, np.inf)
    data = {
        "wave_psd": (("sea_state", "frequency"), psd),
        "bin_ratio": (("comparison", "dof", "sea_state", "bin"), ratios),
    }
    for i, d in enumerate(dofs):
        u = _square(first[d].attrs.get("units", "1"))
        data[f"rao_{d}"] = (
            ("controller", "sea_state", "frequency"),
            r[:, i],
            {
                "units": f"{u} m-2",
                "long_name": f"RAO of {d}: response PSD over wave PSD, "
                f"erased where the wave PSD <= {threshold:g} of its peak",
            },
        )
        data[f"bin_area_{d}"] = (
            ("controller", "sea_state", "bin"),
            areas[:, i],
            {
                "units": f"{u} m-2 Hz",
                "long_name": f"area under the RAO of {d} per frequency bin, dA",
            },
        )
    return xr.Dataset(
        data,
        coords={
            "controller": controllers,
            "dof": list(dofs),
            "sea_state": names,
            "frequency": freq,
            "bin": ("bin", centres),
            "bin_period": ("bin", period),
            "comparison": [n for n, _, _ in present],
        },
        attrs={
            "bin_width_hz": bin_width,
            "threshold": threshold,
            "segment_s": segment_s,
        },
    )


def _block_raos(runs, weight, dofs, *, segment_s, threshold, skip_s):
    """RAOs of every (controller, DOF, block) and the wave PSD of every block.

    Parameters
    ----------
    runs : Mapping
        Controller name -> engine result dataset, all on the same ``time``.
    weight : xarray.DataArray
        Normalised block weights on (sea_state, time) at the runs' time steps.
    dofs : sequence of str
        Channels to analyse.
    segment_s, threshold, skip_s : float
        As for :func:`response_dataset`. [s], [-], [s]

    Returns
    -------
    frequency : numpy.ndarray
        Welch frequencies. [Hz]
    rao : numpy.ndarray
        Shape (controller, dof, sea_state, frequency).
    wave_psd : numpy.ndarray
        Shape (sea_state, frequency). [m2 s]
    """
    first = next(iter(runs.values()))
    t = first["time"].values
    dt = float(t[1] - t[0])
    spans = block_spans(weight)
    names = [str(s) for s in weight["sea_state"].values]
    rao, psd = {}, {}
    freq = None
    for ss in names:
        lo, hi = spans[ss]
        sel = (t >= max(lo, skip_s)) & (t <= hi)
        w = weight.sel(sea_state=ss).values[sel]
        eta = w * first["Wave1Elev"].values[sel]
        for c in runs:
            for dof in dofs:
                x = w * runs[c][dof].values[sel]
                freq, rao[c, dof, ss], psd[ss] = response_operator(
                    x, eta, dt, segment_s=segment_s, threshold=threshold
                )
    r = np.array([[[rao[c, d, s] for s in names] for d in dofs] for c in runs])
    return freq, r, np.array([psd[s] for s in names])


def _square(units):
    """CF unit string of the square of a quantity ('kN m' -> 'kN2 m2', '1' -> '1')."""
    if units in ("1", ""):
        return "1"
    out = []
    for token in units.split():
        base, exp = re.fullmatch(r"([A-Za-z]+)(-?\d*)", token).groups()
        out.append(f"{base}{2 * int(exp or 1)}")
    return " ".join(out)


def weighted_table(responses, *, comparisons=None):
    """Energy-weighted averages of bin ratios per sea state and DOF, with averages (Table 7).

    Parameters
    ----------
    responses : xarray.Dataset
        From :func:`response_dataset`.
    comparisons : sequence of str, optional
        Which ratios (default: all of the dataset's, i.e. every controller v. ``locked`` and
        v. ``passive`` and the study's FSSC/CSSC).

    Returns
    -------
    pandas.DataFrame
        Columns ``comparison``, ``DOF``, the sea states and ``Average``; per comparison one
        row per DOF plus ``Average`` (plain means of the weighted values, as the study's row
        and column averages).
    """
    import pandas as pd

    names = list(responses["comparison"].values) if comparisons is None else comparisons
    frames = []
    cells = weighted_ratio(responses)  # the one home of the energy weighting
    for comp in names:
        ratio = cells.sel(comparison=comp)
        df = pd.DataFrame(
            ratio.values,
            index=list(ratio["dof"].values),
            columns=list(ratio["sea_state"].values),
        )
        df["Average"] = df.mean(axis=1)
        df.loc["Average"] = df.mean(axis=0)
        df = df.rename_axis("DOF").reset_index()
        df.insert(0, "comparison", comp)
        frames.append(df)
    return pd.concat(frames, ignore_index=True)


def weighted_ratio(responses):
    """Energy-weighted bin ratio of every comparison per DOF and sea state (Table 7 cells).

    Parameters
    ----------
    responses : xarray.Dataset
        From :func:`response_dataset`.

    Returns
    -------
    xarray.DataArray
        ``weighted_ratio`` on (``comparison``, ``dof``, ``sea_state``). [-]
    """
    ratio = responses["bin_ratio"].transpose("comparison", "dof", "sea_state", "bin")
    values = energy_weighted_mean(ratio.values, responses["bin_period"].values, axis=-1)
    return xr.DataArray(
        values,
        dims=("comparison", "dof", "sea_state"),
        coords={d: ratio[d].values for d in ("comparison", "dof", "sea_state")},
        name="weighted_ratio",
    )


def weighted_tables(responses):
    """Table 7 of every comparison: :func:`weighted_table` rows stacked, FSSC/CSSC first.

    Parameters
    ----------
    responses : xarray.Dataset
        From :func:`response_dataset`.

    Returns
    -------
    pandas.DataFrame
        Column ``comparison`` then the :func:`weighted_table` columns; the comparisons
        against ``cssc`` (the study's Table 7: ``fssc/cssc``, then e.g. ``fssc_dswp/cssc``)
        come before those against ``locked`` and ``passive``.
    """
    names = [str(c) for c in responses["comparison"].values]
    names = sorted(names, key=lambda n: (not n.endswith("/cssc"), names.index(n)))
    return weighted_table(responses, comparisons=names)


def steepness_dataset(test, *, window=50):
    """Zero-crossed waves of a test with steepness, moving averages and the H-T fit (fig. 17).

    Parameters
    ----------
    test : xarray.Dataset
        Test train (``Wave1Elev`` on ``time``).
    window : int
        Moving-average length in waves. [-]

    Returns
    -------
    xarray.Dataset
        On dim ``wave``: ``height`` [m], ``period`` [s], ``steepness`` [-] and its moving
        average; ``height_fit`` coefficients of H(T) (highest power first) on ``power``.
    """
    from fowtwin.waves import zero_upcrossing_waves

    w = zero_upcrossing_waves(test["Wave1Elev"], test["time"])
    eps = wave_steepness(w["height"].values, w["period"].values)
    order = np.argsort(w["period"].values)
    h_sorted = w["height"].values[order]
    coef = height_period_fit(w["height"].values, w["period"].values)
    return xr.Dataset(
        {
            "start": w["start"],
            "height": w["height"],
            "period": w["period"],
            "steepness": ("wave", eps),
            "steepness_mean": (
                "wave",
                moving_average(eps, window),
                {
                    "units": "1",
                    "long_name": f"{window}-wave moving average of steepness",
                },
            ),
            "height_by_period_mean": (
                "wave",
                moving_average(h_sorted, window)[np.argsort(order)],
                {
                    "units": "m",
                    "long_name": f"{window}-wave moving average of height, waves ordered by period",
                },
            ),
            "height_fit": ("power", coef),
        },
        coords={"power": ("power", np.arange(coef.size)[::-1])},
    )
