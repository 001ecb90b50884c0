"""Configuration validation: the JSON schema first, then the checks a schema cannot express.

:func:`validate_config` is called by the ``Snakefile`` before any rule is defined, so a bad
config stops the workflow before a single job runs. Every message names the config key, the
bad value and what is allowed. Schema ``default:`` values are filled in, so the rest of the
workflow can rely on every key being present.
"""

from __future__ import annotations

import copy
import math
import sys
from collections.abc import Callable, Mapping
from pathlib import Path

import yaml

from fowtwin import sweeps, yaml_text
from fowtwin.errors import ConfigError


def _import_jsonschema():
    """Import jsonschema without the optional IRI grammar of its format checkers.

    ``jsonschema._format`` imports ``rfc3987_syntax`` when it is installed, which compiles a
    Lark grammar at import time: 1.2 s, paid before every Snakemake run and dry run (measured
    with ``python -X importtime``). The schema has no ``format`` keyword and validation uses no
    ``FormatChecker``, so the IRI checks are never used; the module is hidden during the import
    only and importable again afterwards.
    """
    hidden = "rfc3987_syntax" not in sys.modules
    if hidden:
        sys.modules["rfc3987_syntax"] = (
            None  # ImportError inside jsonschema's optional import
        )
    try:
        import jsonschema
    finally:
        if hidden:
            del sys.modules["rfc3987_syntax"]
    return jsonschema


jsonschema = _import_jsonschema()

__all__ = ["CHECKS", "load_config", "validate_config"]

#: The schema, shipped as package data (``config/schema.yaml`` in the repository links to it).
DEFAULT_SCHEMA = Path(__file__).resolve().parent / "schema.yaml"


def _extend_with_default(validator_class):
    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for prop, sub in properties.items():
                if isinstance(sub, dict) and "default" in sub and prop not in instance:
                    instance[prop] = copy.deepcopy(sub["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


_Validator = _extend_with_default(jsonschema.Draft202012Validator)


def _key(path):
    return ".".join(str(p) for p in path) or "<top level>"


def _allowed(error):
    s = error.schema if isinstance(error.schema, dict) else {}
    v = error.validator
    if v == "additionalProperties":
        keys = sorted(s.get("properties", {}))
        return f"allowed keys: {', '.join(keys) if keys else 'none'}"
    if v in (
        "minimum",
        "maximum",
        "exclusiveMinimum",
        "exclusiveMaximum",
        "enum",
        "type",
        "minItems",
        "maxItems",
        "pattern",
        "required",
        "uniqueItems",
        "minProperties",
    ):
        desc = s.get("description")
        return f"{v} {error.validator_value!r}" + (f" ({desc})" if desc else "")
    return s.get("description", "")


def _unexpected_key(error):
    if error.validator != "additionalProperties" or not isinstance(
        error.instance, dict
    ):
        return None
    allowed = set(error.schema.get("properties", {}))
    extra = sorted(set(error.instance) - allowed)
    return extra[0] if extra else None


def _schema_errors(config, schema):
    messages = []
    for err in sorted(
        _Validator(schema).iter_errors(config),
        key=lambda e: list(map(str, e.absolute_path)),
    ):
        path = list(err.absolute_path)
        extra = _unexpected_key(err)
        if extra is not None:
            path = [*path, extra]
            msg = f"config key '{_key(path)}': unknown key ({_allowed(err)})"
        else:
            msg = (
                f"config key '{_key(path)}': bad value {err.instance!r}: {err.message}; "
                f"allowed: {_allowed(err)}"
            )
        messages.append(msg)
    return messages


# --- checks beyond the schema -----------------------------------------------------------------


def _check_sea_states(config):
    for name, ss in config.get("sea_states", {}).items():
        if ss["f_low"] >= ss["f_high"]:
            yield (
                f"config key 'sea_states.{name}.f_low': bad value {ss['f_low']!r}: must be "
                f"below sea_states.{name}.f_high = {ss['f_high']!r} [Hz]"
            )
        fp = 1.0 / ss["Tp"]
        if not ss["f_low"] < fp < ss["f_high"]:
            yield (
                f"config key 'sea_states.{name}.Tp': bad value {ss['Tp']!r}: the peak frequency "
                f"1/Tp = {fp:.4g} Hz must lie between f_low and f_high "
                f"({ss['f_low']}..{ss['f_high']} Hz)"
            )


def _divides(length, dt):
    n = length / dt
    return math.isclose(n, round(n), rel_tol=0, abs_tol=1e-6)


def _check_waves(config):
    waves = config.get("waves", {})
    dt = waves.get("dt")
    if dt is None:
        return
    for label, length in waves.get("durations", {}).items():
        if not _divides(length, dt):
            yield (
                f"config key 'waves.durations.{label}': bad value {length!r}: must be a whole "
                f"multiple of waves.dt = {dt} s"
            )
    if "3h" in waves.get("durations", {}) and waves["durations"]["3h"] < max(
        waves["durations"].values()
    ):
        yield "config key 'waves.durations.3h': must be the longest duration (the reference)"


def _check_tests(config):
    names = set(config.get("sea_states", {}))
    dt = config.get("waves", {}).get("dt")
    for test, spec in config.get("tests", {}).items():
        seq = spec["sequence"]
        for i, ss in enumerate(seq):
            if ss not in names:
                yield (
                    f"config key 'tests.{test}.sequence.{i}': bad value {ss!r}: not a defined "
                    f"sea state; defined: {sorted(names)}"
                )
        if len(set(seq)) != len(seq):
            yield (
                f"config key 'tests.{test}.sequence': bad value {seq!r}: a sea state may appear "
                "only once per test"
            )
        blocks = spec["block_s"]
        if isinstance(blocks, list) and len(blocks) != len(seq):
            yield (
                f"config key 'tests.{test}.block_s': bad value {blocks!r}: needs one length per "
                f"sea state of the sequence ({len(seq)}), or a single number"
            )
            continue
        lengths = blocks if isinstance(blocks, list) else [blocks] * len(seq)
        if spec["ramp_s"] >= min(lengths):
            yield (
                f"config key 'tests.{test}.ramp_s': bad value {spec['ramp_s']!r}: must be "
                f"shorter than the shortest block ({min(lengths)} s)"
            )
        if dt is not None:
            for i, length in enumerate(lengths):
                if not _divides(length, dt):
                    yield (
                        f"config key 'tests.{test}.block_s' (block {i}): bad value {length!r}: "
                        f"must be a whole multiple of waves.dt = {dt} s"
                    )
            if not _divides(spec["ramp_s"], dt):
                yield (
                    f"config key 'tests.{test}.ramp_s': bad value {spec['ramp_s']!r}: must be a "
                    f"whole multiple of waves.dt = {dt} s"
                )


def _ga_blocks(config):
    """(key, GA settings) of every ``<section>.ga`` block (detection, lookup, ...)."""
    for name, section in config.items():
        if isinstance(section, Mapping) and isinstance(section.get("ga"), Mapping):
            yield f"{name}.ga", section["ga"]


def _check_ga(config):
    for key, ga in _ga_blocks(config):
        pop = ga.get("population")
        if pop is not None and pop < 2:
            yield (
                f"config key '{key}.population': bad value {pop!r}: a GA needs at least 2 "
                "individuals"
            )
            continue
        for sub, limit, rel in (
            ("elite", pop, "below"),
            ("tournament_size", pop, "at most"),
        ):
            v = ga.get(sub)
            if v is None or pop is None:
                continue
            if (rel == "below" and v >= limit) or (rel == "at most" and v > limit):
                yield (
                    f"config key '{key}.{sub}': bad value {v!r}: must be {rel} "
                    f"{key}.population = {pop}"
                )
        if ga.get("hall_of_fame") is not None and ga["hall_of_fame"] < ga.get(
            "elite", 0
        ):
            yield (
                f"config key '{key}.hall_of_fame': bad value {ga['hall_of_fame']!r}: must be "
                f">= {key}.elite = {ga['elite']}"
            )
    schemes = config.get("detection", {}).get("schemes", {})
    limits = {"P1": (0, None), "P2": (0, 1), "P3": (0, None), "P4": (0, None)}
    for scheme, spec in schemes.items():
        for gene, (lo, hi) in spec.get("genes", {}).items():
            k = f"detection.schemes.{scheme}.genes.{gene}"
            if not lo < hi:
                yield (
                    f"config key '{k}': bad value {[lo, hi]!r}: GA bounds must be "
                    "[lower, upper] with lower < upper"
                )
            low_lim, high_lim = limits[gene]
            if lo < low_lim or (high_lim is not None and hi > high_lim):
                allowed = f"[{low_lim}, {high_lim if high_lim is not None else 'inf'}]"
                yield (
                    f"config key '{k}': bad value {[lo, hi]!r}: {gene} bounds must lie "
                    f"within {allowed} (eqs 4-6)"
                )


def _check_openfast(config):
    """engine.name: openfast needs an executable (fowtwin.engines.openfast)."""
    from fowtwin.engines.openfast import config_problems

    yield from config_problems(config)


#: Cross-field checks run after the schema, in order; each yields error messages. A stage
#: that adds config keys with relations between them appends its check here.
def _check_lookup_schedule(config):
    lookup = config.get("lookup", {})
    seeds = config.get("waves", {}).get("seeds", [])
    if "seed" in lookup and lookup["seed"] not in seeds:
        yield (
            f"config key 'lookup.seed': bad value {lookup['seed']!r}: must be one of "
            f"waves.seeds {seeds} (the lookup runs on those block trains)"
        )
    lo, hi = lookup.get("zeta_bounds", [0.0, 1.0])
    if not 0 <= lo < hi:
        yield (
            f"config key 'lookup.zeta_bounds': bad value {[lo, hi]!r}: need 0 <= low < high "
            "(the paper's policy is [0, 1]; the engines accept any zeta >= 0)"
        )
    sched = config.get("schedule", {})
    passive = sched.get("passive_sea_state")
    if passive is not None and passive not in config.get("sea_states", {}):
        yield (
            f"config key 'schedule.passive_sea_state': bad value {passive!r}: not a defined "
            f"sea state; defined: {sorted(config.get('sea_states', {}))}"
        )
    schemes = config.get("detection", {}).get("schemes", {})
    for c in sched.get("controllers", []):
        need = "cssc" if c == "pssc" else c
        if c == "pssc" and schemes.get("cssc", {}).get("detector", "cssc") != "cssc":
            yield (
                "config key 'schedule.controllers': bad value 'pssc': needs "
                "detection.schemes.cssc with detector: cssc (PSSC takes its P1)"
            )
        elif c not in ("locked", "passive") and need not in schemes:
            yield (
                f"config key 'schedule.controllers': bad value {c!r}: not locked or passive, "
                f"so it needs detection.schemes.{need} (defined schemes: {sorted(schemes)})"
            )


def _check_forecast(config):
    """The forecast record reaches every dswp scheme's P3; measured records name tests."""
    det = config.get("detection", {})
    fc = config.get("forecast", {})
    horizon = fc.get("horizon_s")
    fixed = det.get("future_window_s")
    for scheme, spec in det.get("schemes", {}).items():
        if spec.get("forecast") != "dswp" or horizon is None:
            continue
        p3 = fixed if fixed is not None else spec.get("genes", {}).get("P3", [0, 0])[1]
        if p3 > horizon:
            yield (
                f"config key 'forecast.horizon_s': bad value {horizon!r}: shorter than P3 = "
                f"{p3!r} s of detection.schemes.{scheme} (forecast: dswp); allowed: >= {p3!r}"
            )
    tests = config.get("tests", {})
    for test in fc.get("probe", {}).get("records", {}):
        if test not in tests:
            yield (
                f"config key 'forecast.probe.records.{test}': bad value {test!r}: not a "
                f"defined test; defined: {sorted(tests)}"
            )


CHECKS: list[Callable[[Mapping], object]] = [
    _check_sea_states,
    _check_waves,
    _check_tests,
    _check_ga,
    _check_openfast,
    _check_lookup_schedule,
    _check_forecast,
]


def _check_sweeps(config):
    """sweeps: keys exist and every point's config is valid (:mod:`fowtwin.sweeps`).

    Every sweep (active or not) is checked: its parameter keys
    (:func:`fowtwin.sweeps.key_problems`); ``zip`` needs equal-length lists and point folders
    must be distinct (:func:`fowtwin.sweeps.sweep_points`); and each point's config must
    itself pass the schema and :data:`CHECKS`.
    """
    schema = None
    for name, spec in (config.get("sweeps") or {}).items():
        base = f"sweeps.{name}"
        bad = sweeps.key_problems(config, name, spec)
        yield from bad
        if bad:
            continue
        try:
            table = sweeps.sweep_points(spec)
        except ConfigError as err:
            yield f"config key '{base}.parameters': {err}"
            continue
        for values in table.to_dict("records"):
            if schema is None:  # read once: the schema file is large
                schema = yaml_text.safe_load(DEFAULT_SCHEMA.read_text(encoding="utf-8"))
            point = sweeps.point_config(config, spec, values)
            messages = _schema_errors(point, schema)
            if not messages:
                messages = [m for check in CHECKS for m in check(point)]
            label = ", ".join(f"{p}={v!r}" for p, v in values.items())
            for msg in messages:
                yield (
                    f"config key '{base}.parameters' (point {label}): the point's "
                    f"config is invalid: {msg}"
                )


def _check_batch_only(config):
    """Settings only a batch engine can honour (lookup.ga.mode: batch, runs.jobs: test).

    Checked here for an ``engine.name`` given in the config; ``auto`` is checked by the
    workflow once resolved (both through
    :func:`fowtwin.workflow.engines.batch_only_problem`).
    """
    from fowtwin.workflow.engines import BATCH_ONLY, batch_only_problem

    name = config.get("engine", {}).get("name", "surrogate")
    if name == "auto":
        return
    for key in BATCH_ONLY:
        problem = batch_only_problem(config, key, name)
        if problem:
            yield problem


CHECKS.append(_check_batch_only)
CHECKS.append(_check_sweeps)


def _check_characterization(config):
    sid = config.get("characterization", {}).get("tmd_sid", {})
    band = sid.get("band_hz")
    if band is not None and not band[0] < band[1]:
        yield (
            f"config key 'characterization.tmd_sid.band_hz': bad value {band!r}: must be an "
            "increasing pair [low, high] in Hz"
        )
    periods, dt = sid.get("periods_s"), sid.get("dt")
    if periods and dt is not None and not dt < min(periods) / 2:
        yield (
            f"config key 'characterization.tmd_sid.dt': bad value {dt!r}: must be below half "
            f"the shortest set-point period ({min(periods)} s) so it does not alias"
        )
    duration = sid.get("duration_s")
    if duration is not None and dt is not None and not _divides(duration, dt):
        yield (
            f"config key 'characterization.tmd_sid.duration_s': bad value {duration!r}: must "
            f"be a whole multiple of characterization.tmd_sid.dt = {dt} s"
        )


CHECKS.append(_check_characterization)


def _check_deck_dir(config):
    """engine.deck_dir must be a readable folder holding one .fst (fowtwin.deck)."""
    from fowtwin.deck import base_deck_dir
    from fowtwin.errors import DeckError

    deck_dir = config.get("engine", {}).get("deck_dir")
    if deck_dir is None:
        return
    try:
        folder = base_deck_dir(deck_dir)
    except DeckError as err:
        yield (
            f"config key 'engine.deck_dir': bad value {deck_dir!r}: {err}; allowed: a "
            "readable OpenFAST deck folder with exactly one .fst file, or null (rosco's deck)"
        )
        return
    import os

    if not os.access(folder, os.R_OK | os.X_OK):
        yield (
            f"config key 'engine.deck_dir': bad value {deck_dir!r}: the folder cannot be "
            "read; allowed: a readable OpenFAST deck folder, or null (rosco's deck)"
        )


CHECKS.append(_check_deck_dir)


def validate_config(config, schema_path=None):
    """Validate a config in place against the schema and the cross-field checks.

    Missing keys that have a schema ``default`` are filled in.

    Parameters
    ----------
    config : dict
        The merged workflow config (modified in place).
    schema_path : str or path-like, optional
        JSON schema in YAML; defaults to ``config/schema.yaml`` of this repository.

    Returns
    -------
    dict
        The same config object.

    Raises
    ------
    ConfigError
        Listing every problem found, each naming the key, the value and what is allowed.
    """
    schema_path = Path(schema_path or DEFAULT_SCHEMA)
    schema = yaml_text.safe_load(schema_path.read_text(encoding="utf-8"))
    messages = _schema_errors(config, schema)
    if not messages:  # cross-field checks assume the schema's shapes
        for check in CHECKS:
            messages.extend(check(config))
    if messages:
        raise ConfigError(
            f"invalid configuration ({len(messages)} problem(s)):\n  - "
            + "\n  - ".join(messages)
        )
    return config


def load_config(*paths, schema_path=None):
    """Load YAML config files (later ones deep-merged over earlier ones) and validate them.

    This reproduces how Snakemake merges ``configfile:`` and ``--configfile``.

    Parameters
    ----------
    *paths : str or path-like
        Config files.
    schema_path : str or path-like, optional
        Schema to validate against.

    Returns
    -------
    dict
        The validated config, defaults filled in.
    """
    config = {}
    for p in paths:
        try:
            data = yaml_text.safe_load(Path(p).read_text(encoding="utf-8")) or {}
        except yaml.YAMLError as err:
            raise ConfigError(f"{p}: not valid YAML: {err}") from err
        _deep_update(config, data)
    return validate_config(config, schema_path)


def _deep_update(base, new):
    for k, v in new.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            _deep_update(base[k], v)
        else:
            base[k] = v
    return base
