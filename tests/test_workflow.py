"""fowtwin.workflow: GA problem specs, engine inputs, wildcard constraints, narrow provenance."""

import copy

import pytest

from fowtwin import workflow as fw
from fowtwin.config import validate_config
from fowtwin.errors import ConfigError


@pytest.fixture
def config(base_config):
    return validate_config(base_config)


def test_ga_problems_build_detection_and_lookup_specs(config):
    specs = fw.ga_problems(config, engine="surrogate")
    schemes = ("cssc", "fssc", "fssc_dswp")
    names = {f"detection_{s}_{t}" for s in schemes for t in config["tests"]}
    names |= {f"lookup_{ss}" for ss in config["sea_states"]}
    assert set(specs) == names
    assert all(isinstance(s, fw.GAProblemSpec) for s in specs.values())
    lk = specs["lookup_SS1"]
    assert lk.mode == "batch" and lk.evaluator == "fowtwin.lookup:ga_evaluator"
    # schedule.calibration: characterization -> the lookup evaluates at the commanded K
    assert lk.inputs == {
        "train": "results/waves/trains/SS1_seed1_1h.nc",
        "calibration": "results/characterization/tmd_sid.nc",
        "model": "results/model/surrogate.nc",
    }
    assert lk.options["engine"] == "surrogate"
    # tmd.stroke_limit_m: null = the StC template's stops
    from fowtwin.deck import stc_stop_positions

    limit = stc_stop_positions()[0]
    assert lk.options["engine_settings"] == {
        "tmd_mass": config["tmd"]["mass"],
        "stroke_limit": limit,
    }
    assert lk.options["stroke_limit"] == limit
    ideal = fw.ga_problems(
        {**config, "schedule": {**config["schedule"], "calibration": "ideal"}},
        engine="surrogate",
    )["lookup_SS1"]
    assert "calibration" not in ideal.inputs
    det = specs["detection_fssc_gradual"]
    assert det.inputs == {"train": "results/waves/test_gradual.nc"}
    assert (
        det.options["future_max_s"]
        == config["detection"]["schemes"]["fssc"]["genes"]["P3"][1]
    )
    assert det.evaluator == "fowtwin.detection:ga_evaluator"
    assert det.options["forecast"] == "designed" and det.options["scheme"] == "fssc"
    dswp = specs["detection_fssc_dswp_storm"]
    assert dswp.evaluator == "fowtwin.forecast.fssc:ga_evaluator"
    assert dswp.inputs == {
        "train": "results/waves/test_storm.nc",
        "forecast": "results/forecast/storm.nc",
    }
    assert dswp.options["scheme"] == "fssc" and "forecast" not in dswp.options
    with pytest.raises(dataclasses_frozen_error()):
        lk.mode = "scatter"


def test_future_window_fixes_p3_of_every_fssc_scheme(config):
    config["detection"]["future_window_s"] = 75.0
    specs = fw.ga_problems(config, engine="surrogate")
    for scheme in ("fssc", "fssc_dswp"):
        spec = specs[f"detection_{scheme}_gradual"]
        assert spec.options["gene_names"] == ["P1", "P2", "P4"]
        assert spec.options["fixed_genes"] == {"P3": 75.0}
        assert spec.options["future_max_s"] == 75.0
    cssc = specs["detection_cssc_gradual"]
    assert cssc.options["fixed_genes"] == {} and cssc.options["future_max_s"] == 0.0
    assert fw.scheme_specs(config)["fssc_dswp"] == {
        "detector": "fssc",
        "forecast": "dswp",
        "fixed": {"P3": 75.0},
    }
    assert fw.dswp_tests(config) == list(config["tests"])


def dataclasses_frozen_error():
    import dataclasses

    return dataclasses.FrozenInstanceError


def test_lookup_on_openfast_takes_the_configured_mode_and_no_model(config):
    config["lookup"]["ga"]["mode"] = "scatter"
    spec = fw.lookup_problem(config, "SS2", engine="openfast")
    assert spec.mode == "scatter" and set(spec.inputs) == {"train", "calibration"}
    assert spec.options["engine_settings"]["work_dir"] == fw.OPENFAST_WORK_DIR
    for key in ("stroke_limit", "stop_stiffness", "stop_damping"):  # real end stops
        assert spec.options["engine_settings"][key] > 0
    assert "retries" not in spec.options["engine_settings"]


def test_lookup_batch_on_a_resolved_openfast_is_an_error(config):
    # engine.name: auto resolving to OpenFAST must not silently switch to scatter
    config["engine"]["name"] = "auto"
    with pytest.raises(
        ConfigError,
        match="lookup.ga.mode.*engine.name: auto.*set lookup.ga.mode: 'scatter'",
    ):
        fw.lookup_problem(config, "SS2", engine="openfast")


def test_engine_inputs_table():
    assert fw.engine_inputs("surrogate") == {"model": "results/model/surrogate.nc"}
    assert fw.engine_inputs("openfast") == {}
    with pytest.raises(KeyError, match="ENGINE_INPUTS"):
        fw.engine_inputs("nope")


def test_wildcard_constraints_come_from_the_config_lists(config):
    wc = fw.wildcard_constraints(config, ["lookup_SS1", "detection_cssc_storm"])
    assert wc["controller"] == "|".join(config["schedule"]["controllers"])
    assert wc["scheme"] == "cssc|fssc|fssc_dswp|pssc"
    assert wc["problem"] == "detection_cssc_storm|lookup_SS1"
    assert fw.wildcard_constraints(config)["problem"] == "(?!)"


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("engine.openfast.timeout_s", 1.0),
        ("waves.seeds", [1, 2, 3, 4, 5, 6]),
        ("postpro.segment_s", 123.0),
    ],
)
def test_ga_provenance_ignores_keys_the_problems_do_not_use(config, key, value):
    before = fw.ga_problems(config, engine="surrogate")
    changed = copy.deepcopy(config)
    *head, last = key.split(".")
    node = changed
    for k in head:
        node = node[k]
    node[last] = value
    after = fw.ga_problems(changed, engine="surrogate")
    for name, spec in before.items():
        assert after[name] == spec, name


def test_provenance_records_exactly_the_named_keys(config):
    import yaml

    attrs = fw.provenance(config, ["tmd.mass", "lookup.seed"], values={"engine": "x"})
    assert yaml.safe_load(attrs["config_yaml"]) == {
        "tmd.mass": config["tmd"]["mass"],
        "lookup.seed": config["lookup"]["seed"],
        "engine": "x",
    }


def test_inherit_engine_takes_the_first_engine_attrs():
    out = fw.inherit_engine(
        {"a": 1}, {}, {"engine": "surrogate", "engine_version": "v1"}, {"engine": "y"}
    )
    assert out == {"a": 1, "engine": "surrogate", "engine_version": "v1"}


def test_table_provenance_sidecar_keeps_the_csv_columns(tmp_path):
    import pandas as pd

    from fowtwin.io import table_provenance_path, write_table

    df = pd.DataFrame({"a": [1.0, 2.0], "b": ["x", "y"]})
    prov = {"engine": "surrogate", "engine_version": "0.1.0+model.abc", "k": 1}
    write_table(df, tmp_path / "t.csv", md_path=tmp_path / "t.md", provenance=prov)
    assert (tmp_path / "t.csv").read_text() == "a,b\n1,x\n2,y\n"
    side = table_provenance_path(tmp_path / "t.csv")
    assert side.name == "t.provenance.yaml"
    import yaml

    assert yaml.safe_load(side.read_text()) == prov
    assert (
        (tmp_path / "t.md")
        .read_text()
        .endswith("\nEngine: surrogate (0.1.0+model.abc).\n")
    )
