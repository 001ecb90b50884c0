"""The surrogate against the committed OpenFAST v5.0.0 reference runs (issue #12).

tests/data/validation holds compact copies of the validation stage's OpenFAST runs of the
project's own decks (full flexible model, second-order loads, waves only, rotor parked): each
sea state at a light and a heavy TMD damping, a scheduled K/C case and the simplified-model
case. The surrogate is driven with each reference's own elevation and K/C and must stay within
the tolerances of issue #12 over the whole analysed record. It fails if the model regresses.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml
from _surrogate_model import CONFIG, built_model

from fowtwin.config import validate_config
from fowtwin.engines import get_engine
from fowtwin.io import read_dataset
from fowtwin.validation import case_names, reference_for_case, validation_case
from fowtwin.validation.compare import (
    TOLERANCES,
    damping_sensitivity,
    recovered_gains,
    surrogate_run,
    validation_table,
)
from fowtwin.workflow import synthesis

DATA = Path(__file__).resolve().parent / "data" / "validation"


@pytest.fixture(scope="module")
def config():
    cfg = yaml.safe_load(CONFIG.read_text(encoding="utf-8"))
    validate_config(cfg, schema_path=CONFIG.parent / "schema.yaml")
    return cfg


@pytest.fixture(scope="module")
def references(config):
    v = config["validation"]
    refs = {}
    for name in case_names(v):
        case = validation_case(
            name,
            v,
            config["sea_states"],
            synthesis(config),
            tmd_mass=config["tmd"]["mass"],
        )
        path = DATA / f"{name}.nc"
        refs[name] = reference_for_case(read_dataset(path), case, source=str(path))
    return refs


@pytest.fixture(scope="module")
def table(config, references):
    engine = get_engine(
        "surrogate", model=built_model(), tmd_mass=config["tmd"]["mass"]
    )
    v = config["validation"]
    pairs = {
        k: (ref, surrogate_run(ref, engine.model)) for k, ref in references.items()
    }
    return validation_table(
        pairs,
        lead_in_s=v["lead_in_s"],
        lf_cutoff_hz=v["lf_cutoff_hz"],
        wave_band_hz=tuple(v["wave_band_hz"]),
    )


def test_committed_references_are_openfast_runs_of_the_configured_cases(references):
    for name, ref in references.items():
        assert ref.attrs["engine"] == "openfast", name
        assert ref.attrs["fidelity"] == (
            "simplified" if name == "simplified" else "full"
        )
        assert float(ref.attrs["openfast_cpu_s"]) > 0, name


def test_a_reference_of_another_case_is_rejected(config, references):
    v = {**config["validation"], "seed": config["validation"]["seed"] + 1}
    other = validation_case(
        "SS2_light", v, config["sea_states"], synthesis(config), tmd_mass=686000.0
    )
    with pytest.raises(ValueError, match="was made for case"):
        reference_for_case(references["SS2_light"], other, source="SS2_light.nc")


def test_a_reference_is_matched_by_its_inputs_not_their_last_bits(config, references):
    """The committed references hold the case on another CPU, where the synthesised
    elevation differs in its last bits (so does the bitwise case_id); a real change of the
    elevation or of the schedule is still refused."""
    v = config["validation"]
    case = validation_case(
        "SS2_light", v, config["sea_states"], synthesis(config), tmd_mass=686000.0
    )
    ref = references["SS2_light"].copy(deep=True)
    ref.attrs["case_id"] = "another-machine"
    eta = ref["Wave1Elev_input"]
    ref["Wave1Elev_input"] = eta * np.float32(1 + 2e-7)  # a few float32 ulps
    assert reference_for_case(ref, case, source="x.nc") is ref
    moved = ref.copy(deep=True)
    moved["Wave1Elev_input"] = eta + np.float32(1e-3) * np.abs(eta).max()
    with pytest.raises(ValueError, match="was made for case"):
        reference_for_case(moved, case, source="x.nc")
    stiffer = ref.copy(deep=True)
    stiffer["stiffness"] = ref["stiffness"] * (1 + 1e-6)
    with pytest.raises(ValueError, match="was made for case"):
        reference_for_case(stiffer, case, source="x.nc")


def test_std_of_every_channel_within_tolerance(table):
    sea = table[table["level"].isin(["light", "heavy"])]
    bad = sea[(sea["ratio"] - 1).abs() > sea["tolerance"]]
    assert bad.empty, bad[["case", "quantity", "ratio"]].to_string()


def test_low_frequency_pitch_within_15_percent(table):
    pitch = table[
        (table["quantity"] == "pitch") & table["level"].isin(["light", "heavy"])
    ]
    assert len(pitch) >= 2
    assert np.all((pitch["ratio_lf"] - 1).abs() <= TOLERANCES["pitch_lf"]), pitch[
        ["case", "ratio_lf"]
    ].to_string()


def test_wave_band_time_series_agree(table):
    sea = table[table["level"].isin(["light", "heavy"])]
    assert np.all(sea["corr_wave"] > 0.98), sea[["case", "quantity", "corr_wave"]]


def test_pitch_sensitivity_to_tmd_damping_matches_openfast(table):
    """What the lookup GA decides on: the pitch std change from light to heavy damping."""
    sens = damping_sensitivity(table)
    assert len(sens) >= 1
    assert np.all(sens["difference_pp"].abs() <= TOLERANCES["pitch_change_pp"]), sens


def test_scheduled_case_within_tolerance_and_openfast_follows_the_commands(
    table, references
):
    sched = table[table["case"] == "scheduled"]
    assert np.all((sched["ratio"] - 1).abs() <= sched["tolerance"]), sched
    gains = recovered_gains(references["scheduled"])
    k_err = gains["stiffness_recovered"] / gains["stiffness_commanded"] - 1
    c_err = gains["damping_recovered"] / gains["damping_commanded"] - 1
    assert np.all(k_err.abs() < 0.02) and np.all(c_err.abs() < 0.05), gains
