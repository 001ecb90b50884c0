"""K/C schedules: controllers built on eqs 8-10, the calibration reader, case assembly."""

import numpy as np
import pytest
import xarray as xr

from fowtwin import lookup, schedule, tmd

MASS = 686000.0


SEA_STATES = ["SS1", "SS2", "SS3", "SS4"]
TE = [8.0, 10.5, 11.5, 13.0]
ZETA = [0.05, 0.3, 0.8, 0.5]

#: A characterization-like calibration (Table 5 of a surrogate run: TMDs 2 and 3 alike).
CHARACTERIZATION = {"a": [1.908e-4, 1.835e-4, 1.835e-4], "b": [0.5029, 0.5048, 0.5048]}


def _table(calibration):
    return lookup.lookup_table(SEA_STATES, TE, ZETA, mass=MASS, calibration=calibration)


@pytest.fixture
def table():
    return _table(tmd.ideal_calibration(MASS))


def test_passive_schedule_is_one_row_of_the_block_tuning(table):
    s = schedule.controller_schedule(
        "passive",
        table,
        calibration=tmd.ideal_calibration(MASS),
        mass=MASS,
        passive_sea_state="SS2",
    )
    assert s.sizes["time"] == 1 and float(s["time"][0]) == 0.0
    assert int(s["locked"]) == 0
    np.testing.assert_allclose(
        s["stiffness"].values[0], table["stiffness"].sel(sea_state="SS2").values
    )
    np.testing.assert_allclose(
        s["damping"].values[0], table["damping"].sel(sea_state="SS2").values
    )


def test_locked_schedule_commands_nothing(table):
    s = schedule.controller_schedule(
        "locked", table, calibration=tmd.ideal_calibration(MASS), mass=MASS
    )
    assert int(s["locked"]) == 1 and s.sizes["time"] == 1
    assert np.isnan(s["stiffness"]).all() and np.isnan(s["damping"]).all()
    t = np.arange(0, 100, 0.5)
    test = xr.Dataset({"Wave1Elev": ("time", np.sin(t / 3))}, coords={"time": t})
    case = schedule.run_case(test, s, fidelity="full", dt=0.05, name="locked_x")
    assert case.locked
    passive = schedule.run_case(
        test,
        schedule.controller_schedule(
            "passive",
            table,
            calibration=tmd.ideal_calibration(MASS),
            mass=MASS,
            passive_sea_state="SS2",
        ),
        fidelity="full",
        dt=0.05,
        name="passive_x",
    )
    assert not passive.locked and passive.case_id != case.case_id


@pytest.mark.parametrize(
    "calibration",
    [tmd.ideal_calibration(MASS), CHARACTERIZATION],
    ids=["ideal", "characterization"],
)
def test_schedule_c_equals_table_c_at_each_block_te(calibration):
    # a detector that reads each block's T_e exactly must command Table 4's K and C, for
    # either calibration, and the passive tuning is Table 4's row of its block
    table = _table(calibration)
    t = 30.0 * np.arange(1, len(TE) + 1)
    det = xr.Dataset({"Te_detected": ("time", TE)}, coords={"time": t})
    s = schedule.controller_schedule(
        "cssc", table, calibration=calibration, mass=MASS, detection=det
    )
    for i, ss in enumerate(SEA_STATES):
        row = s.sel(time=t[i])
        np.testing.assert_allclose(
            row["stiffness"], table["stiffness"].sel(sea_state=ss), rtol=1e-12
        )
        np.testing.assert_allclose(
            row["damping"], table["damping"].sel(sea_state=ss), rtol=1e-12
        )
        zeta = tmd.damping_ratio(row["damping"].values, row["stiffness"].values, MASS)
        np.testing.assert_allclose(zeta, ZETA[i], rtol=1e-12)
    # the commanded K realises f0 = 1/T_e through the calibration (eq. 10)
    f0 = tmd.calibrated_frequency(
        s["stiffness"].values[1:],
        np.array(calibration["a"]),
        np.array(calibration["b"]),
    )
    np.testing.assert_allclose(f0, 1 / np.array(TE)[:, None] * np.ones(3), rtol=1e-12)


def test_detector_schedule_follows_te_and_starts_from_design(table):
    t = np.arange(30.0, 301.0, 30.0)
    te = np.array([np.nan, 8.0, 9.25, 10.5, 11.0, 11.5, 12.25, 13.0, 14.0, 13.0])
    det = xr.Dataset({"Te_detected": ("time", te)}, coords={"time": t})
    s = schedule.controller_schedule(
        "cssc",
        table,
        calibration=tmd.ideal_calibration(MASS),
        mass=MASS,
        detection=det,
        passive_sea_state="SS2",
    )
    assert float(s["time"][0]) == 0.0 and s.sizes["time"] == t.size + 1
    np.testing.assert_allclose(
        s["Te"].values[:2], 10.5
    )  # design tuning until the first estimate
    k = s["stiffness"].sel(tmd=1).values
    np.testing.assert_allclose(k[2:], (2 * np.pi / te[1:]) ** 2 * MASS)
    c = s["damping"].sel(tmd=1).values
    c_tab = dict(
        zip(table["sea_state"].values, table["damping"].sel(tmd=1).values, strict=True)
    )
    z_tab = dict(zip(table["sea_state"].values, table["zeta"].values, strict=True))
    assert c[2] == pytest.approx(c_tab["SS1"])  # Te = 8.0 s: SS1's C
    assert c[4] == pytest.approx(c_tab["SS2"])  # Te = 10.5 s: SS2's C
    zeta = c / (2 * np.sqrt(k * MASS))
    assert zeta[3] == pytest.approx((z_tab["SS1"] + z_tab["SS2"]) / 2)  # midway in Te
    assert zeta[-2] == pytest.approx(z_tab["SS4"])  # beyond the table: held
    assert np.all((zeta >= 0) & (zeta <= 1))
    np.testing.assert_array_equal(s["stiffness"].sel(tmd=2), s["stiffness"].sel(tmd=3))


def test_detector_schedule_rejects_bad_periods(table):
    det = xr.Dataset(
        {"Te_detected": ("time", [9.0, np.nan, 10.0])}, coords={"time": [0.0, 30, 60]}
    )
    with pytest.raises(ValueError, match="after the first estimate"):
        schedule.controller_schedule(
            "cssc",
            table,
            calibration=tmd.ideal_calibration(MASS),
            mass=MASS,
            detection=det,
        )
    with pytest.raises(ValueError, match="unknown controller"):
        schedule.controller_schedule(
            "MPC-1", table, calibration=tmd.ideal_calibration(MASS), mass=MASS
        )
    with pytest.raises(ValueError, match="needs the detector output"):
        schedule.controller_schedule(
            "fssc_dswp", table, calibration=tmd.ideal_calibration(MASS), mass=MASS
        )
    with pytest.raises(ValueError, match="not in the lookup"):
        schedule.controller_schedule(
            "passive",
            table,
            calibration=tmd.ideal_calibration(MASS),
            mass=MASS,
            passive_sea_state="SS9",
        )


def test_read_calibration(tmp_path):
    from fowtwin.errors import DatasetError
    from fowtwin.io import write_dataset

    sid = xr.Dataset(
        {
            "calibration_a": ("tmd", [0.1, 0.2, 0.3]),
            "calibration_b": ("tmd", [0.5, 0.5, 0.5]),
        },
        coords={"tmd": [1, 2, 3]},
    )
    write_dataset(sid, tmp_path / "sid.nc")
    assert schedule.read_calibration(tmp_path / "sid.nc") == {
        "a": [0.1, 0.2, 0.3],
        "b": [0.5] * 3,
    }
    write_dataset(sid.drop_vars("calibration_b"), tmp_path / "bad.nc")
    with pytest.raises(DatasetError, match="calibration_b"):
        schedule.read_calibration(tmp_path / "bad.nc")


def test_run_case_round_trip(table):
    from fowtwin.engines import case_from_dataset, case_to_dataset

    t = np.arange(0, 100, 0.5)
    test = xr.Dataset({"Wave1Elev": ("time", np.sin(t / 3))}, coords={"time": t})
    s = schedule.controller_schedule(
        "passive",
        table,
        calibration=tmd.ideal_calibration(MASS),
        mass=MASS,
        passive_sea_state="SS1",
    )
    case = schedule.run_case(test, s, fidelity="full", dt=0.05, name="passive_x")
    back = case_from_dataset(case_to_dataset(case))
    assert back.case_id == case.case_id
    locked = schedule.run_case(
        test,
        schedule.controller_schedule(
            "locked", table, calibration=tmd.ideal_calibration(MASS), mass=MASS
        ),
        fidelity="full",
        dt=0.05,
        name="locked_x",
    )
    back = case_from_dataset(case_to_dataset(locked))
    assert back.locked and back.case_id == locked.case_id
