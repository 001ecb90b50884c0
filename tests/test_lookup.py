"""Lookup table: wave-region selection, block period, K/C table and interpolation."""

import numpy as np
import pytest

from fowtwin import lookup, waves

SS3 = {"Hs": 8.1, "Tp": 12.8, "gamma": 2.75, "f_low": 0.0455, "f_high": 0.2531}


@pytest.fixture(scope="module")
def train():
    return waves.sea_state_train("SS3", SS3, seed=2, duration=3600, dt=0.1)


@pytest.mark.parametrize("n_waves", [10, 25, 40])
def test_region_holds_exactly_xw_waves_and_hmax(train, n_waves):
    eta, t = train["Wave1Elev"].values, train["time"].values
    reg = lookup.select_wave_region(eta, t, n_waves=n_waves, ramp_s=120.0)
    all_waves = waves.zero_upcrossing_waves(eta, t)
    inside = (all_waves["start"] >= reg["analysis_start"]) & (
        all_waves["end"] <= reg["end"]
    )
    assert int(inside.sum()) == n_waves
    assert reg["hmax"] == pytest.approx(float(all_waves["height"].max()))
    assert reg["analysis_start"] <= reg["hmax_time"] <= reg["end"]
    assert reg["start"] == pytest.approx(max(0.0, reg["analysis_start"] - 120.0))
    # the region taken from the record alone gives the same waves
    sel = (t >= reg["analysis_start"] - 1) & (t <= reg["end"] + 1)
    sub = waves.zero_upcrossing_waves(eta[sel], t[sel])
    assert sub.sizes["wave"] >= n_waves - 1


def test_region_shifted_at_record_end():
    t = np.arange(0, 300, 0.05)
    eta = np.sin(2 * np.pi * t / 10) * np.where(t > 280, 2.0, 1.0)  # H_max near the end
    reg = lookup.select_wave_region(eta, t, n_waves=10, ramp_s=30.0)
    assert reg["last_wave"] - reg["first_wave"] == 9
    assert reg["end"] <= 300 and reg["analysis_start"] <= reg["hmax_time"]


def test_region_too_few_waves_rejected():
    t = np.arange(0, 50, 0.1)
    with pytest.raises(ValueError, match="fewer than x_w"):
        lookup.select_wave_region(np.sin(2 * np.pi * t / 10), t, n_waves=20, ramp_s=10)


def test_block_period_of_sinusoid():
    t = np.arange(0, 2000, 0.05)
    assert lookup.block_period(np.sin(2 * np.pi * t / 11.0), t) == pytest.approx(
        11.0, rel=1e-6
    )


def test_lookup_table_eqs_8_9():
    tab = lookup.lookup_table(["SS1", "SS2"], [8.0, 11.0], [0.1, 0.5], mass=686000.0)
    k = tab["stiffness"].values
    c = tab["damping"].values
    np.testing.assert_allclose(np.sqrt(k / 686000.0), 2 * np.pi / np.array([8.0, 11.0]))
    np.testing.assert_allclose(c / (2 * np.sqrt(k * 686000.0)), [0.1, 0.5])


def test_interpolate_zeta_linear_and_held():
    tab = lookup.lookup_table(
        ["A", "B", "C"], [12.0, 8.0, 14.0], [0.2, 0.1, 0.6], mass=1.0
    )
    assert lookup.interpolate_zeta(10.0, tab) == pytest.approx(0.15)
    assert lookup.interpolate_zeta(5.0, tab) == pytest.approx(0.1)
    assert lookup.interpolate_zeta(20.0, tab) == pytest.approx(0.6)


def test_evaluator_builds_its_engine_from_settings_and_inputs(
    train, tmp_path, monkeypatch
):
    # the evaluator does not branch on the engine: get_engine(name, **settings, **files)
    # and one simulate_constant call per population
    import sys
    import types

    import xarray as xr

    from fowtwin import engines
    from fowtwin.io import write_dataset

    seen = []

    class FakeEngine:
        name = "fake"
        version = "0"

        def __init__(self, **settings):
            seen.append(("settings", settings))

        def simulate_constant(self, elevation, k, c, *, dt, fidelity, channels):
            seen.append(("call", (k.shape, dt, fidelity, tuple(channels))))
            pitch = elevation.values[None, :] / (1.0 + c[:, :1] / 1e5)  # more damping
            return xr.Dataset(
                {"PtfmPitch": (("case", "time"), pitch)},
                coords={"time": elevation["time"].values},
            )

    fake = types.ModuleType("fake_engine")
    fake.FakeEngine = FakeEngine
    monkeypatch.setitem(sys.modules, "fake_engine", fake)
    monkeypatch.setitem(engines.ENGINES, "fake", "fake_engine:FakeEngine")
    path = tmp_path / "train.nc"
    write_dataset(train, path)
    options = {
        "sea_state": "SS3",
        "n_waves": 20,
        "ramp_s": 60.0,
        "mass": 686000.0,
        "dt": 0.1,
        "engine": "fake",
        "engine_settings": {"timeout_s": 5},
    }
    evaluate = lookup.ga_evaluator({"train": path}, **options)
    assert evaluate.provenance["engine"] == "fake"
    fit = evaluate(np.array([[0.0], [0.5], [1.0]]))
    assert seen == [
        ("settings", {"timeout_s": 5}),
        ("call", ((3, 3), 0.1, "simplified", ("PtfmPitch",))),
    ]
    assert fit[0] > fit[1] > fit[2] > 0
