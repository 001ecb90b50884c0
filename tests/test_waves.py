"""Wave stage physics: JONSWAP, synthesis, ramps, spectral estimates, zero up-crossings."""

import numpy as np
import pytest

from fowtwin import waves

SS2 = {
    "Hs": 6.3,
    "Tp": 11.46,
    "gamma": 2.75,
    "f_low": 0.0514,
    "f_high": 0.2752,
    "c_cal": 1.058,
}


@pytest.mark.parametrize(
    "hs,tp,gamma", [(3.1, 8.96, 1.8), (10.9, 14.2, 2.75), (2.0, 10.0, 1.0)]
)
def test_jonswap_m0_gives_target_hs(hs, tp, gamma):
    f = np.linspace(1e-3, 2.0, 400_001)
    m0 = np.trapezoid(waves.jonswap(f, hs, tp, gamma), f)
    assert 4 * np.sqrt(m0) == pytest.approx(hs, rel=2e-3)


@pytest.mark.parametrize("tp,gamma", [(8.96, 1.8), (14.2, 2.75), (10.0, 1.0)])
def test_jonswap_peak_at_one_over_tp(tp, gamma):
    f = np.linspace(0.01, 0.5, 200_001)
    s = waves.jonswap(f, 3.0, tp, gamma)
    assert f[np.argmax(s)] == pytest.approx(1 / tp, rel=1e-3)


def test_jonswap_larger_gamma_higher_peak():
    f = np.linspace(0.01, 0.5, 20_001)
    low, high = (waves.jonswap(f, 5.0, 12.0, g).max() for g in (1.0, 3.3))
    assert high > low


def test_jonswap_gamma_one_is_pierson_moskowitz_shape():
    # gamma = 1: S ∝ f^-5 exp(-5/4 (fp/f)^4) (Pierson-Moskowitz form), independent of sigma
    f = np.linspace(0.03, 0.6, 1000)
    fp = 1 / 10.0
    pm = f**-5 * np.exp(-1.25 * (fp / f) ** 4)
    s = waves.jonswap(f, 4.0, 10.0, 1.0)
    ratio = s / pm
    np.testing.assert_allclose(ratio, ratio[0], rtol=1e-10)


def test_cutoff_rule_is_fraction_of_peak():
    lo, hi = waves.cutoff_frequencies(6.3, 11.46, 2.75, fraction=0.001)
    peak = waves.jonswap(np.array([1 / 11.46]), 6.3, 11.46, 2.75)[0]
    s_lo, s_hi = waves.jonswap(np.array([lo, hi]), 6.3, 11.46, 2.75)
    assert lo < 1 / 11.46 < hi
    np.testing.assert_allclose([s_lo, s_hi], 0.001 * peak, rtol=1e-3)


@pytest.fixture(scope="module")
def long_train():
    return waves.sea_state_train("SS2", SS2, seed=3, duration=10800, dt=0.1)


def test_train_hs_within_3_percent(long_train):
    # 4 sqrt(m0) of a 3 h train vs target Hs (the band between the cut-offs carries almost all
    # of the spectrum's energy)
    eta = long_train["Wave1Elev"].values
    assert 4 * eta.std() == pytest.approx(SS2["Hs"], rel=0.03)


def test_train_with_c_cal_scales_hs():
    a = waves.sea_state_train("SS2", SS2, seed=3, duration=600, dt=0.5)
    b = waves.sea_state_train(
        "SS2", SS2, seed=3, duration=600, dt=0.5, apply_c_cal=True
    )
    np.testing.assert_allclose(
        b["Wave1Elev"], SS2["c_cal"] * a["Wave1Elev"], rtol=1e-12
    )


def test_train_spectral_peak_within_one_bin(long_train):
    eta = long_train["Wave1Elev"].values
    f, s = waves.spectral_estimate(eta, 0.1, segment_s=600)
    fp = f[np.argmax(s)]
    assert abs(fp - 1 / SS2["Tp"]) <= (f[1] - f[0])


def test_components_tile_the_band():
    comps = waves.synthesis_components(
        6.3, 11.46, 2.75, 0.05, 0.28, n_components=500, rng=1
    )
    f = comps["component_frequency"].values
    assert f.size == 500 and np.all(np.diff(f) > 0)
    assert f.min() >= 0.05 and f.max() <= 0.28
    # variance of the components = m0 of the spectrum in the band
    band = np.linspace(0.05, 0.28, 20001)
    m0_band = np.trapezoid(waves.jonswap(band, 6.3, 11.46, 2.75), band)
    var = 0.5 * np.sum(comps["component_amplitude"].values ** 2)
    assert var == pytest.approx(m0_band, rel=0.02)


def test_train_same_seed_identical_different_seed_not():
    a = waves.sea_state_train("SS2", SS2, seed=1, duration=300, dt=0.1)
    b = waves.sea_state_train("SS2", SS2, seed=1, duration=300, dt=0.1)
    c = waves.sea_state_train("SS2", SS2, seed=2, duration=300, dt=0.1)
    d = waves.sea_state_train("SS3", SS2, seed=1, duration=300, dt=0.1)
    np.testing.assert_array_equal(a["Wave1Elev"], b["Wave1Elev"])
    assert not np.allclose(a["Wave1Elev"], c["Wave1Elev"])
    assert not np.allclose(a["Wave1Elev"], d["Wave1Elev"])


def test_short_train_is_prefix_of_long_train():
    a = waves.sea_state_train("SS2", SS2, seed=4, duration=600, dt=0.1)
    b = waves.sea_state_train("SS2", SS2, seed=4, duration=1800, dt=0.1)
    np.testing.assert_array_equal(a["Wave1Elev"], b["Wave1Elev"][: a.sizes["time"]])


def test_zero_upcrossing_single_sinusoid():
    amp, period = 1.7, 9.0
    t = np.arange(0, 3000, 0.05)
    eta = amp * np.sin(2 * np.pi * t / period + 0.4)
    w = waves.zero_upcrossing_waves(eta, t)
    h13, t13, hmax = waves.significant_wave_statistics(w["height"], w["period"])
    assert h13 == pytest.approx(2 * amp, rel=1e-3)
    assert t13 == pytest.approx(period, rel=1e-6)
    assert hmax == pytest.approx(2 * amp, rel=1e-3)
    assert w.sizes["wave"] == pytest.approx(3000 / period, abs=2)


def test_zero_upcrossing_counts_known_waves():
    # two waves of different height and period, stitched at zero crossings
    t1 = np.arange(0, 10, 0.001)
    t2 = np.arange(0, 6, 0.001)
    eta = np.concatenate(
        [
            np.sin(2 * np.pi * t1 / 10),
            3 * np.sin(2 * np.pi * t2 / 6),
            np.sin(2 * np.pi * t1 / 10),
        ]
    )
    eta = np.concatenate(
        [[-0.1], eta]
    )  # start below zero: the first crossing is at ~0 s
    t = np.arange(eta.size) * 0.001
    w = waves.zero_upcrossing_waves(eta, t)
    np.testing.assert_allclose(w["period"], [10, 6], atol=2e-3)
    np.testing.assert_allclose(w["height"], [2, 6], atol=1e-3)


def test_significant_statistics_highest_third():
    h = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    p = np.array([5.0, 6.0, 7.0, 8.0, 9.0, 10.0])
    h13, t13, hmax = waves.significant_wave_statistics(h, p)
    assert h13 == pytest.approx(5.5) and t13 == pytest.approx(9.5) and hmax == 6.0


def test_significant_statistics_weights():
    h = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    p = np.array([5.0, 6.0, 7.0, 8.0, 9.0, 10.0])
    # zero weight removes a wave; uniform scaling of weights changes nothing
    h13, t13, _ = waves.significant_wave_statistics(h, p, weights=[1, 1, 1, 1, 1, 0])
    assert h13 == pytest.approx((5 + 4 * 2 / 3) / (5 / 3))
    a = waves.significant_wave_statistics(h, p, weights=np.full(6, 0.2))
    b = waves.significant_wave_statistics(h, p)
    np.testing.assert_allclose(a, b)
    none = waves.significant_wave_statistics(h, p, weights=np.zeros(6))
    assert np.all(np.isnan(none))


def test_scaling_elevation_scales_h13(long_train):
    eta = long_train["Wave1Elev"].values[:20000]
    t = long_train["time"].values[:20000]
    w1 = waves.zero_upcrossing_waves(eta, t)
    w2 = waves.zero_upcrossing_waves(2.5 * eta, t)
    h1 = waves.significant_wave_statistics(w1["height"], w1["period"])[0]
    h2 = waves.significant_wave_statistics(w2["height"], w2["period"])[0]
    assert h2 == pytest.approx(2.5 * h1, rel=1e-12)


def test_h13_of_long_train_close_to_hs(long_train):
    # narrow-band theory: H1/3 ≈ 4 sqrt(m0) (slightly less for a real spectrum)
    w = waves.zero_upcrossing_waves(long_train["Wave1Elev"], long_train["time"])
    h13 = waves.significant_wave_statistics(w["height"], w["period"])[0]
    assert 0.9 * SS2["Hs"] < h13 < 1.02 * SS2["Hs"]


@pytest.mark.parametrize("ramp", [0.0, 30.0, 100.0])
def test_ramp_weights_sum_to_one_and_are_linear(ramp):
    t = np.arange(0, 400, 0.1)
    w = waves.ramp_weights(t, [0, 100, 250], ramp)
    np.testing.assert_allclose(w.sum(axis=0), 1.0, atol=1e-12)
    assert np.all((w >= 0) & (w <= 1))
    if ramp > 0:
        inside = (t >= 100) & (t <= 100 + ramp)
        np.testing.assert_allclose(
            w[1, inside], (t[inside] - 100) / ramp, atol=1e-12
        )  # N2
        np.testing.assert_allclose(
            w[0, inside], (100 - t[inside]) / ramp + 1, atol=1e-12
        )  # N1
        assert np.max(np.abs(np.diff(w, axis=1))) <= 0.1 / ramp + 1e-12  # continuous


def test_test_train_continuous_across_ramps():
    ss = {
        "A": {**SS2, "Hs": 2.0, "Tp": 9.0, "f_low": 0.05, "f_high": 0.35},
        "B": {**SS2, "Hs": 8.0, "Tp": 14.0, "f_low": 0.04, "f_high": 0.26},
    }
    dt = 0.1
    ds = waves.test_train(ss, ["A", "B"], [600, 600], ramp_s=30, seed=5, dt=dt)
    eta = ds["Wave1Elev"].values
    # the largest sample-to-sample jump stays within what the sea's own slopes give
    slope_max = 2 * np.pi * 0.35 * 4 * 8.0 / 4  # ~ 2π f_max · amplitude bound
    assert np.max(np.abs(np.diff(eta))) < slope_max * dt
    # designed series: linear through the ramp, block label switches at the ramp start
    t = ds["time"].values
    inside = (t > 600) & (t < 630)
    np.testing.assert_allclose(
        ds["Hs_target"].values[inside], 2 + 6 * (t[inside] - 600) / 30
    )
    assert np.all(ds["block"].values[t < 600] == 0) and np.all(
        ds["block"].values[t >= 600] == 1
    )
    np.testing.assert_allclose(ds["block_weight"].sum("sea_state"), 1.0)
    # outside the ramp each block is that sea state's own train
    a = waves.sea_state_train("A", ss["A"], seed=5, duration=630.1, dt=dt)[
        "Wave1Elev"
    ].values
    np.testing.assert_allclose(eta[: int(600 / dt)], a[: int(600 / dt)], rtol=1e-12)


def test_duration_convergence_zero_at_full_length(long_train):
    eta = long_train["Wave1Elev"].values
    e = waves.duration_convergence(eta, 0.1, 0.05, 0.28, lengths_s=[600, 3600, 10800])
    assert e[-1] == pytest.approx(0.0, abs=1e-12)
    assert abs(e[1]) < 0.2  # one hour is within the study's 10 % range (seed-dependent)


def test_synthesize_matches_direct_cosine_sum():
    comps = waves.synthesis_components(
        6.3, 11.46, 2.75, 0.05, 0.28, n_components=200, rng=9
    )
    t = np.arange(30000) * 0.1
    fast = waves.synthesize(comps, t).values
    w = 2 * np.pi * comps["component_frequency"].values
    sel = np.r_[0:500, 29500:30000]
    direct = np.cos(np.outer(t[sel], w) + comps["component_phase"].values)
    np.testing.assert_allclose(
        fast[sel], direct @ comps["component_amplitude"].values, atol=1e-10
    )
    jittered = t + np.random.default_rng(1).uniform(0, 0.01, t.size)  # non-uniform path
    np.testing.assert_allclose(
        waves.synthesize(comps, jittered[sel]).values,
        np.cos(np.outer(jittered[sel], w) + comps["component_phase"].values)
        @ comps["component_amplitude"].values,
        atol=1e-10,
    )


def test_sea_state_trains_equal_single_trains():
    many = waves.sea_state_trains(
        "SS2", SS2, seed=4, durations={"a": 300, "b": 900}, dt=0.5
    )
    for label, length in (("a", 300), ("b", 900)):
        one = waves.sea_state_train("SS2", SS2, seed=4, duration=length, dt=0.5)
        np.testing.assert_array_equal(many[label]["Wave1Elev"], one["Wave1Elev"])
        assert many[label].sizes["time"] == length / 0.5
