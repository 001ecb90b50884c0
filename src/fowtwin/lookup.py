"""Damping lookup table (paper: "Damping Coefficient Lookup Table Interpolation", eqs 8-9,
Table 4, fig. 8).

For each sea-state block a GA searches the TMD damping ratio ζ ∈ [0, 1] that minimises the
pitch response of the simplified model on a short wave region around the block's largest
wave, with the TMD stiffness fixed by the block's wave period (K = ω_e² m, eq. 8) and
C = 2ζ√(Km) (eq. 9).

* :func:`select_wave_region` picks the region: the zero up-crossing wave of height H_max,
  x_w waves centred on it, and a ramp-in of T_ramp before them.
* :func:`block_period` gives the block's T_e (zero up-crossing T1/3 of its train).
* :func:`lookup_table` assembles Te, ζ, K and C per sea state; :func:`interpolate_zeta`
  reads ζ off the table for an estimated Te between the blocks.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from fowtwin.tmd import damping_from_ratio, stiffness_from_period
from fowtwin.waves import significant_wave_statistics, zero_upcrossing_waves

__all__ = [
    "block_period",
    "interpolate_zeta",
    "lookup_table",
    "select_wave_region",
]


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


def lookup_table(sea_states, te, zeta, *, mass):
    """K and C per sea state from its T_e and optimal ζ.

    K by :func:`fowtwin.tmd.stiffness_from_period` (eq. 8) and C by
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

    Returns
    -------
    xarray.Dataset
        ``Te`` [s], ``zeta`` [-], ``stiffness`` [N m-1], ``damping`` [N s m-1] on ``sea_state``.
    """
    te = np.asarray(te, dtype=float)
    zeta = np.asarray(zeta, dtype=float)
    k = stiffness_from_period(te, mass)
    c = damping_from_ratio(zeta, k, mass)
    return xr.Dataset(
        {
            "Te": ("sea_state", te),
            "zeta": ("sea_state", zeta),
            "stiffness": ("sea_state", k),
            "damping": ("sea_state", c),
        },
        coords={"sea_state": list(sea_states)},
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

    For each ζ of a population, the three TMDs get K from the block's T_e
    (:func:`fowtwin.tmd.stiffness_from_period`, eq. 8) and C from ζ
    (:func:`fowtwin.tmd.damping_from_ratio`, eq. 9); the simplified model runs the selected
    region (ramp-in included) and the fitness is the standard deviation of the chosen channel
    after the ramp (PtfmPitch by default; a weighted sum of several channels' standard
    deviations if ``weights`` names more than one).

    Parameters
    ----------
    elevation : xarray.DataArray
        The region's wave elevation, time from 0 at the region start. [m]
    analysis_start : float
        Time within the region from which the response is scored. [s]
    te : float
        Block period T_e. [s]
    mass : float
        TMD mass. [kg]
    simulate : callable
        ``simulate(elevation, stiffness (P, 3), damping (P, 3)) -> Dataset`` with channels
        on (``case``, ``time``): an engine's ``simulate_constant`` with the time step,
        fidelity and channels bound (see :func:`ga_evaluator`).
    weights : Mapping
        Channel -> weight of its standard deviation. [channel unit]^-1
    """

    def __init__(self, elevation, *, analysis_start, te, mass, simulate, weights=None):
        self.elevation = elevation
        self.analysis_start = float(analysis_start)
        self.stiffness = float(stiffness_from_period(te, mass))
        self.mass = float(mass)
        self.simulate = simulate
        self.weights = dict(weights or {"PtfmPitch": 1.0})

    def __call__(self, genes):
        zeta = np.atleast_2d(np.asarray(genes, dtype=float))[:, 0]
        k = np.full((zeta.size, 3), self.stiffness)
        c = damping_from_ratio(zeta[:, None], k, self.mass)
        out = self.simulate(self.elevation, k, c)
        after = out["time"].values >= self.analysis_start
        fitness = np.zeros(zeta.size)
        for name, w in self.weights.items():
            x = out[name].transpose("case", "time").values[:, after]
            fitness += w * x.std(axis=1)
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
    engine="surrogate",
    engine_settings=None,
):
    """Evaluator factory of the lookup GA (``"fowtwin.lookup:ga_evaluator"``).

    Parameters
    ----------
    inputs : Mapping
        ``train`` (the block's wave train) and the engine's file inputs (for the surrogate,
        ``model``: ``results/model/surrogate.nc``), which are passed to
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

    train = read_dataset(inputs["train"], required=["Wave1Elev"])
    eta, t = train["Wave1Elev"].values, train["time"].values
    region = select_wave_region(eta, t, n_waves=n_waves, ramp_s=ramp_s)
    te = block_period(eta, t)
    elevation = region_elevation(train, region)
    channels = sorted(set(weights or {"PtfmPitch": 1.0}))
    files = {k: v for k, v in inputs.items() if k != "train"}
    sim = get_engine(engine, **dict(engine_settings or {}), **files)

    def simulate(elev, k, c):
        return sim.simulate_constant(
            elev, k, c, dt=dt, fidelity=fidelity, channels=channels
        )

    objective = PitchObjective(
        elevation,
        analysis_start=region["analysis_start"] - region["start"],
        te=te,
        mass=mass,
        simulate=simulate,
        weights=weights,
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


def build_lookup(best, trains, *, mass):
    """The lookup table from the GA results and block trains of every sea state.

    Parameters
    ----------
    best : Mapping
        Sea-state name -> GA result dataset (``best.nc``: ``ga_best_genes`` on ``gene``).
    trains : Mapping
        Sea-state name -> block train dataset (``Wave1Elev`` on ``time``).
    mass : float
        TMD mass. [kg]

    Returns
    -------
    xarray.Dataset
        :func:`lookup_table` plus ``fitness`` (the GA's best objective) per sea state.
    """
    names = list(best)
    te = [
        block_period(trains[s]["Wave1Elev"].values, trains[s]["time"].values)
        for s in names
    ]
    zeta = [float(best[s]["ga_best_genes"].sel(gene="zeta")) for s in names]
    table = lookup_table(names, te, zeta, mass=mass)
    table["fitness"] = (
        "sea_state",
        [float(best[s]["ga_best_fitness"]) for s in names],
        {
            "units": "1",
            "long_name": "best lookup-GA objective (std of the scored channels)",
        },
    )
    return table
