"""Tests of fowtwin.forecast: dispersion, virtual probe and linear DSWP (issue #14)."""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from scipy.optimize import brentq
from scipy.signal import hilbert

from fowtwin import io
from fowtwin.constants import GRAVITY as G
from fowtwin.forecast import (
    DEFAULT_DISTANCE_M,
    DEFAULT_WINDOW_S,
    LinearWavePredictor,
    forecast_error,
    group_velocity,
    phase_velocity,
    predict_record,
    predictable_zone,
    probe_elevation,
    probe_test_train,
    significant_band,
    wavenumber,
)
from fowtwin.waves import sea_state_train, synthesis_components, synthesize
from fowtwin.waves import test_train as hull_test_train

CONFIG = yaml.safe_load(
    (Path(__file__).parents[1] / "config" / "config.yaml").read_text(encoding="utf-8")
)
SEA_STATES = CONFIG["sea_states"]
DEPTH = 200.0  # the deck's water_depth [m]


def _k_brentq(f, h):
    """Independent solve of ω² = g k tanh(k h) by bracketing root search."""
    w2 = (2 * np.pi * f) ** 2
    return brentq(lambda k: G * k * np.tanh(k * h) - w2, 1e-12, 10.0 * w2 / G + 10.0)


def _components(f, a=1.0, phase=0.3):
    f = np.atleast_1d(np.asarray(f, dtype=float))
    return xr.Dataset(
        {
            "component_frequency": ("component", f),
            "component_amplitude": ("component", np.full(f.size, a)),
            "component_phase": ("component", np.full(f.size, phase)),
        }
    )


# --- dispersion ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("f", "h"), [(0.01, 5.0), (0.05, 200.0), (0.1, 200.0), (0.3, 50.0), (0.5, 1e4)]
)
def test_wavenumber_matches_brentq(f, h):
    assert wavenumber(f, h) == pytest.approx(_k_brentq(f, h), rel=1e-12)


def test_wavenumber_deep_and_shallow_limits():
    f = np.array([0.2, 0.3, 0.5])
    assert np.allclose(wavenumber(f, 1e4), (2 * np.pi * f) ** 2 / G, rtol=1e-12)
    assert np.allclose(wavenumber(f, np.inf), (2 * np.pi * f) ** 2 / G, rtol=1e-15)
    h, fs = 2.0, np.array([0.002, 0.005])  # k h < 0.03: k = ω/sqrt(g h) (1 + (kh)²/6)
    assert np.allclose(wavenumber(fs, h), 2 * np.pi * fs / np.sqrt(G * h), rtol=2e-4)


def test_velocities_limits_and_derivative():
    f = np.array([0.2, 0.4])
    assert np.allclose(phase_velocity(f, np.inf), G / (2 * np.pi * f), rtol=1e-14)
    assert np.allclose(group_velocity(f, np.inf), G / (4 * np.pi * f), rtol=1e-14)
    assert phase_velocity(0.0, 10.0) == pytest.approx(np.sqrt(G * 10.0))
    assert group_velocity(0.001, 10.0) == pytest.approx(np.sqrt(G * 10.0), rel=1e-4)
    # c_g = dω/dk by a centred difference of the independent solve
    for fi in (0.05, 0.08, 0.15):
        df = 1e-6
        dk = _k_brentq(fi + df, DEPTH) - _k_brentq(fi - df, DEPTH)
        assert group_velocity(fi, DEPTH) == pytest.approx(
            2 * np.pi * 2 * df / dk, rel=1e-6
        )


def test_dispersion_keeps_dataarray():
    f = xr.DataArray([0.05, 0.1], dims="frequency", coords={"frequency": [0.05, 0.1]})
    k = wavenumber(f, DEPTH)
    assert isinstance(k, xr.DataArray) and k.attrs["units"] == "rad m-1"
    assert np.array_equal(k.values, wavenumber(f.values, DEPTH))


@pytest.mark.parametrize(("f", "h"), [(-0.1, 10.0), (np.nan, 10.0), (0.1, 0.0)])
def test_dispersion_rejects_bad_input(f, h):
    with pytest.raises(ValueError, match="frequency|depth"):
        wavenumber(f, h)


# --- probe ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("f", "h", "c_ref"),
    [
        (0.2, 1e4, lambda f, h: G / (2 * np.pi * f)),  # deep water
        (0.002, 2.0, lambda f, h: np.sqrt(G * h)),  # shallow water
        (0.07, DEPTH, lambda f, h: 2 * np.pi * f / _k_brentq(f, h)),  # direct solve
    ],
)
def test_single_component_travels_at_phase_speed(f, h, c_ref):
    comps = _components(f)
    L = 750.0
    t = np.linspace(0.0, 100.0, 1001)
    probe = probe_elevation(comps, t, distance_m=L, depth_m=h).values
    expected = np.cos(2 * np.pi * f * (t + L / c_ref(f, h)) + 0.3)
    tol = 1e-3 if h == 2.0 else 1e-8  # shallow limit is first order in (k h)²
    assert np.max(np.abs(probe - expected)) < tol


def test_narrow_band_group_travels_at_group_speed():
    f0, df = 0.08, 0.002
    comps = _components([f0 - df / 2, f0 + df / 2], phase=0.0)
    L = 3000.0
    t = np.arange(-400.0, 400.0, 0.05)
    hull = np.abs(hilbert(probe_elevation(comps, t, distance_m=0.0, depth_m=DEPTH)))
    probe = np.abs(hilbert(probe_elevation(comps, t, distance_m=L, depth_m=DEPTH)))
    inner = np.abs(t) < 200  # the group maximum at the hull is at t = 0
    t_hull = t[inner][np.argmax(hull[inner])]
    mid = (t > -L / 5.0) & (t < -L / 20.0)
    t_probe = t[mid][np.argmax(probe[mid])]
    # analytic c_g from the independent solve, by centred difference
    d = 1e-6
    cg = 2 * np.pi * 2 * d / (_k_brentq(f0 + d, DEPTH) - _k_brentq(f0 - d, DEPTH))
    assert t_hull - t_probe == pytest.approx(L / cg, rel=0.01)


def test_probe_at_zero_distance_is_the_hull_train():
    s = SEA_STATES["SS2"]
    comps = synthesis_components(
        s["Hs"], s["Tp"], s["gamma"], s["f_low"], s["f_high"], rng=4
    )
    t = np.arange(0, 600, 0.1)
    probe = probe_elevation(comps, t, distance_m=0.0, depth_m=DEPTH)
    assert np.array_equal(probe.values, synthesize(comps, t).values)
    kw = dict(ramp_s=30.0, seed=7, dt=0.1)
    hull = hull_test_train(SEA_STATES, ["SS1", "SS3"], [300.0, 200.0], **kw)
    ptest = probe_test_train(
        SEA_STATES, ["SS1", "SS3"], [300.0, 200.0], distance_m=0.0, depth_m=DEPTH, **kw
    )
    assert np.array_equal(ptest["probe_elevation"].values, hull["Wave1Elev"].values)
    assert np.array_equal(ptest["Hs_probe"].values, hull["Hs_target"].values)


def test_probe_test_train_block_interior_is_the_block_probe():
    kw = dict(ramp_s=30.0, seed=7, dt=0.1)
    L = 1000.0
    ptest = probe_test_train(
        SEA_STATES, ["SS1", "SS3"], [600.0, 600.0], distance_m=L, depth_m=DEPTH, **kw
    )
    comps = sea_state_train("SS3", SEA_STATES["SS3"], seed=7, duration=0.1, dt=0.1)
    t = ptest["time"].values
    # group delays of SS3 are < 1000 m / 2.7 m/s ≈ 370 s: from t = 660 s on, block 2 only
    inner = (t > 700.0) & (t < 1100.0)
    alone = probe_elevation(comps, t[inner] - 600.0, distance_m=L, depth_m=DEPTH)
    assert np.allclose(ptest["probe_elevation"].values[inner], alone.values, atol=1e-9)


def test_probe_noise_is_seeded_and_scaled():
    comps = _components([0.1, 0.12])
    t = np.arange(0, 2000, 0.1)
    kw = dict(distance_m=100.0, depth_m=DEPTH, noise_fraction=0.1, hs=2.0)
    a = probe_elevation(comps, t, rng=5, **kw)
    b = probe_elevation(comps, t, rng=5, **kw)
    c = probe_elevation(comps, t, rng=6, **kw)
    clean = probe_elevation(comps, t, distance_m=100.0, depth_m=DEPTH)
    assert np.array_equal(a.values, b.values) and not np.array_equal(a.values, c.values)
    assert np.std(a.values - clean.values) == pytest.approx(0.2, rel=0.03)
    with pytest.raises(ValueError, match="rng"):
        probe_elevation(comps, t, distance_m=1.0, depth_m=DEPTH, noise_fraction=0.1)
    with pytest.raises(ValueError, match="distance_m"):
        probe_elevation(comps, t, distance_m=-1.0, depth_m=DEPTH)


# --- predictable zone ----------------------------------------------------------------


def test_predictable_zone_deep_water_formula():
    L, T, f1, f2 = 1500.0, 600.0, 0.06, 0.25
    lo, hi = predictable_zone((f1, f2), np.inf, L, T)
    # deep water: c_g = g / (4π f), so L / c_g = 4π f L / g
    assert hi == pytest.approx(4 * np.pi * f1 * L / G, rel=1e-12)
    assert lo == pytest.approx(4 * np.pi * f2 * L / G - T, rel=1e-12)
    with pytest.raises(ValueError, match="band"):
        predictable_zone((0.2, 0.1), DEPTH, L, T)


def test_significant_band_of_a_uniform_spread():
    f = np.linspace(0.0, 1.0, 100001)
    lo, hi = significant_band(f, np.ones_like(f), energy_fraction=0.9)
    assert (lo, hi) == pytest.approx((0.05, 0.95), abs=1e-4)


# --- DSWP ----------------------------------------------------------------------------


def _sea(name, seed=3):
    s = SEA_STATES[name]
    comps = synthesis_components(
        s["Hs"], s["Tp"], s["gamma"], s["f_low"], s["f_high"], rng=seed
    )
    band = significant_band(
        comps["component_frequency"].values,
        comps["component_amplitude"].values ** 2 / 2,
    )
    predictor = LinearWavePredictor(
        DEFAULT_DISTANCE_M,
        DEPTH,
        window_s=DEFAULT_WINDOW_S,
        dt=0.1,
        band=(s["f_low"], s["f_high"]),
        zone_band=band,
        outside="zero",
    )
    return comps, predictor


def _nrms(comps, predictor, probe, t, horizon, issue):
    """Normalised RMS error per horizon of the uncut prediction vs the true hull."""
    ds = predict_record(predictor, t, probe, issue, horizon, cut=False)
    truth = synthesize(comps, ds["forecast_time"].values.ravel()).values
    raw = ds["forecast_elevation"].values
    truth = truth.reshape(raw.shape)
    return np.sqrt(np.mean((raw - truth) ** 2, axis=0)) / truth.std(), ds


@pytest.mark.parametrize("name", ["SS1", "SS2", "SS3", "SS4"])
def test_dswp_accurate_inside_zone_and_worse_beyond(name):
    comps, pred = _sea(name)
    t = np.arange(0.0, 2400.0, 0.1)
    probe = probe_elevation(comps, t, distance_m=pred.distance_m, depth_m=DEPTH).values
    lo, hi = pred.zone
    inside = np.linspace(max(lo, 0.0), hi, 12)
    beyond = np.linspace(1.5 * hi, 2.0 * hi, 6)
    issue = np.arange(DEFAULT_WINDOW_S + 1.0, 2400.0, 23.3)
    err_in, ds = _nrms(comps, pred, probe, t, inside, issue)
    err_out, _ = _nrms(comps, pred, probe, t, beyond, issue)
    assert err_in.max() <= 0.10, (name, pred.zone, err_in)
    assert err_out.mean() > max(0.2, 3 * err_in.max()), (name, err_out)
    assert ds["forecast_valid"].values.all()


def test_dswp_noise_degrades_gracefully():
    comps, pred = _sea("SS3")
    t = np.arange(0.0, 2400.0, 0.1)
    horizon = np.linspace(0.0, pred.zone[1], 8)
    issue = np.arange(DEFAULT_WINDOW_S + 1.0, 2400.0, 23.3)
    errs = []
    for frac in (0.0, 0.05, 0.1, 0.2):
        probe = probe_elevation(
            comps,
            t,
            distance_m=pred.distance_m,
            depth_m=DEPTH,
            noise_fraction=frac,
            rng=9,
        ).values
        errs.append(_nrms(comps, pred, probe, t, horizon, issue)[0].mean())
    assert np.all(np.diff(errs) > 0), errs
    # the block-mean fit averages the out-of-band noise: the error stays below 2 x the
    # noise fraction, i.e. half the probe's own relative noise (std 4 frac of σ_η)
    fracs = (0.05, 0.1, 0.2)
    assert all(e < 2 * f for e, f in zip(errs[1:], fracs, strict=True)), errs


def test_streaming_matches_batch_and_is_causal():
    comps, pred = _sea("SS2")
    dt = 0.1
    t = np.arange(0.0, 1200.0, dt)
    probe = probe_elevation(comps, t, distance_m=pred.distance_m, depth_m=DEPTH).values
    horizon = np.array([-5.0, 0.0, 30.0, 60.0, 120.0, 400.0])
    pred.update(t[:5000], probe[:5000])
    early = pred.predict(horizon)
    assert not early.valid.any() and np.all(early.elevation == 0.0)  # window not full
    pred.update(t[5000:10000], probe[5000:10000])
    streamed = pred.predict(horizon)
    issued = t[9999]
    assert streamed.issued == issued
    batch = predict_record(pred, t, probe, [issued], horizon)
    assert np.allclose(batch["forecast_elevation"].values[0], streamed.elevation)
    assert np.array_equal(batch["forecast_valid"].values[0], streamed.valid)
    assert not streamed.valid[-1] and streamed.elevation[-1] == 0.0  # beyond the zone
    # causality: other samples after the issue time change nothing issued at or before it
    rng = np.random.default_rng(1)
    altered = probe.copy()
    altered[10000:] = rng.normal(0.0, 5.0, altered.size - 10000)
    issue = np.arange(950.0, issued + 1e-9, 30.0)
    a = predict_record(pred, t, probe, issue, horizon)
    b = predict_record(pred, t, altered, issue, horizon)
    xr.testing.assert_identical(a, b)
    other = LinearWavePredictor(
        pred.distance_m,
        DEPTH,
        window_s=DEFAULT_WINDOW_S,
        dt=dt,
        band=(SEA_STATES["SS2"]["f_low"], SEA_STATES["SS2"]["f_high"]),
        zone_band=pred._zone_band,
        outside="zero",
    )
    other.update(t[:10000], probe[:10000])
    assert np.array_equal(other.predict(horizon).elevation, streamed.elevation)


def test_predictor_outside_fallback_nan_and_errors():
    pred = LinearWavePredictor(1000.0, DEPTH, window_s=300.0, dt=0.5, band=(0.06, 0.2))
    out = pred.predict([0.0, 10.0])
    assert np.isnan(out.elevation).all() and not out.valid.any()
    with pytest.raises(ValueError, match="outside"):
        LinearWavePredictor(
            1000.0, DEPTH, window_s=300.0, dt=0.5, band=(0.06, 0.2), outside="x"
        )
    with pytest.raises(ValueError, match="fit_step"):
        LinearWavePredictor(
            1000.0, DEPTH, window_s=300.0, dt=0.5, band=(0.06, 0.2), fit_step=0.7
        )
    with pytest.raises(ValueError, match="horizon"):
        pred.predict()
    pred.update([0.0, 0.5], [0.1, 0.2])
    with pytest.raises(ValueError, match="continue"):
        pred.update([2.0], [0.0])


def test_predictor_default_horizon_and_absolute_times_agree():
    kw = dict(window_s=300.0, dt=0.5, band=(0.06, 0.2))
    pred = LinearWavePredictor(1000.0, DEPTH, horizon=[0.0, 10.0, 40.0], **kw)
    t = np.arange(0.0, 400.0, 0.5)
    pred.update(t, np.cos(2 * np.pi * 0.1 * t))
    by_default = pred.predict()
    at = pred.predict_at(t[-1] + np.array([0.0, 10.0, 40.0]))
    assert np.allclose(by_default.elevation, at.elevation, atol=1e-10)
    assert np.array_equal(by_default.valid, at.valid) and by_default.valid.all()


def test_forecast_error_of_perfect_and_zero_forecasts():
    t = np.arange(0.0, 600.0, 0.1)
    eta = np.sin(2 * np.pi * 0.1 * t)
    issue, tau = np.array([100.0, 200.0, 300.0]), np.array([0.0, 5.0, 10.0])
    ft = issue[:, None] + tau[None, :]
    fc = xr.Dataset(
        {
            "forecast_elevation": (("issue_time", "horizon"), np.interp(ft, t, eta)),
            "forecast_time": (("issue_time", "horizon"), ft),
        },
        coords={"issue_time": issue, "horizon": tau},
    )
    perfect = forecast_error(fc, t, eta)
    assert np.allclose(perfect["forecast_nrms_error"].values, 0.0)
    zero = forecast_error(
        fc.assign(forecast_elevation=fc["forecast_elevation"] * 0), t, eta
    )
    truth = perfect["true_elevation"].values
    expected = np.sqrt((truth**2).mean(0)) / truth.std(0)
    assert np.allclose(zero["forecast_nrms_error"].values, expected)


def test_forecast_datasets_round_trip(tmp_path):
    kw = dict(ramp_s=30.0, seed=7, dt=0.5)
    probe = probe_test_train(
        SEA_STATES,
        ["SS1", "SS2"],
        [600.0, 600.0],
        distance_m=500.0,
        depth_m=DEPTH,
        **kw,
    )
    pred = LinearWavePredictor(500.0, DEPTH, window_s=300.0, dt=0.5, band=(0.06, 0.3))
    t = probe["time"].values
    fc = predict_record(
        pred, t, probe["probe_elevation"].values, [400.0, 800.0], [0, 30]
    )
    for name, ds in (("probe", probe), ("forecast", fc)):
        io.write_dataset(ds, tmp_path / f"{name}.nc")
        back = io.read_dataset(tmp_path / f"{name}.nc")
        io.write_dataset(back, tmp_path / f"{name}2.nc")
        xr.testing.assert_identical(io.read_dataset(tmp_path / f"{name}2.nc"), back)
        xr.testing.assert_equal(back, ds)
    assert back["forecast_valid"].dtype == bool


def test_probe_test_train_noise_is_seeded_and_follows_hs():
    kw = dict(ramp_s=30.0, seed=7, dt=0.1, distance_m=800.0, depth_m=DEPTH)
    blocks = (SEA_STATES, ["SS1", "SS4"], [600.0, 600.0])
    clean = probe_test_train(*blocks, **kw)
    a = probe_test_train(*blocks, noise_fraction=0.05, rng=3, **kw)
    b = probe_test_train(*blocks, noise_fraction=0.05, rng=3, **kw)
    xr.testing.assert_identical(a, b)
    noise = (a["probe_elevation"] - clean["probe_elevation"]).values
    t = clean["time"].values
    for lo, hi, hs in ((100.0, 400.0, 3.1), (800.0, 1150.0, 10.9)):
        inner = (t > lo) & (t < hi)
        assert np.allclose(clean["Hs_probe"].values[inner], hs)
        assert noise[inner].std() == pytest.approx(0.05 * hs, rel=0.05)
