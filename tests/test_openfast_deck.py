"""OpenFAST deck generation: re-read with openfast_io, .Elev rules, schedule, ballast."""

import contextlib
import io
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from fowtwin.deck import read_deck, read_stc_positions
from fowtwin.engines import (
    Case,
    case_from_dataset,
    case_to_dataset,
    constant_schedule,
    make_schedule,
)
from fowtwin.engines.openfast_deck import (
    DeckSettings,
    write_case_deck,
)
from fowtwin.engines.openfast_files import (
    elevation_file_rows,
    schedule_rows,
    stc_group_index,
    validate_elevation_file,
    wave_steps,
    write_elevation_file,
)
from fowtwin.errors import DeckError
from fowtwin.io import read_dataset, write_dataset
from fowtwin.model.mass import ballast_without_tmds

MASS = 686000.0


def _elevation(duration=60.0, dt=0.1, seed=3):
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration + dt / 2, dt)
    f = rng.uniform(0.05, 0.2, 8)
    a = rng.uniform(0.2, 1.0, 8)
    p = rng.uniform(0, 2 * np.pi, 8)
    eta = (a[:, None] * np.cos(2 * np.pi * f[:, None] * t + p[:, None])).sum(axis=0)
    return xr.DataArray(eta, coords={"time": t}, dims="time", name="Wave1Elev")


def _scheduled_case(fidelity="simplified"):
    sched = make_schedule(
        [0.0, 20.0, 40.0],
        [[1.0e6, 1.1e6, 1.2e6], [2.0e6, 2.1e6, 2.2e6], [1.5e6, 1.6e6, 1.7e6]],
        [[1.0e5, 1.1e5, 1.2e5], [1.0e6, 1.1e6, 1.2e6], [3.0e5, 3.1e5, 3.2e5]],
    )
    return Case(_elevation(), sched, fidelity=fidelity, dt=0.1, name="sched")


def _reread(fst):
    from fowtwin.deck import openfast_io_module

    reader = openfast_io_module("FAST_reader", rosco=True).InputReader_OpenFAST()
    reader.FAST_InputFile = fst.name
    reader.FAST_directory = str(fst.parent)
    with contextlib.redirect_stdout(io.StringIO()):
        reader.execute()
    return reader.fst_vt


def _outlist(path):
    """Channel names of the first OutList block of an OpenFAST input file."""
    names, inside = set(), False
    for line in path.read_text().splitlines():
        if not inside:
            inside = (
                "OutList" in line or "OUTPUT CHANNELS" in line
            ) and '"' not in line
            continue
        if line.strip().upper().startswith("END"):
            return names
        names.update(w.strip('"') for w in line.split() if w.startswith('"'))
    raise AssertionError(f"{path}: no OutList block")


@pytest.fixture(scope="module")
def scheduled_deck(tmp_path_factory):
    case = _scheduled_case()
    folder = tmp_path_factory.mktemp("deck")
    fst = write_case_deck(case, folder, DeckSettings(tmd_mass=MASS))
    return case, fst, _reread(fst)


# --- pure helpers ------------------------------------------------------------------------------


def test_stc_group_index_is_v5_layout():
    # openfast-interface note section 9 / issue 5: K_Z, C_Z of groups 1..3 in OpenFAST v5.0.0
    assert stc_group_index() == [2809, 2812, 2834, 2837, 2859, 2862]


def test_stc_positions_are_the_outer_column_centres():
    # VolturnUS-S outer columns at radius 51.75 m, 10 m below SWL (surrogate-design note §6)
    expect = [[-51.75, 0.0, -10.0], [25.875, 44.8168, -10.0], [25.875, -44.8168, -10.0]]
    np.testing.assert_allclose(read_stc_positions(), expect, atol=1e-4)


def test_ballast_keeps_the_deck_mass_properties():
    base = dict(
        mass=1.7838e7, cm=(0.0, 0.0, -14.4), inertia=(1.2507e10, 1.2507e10, 2.3667e10)
    )
    positions = read_stc_positions()
    new = ballast_without_tmds(**base, tmd_mass=MASS, positions=positions)
    # independent reassembly: new platform + three point masses about the old CM
    m = new["PtfmMass"] + 3 * MASS
    cm = (
        new["PtfmMass"] * np.array([new["PtfmCMxt"], new["PtfmCMyt"], new["PtfmCMzt"]])
        + MASS * positions.sum(axis=0)
    ) / m
    assert m == pytest.approx(base["mass"])
    np.testing.assert_allclose(cm, base["cm"], atol=1e-9)
    c_new = np.array([new["PtfmCMxt"], new["PtfmCMyt"], new["PtfmCMzt"]])
    for k, name in enumerate(("PtfmRIner", "PtfmPIner", "PtfmYIner")):
        a, b = [j for j in range(3) if j != k]
        r_tmd = positions - np.array(base["cm"])
        r_new = c_new - np.array(base["cm"])
        total = (
            new[name]
            + new["PtfmMass"] * (r_new[a] ** 2 + r_new[b] ** 2)
            + MASS * np.sum(r_tmd[:, a] ** 2 + r_tmd[:, b] ** 2)
        )
        assert total == pytest.approx(base["inertia"][k], rel=1e-12)
    # the surrogate-design note (section 2, option A) gives the same deck values
    assert new["PtfmMass"] == pytest.approx(1.578e7)
    assert new["PtfmCMzt"] == pytest.approx(-14.974, abs=1e-3)
    assert new["PtfmPIner"] == pytest.approx(9.706e9, rel=1e-3)
    assert new["PtfmRIner"] == pytest.approx(9.706e9, rel=1e-3)
    assert new["PtfmYIner"] == pytest.approx(1.8156e10, rel=1e-3)


_ED_KEYS = ("PtfmMass", "PtfmCMxt", "PtfmCMzt", "PtfmRIner", "PtfmPIner", "PtfmYIner")


def test_written_elastodyn_platform_is_the_booking_of_the_deck(scheduled_deck):
    """The case deck's ElastoDyn platform plus the locked TMDs is the base deck (about the PRP)."""
    _, _, vt = scheduled_deck
    new, base = vt["ElastoDyn"], read_deck()["elastodyn"]
    positions = read_stc_positions()
    m_new = new["PtfmMass"]
    c_new = np.array([new["PtfmCMxt"], new["PtfmCMyt"], new["PtfmCMzt"]])
    c_base = np.array([base["PtfmCMxt"], base["PtfmCMyt"], base["PtfmCMzt"]])
    # total mass and first moments of the locked system are the deck's
    assert m_new + 3 * MASS == pytest.approx(base["PtfmMass"], rel=1e-12)
    np.testing.assert_allclose(
        m_new * c_new + MASS * positions.sum(axis=0),
        base["PtfmMass"] * c_base,
        rtol=1e-12,
        atol=1e-9 * base["PtfmMass"],
    )
    # the inertia about the PRP is conserved, axis by axis
    for k, name in enumerate(("PtfmRIner", "PtfmPIner", "PtfmYIner")):
        a, b = [j for j in range(3) if j != k]
        locked = (
            new[name]
            + m_new * (c_new[a] ** 2 + c_new[b] ** 2)
            + MASS * np.sum(positions[:, a] ** 2 + positions[:, b] ** 2)
        )
        deck = base[name] + base["PtfmMass"] * (c_base[a] ** 2 + c_base[b] ** 2)
        assert locked == pytest.approx(deck, rel=1e-12), name


def test_written_elastodyn_platform_matches_the_surrogate_model(scheduled_deck):
    """Both engines book the TMD ballast alike: the deck's values are model.nc's optionA_*."""
    from _surrogate_model import built_model, config_tmd_mass

    assert config_tmd_mass() == MASS
    _, _, vt = scheduled_deck
    ds = built_model()
    for key in _ED_KEYS:
        assert vt["ElastoDyn"][key] == pytest.approx(
            float(ds[f"optionA_{key}"]), rel=1e-12
        ), key


def test_ballast_rejects_tmds_heavier_than_the_platform():
    with pytest.raises(DeckError, match="tmd.mass"):
        ballast_without_tmds(
            1e6,
            (0, 0, -14),
            (1e9, 1e9, 1e9),
            tmd_mass=5e5,
            positions=read_stc_positions(),
        )


def _smooth(n):
    for p in (2, 3, 5, 7, 11, 13, 17, 19, 23):
        while n % p == 0:
            n //= p
    return n == 1


@settings(max_examples=60, deadline=None)
@given(tmax=st.floats(1.0, 4000.0), dt=st.sampled_from([0.05, 0.1, 0.25, 0.5]))
def test_wave_steps_follow_openfast_sizing(tmax, dt):
    n = wave_steps(tmax, dt)
    assert n % 2 == 0 and _smooth(n // 2)
    assert (n - 0.5) * dt >= tmax - 1e-9
    # OpenFAST's ceil(WaveTMax/WaveDT) gives back n, so it does not resize the grid
    assert np.ceil((n - 0.5) * dt / dt) == n
    # it is the smallest such grid
    m = n - 2
    while m > 0 and not _smooth(m // 2):
        m -= 2
    assert m <= 0 or (m - 0.5) * dt < tmax - 1e-9


def test_elevation_file_obeys_openfast_rules(tmp_path):
    eta = _elevation(60.0, 0.1)
    rows, wave_dt, wave_tmax = elevation_file_rows(eta, 60.0)
    path = write_elevation_file(rows, tmp_path / "case.Elev")
    back = validate_elevation_file(
        path, wave_dt=wave_dt, wave_tmax=wave_tmax, tmax=60.0
    )
    np.testing.assert_allclose(back[: eta.size, 1], eta.values, rtol=1e-6, atol=1e-7)
    assert np.all(back[eta.size :, 1] == 0)  # padding lies after TMax
    text = path.read_text()
    assert text.startswith("Time Elevation\n(s) (m)\n") and not text.endswith("\n\n")


@pytest.mark.parametrize(
    ("mutate", "match"),
    [
        (lambda s: s + "\n", "blank line"),
        (lambda s: s.replace("0.100000 ", "0.100000 1.0 ", 1), "3 columns"),
        (lambda s: s.replace("\n0.200000", "\nnote here\n0.200000", 1), "text line"),
        (lambda s: s.rsplit("\n", 30)[0] + "\n", "less than WaveTMax|resizes"),
    ],
)
def test_elevation_validator_catches_broken_files(tmp_path, mutate, match):
    rows, wave_dt, wave_tmax = elevation_file_rows(_elevation(60.0, 0.1), 60.0)
    path = write_elevation_file(rows, tmp_path / "case.Elev")
    path.write_text(mutate(path.read_text()))
    with pytest.raises(DeckError, match=match):
        validate_elevation_file(path, wave_dt=wave_dt, wave_tmax=wave_tmax, tmax=60.0)


def test_elevation_validator_checks_step_and_length(tmp_path):
    rows, wave_dt, wave_tmax = elevation_file_rows(_elevation(60.0, 0.1), 60.0)
    path = write_elevation_file(rows, tmp_path / "case.Elev")
    with pytest.raises(DeckError, match="differs from WaveDT"):
        validate_elevation_file(path, wave_dt=0.2, wave_tmax=wave_tmax, tmax=60.0)
    with pytest.raises(DeckError, match="shorter than TMax"):
        validate_elevation_file(path, wave_dt=wave_dt, wave_tmax=wave_tmax, tmax=70.0)


def test_schedule_rows_make_rosco_interpolation_piecewise_constant():
    case = _scheduled_case()
    dt = 0.05
    rows = schedule_rows(case.schedule, tmax=case.tmax, hold=dt / 2)
    assert np.all(
        np.diff(rows[:, 0]) > 0
    )  # ROSCO needs strictly increasing breakpoints
    grid = np.arange(0, case.tmax + dt / 2, dt)
    sched = case.schedule
    for j, (var, tmd) in enumerate(
        (v, n) for n in (1, 2, 3) for v in ("stiffness", "damping")
    ):
        rosco = np.interp(
            grid, rows[:, 0], rows[:, 1 + j]
        )  # linear, holds the last row
        expect = sched[var].sel(tmd=tmd).sel(time=grid, method="ffill").values
        np.testing.assert_allclose(rosco, expect, rtol=1e-12)


# --- whole decks -------------------------------------------------------------------------------


def test_generated_deck_gives_back_every_changed_value(scheduled_deck):
    case, fst, vt = scheduled_deck
    assert vt["Fst"]["ModCoupling"] == 3
    assert vt["Fst"]["TMax"] == case.tmax and vt["Fst"]["DT_Out"] == case.dt
    assert vt["Fst"]["DT"] == 0.05 and vt["Fst"]["CompAero"] == 0
    ss = vt["SeaState"]
    assert ss["WaveMod"] == 5 and ss["WvKinFile"] == "case"
    assert ss["WaveDT"] == pytest.approx(0.1) and ss["WaveTMax"] >= case.tmax
    assert ss["WvLowCOff"] < 2 * np.pi * 0.04 < 2 * np.pi * 0.36 < ss["WvHiCOff"]
    pot = [Path(p).relative_to(fst.parent) for p in vt["HydroDyn"]["PotFile"]]
    assert pot == [Path("HydroData/IEA-15-240-RWT-UMaineSemi")]
    assert (fst.parent / "HydroData" / "IEA-15-240-RWT-UMaineSemi.hst").is_file()
    sd = vt["ServoDyn"]
    assert sd["NumSStC"] == 3 and len(vt["SStC"]) == 3
    assert sd["DLL_FileName"].endswith(
        ("libdiscon.so", "libdiscon.dylib", "libdiscon.dll")
    )
    for i, stc in enumerate(vt["SStC"]):
        assert stc["StC_DOF_MODE"] == 1 and stc["StC_Z_DOF"] and not stc["StC_X_DOF"]
        assert stc["StC_Z_M"] == MASS and stc["StC_Omni_M"] == 0
        assert (stc["StC_P_X"], stc["StC_P_Y"], stc["StC_P_Z"]) == tuple(
            read_stc_positions()[i]
        )
        assert stc["StC_CMODE"] == 5 and stc["StC_CChan"] == i + 1
        assert stc["StC_Z_PreLd"].strip('"').lower() == "gravity"
        assert stc["StC_Z_K"] == case.schedule["stiffness"].isel(time=0, tmd=i)
    dis = vt["DISCON_in"]
    assert dis["LoggingLevel"] == 0 and dis["StC_Mode"] == 2 and dis["OL_Mode"] == 1
    assert list(np.atleast_1d(dis["StC_GroupIndex"]).astype(int)) == [
        2809, 2812, 2834, 2837, 2859, 2862,
    ]  # fmt: skip
    assert list(np.atleast_1d(dis["Ind_StructControl"]).astype(int)) == [
        2,
        3,
        4,
        5,
        6,
        7,
    ]
    ed = vt["ElastoDyn"]
    assert ed["PtfmMass"] == pytest.approx(1.7838e7 - 3 * MASS)
    assert (
        not ed["PtfmSwDOF"]
        and not ed["TwFADOF1"]
        and ed["PtfmHvDOF"]
        and ed["PtfmPDOF"]
    )
    # the reader starts from openfast_io's default flags, so read the written OutLists
    assert _outlist(fst.parent / "case_SeaState.dat") == {"Wave1Elev"}
    assert _outlist(fst.parent / "case_ElastoDyn.dat") == {
        "PtfmSurge", "PtfmHeave", "PtfmPitch", "TwrBsMyt",
    }  # fmt: skip
    assert _outlist(fst.parent / "case_ServoDyn.dat") == {
        f"SStC{n}_{q}" for n in (1, 2, 3) for q in ("ZQ", "ZQD", "Fzi", "Fzl")
    }
    # schedule file: the rows ROSCO reads, relative to the DISCON file
    table = np.loadtxt(fst.parent / str(dis["OL_Filename"]).strip('"'), comments="!")
    np.testing.assert_allclose(
        table, schedule_rows(case.schedule, tmax=case.tmax, hold=0.025), rtol=1e-10
    )
    k2 = np.interp(30.0, table[:, 0], table[:, 3])
    assert k2 == pytest.approx(2.1e6)


def test_elevation_file_of_the_deck_matches_the_case(scheduled_deck):
    case, fst, vt = scheduled_deck
    ss = vt["SeaState"]
    rows = validate_elevation_file(
        fst.parent / "case.Elev",
        wave_dt=ss["WaveDT"],
        wave_tmax=ss["WaveTMax"],
        tmax=case.tmax,
    )
    np.testing.assert_allclose(
        rows[: case.elevation.size, 1], case.elevation.values, atol=1e-6
    )


def test_fixed_full_deck_without_second_order(tmp_path):
    case = Case(
        _elevation(),
        constant_schedule([1.3e6] * 3, [2.0e5] * 3),
        fidelity="full",
        dt=0.1,
    )
    fst = write_case_deck(
        case, tmp_path, DeckSettings(tmd_mass=MASS, second_order=False, dt_full=0.025)
    )
    vt = _reread(fst)
    assert vt["Fst"]["DT"] == 0.025
    for stc in vt["SStC"]:
        assert (
            stc["StC_CMODE"] == 0
            and stc["StC_Z_K"] == 1.3e6
            and stc["StC_Z_C"] == 2.0e5
        )
    assert vt["DISCON_in"]["StC_Mode"] == 0 and vt["DISCON_in"]["LoggingLevel"] == 0
    hd = vt["HydroDyn"]
    assert (hd["DiffQTF"], hd["SumQTF"], hd["MnDrift"], hd["NewmanApp"]) == (0, 0, 0, 0)
    ed = vt["ElastoDyn"]
    assert ed["TwFADOF1"] and ed["FlapDOF1"] and ed["PtfmSwDOF"]  # the deck's fidelity
    assert not (tmp_path / "case_schedule.dat").exists()


def test_output_step_must_be_a_multiple_of_the_integration_step(tmp_path):
    case = Case(_elevation(), constant_schedule([1e6] * 3, [1e5] * 3), dt=0.07)
    with pytest.raises(DeckError, match="whole multiple"):
        write_case_deck(case, tmp_path, DeckSettings(tmd_mass=MASS))


def test_duration_must_be_a_multiple_of_the_output_step(tmp_path):
    case = Case(
        _elevation(), constant_schedule([1e6] * 3, [1e5] * 3), dt=0.1, duration=30.05
    )
    with pytest.raises(DeckError, match="duration 30.05 s must be a whole multiple"):
        write_case_deck(case, tmp_path, DeckSettings(tmd_mass=MASS))


def test_case_file_round_trip(tmp_path):
    case = _scheduled_case()
    write_dataset(case_to_dataset(case), tmp_path / "c.nc")
    back = case_from_dataset(read_dataset(tmp_path / "c.nc"))
    assert back.case_id == case.case_id and back.name == case.name
    xr.testing.assert_identical(back.schedule, case.schedule)
    timed = Case(case.elevation, case.schedule, dt=0.1, duration=30.0)
    write_dataset(case_to_dataset(timed), tmp_path / "d.nc")
    assert case_from_dataset(read_dataset(tmp_path / "d.nc")).tmax == 30.0


def test_case_file_with_edited_data_is_rejected(tmp_path):
    ds = case_to_dataset(_scheduled_case())
    ds["stiffness"][0, 0] = 5e6
    with pytest.raises(ValueError, match="case_id"):
        case_from_dataset(ds)


# --- locked TMDs, end stops, over-damped TMDs ----------------------------------------------------


def test_locked_deck_is_the_base_deck_with_the_stcs_off(tmp_path):
    from fowtwin.engines import locked_schedule

    case = Case(_elevation(), locked_schedule(), fidelity="simplified", dt=0.1)
    vt = _reread(write_case_deck(case, tmp_path, DeckSettings(tmd_mass=MASS)))
    base = read_deck()["elastodyn"]
    for (
        key
    ) in _ED_KEYS:  # ballast NOT reduced: the TMD masses ride in the deck's platform
        assert vt["ElastoDyn"][key] == pytest.approx(base[key], rel=1e-12), key
    assert vt["ServoDyn"]["NumSStC"] == 3
    for stc in vt["SStC"]:
        assert stc["StC_DOF_MODE"] == 0 and not stc["StC_Z_DOF"]
        assert stc["StC_CMODE"] == 0
    assert not (tmp_path / "case_schedule.dat").exists()


@pytest.mark.parametrize("limit", [None, 2.5])
def test_decks_write_real_end_stops(tmp_path, limit):
    from fowtwin.deck import stc_stop_positions

    settings = DeckSettings(
        tmd_mass=MASS, stroke_limit=limit, stop_stiffness=3.0e7, stop_damping=2.0e6
    )
    case = Case(_elevation(), constant_schedule([1e6] * 3, [1e5] * 3), dt=0.1)
    vt = _reread(write_case_deck(case, tmp_path, settings))
    psp, nsp = (limit, -limit) if limit else stc_stop_positions()
    for stc in vt["SStC"]:
        assert (stc["StC_Z_PSP"], stc["StC_Z_NSP"]) == (psp, nsp)
        assert stc["StC_Z_KS"] == 3.0e7 and stc["StC_Z_CS"] == 2.0e6


def test_template_stops_are_the_default_stroke_limit():
    from fowtwin.deck import STC_TEMPLATE, read_stc_values, stc_stop_positions

    v = read_stc_values(STC_TEMPLATE, ("StC_Z_PSP", "StC_Z_NSP"))
    assert stc_stop_positions() == (v["StC_Z_PSP"], v["StC_Z_NSP"])
    assert v["StC_Z_PSP"] > 0 > v["StC_Z_NSP"]


@pytest.mark.parametrize(
    "field, value, match",
    [
        ("stroke_limit", -1.0, "stroke_limit"),
        ("stop_stiffness", -5.0, "stop_stiffness"),
    ],
)
def test_bad_stop_settings_rejected(field, value, match):
    with pytest.raises(DeckError, match=match):
        DeckSettings(tmd_mass=MASS, **{field: value})


def test_overdamped_tmds_are_written_as_commanded(tmp_path):
    # zeta = C / (2 sqrt(K m)) = 3: the engine accepts any zeta >= 0 (a policy of the
    # lookup GA, not of the engine)
    k = 2.0e5
    c = 3.0 * 2 * np.sqrt(k * MASS)
    case = Case(_elevation(), constant_schedule([k] * 3, [c] * 3), dt=0.1)
    vt = _reread(write_case_deck(case, tmp_path, DeckSettings(tmd_mass=MASS)))
    for stc in vt["SStC"]:
        assert stc["StC_Z_K"] == pytest.approx(k) and stc["StC_Z_C"] == pytest.approx(c)
