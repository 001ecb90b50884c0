"""Sea-state detectors (eqs 3-6), objective (eq. 7) and the GA evaluator."""

import numpy as np
import pytest
import xarray as xr

from fowtwin import detection as det
from fowtwin import waves

SS3 = {"Hs": 8.1, "Tp": 12.8, "gamma": 2.75, "f_low": 0.0455, "f_high": 0.2531}
DT = 0.2


@pytest.fixture(scope="module")
def constant_train():
    """A 3 h train of one sea state, with its designed Hs/Tp as a test dataset."""
    ds = waves.sea_state_train("SS3", SS3, seed=4, duration=10800, dt=DT)
    n = ds.sizes["time"]
    return xr.Dataset(
        {
            "Wave1Elev": ds["Wave1Elev"],
            "Hs_target": ("time", np.full(n, SS3["Hs"])),
            "Tp_target": ("time", np.full(n, SS3["Tp"])),
        }
    )


@pytest.fixture(scope="module")
def constant_waves(constant_train):
    return waves.zero_upcrossing_waves(
        constant_train["Wave1Elev"].values, constant_train["time"].values
    )


@pytest.fixture(scope="module")
def ramp_train():
    """Two blocks (SS1 then SS3) of 20 min with a 30 s ramp."""
    ss = {
        "SS1": {"Hs": 3.1, "Tp": 8.96, "gamma": 1.8, "f_low": 0.0599, "f_high": 0.354},
        "SS3": SS3,
    }
    return waves.test_train(ss, ["SS1", "SS3"], 1200, ramp_s=30, seed=2, dt=DT)


# --- weights: eqs 3-6 -----------------------------------------------------------------------


@pytest.mark.parametrize("window", [100.0, 900.0, 3600.0])
@pytest.mark.parametrize("p2", [0.0, 0.2, 0.5, 0.8, 1.0])
def test_polynomial_weight_satisfies_eq4(window, p2):
    # independent: solve a t² + b t + c from w(0) = 0, w(Δt) = 1 and the slope b of eq. 6
    b = 2 * p2 / window
    a, c = np.linalg.solve([[window**2, 1.0], [0.0, 1.0]], [1.0 - b * window, 0.0])
    tau = np.linspace(0, window, 101)
    np.testing.assert_allclose(
        det.polynomial_weight(tau, window, p2), a * tau**2 + b * tau + c, atol=1e-12
    )
    assert det.polynomial_weight(0.0, window, p2) == pytest.approx(0.0, abs=1e-15)
    assert det.polynomial_weight(window, window, p2) == pytest.approx(1.0, rel=1e-12)
    # eq. 4: non-negative slope at both ends (strict inside 0 < P2 < 1)
    h = 1e-3 * window  # one-sided second-order differences, exact for a quadratic
    w = lambda x: det.polynomial_weight(x, window, p2)  # noqa: E731
    slope0 = (-3 * w(0.0) + 4 * w(h) - w(2 * h)) / (2 * h)
    slope1 = (3 * w(window) - 4 * w(window - h) + w(window - 2 * h)) / (2 * h)
    assert slope0 == pytest.approx(b, rel=1e-6, abs=1e-12 / window)
    assert slope1 == pytest.approx(2 * a * window + b, rel=1e-6, abs=1e-12 / window)
    assert slope0 >= 0 and slope1 >= -1e-12


def test_polynomial_weight_half_is_linear():
    tau = np.linspace(0, 1234.0, 50)
    np.testing.assert_allclose(det.polynomial_weight(tau, 1234.0, 0.5), tau / 1234.0)


def test_window_weights_use_end_crossing_time(constant_waves):
    instants = np.array([1800.0, 3600.0])
    ww = det.WindowedWaves(constant_waves, instants, past_max=600.0)
    w = ww.weights("cssc", 600.0, P2=0.3)
    end = constant_waves["end"].values
    for k, t in enumerate(instants):
        inside = (end > t - 600.0) & (end <= t)
        expected = np.sort(det.polynomial_weight(end[inside] - (t - 600.0), 600.0, 0.3))
        got = np.sort(w[k][w[k] > 0])
        np.testing.assert_allclose(got, expected[expected > 0], rtol=1e-12)
    pssc = ww.weights("pssc", 600.0)
    assert set(np.unique(pssc)) <= {0.0, 1.0}


# --- estimates ------------------------------------------------------------------------------


@pytest.mark.parametrize("scheme", ["pssc", "cssc", "fssc"])
@pytest.mark.parametrize("window", [100.0, 300.0, 600.0, 1800.0, 3600.0])
def test_constant_sea_state_estimates_true_h13_t13(constant_waves, scheme, window):
    h13, t13, _ = waves.significant_wave_statistics(
        constant_waves["height"].values, constant_waves["period"].values
    )
    instants = np.arange(3600.0, 10800.0 - 120.0, 30.0)  # full windows
    ds = det.detect(
        constant_waves, instants, scheme=scheme, P1=window, P2=0.3, P3=60.0, P4=3.0
    )
    assert np.isfinite(ds["Hs_detected"]).all()
    # a 100 s window holds ~9 waves of SS3: the mean of the highest third of so few waves
    # is biased low by a few per cent (small-sample effect), hence the wider tolerance
    rel = 0.08 if window < 300 else 0.035
    assert float(ds["Hs_detected"].mean()) == pytest.approx(float(h13), rel=rel)
    assert float(ds["Te_detected"].mean()) == pytest.approx(float(t13), rel=rel)


@pytest.mark.parametrize("scheme", ["pssc", "cssc", "fssc"])
def test_constant_sea_state_scatter_shrinks_with_window(constant_waves, scheme):
    instants = np.arange(3600.0, 10800.0 - 120.0, 30.0)
    spread = [
        float(
            det.detect(constant_waves, instants, scheme=scheme, P1=w, P3=60.0, P4=3.0)[
                "Hs_detected"
            ].std()
        )
        for w in (100.0, 600.0, 3600.0)
    ]
    assert spread[0] > spread[1] > spread[2]


def test_fast_statistics_equal_significant_wave_statistics(ramp_train):
    wv = waves.zero_upcrossing_waves(
        ramp_train["Wave1Elev"].values, ramp_train["time"].values
    )
    instants = det.evaluation_instants(ramp_train["time"].values, 30.0)
    p1, p2, p3, p4 = 700.0, 0.2, 90.0, 2.5
    ds = det.detect(wv, instants, scheme="fssc", P1=p1, P2=p2, P3=p3, P4=p4)
    end = wv["end"].values
    for k in (5, 40, 41, 70):  # direct selection by end time, the lead's statistics
        t = instants[k]
        past = (end > t - p1) & (end <= t)
        fut = (end > t) & (end <= t + p3)
        w = np.where(past, det.polynomial_weight(end - (t - p1), p1, p2), 0.0)
        w = w + np.where(fut, p4, 0.0)
        h, tt, _ = waves.significant_wave_statistics(wv["height"], wv["period"], w)
        assert float(ds["Hs_detected"][k]) == pytest.approx(float(h), rel=1e-12)
        assert float(ds["Te_detected"][k]) == pytest.approx(float(tt), rel=1e-12)


def test_fssc_reduces_to_cssc(ramp_train):
    wv = waves.zero_upcrossing_waves(
        ramp_train["Wave1Elev"].values, ramp_train["time"].values
    )
    instants = det.evaluation_instants(ramp_train["time"].values, 30.0)
    cssc = det.detect(wv, instants, scheme="cssc", P1=500.0, P2=0.7)
    for p3, p4 in [(0.0, 1.0), (1e-9, 1.0 + 1e-12), (1e-9, 5.0)]:
        fssc = det.detect(wv, instants, scheme="fssc", P1=500.0, P2=0.7, P3=p3, P4=p4)
        np.testing.assert_allclose(fssc["Hs_detected"], cssc["Hs_detected"], rtol=1e-12)
        np.testing.assert_allclose(fssc["Te_detected"], cssc["Te_detected"], rtol=1e-12)


def test_future_window_anticipates_change(ramp_train):
    wv = waves.zero_upcrossing_waves(
        ramp_train["Wave1Elev"].values, ramp_train["time"].values
    )
    instants = np.array([1170.0])  # 30 s before the change to the higher sea
    cssc = det.detect(wv, instants, scheme="cssc", P1=300.0, P2=0.5)
    fssc = det.detect(wv, instants, scheme="fssc", P1=300.0, P2=0.5, P3=120.0, P4=5.0)
    assert float(fssc["Hs_detected"][0]) > float(cssc["Hs_detected"][0])


def test_scaling_elevation_scales_hs_not_te(constant_train):
    t = constant_train["time"].values
    eta = constant_train["Wave1Elev"].values
    inst = np.arange(1200.0, 3000.0, 60.0)
    a = det.detect(waves.zero_upcrossing_waves(eta, t), inst, scheme="cssc", P1=900.0)
    b = det.detect(
        waves.zero_upcrossing_waves(2.5 * eta, t), inst, scheme="cssc", P1=900.0
    )
    np.testing.assert_allclose(b["Hs_detected"], 2.5 * a["Hs_detected"], rtol=1e-10)
    np.testing.assert_allclose(b["Te_detected"], a["Te_detected"], rtol=1e-10)


def test_sparse_windows_hold_previous_estimate(constant_waves):
    instants = np.arange(30.0, 600.0, 30.0)
    ds = det.detect(constant_waves, instants, scheme="pssc", P1=100.0, min_waves=9)
    held = ds["estimate_held"].values.astype(bool)
    assert held.any() and not held.all()
    hs = ds["Hs_detected"].values
    first = np.flatnonzero(~held)[0]
    assert np.isnan(hs[:first]).all()  # nothing to hold yet
    assert np.isfinite(hs[first:]).all()
    for k in np.flatnonzero(held):
        if k > first:
            assert hs[k] == hs[k - 1]
    assert (ds["n_waves_window"].values[held] < 9).all()
    # the objective ignores the leading NaN instants and is finite
    c = det.objective(hs, ds["Te_detected"], 8.1, 12.8)
    assert np.isfinite(c)


def test_custom_forecast_interface(ramp_train):
    """A forecast issued at each instant (dims time, wave) equal to the designed waves."""
    wv = waves.zero_upcrossing_waves(
        ramp_train["Wave1Elev"].values, ramp_train["time"].values
    )
    instants = det.evaluation_instants(ramp_train["time"].values, 60.0)

    def per_instant(measured, inst):
        return xr.Dataset(
            {
                v: (
                    ("time", "wave"),
                    np.broadcast_to(
                        measured[v].values, (inst.size, measured.sizes["wave"])
                    ),
                )
                for v in ("height", "period", "end")
            }
        )

    kw = dict(scheme="fssc", P1=400.0, P2=0.5, P3=100.0, P4=3.0)
    a = det.detect(wv, instants, **kw)
    b = det.detect(wv, instants, forecast=per_instant, **kw)
    xr.testing.assert_identical(a, b)


# --- objective (eq. 7) ----------------------------------------------------------------------


def test_objective_of_designed_series_is_zero(ramp_train):
    hs = ramp_train["Hs_target"].values
    tp = ramp_train["Tp_target"].values
    assert det.objective(hs, tp, hs, tp) == 0.0


def test_objective_is_mean_half_absolute_errors():
    assert det.objective(
        [1.0, 2.0], [10.0, 10.0], [1.5, 1.0], [9.0, 12.0]
    ) == pytest.approx(0.5 * ((0.5 + 1.0) + (1.0 + 2.0)) / 2)
    with pytest.raises(ValueError, match="no evaluation instant"):
        det.objective([np.nan], [np.nan], [1.0], [1.0])


# --- GA evaluator and outputs ---------------------------------------------------------------


def test_detection_objective_batch_matches_dataset(ramp_train):
    obj = det.DetectionObjective(
        ramp_train,
        scheme="fssc",
        gene_names=["P1", "P2", "P3", "P4"],
        update_interval=30.0,
        past_max=3600.0,
        future_max=120.0,
    )
    genes = np.array([[300.0, 0.1, 40.0, 1.5], [2000.0, 0.9, 110.0, 4.0]])
    values = obj(genes)
    for row, v in zip(genes, values, strict=True):
        ds = det.detection_dataset(
            ramp_train,
            dict(zip(["P1", "P2", "P3", "P4"], row, strict=True)),
            scheme="fssc",
            update_interval_s=30.0,
        )
        assert float(ds["detection_objective"]) == pytest.approx(v, rel=1e-12)


@pytest.mark.parametrize("scheme", ["cssc", "fssc"])
def test_blocked_objective_is_bit_identical_to_full_matrix(ramp_train, scheme):
    # the GA objective's compact row blocks (one layout per past-window level) against the
    # plain full (instants x candidates) computation: every estimate bit for bit
    names = list(det.SCHEMES[scheme])
    obj = det.DetectionObjective(
        ramp_train,
        scheme=scheme,
        gene_names=names,
        update_interval=30.0,
        past_max=1200.0,
        future_max=120.0,
    )
    rng = np.random.default_rng(3)
    genes = np.column_stack(
        [
            rng.uniform(30.0, 1200.0, 40),
            rng.uniform(0.0, 1.0, 40),
            rng.uniform(30.0, 120.0, 40),
            rng.uniform(1.0, 5.0, 40),
        ]
    )
    genes[:4, :2] = [[1200.0, 0.0], [1200.0, 1.0], [30.0, 0.5], [983.04, 0.3]]
    genes = genes[:, : len(names)]
    assert len({id(obj.blocks(p1)) for p1 in genes[:, 0]}) > 3  # several levels used
    full = []
    for row in genes:
        p = obj.parameters(row)
        w = obj.windows.weights(scheme, **p)
        full.append(obj.windows.statistics(w, min_waves=obj.min_waves))
        for got, ref in zip(obj.estimates(row), full[-1], strict=True):
            np.testing.assert_array_equal(got, ref)
    values = obj(genes)
    expected = [
        det.objective(h, t, obj.hs_target, obj.tp_target) for h, t, _, _ in full
    ]
    assert values.tolist() == expected


def test_objective_prefers_short_window_after_sudden_change(ramp_train):
    obj = det.DetectionObjective(
        ramp_train,
        scheme="pssc",
        gene_names=["P1"],
        update_interval=30.0,
        past_max=2400.0,
    )
    short, long_ = obj(np.array([[300.0], [2400.0]]))
    assert short < long_


def test_evaluation_instants():
    np.testing.assert_allclose(
        det.evaluation_instants(np.arange(0, 100.01, 0.5), 30.0), [30, 60, 90]
    )
    with pytest.raises(ValueError, match="must be > 0"):
        det.evaluation_instants(np.arange(10.0), 0.0)


def test_unknown_scheme_and_missing_genes():
    with pytest.raises(ValueError, match="choose one of"):
        det.detect(None, [1.0], scheme="xssc", P1=100.0)
    with pytest.raises(ValueError, match="fssc needs genes"):
        det.DetectionObjective(
            None,
            scheme="fssc",
            gene_names=["P1", "P2"],
            update_interval=30.0,
            past_max=100.0,
        )


def test_table3_layout(ramp_train, tmp_path):
    rows = []
    for scheme, p in [("cssc", {"P1": 500.0, "P2": 0.2}), ("pssc", {"P1": 500.0})]:
        rows.append(
            det.detection_dataset(
                ramp_train, p, scheme=scheme, update_interval_s=30.0, test="t1"
            )
        )
    df = det.table3(rows)
    assert list(df.columns) == ["scheme", "test", "P1", "P2", "P3", "P4", "Obj"]
    assert df["scheme"].tolist() == ["CSSC", "PSSC"]
    assert np.isnan(df.loc[1, "P2"]) and np.isnan(df.loc[0, "P3"])
