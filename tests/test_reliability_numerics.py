"""Reliability: numerical guards (issue 8).

The surrogate engine refuses schedules it cannot simulate faithfully, naming the case and the
value: a TMD stiffness K <= 0, a negative damping (zeta < 0), and a time step that aliases the
fastest mode of the coupled system (omega_max dt >= pi). Any damping ratio
zeta = C / (2 sqrt(K m)) >= 0 is accepted: over-damped TMDs are well posed (the study's
zeta <= 1 is the lookup GA's policy, lookup.zeta_bounds), and a huge damping approaches the
locked TMDs. The detectors handle windows with fewer than three waves by the
documented fallback (hold the previous estimate, NaN only before the first estimate, left out
of eq. 7), so no NaN propagates into an estimate or the GA objective.
"""

import numpy as np
import pytest
import xarray as xr
from _surrogate_model import built_model

from fowtwin import detection as det
from fowtwin import waves
from fowtwin.engines import Case, constant_schedule, make_schedule
from fowtwin.engines import surrogate as sur

M_TMD = 686000.0  # tmd.mass of config/config.yaml (the model's TMD mass) [kg]


@pytest.fixture(scope="module")
def model():
    return built_model()


def _case(k, c, dt=0.1, duration=40.0):
    t = np.arange(0.0, duration + 1e-9, 0.1)
    eta = xr.DataArray(
        0.5 * np.sin(2 * np.pi * t / 10.0), coords={"time": t}, dims="time"
    )
    sched = k if isinstance(k, xr.Dataset) else constant_schedule([k] * 3, [c] * 3)
    return Case(eta, sched, fidelity="simplified", dt=dt, name="guard")


def _c(zeta, k):
    return 2.0 * zeta * np.sqrt(k * M_TMD)


K0 = (2 * np.pi / 12.0) ** 2 * M_TMD  # a TMD tuned to 12 s [N m-1]


def test_model_tmd_mass_is_the_configured_one(model):
    np.testing.assert_allclose(sur.load_model(model).m_tmd, M_TMD)


@pytest.mark.parametrize("k", [0.0, -K0, np.nan])
def test_non_positive_stiffness_rejected(model, k):
    """Refused when the schedule is made, and by the surrogate for a hand-made schedule."""
    with pytest.raises(ValueError, match="stiffness must be positive"):
        _case(k, 1e4)
    sched = constant_schedule([K0] * 3, [1e4] * 3)
    sched["stiffness"][:] = k  # bypasses make_schedule (e.g. an edited case file)
    case = _case(sched, None)
    with pytest.raises(ValueError, match="stiffness must be positive") as info:
        sur.simulate(case, model=model)
    assert case.case_id in str(info.value)


def _stroke_std(ds):
    return float(ds["SStC1_ZQ"].values.std())


def test_overdamped_tmd_accepted_and_strokes_shrink(model):
    runs = {
        z: sur.simulate(_case(K0, _c(z, K0), duration=120.0), model=model)
        for z in (1.0, 1.2, 5.0)
    }
    for ds in runs.values():
        assert np.all(np.isfinite(ds["PtfmPitch"].values))
    assert _stroke_std(runs[5.0]) < _stroke_std(runs[1.2]) < _stroke_std(runs[1.0])


def test_huge_damping_approaches_the_locked_tmds(model):
    """C -> infinity ties the TMD to the hull: the response tends to the locked case's."""
    from fowtwin.engines import locked_schedule

    t = np.arange(0.0, 300.0 + 1e-9, 0.1)
    eta = xr.DataArray(
        np.sin(2 * np.pi * t / 12.0) * np.sin(np.pi * t / 300.0),
        coords={"time": t},
        dims="time",
    )
    locked = sur.simulate(Case(eta, locked_schedule(), dt=0.1), model=model)
    heavy = sur.simulate(
        Case(eta, constant_schedule([K0] * 3, [_c(500.0, K0)] * 3), dt=0.1), model=model
    )
    light = sur.simulate(
        Case(eta, constant_schedule([K0] * 3, [_c(0.1, K0)] * 3), dt=0.1), model=model
    )
    scale = np.abs(locked["PtfmPitch"].values - locked["PtfmPitch"].values[0]).max()
    err_heavy = np.abs(heavy["PtfmPitch"].values - locked["PtfmPitch"].values).max()
    err_light = np.abs(light["PtfmPitch"].values - locked["PtfmPitch"].values).max()
    assert err_heavy < 0.02 * scale < err_light
    assert _stroke_std(heavy) < 1e-3 * _stroke_std(light)
    np.testing.assert_array_equal(locked["SStC1_ZQ"].values, 0.0)


def test_negative_damping_is_zeta_below_zero_rejected(model):
    with pytest.raises(ValueError, match="damping must be non-negative"):
        sur.simulate(_case(K0, _c(-0.1, K0)), model=model)


def test_overdamped_interval_of_a_piecewise_schedule_accepted(model):
    ks = [[K0] * 3, [2 * K0] * 3, [K0] * 3]
    cs = [[_c(0.1, K0)] * 3, [_c(1.5, 2 * K0)] * 3, [_c(0.1, K0)] * 3]
    ds = sur.simulate(
        _case(make_schedule([0.0, 10.0, 20.0], ks, cs), None), model=model
    )
    assert np.all(np.isfinite(ds["SStC1_ZQ"].values))


@pytest.mark.parametrize("zeta", [0.0, 1.0])
def test_zeta_at_the_bounds_accepted(model, zeta):
    ds = sur.simulate(_case(K0, _c(zeta, K0), duration=20.0), model=model)
    assert np.all(np.isfinite(ds["PtfmPitch"].values))


def test_batch_path_accepts_zeta_above_one(model):
    t = np.arange(0.0, 200.0 + 1e-9, 0.1)
    eta = xr.DataArray(np.sin(2 * np.pi * t / 10.0), coords={"time": t}, dims="time")
    k = np.full((2, 3), K0)
    c = np.array([[_c(0.2, K0)] * 3, [_c(2.0, K0)] * 3])
    out = sur.simulate_constant(eta, k, c, model=model, dt=0.1)
    u = out["SStC1_ZQ"].values
    assert np.all(np.isfinite(u)) and u[1].std() < u[0].std()
    with pytest.raises(ValueError, match="damping must be non-negative"):
        sur.simulate_constant(eta, k, -c, model=model, dt=0.1)


def test_dt_aliasing_the_fastest_mode_rejected(model):
    k_stiff = 1.0e9  # sqrt(K/m) = 38 rad/s: a 0.16 s TMD mode
    omega = np.sqrt(k_stiff / M_TMD)
    dt = 0.1  # omega dt = 3.8 > pi
    assert omega * dt > np.pi
    case = _case(k_stiff, _c(0.05, k_stiff), dt=dt)
    with pytest.raises(ValueError, match="aliases the fastest mode") as info:
        sur.simulate(case, model=model)
    assert case.case_id in str(info.value)
    # a step resolving that mode is accepted
    ok = _case(k_stiff, _c(0.05, k_stiff), dt=0.05, duration=10.0)
    assert np.all(np.isfinite(sur.simulate(ok, model=model)["PtfmPitch"].values))


# --- detectors: windows with fewer than three waves --------------------------------------------


@pytest.fixture(scope="module")
def gappy_waves():
    """10 s waves, a 200 s calm (no crossing), 10 s waves again: windows of 0, 1, 2 waves."""
    t = np.arange(0.0, 800.0, 0.1)
    period = np.where(t < 400, 10.0, 12.5)
    eta = np.where((t > 300) & (t < 500), 0.0, np.sin(2 * np.pi * t / period))
    eta = eta * np.where(t < 400, 1.0, 2.0)
    return waves.zero_upcrossing_waves(eta, t)


@pytest.mark.parametrize(
    ("scheme", "genes"),
    [
        ("pssc", {"P1": 25.0}),
        ("cssc", {"P1": 25.0, "P2": 0.3}),
        ("fssc", {"P1": 25.0, "P2": 0.3, "P3": 20.0, "P4": 2.0}),
    ],
)
def test_sparse_windows_fall_back_without_nan(gappy_waves, scheme, genes):
    instants = np.arange(5.0, 800.0, 5.0)
    ds = det.detect(gappy_waves, instants, scheme=scheme, min_waves=3, **genes)
    n = ds["n_waves_window"].values
    held = ds["estimate_held"].values.astype(bool)
    hs, te = ds["Hs_detected"].values, ds["Te_detected"].values
    assert (n[held] < 3).all() and held[(n >= 1) & (n < 3)].all()
    assert (n[held] == 0).any() and ((n[held] > 0) & (n[held] < 3)).any()
    first = np.flatnonzero(~held)[0]
    assert np.isnan(hs[:first]).all() and np.isnan(te[:first]).all()
    assert np.isfinite(hs[first:]).all() and np.isfinite(te[first:]).all()
    for k in np.flatnonzero(held):
        if k > first:  # the previous estimate is held, unchanged
            assert hs[k] == hs[k - 1] and te[k] == te[k - 1]
    # inside the calm the estimate is the last one before it (waves of 1 m, 10 s)
    calm = (instants > 360) & (instants < 500)
    np.testing.assert_allclose(hs[calm], hs[calm][0])
    c = det.objective(hs, te, np.full(hs.shape, 2.0), np.full(hs.shape, 10.0))
    assert np.isfinite(c)


def test_no_estimate_at_all_is_an_error_not_nan():
    t = np.arange(0.0, 100.0, 0.1)
    calm = waves.zero_upcrossing_waves(np.sin(2 * np.pi * t / 40.0), t)  # 1-2 waves
    ds = det.detect(calm, np.arange(10.0, 100.0, 10.0), scheme="pssc", P1=60.0)
    assert ds["estimate_held"].values.all()
    with pytest.raises(ValueError, match="no evaluation instant has an estimate"):
        det.objective(ds["Hs_detected"], ds["Te_detected"], 1.0, 10.0)
