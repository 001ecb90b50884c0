"""FSSC on the real forecast (fowtwin.forecast.fssc): the forecast record of a test, the dswp
future waves, causality, the cut to the predictable zone, measured probe records."""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from fowtwin import io, lookup, schedule, tmd
from fowtwin.detection import DetectionObjective, detect, evaluation_instants
from fowtwin.errors import DatasetError
from fowtwin.forecast import group_velocity, probe_test_train
from fowtwin.forecast.fssc import (
    DswpForecast,
    block_bands,
    forecast_record,
    record_predictor,
)
from fowtwin.postpro import comparisons
from fowtwin.waves import test_train as hull_test_train
from fowtwin.waves import zero_upcrossing_waves
from fowtwin.workflow.forecast import read_probe_record, write_probe

CONFIG = yaml.safe_load(
    (Path(__file__).parents[1] / "config" / "config.yaml").read_text(encoding="utf-8")
)
SEA_STATES = CONFIG["sea_states"]
DEPTH = 200.0
DT = 0.5
SYNTH = {"dt": DT, "n_components": 150}
SEQ, BLOCK, RAMP, SEED = ["SS1", "SS4"], 600.0, 30.0, 11
PREDICTOR = {"window_s": 300.0, "regularisation": 1e-3, "fallback": "nan"}
L = 600.0
MASS = 686000.0
FSSC = {"P1": 300.0, "P2": 0.5, "P3": 60.0, "P4": 2.0}


def _hull():
    return hull_test_train(
        SEA_STATES, SEQ, BLOCK, ramp_s=RAMP, seed=SEED, dt=DT, n_components=150
    )


def _probe(noise=0.0, rng=None, distance_m=L):
    return probe_test_train(
        SEA_STATES,
        SEQ,
        BLOCK,
        ramp_s=RAMP,
        seed=SEED,
        dt=DT,
        distance_m=distance_m,
        depth_m=DEPTH,
        noise_fraction=noise,
        rng=rng,
        n_components=150,
    )


def _record(train, probe, horizon_s=120.0):
    bands = block_bands(SEA_STATES, SEQ, seed=SEED, **SYNTH)
    horizon = DT * np.arange(1, int(horizon_s / DT) + 1)
    pred = record_predictor(
        bands,
        SEA_STATES,
        distance_m=L,
        depth_m=DEPTH,
        dt=DT,
        predictor=PREDICTOR,
        horizon=horizon,
    )
    instants = evaluation_instants(train["time"].values, 30.0)
    return forecast_record(pred, probe, train, instants, horizon, bands), instants


@pytest.fixture(scope="module")
def case():
    train = _hull()
    probe = _probe()
    fc, instants = _record(train, probe)
    return train, probe, fc, instants


def _detect_dswp(train, fc, instants):
    waves = zero_upcrossing_waves(train["Wave1Elev"].values, train["time"].values)
    source = DswpForecast(fc, train["time"].values, train["Wave1Elev"].values)
    return detect(waves, instants, scheme="fssc", forecast=source, **FSSC), source


def test_forecast_record_is_accurate_inside_the_zone_and_cut_outside(case):
    train, _, fc, _ = case
    zone = fc.attrs["zone_min_s"], fc.attrs["zone_max_s"]
    tau = fc["horizon"].values
    inside = (tau >= max(zone[0], 0)) & (tau <= zone[1])
    # the acceptance bound of the DSWP: <= 10 % normalised RMS inside the zone, per block
    assert np.nanmax(fc["block_nrms_error"].values[:, inside]) <= 0.10
    # over the whole test, ramps included (the probe's ramp model is first order)
    assert np.nanmax(fc["forecast_nrms_error"].values[inside]) <= 0.12
    assert np.isnan(fc["forecast_elevation"].values[:, ~inside]).all()
    assert not fc["forecast_valid"].values[:, ~inside].any()
    # the uncut diagnostic grows beyond the zone in every block
    raw = fc["block_nrms_error"].values
    far = tau > 2 * zone[1]
    assert (np.nanmean(raw[:, far], 1) > 2 * np.nanmax(raw[:, inside], 1)).all()
    # each block's own zone contains the predictor's (union band: the most restrictive)
    assert (fc["zone_max"].values >= zone[1] - 1e-9).all()


def test_perfect_record_gives_the_designed_fssc(case):
    """A forecast record equal to the true hull elevation reproduces the designed FSSC."""
    train, _, fc, instants = case
    eta = train["Wave1Elev"].values - train["Wave1Elev"].values.mean()
    train = train.assign(Wave1Elev=("time", eta))
    t = fc["issue_time"].values[:, None] + fc["horizon"].values[None, :]
    perfect = fc.assign(
        forecast_elevation=(
            fc["forecast_elevation"].dims,
            np.interp(t, train["time"].values, eta),
        ),
        forecast_valid=(fc["forecast_valid"].dims, np.ones(t.shape, np.int8)),
    )
    waves = zero_upcrossing_waves(eta, train["time"].values)
    src = DswpForecast(perfect, train["time"].values, eta)
    real = detect(waves, instants, scheme="fssc", forecast=src, **FSSC)
    designed = detect(waves, instants, scheme="fssc", **FSSC)
    for v in ("Hs_detected", "Te_detected"):
        np.testing.assert_allclose(real[v].values, designed[v].values, rtol=1e-9)


def test_future_waves_stay_inside_the_valid_horizon(case):
    train, _, fc, instants = case
    waves = zero_upcrossing_waves(train["Wave1Elev"].values, train["time"].values)
    src = DswpForecast(fc, train["time"].values, train["Wave1Elev"].values)
    fw = src(waves, instants)
    end = fw["end"].values
    lim = (instants + src.valid_horizon)[:, None]
    assert (np.nan_to_num(end, nan=-np.inf) <= lim + 1e-9).all()
    assert (np.nan_to_num(end, nan=np.inf) > instants[:, None]).all()
    # before the probe window is full there is no forecast (flagged 0)
    early = instants < PREDICTOR["window_s"]
    assert (src.valid_horizon[early] == 0).all() and np.isnan(end[early]).all()
    late = ~early
    np.testing.assert_allclose(
        src.valid_horizon[late], np.floor(fc.attrs["zone_max_s"] / DT) * DT, atol=DT
    )


def test_mismatched_instants_are_rejected(case):
    train, _, fc, instants = case
    src = DswpForecast(fc, train["time"].values, train["Wave1Elev"].values)
    with pytest.raises(ValueError, match="issue times do not match"):
        src(None, instants[:-1] + 7.0)


def test_causality_probe_after_t_changes_nothing_at_or_before_t(case):
    """Changing probe samples after t leaves detector and schedule at or before t alone."""
    train, probe, fc, instants = case
    t_star = 720.0
    late = probe["time"].values > t_star
    rng = np.random.default_rng(5)
    eta = probe["probe_elevation"].values.copy()
    eta[late] += rng.normal(0, 2.0, late.sum())
    changed = probe.assign(probe_elevation=("time", eta))
    fc2, _ = _record(train, changed)
    table = lookup.lookup_table(
        ["SS1", "SS2", "SS3", "SS4"],
        [8.0, 10.5, 11.5, 13.0],
        [0.05, 0.3, 0.8, 0.5],
        mass=MASS,
        calibration=tmd.ideal_calibration(MASS),
    )
    out = []
    for f in (fc, fc2):
        det, _ = _detect_dswp(train, f, instants)
        sched = schedule.controller_schedule(
            "fssc_dswp",
            table,
            calibration=tmd.ideal_calibration(MASS),
            mass=MASS,
            detection=det,
            passive_sea_state="SS2",
        )
        out.append((det, sched))
    (d1, s1), (d2, s2) = out
    before = instants <= t_star
    for v in ("Hs_detected", "Te_detected", "n_waves_window"):
        np.testing.assert_array_equal(d1[v].values[before], d2[v].values[before])
    sb = s1["time"].values <= t_star
    np.testing.assert_array_equal(
        s1["stiffness"].values[sb], s2["stiffness"].values[sb]
    )
    np.testing.assert_array_equal(s1["damping"].values[sb], s2["damping"].values[sb])
    # the change is real: later estimates differ
    assert not np.array_equal(
        d1["Te_detected"].values[~before], d2["Te_detected"].values[~before]
    )


def test_fixed_p3_equals_the_p3_gene(case):
    train, _, fc, _ = case
    kw = dict(update_interval=30.0, past_max=600.0, future_max=60.0)
    genes = DetectionObjective(
        train, scheme="fssc", gene_names=["P1", "P2", "P3", "P4"], **kw
    )
    fixed = DetectionObjective(
        train, scheme="fssc", gene_names=["P1", "P2", "P4"], fixed={"P3": 60.0}, **kw
    )
    rows = np.array([[300.0, 0.4, 2.0], [500.0, 0.7, 3.5]])
    full = np.insert(rows, 2, 60.0, axis=1)
    np.testing.assert_array_equal(fixed(rows), genes(full))
    with pytest.raises(ValueError, match="needs genes"):
        DetectionObjective(train, scheme="fssc", gene_names=["P1", "P2", "P4"], **kw)


def test_comparisons_are_generic_over_schemes():
    names = [n for n, _, _ in comparisons(["locked", "cssc", "fssc", "fssc_dswp"])]
    assert names == [
        "cssc/locked",
        "fssc/locked",
        "fssc_dswp/locked",
        "fssc/cssc",
        "fssc_dswp/cssc",
    ]
    assert [n for n, _, _ in comparisons(["cssc", "pssc"])] == []


# --- probe records (virtual and measured) ---------------------------------------------------


def _model(tmp_path, depth=DEPTH):
    path = tmp_path / "model.nc"
    io.write_dataset(xr.Dataset({"water_depth": ((), depth)}), path)
    return path


def _write_probe(tmp_path, name, noise, seed):
    out = tmp_path / f"{name}.nc"
    write_probe(
        out,
        test="t",
        spec={"sequence": SEQ, "block_s": BLOCK, "ramp_s": RAMP, "seed": SEED},
        sea_states=SEA_STATES,
        synthesis=SYNTH,
        model=_model(tmp_path),
        probe={"distance_m": L, "dt": DT, "noise_fraction": noise, "seed": seed},
    )
    return io.read_dataset(out)


def test_probe_record_is_deterministic_for_config_and_seed(tmp_path):
    a = _write_probe(tmp_path, "a", 0.05, 3)
    b = _write_probe(tmp_path, "b", 0.05, 3)
    c = _write_probe(tmp_path, "c", 0.05, 4)
    np.testing.assert_array_equal(a["probe_elevation"], b["probe_elevation"])
    assert not np.array_equal(a["probe_elevation"], c["probe_elevation"])
    assert a.attrs["water_depth_m"] == DEPTH and a.attrs["probe_source"] == "virtual"


def test_probe_at_zero_distance_is_the_hull_train():
    hull = _hull()
    probe = _probe(distance_m=0.0)
    np.testing.assert_array_equal(
        probe["probe_elevation"].values, hull["Wave1Elev"].values
    )


def _measured(tmp_path, t, eta, name="m.nc"):
    path = tmp_path / name
    xr.Dataset({"probe_elevation": ("time", eta)}, coords={"time": t}).to_netcdf(path)
    return path


def test_measured_probe_record_is_read_and_checked(tmp_path):
    t = np.arange(0.0, 100.01, 0.5)
    good = _measured(tmp_path, t, np.sin(t))
    ds = read_probe_record(good, dt=0.5, start=0.0, end=100.0)
    np.testing.assert_array_equal(ds["probe_elevation"].values, np.sin(t))
    with pytest.raises(DatasetError, match="time step must be uniform"):
        read_probe_record(good, dt=0.1, start=0.0, end=100.0)
    with pytest.raises(DatasetError, match="the test needs"):
        read_probe_record(good, dt=0.5, start=0.0, end=200.0)
    bad = np.sin(t)
    bad[3] = np.nan
    with pytest.raises(DatasetError, match="non-finite"):
        read_probe_record(
            _measured(tmp_path, t, bad, "nan.nc"), dt=0.5, start=0, end=100
        )
    other = tmp_path / "other.nc"
    xr.Dataset({"eta": ("time", np.sin(t))}, coords={"time": t}).to_netcdf(other)
    with pytest.raises(DatasetError, match="probe_elevation"):
        read_probe_record(other, dt=0.5, start=0.0, end=100.0)


# --- value of the forecast --------------------------------------------------------------------


def test_forecast_value_table_averages_table7_and_the_gain_kept():
    from fowtwin.forecast.value import forecast_value_table

    comps = ["cssc/fixed", "fssc/cssc", "fssc_dswp/cssc"]
    d, p3 = [1000.0, 2200.0], [40.0, 120.0]
    data = np.ones((2, 2, 3, 2, 2))
    data[:, :, 1] = 0.9  # perfect: 10 % better than CSSC everywhere
    data[0, :, 2] = 0.98  # real at 1000 m keeps 20 % of it, at 2200 m 80 %
    data[1, :, 2] = [[0.9, 0.94], [0.92, 0.92]]  # mean 0.92
    sweep = xr.Dataset(
        {
            "weighted_ratio": (
                ("distance_m", "P3", "comparison", "dof", "sea_state"),
                data,
            )
        },
        coords={"distance_m": d, "P3": p3, "comparison": comps},
    )
    t = forecast_value_table(sweep)
    assert len(t) == 8 and set(t["forecast"]) == {"designed", "dswp"}
    real = t[t["forecast"] == "dswp"].set_index(["distance_m", "P3"])
    np.testing.assert_allclose(real.loc[(1000.0, 40.0), "ratio"], 0.98)
    np.testing.assert_allclose(real.loc[(1000.0, 40.0), "gain_kept"], 0.2)
    np.testing.assert_allclose(real.loc[(2200.0, 120.0), "gain_kept"], 0.8)
    assert t[t["forecast"] == "designed"]["gain_kept"].isna().all()
    from fowtwin.plots.forecast import fig_forecast_value

    fig = fig_forecast_value(t)
    assert len(fig.axes) == 2 and len(fig.axes[0].lines) >= 3


def test_automatic_window_is_the_shortest_with_a_nowcast():
    bands = block_bands(SEA_STATES, SEQ, seed=SEED, **SYNTH)
    pred = record_predictor(
        bands,
        SEA_STATES,
        distance_m=L,
        depth_m=DEPTH,
        dt=DT,
        predictor={**PREDICTOR, "window_s": None},
        horizon=[DT],
    )
    # T = L / c_g,min rounded up to 10 s: the zone starts at (or just before) the nowcast
    assert -10.0 - DT <= pred.zone[0] <= 0.0
    assert pred.zone[1] == pytest.approx(
        L / float(group_velocity(min(b[0] for b in bands.values()), DEPTH))
    )
