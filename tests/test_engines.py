"""The engine objects of ``fowtwin.engines.get_engine``: one interface, both engines."""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from _surrogate_model import built_model

from fowtwin.engines import CHANNELS, Case, constant_schedule, get_engine
from fowtwin.engines import openfast as of
from fowtwin.errors import EngineError

MASS = 686000.0
EXE = of.find_executable(None)
K = (2 * np.pi / 20.0) ** 2 * MASS  # TMDs tuned to 20 s [N m-1]
C = 2 * 0.1 * np.sqrt(K * MASS)  # zeta = 0.1 [N s m-1]


def _case():
    t = np.arange(0.0, 60.0 + 1e-9, 0.1)
    eta = xr.DataArray(
        1.5 * np.sin(2 * np.pi * t / 12.0), coords={"time": t}, dims="time"
    )
    return Case(eta, constant_schedule([K] * 3, [C] * 3), fidelity="simplified", dt=0.1)


def _settings(name, tmp_path):
    if name == "surrogate":
        return {"model": built_model(), "tmd_mass": MASS}
    return {"executable": str(EXE), "work_dir": str(tmp_path), "tmd_mass": MASS}


@pytest.mark.parametrize(
    "name",
    [
        "surrogate",
        pytest.param(
            "openfast",
            marks=[
                pytest.mark.openfast,
                pytest.mark.slow,
                pytest.mark.skipif(EXE is None, reason="no OpenFAST executable"),
            ],
        ),
    ],
)
def test_one_case_through_either_engine_object(name, tmp_path):
    engine = get_engine(name, **_settings(name, tmp_path))
    case = _case()
    ds = engine.simulate(case)
    assert engine.name == name and engine.version
    assert ds.attrs["engine"] == name and ds.attrs["engine_version"] == engine.version
    assert ds.attrs["case_id"] == case.case_id and ds.attrs["fidelity"] == "simplified"
    assert set(CHANNELS) <= set(ds.data_vars)
    np.testing.assert_allclose(ds["time"].values, case.elevation["time"].values)
    pitch = ds["PtfmPitch"].values
    assert np.all(np.isfinite(pitch)) and np.ptp(pitch) > 0
    # the TMDs 2 and 3 at the same x and with the same K and C move alike
    np.testing.assert_allclose(ds["SStC2_ZQ"], ds["SStC3_ZQ"], atol=1e-3)
    # the population path: the same K and C as one constant set give the same response
    batch = engine.simulate_constant(
        case.elevation,
        [[K] * 3, [K] * 3],
        [[C] * 3, [0.5 * C] * 3],
        dt=case.dt,
        fidelity=case.fidelity,
        channels=["PtfmPitch"],
    )
    assert batch["PtfmPitch"].dims == ("case", "time")
    np.testing.assert_allclose(batch["PtfmPitch"][0], pitch, rtol=1e-9, atol=1e-9)
    assert batch["PtfmPitch"].sizes["case"] == 2


def test_surrogate_settings_are_checked():
    with pytest.raises(TypeError, match=r"unknown setting.*'deck_dir'.*valid settings"):
        get_engine("surrogate", model=built_model(), tmd_mass=MASS, deck_dir="x")
    with pytest.raises(TypeError, match="missing required setting.*tmd_mass"):
        get_engine("surrogate", model=built_model())
    with pytest.raises(ValueError, match=r"tmd_mass = 700000 kg.*differs.*rebuild"):
        get_engine("surrogate", model=built_model(), tmd_mass=7.0e5)
    with pytest.raises(KeyError, match="known engines"):
        get_engine("fastsim")


def test_surrogate_simplified_is_the_simplified_decks_dof_set():
    """The surrogate's one model is the simplified OpenFAST deck's DOF set; both fidelity
    names give it, and the outputs say so."""
    deck = (
        Path(__file__).resolve().parents[1] / "openfast_templates" / "simplified.yaml"
    )
    dofs = yaml.safe_load(deck.read_text())["ElastoDyn"]
    platform_on = {k for k, v in dofs.items() if k.startswith("Ptfm") and v}
    assert platform_on == {"PtfmSgDOF", "PtfmHvDOF", "PtfmPDOF"}  # surge, heave, pitch
    assert not any(v for k, v in dofs.items() if k.startswith(("Tw", "Flap", "Edge")))
    model = built_model()
    assert [str(d) for d in model["dof"].values] == ["surge", "heave", "pitch"]
    engine = get_engine("surrogate", model=model, tmd_mass=MASS)
    simple = engine.simulate(_case())
    full = engine.simulate(
        Case(_case().elevation, _case().schedule, fidelity="full", dt=0.1)
    )
    for name in CHANNELS:
        np.testing.assert_array_equal(simple[name], full[name])
    assert "simplified" in simple.attrs["fidelity_note"]
    with pytest.raises(ValueError, match="one model"):
        engine.simulate_constant(
            _case().elevation, [[K] * 3], [[C] * 3], dt=0.1, fidelity="coarse"
        )


def test_openfast_settings_take_the_workflow_run_settings(tmp_path):
    """RUN_SETTINGS of workflow/rules/common.smk (fowtwin.workflow.engine_settings):
    engine.openfast minus retries, plus work_dir, deck_dir, tmd_mass and stc_files, become
    one OpenFASTSettings."""
    from fowtwin.workflow import engine_settings

    config = yaml.safe_load(
        (Path(__file__).resolve().parents[1] / "config" / "config.yaml").read_text()
    )
    options = {**engine_settings(config, "openfast"), "work_dir": str(tmp_path)}
    settings = of.OpenFASTSettings.from_config(**options)
    assert settings.deck.tmd_mass == MASS and settings.work_dir == str(tmp_path)
    assert settings.deck.dt_full == options["full"]["dt"]
    assert settings.deck.dt_simplified == options["simplified"]["dt"]
    assert settings.timeout_s == float(options["timeout_s"])
    engine = get_engine("openfast", **options)
    assert engine.settings == settings
    with pytest.raises(EngineError, match="engine.openfast.full.*allowed: dt"):
        of.OpenFASTSettings.from_config(**{**options, "full": {"step": 0.1}})
