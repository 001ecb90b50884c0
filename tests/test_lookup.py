"""Lookup table: wave-region selection, block period, K/C table and interpolation."""

import numpy as np
import pytest

from fowtwin import lookup, tmd, waves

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
    cal = tmd.ideal_calibration(686000.0)
    tab = lookup.lookup_table(
        ["SS1", "SS2"], [8.0, 11.0], [0.1, 0.5], mass=686000.0, calibration=cal
    )
    k = tab["stiffness"].values
    c = tab["damping"].values
    assert k.shape == (2, 3)
    np.testing.assert_allclose(
        np.sqrt(k / 686000.0), 2 * np.pi / np.array([[8.0], [11.0]]) * np.ones(3)
    )
    np.testing.assert_allclose(c / (2 * np.sqrt(k * 686000.0)), [[0.1] * 3, [0.5] * 3])


def test_lookup_table_commands_the_calibrated_stiffness():
    # a soft calibration (b = 0.5, a 5 % above ideal) needs less K for the same f0
    m = 686000.0
    ideal = tmd.ideal_calibration(m)
    cal = {
        "a": [1.05 * ideal["a"], 1.02 * ideal["a"], 1.02 * ideal["a"]],
        "b": [0.5] * 3,
    }
    tab = lookup.lookup_table(["SS2"], [10.0], [0.3], mass=m, calibration=cal)
    f0 = tmd.calibrated_frequency(tab["stiffness"].values[0], np.array(cal["a"]), 0.5)
    np.testing.assert_allclose(f0, 0.1, rtol=1e-12)
    np.testing.assert_allclose(
        tab["stiffness"].values[0],
        tmd.stiffness_from_period(10.0, m) / [1.05**2, 1.02**2, 1.02**2],
    )


def test_stroke_penalty_is_one_below_the_allowed_exceedance():
    from scipy.stats import norm

    limit = 5.0
    std = np.array(
        [0.5, limit / norm.isf(0.0005), 2.5, 5.0]
    )  # last two: P = 4.6 %, 32 %
    pen = lookup.stroke_penalty(std, limit=limit, exceedance=1e-3)
    assert pen[0] == 1.0 and pen[1] == pytest.approx(1.0)
    np.testing.assert_allclose(pen[2:], 2 * norm.sf(limit / std[2:]) / 1e-3)
    with pytest.raises(ValueError, match="exceedance"):
        lookup.stroke_penalty(std, limit=limit, exceedance=1.5)


def test_interpolate_zeta_linear_and_held():
    tab = lookup.lookup_table(
        ["A", "B", "C"],
        [12.0, 8.0, 14.0],
        [0.2, 0.1, 0.6],
        mass=1.0,
        calibration=tmd.ideal_calibration(1.0),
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

    from fowtwin import engines, schedule
    from fowtwin.io import write_dataset

    seen = []

    class FakeEngine:
        name = "fake"
        version = "0"

        def __init__(self, **settings):
            seen.append(("settings", settings))

        def simulate_constant(self, elevation, k, c, *, dt, fidelity, channels):
            seen.append(("call", (k.shape, dt, fidelity, tuple(channels))))
            seen.append(("stiffness", k.copy()))
            pitch = elevation.values[None, :] / (1.0 + c[:, :1] / 1e5)  # more damping
            # a stroke that shrinks with damping: 3 m std at zeta 0
            zeta = c / (2 * np.sqrt(k * 686000.0))
            u = (
                3.0
                * elevation.values[None, :]
                / elevation.values.std()
                / (1 + 4 * zeta[:, :1])
            )
            out = {"PtfmPitch": (("case", "time"), pitch)}
            out.update({f"SStC{n}_ZQ": (("case", "time"), u) for n in (1, 2, 3)})
            return xr.Dataset(
                {k: v for k, v in out.items() if k in channels},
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
    assert seen[:2] == [
        ("settings", {"timeout_s": 5}),
        ("call", ((3, 3), 0.1, "simplified", ("PtfmPitch",))),
    ]
    assert fit[0] > fit[1] > fit[2] > 0
    # without a calibration file: eq. 8 at the block's T_e
    te = lookup.block_period(train["Wave1Elev"].values, train["time"].values)
    np.testing.assert_allclose(seen[2][1], tmd.stiffness_from_period(te, 686000.0))

    # with the characterization's calibration file: the K the schedules command
    cal = xr.Dataset(
        {
            "calibration_a": ("tmd", [1.9e-4, 1.8e-4, 1.8e-4]),
            "calibration_b": ("tmd", [0.503, 0.505, 0.505]),
        },
        coords={"tmd": [1, 2, 3]},
    )
    write_dataset(cal, tmp_path / "sid.nc")
    seen.clear()
    evaluate = lookup.ga_evaluator(
        {"train": path, "calibration": tmp_path / "sid.nc"}, **options
    )
    evaluate(np.array([[0.5]]))
    expected = lookup.commanded_stiffness(
        [te], schedule.read_calibration(tmp_path / "sid.nc")
    )
    np.testing.assert_allclose(seen[2][1], expected)
    assert not np.allclose(expected, tmd.stiffness_from_period(te, 686000.0), rtol=0.01)

    # the stroke limit penalises the lightly damped designs (the fake stroke std is
    # 3/(1 + 4 zeta) m: P(|x| > 4 m) = 18 % at zeta 0, 0.6 ppm at zeta 1)
    free = lookup.ga_evaluator({"train": path}, **options)(np.array([[0.0], [1.0]]))
    capped = lookup.ga_evaluator(
        {"train": path}, **options, stroke_limit=4.0, stroke_exceedance=1e-3
    )(np.array([[0.0], [1.0]]))
    assert capped[1] == pytest.approx(free[1])
    assert capped[0] / free[0] == pytest.approx(
        lookup.stroke_penalty(np.array([3.0]), limit=4.0, exceedance=1e-3)[0], rel=0.05
    )
    assert capped[0] > 50 * free[0]


def test_landscape_collects_distinct_evaluations_sorted():
    import xarray as xr

    def ckpt(z, f):
        return xr.Dataset(
            {
                "ga_population": (("individual", "gene"), np.array(z)[:, None]),
                "ga_fitness": ("individual", np.array(f)),
            },
            coords={"gene": ["zeta"]},
        )

    land = lookup.landscape(
        {
            "SS1": [
                ckpt([0.9, 0.1, 0.5], [1.0, 3.0, 2.0]),
                ckpt([0.9, 0.95], [1.0, 0.9]),
            ],
            "SS2": [ckpt([0.2], [5.0])],
        }
    )
    np.testing.assert_allclose(
        land["landscape_zeta"].sel(sea_state="SS1"), [0.1, 0.5, 0.9, 0.95]
    )
    np.testing.assert_allclose(
        land["landscape_fitness"].sel(sea_state="SS1"), [3.0, 2.0, 1.0, 0.9]
    )
    z2 = land["landscape_zeta"].sel(sea_state="SS2").values
    assert z2[0] == 0.2 and np.isnan(z2[1:]).all()
