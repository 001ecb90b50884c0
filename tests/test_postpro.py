"""Post-processing: splitting by block, RAO with input filter, bin areas, energy weighting."""

import numpy as np
import pytest
import xarray as xr
from scipy import signal

from fowtwin import postpro, waves


@pytest.fixture(scope="module")
def test_ds():
    ss = {
        "A": {"Hs": 2.0, "Tp": 9.0, "gamma": 1.8, "f_low": 0.05, "f_high": 0.35},
        "B": {"Hs": 6.0, "Tp": 13.0, "gamma": 2.75, "f_low": 0.04, "f_high": 0.26},
    }
    return waves.test_train(ss, ["A", "B"], [900, 900], ramp_s=30, seed=3, dt=0.2)


def test_split_parts_sum_to_whole(test_ds):
    x = test_ds["Wave1Elev"] * 3.0 + 1.0
    parts = postpro.split_by_block(x, test_ds["block_weight"])
    np.testing.assert_allclose(parts.sum("sea_state"), x, rtol=0, atol=1e-12)
    t = test_ds["time"].values
    np.testing.assert_array_equal(parts.sel(sea_state="B").values[t < 900], 0.0)
    spans = postpro.block_spans(test_ds["block_weight"])
    assert spans["A"][0] == 0.0 and spans["A"][1] == pytest.approx(929.8)
    assert spans["B"][0] == pytest.approx(900.2)


def test_split_rejects_bad_weights(test_ds):
    with pytest.raises(ValueError, match="sum to 1"):
        postpro.split_by_block(test_ds["Wave1Elev"], test_ds["block_weight"] * 0.5)


def test_rao_of_lti_system_matches_transfer_function():
    # a damped oscillator driven by a JONSWAP sea: the estimated |H|² matches theory
    dt = 0.2
    comps = waves.synthesis_components(
        5.0, 11.0, 2.0, 0.04, 0.3, n_components=2000, rng=4
    )
    t = np.arange(int(6 * 3600 / dt)) * dt
    eta = waves.synthesize(comps, t).values
    fn, zeta, gain = 0.09, 0.15, 2.0
    wn = 2 * np.pi * fn
    sys_ = signal.lti([gain * wn**2], [1, 2 * zeta * wn, wn**2])
    _, x, _ = signal.lsim(sys_, eta, t)
    f, rao, _ = postpro.response_operator(x[1000:], eta[1000:], dt, segment_s=800)
    _, h = signal.freqresp(sys_, 2 * np.pi * f)
    band = np.isfinite(rao) & (f > 0.06) & (f < 0.2)
    assert band.sum() > 20
    np.testing.assert_allclose(rao[band], np.abs(h[band]) ** 2, rtol=0.08)
    median_err = np.median(np.abs(rao[band] / np.abs(h[band]) ** 2 - 1))
    assert median_err < 0.03


def test_filter_keeps_exactly_points_above_threshold():
    rng = np.random.default_rng(5)
    eta = rng.normal(size=20000)
    f, rao, se = postpro.response_operator(
        2 * eta, eta, 0.5, segment_s=100, threshold=0.05
    )
    keep = se > 0.05 * se.max()
    np.testing.assert_array_equal(np.isfinite(rao), keep)
    np.testing.assert_allclose(rao[keep], 4.0, rtol=1e-9)


def test_single_frequency_input_gives_one_bin():
    dt, f0 = 0.1, 0.1025
    t = np.arange(int(7200 / dt)) * dt
    eta = np.cos(2 * np.pi * f0 * t)
    f, rao, _ = postpro.response_operator(0.5 * eta, eta, dt, segment_s=600)
    areas = postpro.bin_areas(f, rao, np.arange(0.0, 0.3001, 0.01))
    assert np.count_nonzero(np.isfinite(areas)) == 1
    assert np.isfinite(areas[10])  # the bin [0.10, 0.11) that holds f0


def test_bin_areas_add_up_and_nan_bins():
    f = np.arange(0, 1, 0.01)
    y = np.ones_like(f)
    areas = postpro.bin_areas(f, y, np.arange(0, 1.0001, 0.1))
    np.testing.assert_allclose(areas, 0.1)
    y[55] = np.nan  # an erased point contributes nothing
    y[70:80] = np.nan  # a wholly erased bin is NaN
    areas = postpro.bin_areas(f, y, np.arange(0, 1.0001, 0.1))
    assert areas[5] == pytest.approx(0.09)
    assert np.isnan(areas[7]) and np.all(np.isfinite(np.delete(areas, 7)))


def test_bin_ratio():
    np.testing.assert_allclose(
        postpro.bin_ratio([1.0, 2.0, 1.0], [2.0, 2.0, 0.0]), [0.5, 1.0, np.nan]
    )


def test_energy_weighting_of_equal_ratios_returns_that_ratio():
    period = np.array([6.0, 9.0, 14.0, 20.0])
    assert postpro.energy_weighted_mean(np.full(4, 0.93), period) == pytest.approx(0.93)
    r = np.array([1.0, np.nan, 1.0, 0.5])
    expected = (6**4 + 14**4 + 0.5 * 20**4) / (6**4 + 14**4 + 20**4)
    assert postpro.energy_weighted_mean(r, period) == pytest.approx(expected)
    assert np.isnan(postpro.energy_weighted_mean(np.full(4, np.nan), period))


def test_energy_weighting_over_an_axis():
    r = xr.DataArray(np.array([[1.0, 1.0], [0.5, 1.5]]), dims=("sea_state", "bin"))
    out = postpro.energy_weighted_mean(r.values, np.array([10.0, 10.0]), axis=-1)
    np.testing.assert_allclose(out, [1.0, 1.0])


def test_steepness_of_deep_water_wave():
    # a 100 m long deep-water wave has T = sqrt(2π L / g)
    t = np.sqrt(2 * np.pi * 100 / 9.80665)
    assert postpro.wave_steepness(5.0, t) == pytest.approx(0.05)


def test_height_period_fit_recovers_quadratic():
    t = np.linspace(4, 16, 50)
    h = 0.03 * t**2 + 0.1 * t + 0.2
    np.testing.assert_allclose(
        postpro.height_period_fit(h, t), [0.03, 0.1, 0.2], atol=1e-10
    )


def test_moving_average():
    x = np.arange(10.0)
    np.testing.assert_allclose(postpro.moving_average(x, 3)[1:-1], x[1:-1])
    assert postpro.moving_average(x, 1).tolist() == x.tolist()


def _fake_runs(test_ds):
    # three "controllers" whose responses are known multiples of one linear response
    from scipy.signal import lfilter

    eta = test_ds["Wave1Elev"].values
    base = lfilter([0.05], [1, -0.95], eta)
    runs = {}
    for name, gain in (
        ("locked", 1.0),
        ("passive", 1.1),
        ("cssc", 1.2),
        ("fssc", 0.9),
        ("fssc_dswp", 0.8),  # a new detection scheme gets its rows without code
    ):
        runs[name] = xr.Dataset(
            {
                "Wave1Elev": ("time", eta, {"units": "m"}),
                "PtfmHeave": ("time", gain * base, {"units": "m"}),
                "PtfmPitch": ("time", 2 * gain * base, {"units": "degree"}),
                "TwrBsMyt": ("time", 1e4 * gain * base, {"units": "kN m"}),
            },
            coords={"time": test_ds["time"].values},
        )
    return runs


def test_response_dataset_ratios_and_table(test_ds):
    resp = postpro.response_dataset(
        _fake_runs(test_ds), test_ds, segment_s=300, bin_width=0.01
    )
    assert resp["rao_PtfmPitch"].attrs["units"] == "degree2 m-2"
    ratio = resp["bin_ratio"]
    assert list(resp["comparison"].values) == [
        "passive/locked",
        "cssc/locked",
        "fssc/locked",
        "fssc_dswp/locked",
        "cssc/passive",
        "fssc/passive",
        "fssc_dswp/passive",
        "fssc/cssc",
        "fssc_dswp/cssc",
    ]
    for comp, expected in (
        ("passive/locked", 1.21),
        ("cssc/locked", 1.44),
        ("fssc/locked", 0.81),
        ("fssc_dswp/passive", 0.64 / 1.21),
        ("fssc/cssc", 0.81 / 1.44),
        ("fssc_dswp/cssc", 0.64 / 1.44),
    ):
        vals = ratio.sel(comparison=comp).values
        finite = vals[np.isfinite(vals)]
        assert finite.size > 10
        np.testing.assert_allclose(finite, expected, rtol=1e-9)
    table = postpro.weighted_table(resp)
    paper = table[table["comparison"] == "fssc/cssc"]
    assert list(paper["DOF"]) == ["PtfmHeave", "PtfmPitch", "TwrBsMyt", "Average"]
    np.testing.assert_allclose(
        paper.drop(columns=["comparison", "DOF"]).values, 0.81 / 1.44, rtol=1e-9
    )
    locked = table[table["comparison"] == "cssc/locked"]
    np.testing.assert_allclose(
        locked.drop(columns=["comparison", "DOF"]).values, 1.44, rtol=1e-9
    )
    assert len(table) == 4 * resp.sizes["comparison"]
    # each block has its own valid band: the calmer block's band ends at a higher frequency
    valid = np.isfinite(resp["bin_ratio"].sel(comparison="fssc/cssc", dof="PtfmHeave"))
    f_top = [float(resp["bin"][valid.sel(sea_state=s)].max()) for s in ("A", "B")]
    assert f_top[0] > f_top[1]


def test_steepness_dataset(test_ds):
    st = postpro.steepness_dataset(test_ds, window=20)
    assert st.sizes["wave"] > 100
    assert np.all(st["steepness"] > 0) and float(st["steepness"].max()) < 0.15
    assert st["height_fit"].size == 3
