"""Damping lookup table (paper: "Damping Coefficient Lookup Table Interpolation", eqs 8-9,
Table 4, fig. 8).

For each sea-state block a GA searches the TMD damping ratio ζ (within ``lookup.zeta_bounds``,
the paper's [0, 1] by default: a design policy, not a limit of the engines) that minimises the
pitch response of the simplified model on a short wave region around the block's largest
wave, with the TMD stiffness the schedules will command for the block's wave period
(:func:`commanded_stiffness`: eq. 8 through the configured calibration, eq. 10) and
C = 2ζ√(Km) (eq. 9). With a stroke limit the fitness is penalised by the predicted
probability of a stroke past it (:func:`stroke_penalty`).

* :func:`select_wave_region` picks the region: the zero up-crossing wave of height H_max,
  x_w waves centred on it, and a ramp-in of T_ramp before them.
* :func:`block_period` gives the block's T_e (zero up-crossing T1/3 of its train).
* :func:`lookup_table` assembles Te, ζ, K and C per sea state (K and C per TMD, as
  commanded); :func:`interpolate_zeta` reads ζ off the table for an estimated Te between the
  blocks; :func:`landscape` gathers the ζ and fitness the GA evaluated (its checkpoints'
  populations), to show how flat each optimum is.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from fowtwin.control_cost import exceedance_probability
from fowtwin.engines import TMDS
from fowtwin.tmd import damping_from_ratio, stiffness_command
from fowtwin.waves import significant_wave_statistics, zero_upcrossing_waves

__all__ = [
    "block_period",
    "commanded_stiffness",
    "interpolate_zeta",
    "landscape",
    "lookup_table",
    "select_wave_region",
    "stroke_penalty",
    "table4",
]

#: Stroke channels of the TMDs (scored for the stroke penalty).
STROKE_CHANNELS = tuple(f"SStC{n}_ZQ" for n in TMDS)


def commanded_stiffness(period, calibration):
    """Stiffness each TMD is commanded for wave periods T_e: k_i = (f0 / a_i)^(1/b_i) at
    f0 = 1/T_e (eq. 10 inverted by :func:`fowtwin.tmd.stiffness_command`; eq. 8 with the
    ideal calibration).

    The one place both the lookup GA and the schedules turn a period into a K command, so
    Table 4's C and the schedules' C agree.

    Parameters
    ----------
    period : array-like, shape (n,)
        Tuned wave periods T_e. [s]
    calibration : Mapping
        ``a`` and ``b``, one per TMD or one for all (:func:`fowtwin.tmd.calibrated_frequency`).

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        K of TMDs 1..3. [N m-1]

    Raises
    ------
    ValueError
        If a period or a coefficient is not positive and finite.
    """
    te = np.atleast_1d(np.asarray(period, dtype=float))
    if not np.all(np.isfinite(te)) or np.any(te <= 0):
        raise ValueError(f"periods must be positive and finite [s], got {period!r}")
    a, b = (
        np.broadcast_to(np.asarray(calibration[key], dtype=float), len(TMDS))
        for key in ("a", "b")
    )
    return stiffness_command(1.0 / te, a, b)


def stroke_penalty(stroke_std, *, limit, exceedance):
    """Penalty factor of the lookup fitness for the predicted stroke of a damping ratio.

    The stroke of a linear TMD in a Gaussian sea is Gaussian with the standard deviation
    σ the simulation predicts, so P(|x| > L) = erfc(L / (√2 σ))
    (:func:`fowtwin.control_cost.exceedance_probability`). A design may exceed the limit
    with at most the probability ``exceedance``; beyond it the fitness is multiplied by
    ``P / exceedance`` (a design twice as likely to hit the stops scores twice as bad):

        factor = max(1, P(|x| > L) / exceedance)

    Parameters
    ----------
    stroke_std : array-like
        Largest stroke standard deviation over the TMDs of each design. [m]
    limit : float
        Stroke limit L (end stops at ±L). [m]
    exceedance : float
        Allowed P(|x| > L), in (0, 1). [-]

    Returns
    -------
    numpy.ndarray
        Factor >= 1 per design. [-]

    Raises
    ------
    ValueError
        If ``exceedance`` is not in (0, 1).
    """
    if not 0 < exceedance < 1:
        raise ValueError(f"stroke exceedance must be in (0, 1) [-], got {exceedance!r}")
    p = exceedance_probability(stroke_std, limit)
    return np.maximum(1.0, p / exceedance)


def select_wave_region(elevation, time, *, n_waves, ramp_s):
    """The wave region of the lookup GA: x_w zero up-crossing waves around H_max plus a ramp.

    The study writes the region as H_max − x_w/2 − T_ramp < t < H_max + x_w/2, with x_w a
    number of waves ("the number of waves ... is kept the same (not necessarily the same
    duration)"). Our reading: take the zero up-crossing wave of largest height, the
    ⌊x_w/2⌋ waves before it and the waves after it up to x_w waves in all (the window is
    shifted, not shortened, where the record ends); the analysed part runs from the first of
    these waves' start crossing to the last one's end crossing, and the simulation starts
    T_ramp earlier (clipped at the record start) so transients die out before the analysis.

    Parameters
    ----------
    elevation : array-like, shape (n,)
        Wave elevation of the block. [m]
    time : array-like, shape (n,)
        Sample times. [s]
    n_waves : int
        x_w, number of waves analysed. [-]
    ramp_s : float
        T_ramp, simulated time before the analysed waves. [s]

    Returns
    -------
    dict
        ``start`` (simulation start), ``analysis_start``, ``end`` [s], ``hmax`` [m],
        ``hmax_time`` (crest time of the H_max wave) [s], ``first_wave``/``last_wave``
        (indices into the record's zero up-crossing waves) and ``n_waves``.

    Raises
    ------
    ValueError
        If the record holds fewer than ``n_waves`` complete waves.
    """
    waves = zero_upcrossing_waves(elevation, time)
    n = waves.sizes["wave"]
    if n < n_waves:
        raise ValueError(
            f"the record holds {n} complete waves, fewer than x_w = {n_waves}"
        )
    i_max = int(np.argmax(waves["height"].values))
    first = min(max(i_max - n_waves // 2, 0), n - n_waves)
    last = first + n_waves - 1
    t0 = float(np.asarray(time)[0])
    analysis_start = float(waves["start"].values[first])
    return {
        "start": max(t0, analysis_start - ramp_s),
        "analysis_start": analysis_start,
        "end": float(waves["end"].values[last]),
        "hmax": float(waves["height"].values[i_max]),
        "hmax_time": float(waves["crest_time"].values[i_max]),
        "first_wave": first,
        "last_wave": last,
        "n_waves": n_waves,
    }


def block_period(elevation, time):
    """T_e of a sea-state block: the zero up-crossing significant period T1/3. [s]

    The same statistic the detectors estimate (mean period of the highest third of waves), so
    the lookup's stiffness and the schedules' stiffness follow one definition.
    """
    w = zero_upcrossing_waves(elevation, time)
    return float(significant_wave_statistics(w["height"], w["period"])[1])


def lookup_table(sea_states, te, zeta, *, mass, calibration):
    """K and C per sea state and TMD from its T_e and optimal ζ, as the schedules command them.

    K by :func:`commanded_stiffness` (eq. 8 through the calibration, eq. 10) and C by
    :func:`fowtwin.tmd.damping_from_ratio` (eq. 9).

    Parameters
    ----------
    sea_states : sequence of str
        Block names.
    te : array-like
        T_e per block. [s]
    zeta : array-like
        Optimal damping ratio per block (Table 4). [-]
    mass : float
        TMD mass m. [kg]
    calibration : Mapping
        ``a``, ``b`` of the calibration the schedules use (``schedule.calibration``).

    Returns
    -------
    xarray.Dataset
        ``Te`` [s], ``zeta`` [-] on ``sea_state``; ``stiffness`` [N m-1] and ``damping``
        [N s m-1] on (``sea_state``, ``tmd``).
    """
    te = np.asarray(te, dtype=float)
    zeta = np.asarray(zeta, dtype=float)
    k = commanded_stiffness(te, calibration)
    c = damping_from_ratio(zeta[:, None], k, mass)
    return xr.Dataset(
        {
            "Te": ("sea_state", te),
            "zeta": ("sea_state", zeta),
            "stiffness": (("sea_state", "tmd"), k),
            "damping": (("sea_state", "tmd"), c),
        },
        coords={"sea_state": list(sea_states), "tmd": np.array(TMDS)},
        attrs={"tmd_mass_kg": float(mass)},
    )


def interpolate_zeta(te, table):
    """Damping ratio for estimated periods, interpolated linearly in T_e between the blocks.

    The lookup's optimum is a damping *ratio* per block; a schedule combines it with the
    stiffness it actually commands (:func:`fowtwin.tmd.damping_from_ratio`, eq. 9), so C
    matches the table at each block's T_e and ζ stays inside the GA's bounds in between.
    Outside the table's range the nearest block's ζ is held (no extrapolation).

    Parameters
    ----------
    te : array-like
        Estimated wave periods. [s]
    table : xarray.Dataset
        From :func:`lookup_table`.

    Returns
    -------
    numpy.ndarray
        Damping ratio. [-]
    """
    order = np.argsort(table["Te"].values)
    return np.interp(
        np.asarray(te, dtype=float),
        table["Te"].values[order],
        table["zeta"].values[order],
    )


class PitchObjective:
    """Batch fitness of TMD damping ratios on one sea-state block's wave region.

    For each ζ of a population, the three TMDs get the block's commanded K (``stiffness``,
    :func:`commanded_stiffness`) and C from ζ (:func:`fowtwin.tmd.damping_from_ratio`,
    eq. 9); the simplified model runs the selected region (ramp-in included) and the
    fitness is the standard deviation of the chosen channel after the ramp (PtfmPitch by
    default; a weighted sum of several channels' standard deviations if ``weights`` names
    more than one), times :func:`stroke_penalty` when a stroke limit is given.

    Parameters
    ----------
    elevation : xarray.DataArray
        The region's wave elevation, time from 0 at the region start. [m]
    analysis_start : float
        Time within the region from which the response is scored. [s]
    stiffness : array-like, shape (3,)
        Commanded K of TMDs 1..3 for the block. [N m-1]
    mass : float
        TMD mass. [kg]
    simulate : callable
        ``simulate(elevation, stiffness (P, 3), damping (P, 3), channels) -> Dataset`` with
        channels on (``case``, ``time``): an engine's ``simulate_constant`` with the time
        step and fidelity bound (see :func:`ga_evaluator`).
    weights : Mapping
        Channel -> weight of its standard deviation. [channel unit]^-1
    stroke_limit : float, optional
        Stroke limit L (end stops at ±L) [m]; None = no stroke penalty.
    stroke_exceedance : float
        Allowed P(|x| > L) of :func:`stroke_penalty`. [-]
    """

    def __init__(
        self,
        elevation,
        *,
        analysis_start,
        stiffness,
        mass,
        simulate,
        weights=None,
        stroke_limit=None,
        stroke_exceedance=1e-3,
    ):
        self.elevation = elevation
        self.analysis_start = float(analysis_start)
        self.stiffness = np.broadcast_to(np.asarray(stiffness, float), len(TMDS))
        self.mass = float(mass)
        self.simulate = simulate
        self.weights = dict(weights or {"PtfmPitch": 1.0})
        self.stroke_limit = None if stroke_limit is None else float(stroke_limit)
        self.stroke_exceedance = float(stroke_exceedance)

    def __call__(self, genes):
        zeta = np.atleast_2d(np.asarray(genes, dtype=float))[:, 0]
        k = np.broadcast_to(self.stiffness, (zeta.size, len(TMDS))).copy()
        c = damping_from_ratio(zeta[:, None], k, self.mass)
        channels = sorted(set(self.weights))
        if self.stroke_limit is not None:
            channels = sorted(set(channels) | set(STROKE_CHANNELS))
        out = self.simulate(self.elevation, k, c, channels)
        after = out["time"].values >= self.analysis_start
        fitness = np.zeros(zeta.size)
        for name, w in self.weights.items():
            x = out[name].transpose("case", "time").values[:, after]
            fitness += w * x.std(axis=1)
        if self.stroke_limit is not None:
            std = np.max(
                [
                    out[n].transpose("case", "time").values[:, after].std(axis=1)
                    for n in STROKE_CHANNELS
                ],
                axis=0,
            )
            fitness *= stroke_penalty(
                std, limit=self.stroke_limit, exceedance=self.stroke_exceedance
            )
        return fitness


def region_elevation(train, region):
    """The region's elevation as a record starting at time 0 (for an engine case). [m]"""
    t = train["time"].values
    sel = (t >= region["start"] - 1e-9) & (t <= region["end"] + 1e-9)
    eta = train["Wave1Elev"].values[sel]
    dt = float(t[1] - t[0])
    return xr.DataArray(
        eta, coords={"time": np.arange(eta.size) * dt}, dims="time", name="Wave1Elev"
    )


def ga_evaluator(
    inputs,
    *,
    sea_state,
    n_waves,
    ramp_s,
    mass,
    dt,
    fidelity="simplified",
    weights=None,
    stroke_limit=None,
    stroke_exceedance=1e-3,
    engine="surrogate",
    engine_settings=None,
):
    """Evaluator factory of the lookup GA (``"fowtwin.lookup:ga_evaluator"``).

    Parameters
    ----------
    inputs : Mapping
        ``train`` (the block's wave train), optionally ``calibration`` (the characterization's
        ``tmd_sid.nc``; absent = the ideal calibration, eq. 8) and the engine's file inputs
        (for the surrogate, ``model``: ``results/model/surrogate.nc``), which are passed to
        :func:`fowtwin.engines.get_engine` as settings.
    sea_state : str
        Block name (the problem's label; not used by the evaluation).
    n_waves, ramp_s
        x_w and T_ramp of :func:`select_wave_region`.
    mass : float
        TMD mass. [kg]
    dt : float
        Engine time step. [s]
    fidelity : {"simplified", "full"}
        Model fidelity (the study uses its simplified model for the lookup).
    weights : Mapping, optional
        Channel weights of the fitness (default PtfmPitch only).
    stroke_limit, stroke_exceedance : float, optional
        Stroke penalty of :class:`PitchObjective` ([m], [-]); None = no penalty.
    engine : {"surrogate", "openfast"}
        The resolved engine; a population is one ``simulate_constant`` call (the surrogate
        solves it in one batch, OpenFAST runs a case per individual).
    engine_settings : Mapping, optional
        The engine's settings other than file inputs (see :func:`fowtwin.engines.get_engine`).

    Returns
    -------
    PitchObjective
        With ``provenance``: the ``engine`` and its ``engine_version`` (recorded in the GA
        files).
    """
    from fowtwin.engines import get_engine
    from fowtwin.io import read_dataset
    from fowtwin.schedule import read_calibration
    from fowtwin.tmd import ideal_calibration

    train = read_dataset(inputs["train"], required=["Wave1Elev"])
    eta, t = train["Wave1Elev"].values, train["time"].values
    region = select_wave_region(eta, t, n_waves=n_waves, ramp_s=ramp_s)
    te = block_period(eta, t)
    cal = (
        read_calibration(inputs["calibration"])
        if "calibration" in inputs
        else ideal_calibration(mass)
    )
    elevation = region_elevation(train, region)
    files = {k: v for k, v in inputs.items() if k not in ("train", "calibration")}
    sim = get_engine(engine, **dict(engine_settings or {}), **files)

    def simulate(elev, k, c, channels):
        return sim.simulate_constant(
            elev, k, c, dt=dt, fidelity=fidelity, channels=channels
        )

    objective = PitchObjective(
        elevation,
        analysis_start=region["analysis_start"] - region["start"],
        stiffness=commanded_stiffness([te], cal)[0],
        mass=mass,
        simulate=simulate,
        weights=weights,
        stroke_limit=stroke_limit,
        stroke_exceedance=stroke_exceedance,
    )
    objective.provenance = {"engine": sim.name, "engine_version": str(sim.version)}
    return objective


def region_dataset(train, region, *, sea_state):
    """The block train with the lookup region marked (fig. 8).

    Returns
    -------
    xarray.Dataset
        ``Wave1Elev`` on ``time`` and the region bounds and H_max as scalar attrs-bearing
        variables ``region_start``, ``analysis_start``, ``region_end`` [s], ``Hmax`` [m].
    """
    ds = train[["Wave1Elev"]].copy()
    ds["region_start"] = (
        (),
        region["start"],
        {"units": "s", "long_name": "start of the simulated region (ramp included)"},
    )
    ds["analysis_start"] = (
        (),
        region["analysis_start"],
        {"units": "s", "long_name": "start of the x_w analysed waves"},
    )
    ds["region_end"] = (
        (),
        region["end"],
        {"units": "s", "long_name": "end of the x_w analysed waves"},
    )
    ds["Hmax"] = ((), region["hmax"])
    ds["hmax_time"] = (
        (),
        region["hmax_time"],
        {"units": "s", "long_name": "crest time of the largest wave"},
    )
    ds.attrs.update(sea_state=sea_state, n_waves=region["n_waves"])
    return ds


def build_lookup(best, trains, *, mass, calibration, checkpoints=None):
    """The lookup table from the GA results and block trains of every sea state.

    Parameters
    ----------
    best : Mapping
        Sea-state name -> GA result dataset (``best.nc``: ``ga_best_genes`` on ``gene``).
    trains : Mapping
        Sea-state name -> block train dataset (``Wave1Elev`` on ``time``).
    mass : float
        TMD mass. [kg]
    calibration : Mapping
        ``a``, ``b`` of the schedules' calibration (see :func:`lookup_table`).
    checkpoints : Mapping, optional
        Sea-state name -> list of the GA chain's checkpoint datasets, for :func:`landscape`.

    Returns
    -------
    xarray.Dataset
        :func:`lookup_table` plus ``fitness`` (the GA's best objective) per sea state, and
        with ``checkpoints`` the landscape ``landscape_zeta``, ``landscape_fitness`` on
        (``sea_state``, ``evaluation``).
    """
    names = list(best)
    te = [
        block_period(trains[s]["Wave1Elev"].values, trains[s]["time"].values)
        for s in names
    ]
    zeta = [float(best[s]["ga_best_genes"].sel(gene="zeta")) for s in names]
    table = lookup_table(names, te, zeta, mass=mass, calibration=calibration)
    table["fitness"] = (
        "sea_state",
        [float(best[s]["ga_best_fitness"]) for s in names],
        {
            "units": "1",
            "long_name": "best lookup-GA objective (std of the scored channels)",
        },
    )
    if checkpoints is not None:
        table = table.merge(landscape({s: checkpoints[s] for s in names}))
    return table


def landscape(checkpoints):
    """The ζ and fitness the lookup GA evaluated, per sea state (its fitness landscape).

    Every distinct individual of the stored populations of a chain (the random initial
    population and each checkpoint's survivors), sorted by ζ; padded with NaN to the
    longest sea state.

    Parameters
    ----------
    checkpoints : Mapping
        Sea-state name -> sequence of GA checkpoint datasets (``ga_population`` on
        (``individual``, ``gene``), ``ga_fitness`` on ``individual``).

    Returns
    -------
    xarray.Dataset
        ``landscape_zeta`` [-] and ``landscape_fitness`` [-] on (``sea_state``,
        ``evaluation``).
    """
    pts = {}
    for ss, dss in checkpoints.items():
        z = np.concatenate([d["ga_population"].sel(gene="zeta").values for d in dss])
        f = np.concatenate([d["ga_fitness"].values for d in dss])
        z, idx = np.unique(z, return_index=True)
        pts[ss] = (z, f[idx])
    n = max(z.size for z, _ in pts.values())

    def pad(v):
        return np.concatenate([v, np.full(n - v.size, np.nan)])

    return xr.Dataset(
        {
            "landscape_zeta": (
                ("sea_state", "evaluation"),
                np.stack([pad(z) for z, _ in pts.values()]),
            ),
            "landscape_fitness": (
                ("sea_state", "evaluation"),
                np.stack([pad(f) for _, f in pts.values()]),
            ),
        },
        coords={"sea_state": list(pts), "evaluation": np.arange(n)},
    )


def table4(table):
    """Table 4 as a table: per sea state T_e, ζ, the commanded K and C of each TMD, the best
    fitness and how flat the GA's landscape is.

    Parameters
    ----------
    table : xarray.Dataset
        From :func:`build_lookup` (with the landscape).

    Returns
    -------
    pandas.DataFrame
        ``sea_state``, ``Te`` [s], ``zeta`` [-], ``stiffness_tmd{n}`` [N m-1],
        ``damping_tmd{n}`` [N s m-1], ``fitness`` [-] and, with a landscape,
        ``landscape_range_pct``: 100 (max - min) / min of the evaluated fitness [%].
    """
    import pandas as pd

    df = pd.DataFrame({"sea_state": list(table["sea_state"].values)})
    df["Te"] = table["Te"].values
    df["zeta"] = table["zeta"].values
    for var in ("stiffness", "damping"):
        for n in table["tmd"].values:
            df[f"{var}_tmd{n}"] = table[var].sel(tmd=n).values
    df["fitness"] = table["fitness"].values
    if "landscape_fitness" in table:
        f = table["landscape_fitness"].values
        lo, hi = np.nanmin(f, axis=1), np.nanmax(f, axis=1)
        df["landscape_range_pct"] = 100.0 * (hi - lo) / lo
    return df
