"""Config validation: schema + cross-field checks reject bad input, naming the key."""

import re
import subprocess
import sys

import pytest
import yaml

from fowtwin.config import load_config, validate_config
from fowtwin.errors import ConfigError


def test_shipped_configs_are_valid(repo):
    cfg = load_config(repo / "config" / "config.yaml")
    assert cfg["waves"]["n_components"] == 500
    tiny = load_config(repo / "config" / "config.yaml", repo / "config" / "test.yaml")
    assert tiny["waves"]["durations"]["3h"] < cfg["waves"]["durations"]["3h"]


def test_defaults_are_filled(base_config):
    del base_config["waves"]
    cfg = validate_config(base_config)
    assert cfg["waves"]["dt"] == 0.1 and cfg["waves"]["cutoff"] == "table"


def _set(cfg, dotted, value):
    *head, last = dotted.split(".")
    node = cfg
    for k in head:
        node = node[int(k)] if isinstance(node, list) else node[k]
    if value is _DELETE:
        del node[last]
    else:
        node[last] = value


_DELETE = object()

# (dotted key to change, new value, text the message must contain)
MALFORMED = [
    ("sea_states.SS1.Hs", -1.0, "sea_states.SS1.Hs"),
    ("sea_states.SS2.Hs", 0.0, "sea_states.SS2.Hs"),
    ("sea_states.SS3.Tp", 0.0, "sea_states.SS3.Tp"),
    ("sea_states.SS1.gamma", 0.5, "sea_states.SS1.gamma"),
    ("sea_states.SS1.f_low", 0.4, "sea_states.SS1.f_low"),
    ("sea_states.SS4.Hs", "big", "sea_states.SS4.Hs"),
    ("sea_states.SS1.colour", "blue", "sea_states.SS1.colour"),
    ("waves.typo", 1, "waves.typo"),
    ("toplevel_typo", 1, "toplevel_typo"),
    ("tests.gradual.sequence", ["SS1", "SS9"], "tests.gradual.sequence.1", "'SS9'"),
    ("tests.storm.sequence", ["SS1", "SS1"], "tests.storm.sequence"),
    ("tests.storm.block_s", [100, 200, 300], "tests.storm.block_s"),
    ("tests.gradual.ramp_s", 5000, "tests.gradual.ramp_s"),
    ("tests.gradual.block_s", 3600.05, "tests.gradual.block_s"),
    ("waves.durations.1h", 3600.05, "waves.durations.1h"),
    ("waves.dt", -0.1, "waves.dt"),
    ("waves.cutoff", "magic", "waves.cutoff"),
    ("waves.seeds", [1, 1], "waves.seeds"),
    ("sea_states.SS1.Tp", 30.0, "sea_states.SS1.Tp"),  # 1/Tp outside the band
    ("sea_states.SS2.f_high", _DELETE, "f_high"),
    ("engine.name", "ansys", "engine.name"),
    ("tmd.mass", -5.0, "tmd.mass"),
    ("lookup.seed", 99, "lookup.seed"),
    ("lookup.zeta_bounds", [0.6, 0.2], "lookup.zeta_bounds"),
    ("lookup.n_waves", 1, "lookup.n_waves"),
    ("lookup.zeta_bounds", [-0.1, 1.5], "lookup.zeta_bounds"),
    ("schedule.passive_sea_state", "SS7", "schedule.passive_sea_state"),
    ("schedule.controllers", ["locked", "mpc"], "schedule.controllers", "'mpc'"),
    (
        "schedule.controllers",
        ["locked", "Bad-Name"],
        "schedule.controllers.1",
        "'Bad-Name'",
    ),
    ("tmd.stroke_limit_m", 0.0, "tmd.stroke_limit_m"),
    ("lookup.stroke_exceedance", 1.0, "lookup.stroke_exceedance"),
    ("forecast.horizon_s", 60.0, "forecast.horizon_s"),
    ("forecast.probe.distance_m", -1.0, "forecast.probe.distance_m"),
    (
        "forecast.probe.records",
        {"calm": "p.nc"},
        "forecast.probe.records.calm",
        "'calm'",
    ),
    ("forecast.predictor.fallback", "extrapolate", "forecast.predictor.fallback"),
    ("detection.schemes.fssc.forecast", "oracle", "detection.schemes.fssc.forecast"),
    ("detection.schemes.fssc_dswp.forecast", _DELETE, "detection.schemes.fssc_dswp"),
    ("detection.schemes.cssc.forecast", "dswp", "detection.schemes.cssc"),
    ("detection.schemes.cssc.genes.P3", [30, 60], "detection.schemes.cssc.genes"),
    ("detection.schemes.pssc", {"detector": "cssc"}, "pssc"),
    ("postpro.threshold", 1.5, "postpro.threshold"),
    ("runs.fidelity", "medium", "runs.fidelity"),
]


@pytest.mark.parametrize("case", MALFORMED, ids=[f"{m[0]}={m[1]!r}" for m in MALFORMED])
def test_malformed_config_rejected_naming_key(base_config, case):
    key, value, expected, *value_text = case
    _set(base_config, key, value)
    with pytest.raises(ConfigError, match="invalid configuration") as info:
        validate_config(base_config)
    message = str(info.value)
    assert expected in message
    if (
        value is not _DELETE
    ):  # the message shows the bad value (or says the key is unknown)
        shown = value_text[0] if value_text else repr(value)
        assert shown in message or "unknown key" in message


def test_zeta_bounds_above_one_are_a_valid_policy(base_config):
    base_config["lookup"]["zeta_bounds"] = [0.0, 2.0]
    validate_config(base_config)


@pytest.mark.slow
def test_snakemake_rejects_bad_config_before_any_job(repo, tmp_path, base_config):
    base_config["sea_states"]["SS1"]["Hs"] = -3.0
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(base_config))
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "-s",
            str(repo / "Snakefile"),
            "-d",
            str(tmp_path / "wd"),
            "--configfile",
            str(bad),
            "--cores",
            "1",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode != 0
    assert "sea_states.SS1.Hs" in proc.stdout + proc.stderr
    assert not (tmp_path / "wd" / "results").exists()


def test_cli_check_config(repo, tmp_path, capsys, base_config):
    from fowtwin.cli import main

    assert main(["check-config", str(repo / "config" / "config.yaml")]) == 0
    assert "config OK" in capsys.readouterr().out
    base_config["waves"]["dt"] = 0
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(base_config))
    assert main(["check-config", str(bad)]) == 2
    assert "waves.dt" in capsys.readouterr().err


def test_lookup_batch_mode_with_openfast_is_rejected(base_config):
    base_config["engine"]["name"] = "openfast"
    base_config["lookup"]["ga"]["mode"] = "batch"
    with pytest.raises(ConfigError, match="lookup.ga.mode.*'batch'.*'scatter'"):
        validate_config(base_config)


def test_lookup_scatter_mode_with_openfast_passes_the_mode_check(base_config):
    from fowtwin.config import _check_batch_only

    base_config["engine"]["name"] = "openfast"
    base_config["lookup"]["ga"]["mode"] = "scatter"
    base_config["runs"]["jobs"] = "case"
    assert not list(_check_batch_only(base_config))
    base_config["lookup"]["ga"]["mode"] = "batch"
    base_config["engine"]["name"] = "surrogate"
    assert not list(_check_batch_only(base_config))
    base_config["engine"]["name"] = "auto"  # resolved (and checked) by the workflow
    assert not list(_check_batch_only(base_config))


def test_every_batch_only_setting_is_named_with_its_alternative(base_config):
    """One message per setting a one-case-per-job engine cannot honour, each naming the
    key, the bad value and the value to set instead."""
    from fowtwin.config import _check_batch_only
    from fowtwin.workflow import BATCH_ONLY, batch_only_problem

    base_config["engine"]["name"] = "openfast"
    base_config["lookup"]["ga"]["mode"] = "batch"
    base_config["runs"]["jobs"] = "test"
    messages = list(_check_batch_only(base_config))
    assert len(messages) == len(BATCH_ONLY) == 2
    for msg, (key, (value, _, other, _)) in zip(
        messages, BATCH_ONLY.items(), strict=True
    ):
        assert msg.startswith(f"config key '{key}': bad value '{value}'")
        assert f"set {key}: '{other}'" in msg
    # auto resolved to OpenFAST: the same message, saying where the engine came from
    base_config["engine"]["name"] = "auto"
    msg = batch_only_problem(base_config, "runs.jobs", "openfast")
    assert "'openfast' engine (engine.name: auto)" in msg
    assert batch_only_problem(base_config, "runs.jobs", "surrogate") is None


def test_runs_in_one_job_per_test_need_a_batch_engine(base_config):
    from fowtwin.config import _check_batch_only
    from fowtwin.workflow import runs_per_test, simulated_case_pattern

    base_config["engine"]["name"] = "openfast"
    base_config["lookup"]["ga"]["mode"] = "scatter"
    base_config["runs"]["jobs"] = "test"
    with pytest.raises(ConfigError, match="runs.jobs.*'test'.*'case'"):
        validate_config(base_config)
    base_config["runs"]["jobs"] = "case"
    assert not list(_check_batch_only(base_config))
    assert runs_per_test(base_config, "openfast") is False
    base_config["runs"]["jobs"] = "test"
    assert runs_per_test(base_config, "surrogate") is True
    with pytest.raises(ConfigError, match="runs.jobs"):  # engine.name: auto -> openfast
        runs_per_test(base_config, "openfast")
    # the per-case rule leaves the study's runs to the per-test rule, and only those
    pattern = simulated_case_pattern(["pssc", "locked"], ["storm"], per_test=True)
    rule = re.compile(rf"results/runs/(?P<case>{pattern})\.nc$")
    taken = {
        n: bool(rule.match(f"results/runs/{n}.nc"))
        for n in (
            "pssc_storm",
            "locked_storm",
            "pssc_storm.v2",
            "SS1_light",
            "pssc_gradual",
        )
    }
    assert taken == {
        "pssc_storm": False,
        "locked_storm": False,
        "pssc_storm.v2": True,
        "SS1_light": True,
        "pssc_gradual": True,
    }


def test_config_and_sweeps_import_without_a_circle():
    # fowtwin.sweeps must not import fowtwin.config (config imports sweeps at the top)
    out = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys, fowtwin.sweeps; print('fowtwin.config' in sys.modules)",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    assert out.stdout.strip() == "False"
