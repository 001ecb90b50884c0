"""Cost of control: Gaussian stroke exceedance, excursion counting, damper power, rates."""

import numpy as np
import pytest
import xarray as xr

from fowtwin.control_cost import (
    control_cost_table,
    exceedance_probability,
    run_cost,
    stroke_excursions,
)
from fowtwin.engines import locked_schedule, make_schedule


def test_exceedance_probability_matches_a_gaussian_sample():
    rng = np.random.default_rng(5)
    x = rng.normal(0.0, 2.0, 2_000_000)
    for limit in (1.0, 3.0, 5.0):
        p = float(exceedance_probability(2.0, limit))
        assert p == pytest.approx(np.mean(np.abs(x) > limit), rel=0.02)
    assert exceedance_probability(0.0, 1.0) == 0.0
    with pytest.raises(ValueError, match="stroke limit"):
        exceedance_probability(1.0, 0.0)


def test_stroke_excursions_counts_entries_past_either_stop():
    x = np.array([0, 2, 3, 2, 0, -3, -1, 3.5, 3.5, 0.0])
    assert stroke_excursions(x, 2.5) == 3
    assert stroke_excursions(np.array([3.0, 0.0]), 2.5) == 1  # starting beyond counts
    np.testing.assert_array_equal(stroke_excursions(np.stack([x, -x]), 10.0), [0, 0])


def _run(u, dt=0.1):
    t = np.arange(u.size) * dt
    v = np.gradient(u, dt)
    data = {}
    for n in (1, 2, 3):
        data[f"SStC{n}_ZQ"] = ("time", u)
        data[f"SStC{n}_ZQD"] = ("time", v)
    return xr.Dataset(data, coords={"time": t})


def test_damper_power_of_a_sinusoid_and_change_rates():
    # u = A sin(w t): mean C u'^2 = C A^2 w^2 / 2
    dt, a, w = 0.01, 2.0, 2 * np.pi / 10.0
    t = np.arange(0.0, 3600.0 + dt / 2, dt)
    run = _run(a * np.sin(w * t), dt)
    sched = make_schedule([0.0, 1800.0], [[2e5] * 3, [3e5] * 3], [[1e5] * 3, [2e5] * 3])
    cost = run_cost(run, sched, limit=1.5)
    expect = (0.5 * 1e5 + 0.5 * 2e5) * a**2 * w**2 / 2
    np.testing.assert_allclose(cost["damper_power"], expect, rtol=2e-3)
    np.testing.assert_allclose(cost["stroke_std"], a / np.sqrt(2), rtol=1e-3)
    np.testing.assert_allclose(cost["stroke_max"], a, rtol=1e-6)
    # past +1.5 m and past -1.5 m once per period: 2 x 360 periods
    np.testing.assert_array_equal(cost["excursions"], 720)
    np.testing.assert_allclose(cost["stiffness_rate"], 1e5)  # one step of 1e5 in 1 h
    np.testing.assert_allclose(cost["damping_rate"], 1e5)


def test_locked_run_costs_nothing_and_table_has_one_row_per_case():
    run = _run(np.zeros(100))
    sched = make_schedule([0.0], [2e5] * 3, [1e5] * 3)
    runs = {
        ("locked", "gradual"): run,
        ("passive", "gradual"): _run(np.ones(100) * 0.1),
    }
    scheds = {("locked", "gradual"): locked_schedule(), ("passive", "gradual"): sched}
    df = control_cost_table(runs, scheds, limit=1.0)
    assert list(df["controller"]) == ["locked", "passive"]
    locked = df.iloc[0]
    assert locked["damper_power_kW"] == 0 and locked["stroke_max_m"] == 0
    assert locked["excursions"] == 0 and df.attrs["stroke_limit_m"] == 1.0
