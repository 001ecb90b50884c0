"""Reliability: malformed configs are rejected before any job runs (issue 8).

Table-driven, complementing tests/test_config.py (which covers the physics bounds of the sea
states, undefined sea states in tests, the lookup and schedule keys): wrong types at several
levels, GA bounds and sizes, unknown keys at every level, the OpenFAST engine without an
executable, a base deck folder that does not exist or holds no deck, and time steps that do
not divide a block length. Every message must name the key, show the bad value and say what
is allowed; the Snakemake-level test checks that no results/ file is created.
"""

import copy
import subprocess
import sys

import pytest
import yaml

from fowtwin.config import validate_config
from fowtwin.errors import ConfigError

_DEL = object()


def _tmp_missing(tmp_path):
    return str(tmp_path / "no such deck")


def _tmp_empty(tmp_path):
    (tmp_path / "empty deck").mkdir()
    return str(tmp_path / "empty deck")


def _tmp_file(tmp_path):
    (tmp_path / "deck.fst").write_text("not a folder\n")
    return str(tmp_path / "deck.fst")


def _tmp_no_exe(tmp_path):
    return str(tmp_path / "bin" / "openfast")


# (dotted key to set, value (or a function of tmp_path), key the message must name,
#  text showing the value (default repr(value)), text saying what is allowed)
CASES = [
    # --- wrong types at several levels
    ("waves", 5, "waves", None, "type 'object'"),
    ("waves.dt", "0.1", "waves.dt", None, "type 'number'"),
    ("waves.n_components", 2.5, "waves.n_components", None, "type 'integer'"),
    ("waves.seeds", 3, "waves.seeds", None, "type 'array'"),
    ("waves.seeds", [1, "two"], "waves.seeds.1", "'two'", "type 'integer'"),
    ("sea_states", ["SS1"], "sea_states", None, "type 'object'"),
    ("sea_states.SS1.gamma", "high", "sea_states.SS1.gamma", None, "type 'number'"),
    ("tests.gradual", "SS1", "tests.gradual", None, "type 'object'"),
    ("detection.ga.population", "60", "detection.ga.population", None, "type"),
    ("runs.dt", "fast", "runs.dt", None, "type"),
    ("engine.openfast.timeout_s", [60], "engine.openfast.timeout_s", None, "type"),
    # --- out of range
    ("engine.openfast.timeout_s", 0, "engine.openfast.timeout_s", None, "Minimum"),
    ("detection.update_interval_s", 0, "detection.update_interval_s", None, "Minimum"),
    (
        "detection.ga.mutation_probability",
        1.5,
        "mutation_probability",
        None,
        "maximum 1",
    ),
    ("detection.ga.crossover", "uniform", "detection.ga.crossover", None, "enum"),
    ("engine.openfast.output_format", "csv", "output_format", None, "enum"),
    ("lookup.dt", -0.1, "lookup.dt", None, "Minimum"),
    # --- GA bounds and sizes
    (
        "detection.schemes.cssc.genes.P1",
        [600, 100],
        "genes.P1",
        "[600, 100]",
        "lower <",
    ),
    (
        "detection.schemes.cssc.genes.P2",
        [0.5, 0.5],
        "genes.P2",
        "[0.5, 0.5]",
        "lower <",
    ),
    ("detection.schemes.fssc.genes.P4", [1], "genes.P4", None, "minItems 2"),
    ("detection.schemes.fssc.genes.P2", [0.0, 2.0], "genes.P2", None, "within [0, 1]"),
    ("detection.ga.population", 1, "detection.ga.population", None, "minimum 2"),
    ("lookup.ga.population", 1, "lookup.ga.population", None, "minimum 2"),
    ("detection.ga.elite", 60, "detection.ga.elite", None, "below"),
    ("detection.ga.tournament_size", 61, "tournament_size", None, "at most"),
    ("lookup.ga.hall_of_fame", 0, "lookup.ga.hall_of_fame", None, "minimum 1"),
    # --- unknown keys at every level
    ("studyy", "x", "studyy", "unknown key", "allowed keys"),
    ("waves.seed", 1, "waves.seed", "unknown key", "allowed keys: "),
    ("sea_states.SS1.hs", 3.0, "sea_states.SS1.hs", "unknown key", "allowed keys"),
    ("tests.storm.ramp", 30, "tests.storm.ramp", "unknown key", "allowed keys"),
    (
        "engine.openfast.timeout",
        60,
        "engine.openfast.timeout",
        "unknown key",
        "allowed",
    ),
    ("engine.surrogate.states", 8, "engine.surrogate.states", "unknown key", "allowed"),
    ("tmd.masses", 1.0, "tmd.masses", "unknown key", "allowed keys"),
    (
        "characterization.offset.max",
        1,
        "characterization.offset.max",
        "unknown",
        "keys",
    ),
    ("detection.ga.popsize", 10, "detection.ga.popsize", "unknown key", "allowed keys"),
    ("detection.schemes.cssc.gens", 3, "schemes.cssc.gens", "unknown key", "allowed"),
    ("detection.schemes.cssc.genes.P9", [0, 1], "genes.P9", "unknown key", "allowed"),
    ("lookup.zeta_bound", [0, 1], "lookup.zeta_bound", "unknown key", "allowed keys"),
    ("lookup.ga.sed", 3, "lookup.ga.sed", "unknown key", "allowed keys"),
    ("schedule.controller", ["fixed"], "schedule.controller", "unknown key", "allowed"),
    ("runs.fidelty", "full", "runs.fidelty", "unknown key", "allowed keys"),
    ("postpro.dof", ["PtfmPitch"], "postpro.dof", "unknown key", "allowed keys"),
    (
        "sweeps.tmd_ramp.paramters",
        {},
        "sweeps.tmd_ramp.paramters",
        "unknown",
        "allowed",
    ),
    # --- characterization relations
    ("characterization.tmd_sid.band_hz", [1.0, 0.01], "band_hz", None, "increasing"),
    ("characterization.tmd_sid.periods_s", [0.09, 6], "tmd_sid.dt", "0.05", "alias"),
    # --- time steps that do not divide a block length
    ("waves.dt", 0.7, "waves.durations", "3600", "whole multiple of waves.dt"),
    (
        "tests.storm.block_s",
        [7200, 3600.03],
        "tests.storm.block_s",
        "3600.03",
        "multiple",
    ),
    ("tests.gradual.ramp_s", 30.05, "tests.gradual.ramp_s", None, "whole multiple"),
    # --- engine and deck
    ("engine.deck_dir", _tmp_missing, "engine.deck_dir", None, "does not exist"),
    ("engine.deck_dir", _tmp_empty, "engine.deck_dir", None, "exactly one .fst"),
    ("engine.deck_dir", _tmp_file, "engine.deck_dir", None, "not a folder"),
    ("engine.deck_dir", 42, "engine.deck_dir", None, "type"),
    ("engine.openfast.executable", _tmp_no_exe, "engine.openfast.executable", None, ""),
]


def _ids():
    seen = {}
    out = []
    for key, *_ in CASES:
        seen[key] = seen.get(key, 0) + 1
        out.append(key if seen[key] == 1 else f"{key}#{seen[key]}")
    return out


def _set(cfg, dotted, value):
    *head, last = dotted.split(".")
    node = cfg
    for k in head:
        node = node.setdefault(k, {})
    if value is _DEL:
        del node[last]
    else:
        node[last] = value


@pytest.fixture
def no_openfast(tmp_path, monkeypatch):
    """No OpenFAST anywhere: empty PATH entry, no $FOWTWIN_OPENFAST."""
    monkeypatch.setenv("PATH", str(tmp_path / "empty-bin"))
    monkeypatch.delenv("FOWTWIN_OPENFAST", raising=False)


@pytest.mark.parametrize("case", CASES, ids=_ids())
def test_malformed_config_names_key_value_and_allowed(
    base_config, tmp_path, no_openfast, case
):
    key, value, named, shown, allowed = case
    if callable(value):
        value = value(tmp_path)
    if key == "engine.openfast.executable":
        base_config["engine"]["name"] = "openfast"
    _set(base_config, key, value)
    with pytest.raises(ConfigError, match="invalid configuration") as info:
        validate_config(base_config)
    message = str(info.value)
    lines = [ln for ln in message.splitlines() if f"'{named}" in ln or named in ln]
    assert lines, f"no message names {named!r}:\n{message}"
    line = lines[0]
    assert line.startswith("  - config key '"), line
    assert (shown if shown is not None else repr(value)) in line, line
    assert allowed in line, line
    assert "allowed" in line or "must" in line or "need" in line, line


def test_the_table_is_large_and_every_case_fails_alone(base_config):
    """Each case breaks the (valid) base config by itself: the base config passes."""
    assert len(CASES) >= 20
    validate_config(copy.deepcopy(base_config))


def test_openfast_engine_without_any_executable(base_config, no_openfast):
    base_config["engine"]["name"] = "openfast"
    with pytest.raises(ConfigError) as info:
        validate_config(base_config)
    msg = str(info.value)
    assert "config key 'engine.name': bad value 'openfast'" in msg
    assert "engine.openfast.executable is null" in msg and "allowed:" in msg


def test_valid_deck_dir_is_accepted(base_config, tmp_path):
    from fowtwin.deck import base_deck_dir

    base_config["engine"]["deck_dir"] = str(base_deck_dir())
    validate_config(base_config)


def test_every_problem_is_listed_at_once(base_config):
    base_config["waves"]["typo"] = 1
    base_config["detection"]["ga"]["population"] = 1
    base_config["postpro"]["dof"] = []
    with pytest.raises(ConfigError, match=r"\(3 problem\(s\)\)"):
        validate_config(base_config)


# --- Snakemake level: rejected before any job, nothing under results/ -------------------------

SNAKEMAKE_CASES = [
    ("detection.schemes.cssc.genes.P1", [600, 100]),
    ("engine.deck_dir", "no such deck"),
]


@pytest.mark.slow
def test_snakemake_rejects_before_any_job(repo, tmp_path, base_config):
    procs = []
    for i, (key, value) in enumerate(SNAKEMAKE_CASES):  # both at once (2 cores)
        cfg = copy.deepcopy(base_config)
        _set(cfg, key, value)
        bad = tmp_path / f"bad{i}.yaml"
        bad.write_text(yaml.safe_dump(cfg))
        wd = tmp_path / f"wd{i}"
        cmd = [sys.executable, "-m", "snakemake", "-s", str(repo / "Snakefile")]
        cmd += ["-d", str(wd), "--configfile", str(bad), "--cores", "1"]
        proc = subprocess.Popen(
            cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
        )
        procs.append((key, wd, proc))
    for key, wd, proc in procs:
        out, _ = proc.communicate(timeout=300)
        assert proc.returncode != 0, out
        assert f"config key '{key}'" in out, out[-3000:]
        assert "Traceback" not in out or "ConfigError" in out
        assert not (wd / "results").exists()
        assert not wd.exists() or not list(wd.rglob("*.nc"))
