"""Config values as the rules use them: the study's lists, wildcard constraints, provenance.

Every stage file takes its lists (controllers, tests, schemes, the figure test) and its
provenance from here, so no stage file defines a name another one uses.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from fowtwin.io import provenance as _provenance
from fowtwin.sweeps import get_config_value

__all__ = [
    "SYNTHESIS_KEYS",
    "ENGINE_ATTRS",
    "config_values",
    "controllers",
    "detection_schemes",
    "dswp_tests",
    "fig_test",
    "forecast_settings",
    "ga_schemes",
    "inherit_engine",
    "provenance_of",
    "probe_record_inputs",
    "provenance",
    "reference_trains",
    "scheme_specs",
    "synthesis",
    "tests",
    "tuned_scheme",
    "wildcard_constraints",
]

#: ``waves`` keys of the wave synthesis shared by every train (block trains and tests).
SYNTHESIS_KEYS = (
    "dt",
    "n_components",
    "alpha",
    "cutoff",
    "cutoff_fraction",
    "apply_c_cal",
)


def _alternatives(names):
    """A regex matching exactly one of ``names`` (nothing when empty). (str)"""
    return "|".join(str(n) for n in names) or "(?!)"


def controllers(config):
    """The simulated controllers, in config order (``schedule.controllers``). (list of str)"""
    return list(config["schedule"]["controllers"])


def tests(config):
    """The sea-state-varying tests, in config order. (list of str)"""
    return list(config["tests"])


def ga_schemes(config):
    """Detection schemes tuned by a GA (``detection.schemes``). (list of str)"""
    return list(config["detection"]["schemes"])


def detection_schemes(config):
    """Every detector that runs: the GA-tuned schemes plus PSSC (CSSC's P1). (list of str)"""
    return [*ga_schemes(config), "pssc"]


def scheme_specs(config):
    """How each detection scheme runs: detector, forecast source and fixed parameters.

    Returns
    -------
    dict
        Scheme name (:func:`detection_schemes`) -> ``{"detector": pssc | cssc | fssc,
        "forecast": designed | dswp | None, "fixed": {"P3": ...} or {}}``; ``fixed`` holds
        ``detection.future_window_s`` for the fssc schemes when it is set.
    """
    det = config["detection"]
    p3 = det.get("future_window_s")
    out = {}
    for name, spec in det["schemes"].items():
        fssc = spec["detector"] == "fssc"
        out[name] = {
            "detector": spec["detector"],
            "forecast": spec.get("forecast") if fssc else None,
            "fixed": {"P3": float(p3)} if fssc and p3 is not None else {},
        }
    out["pssc"] = {"detector": "pssc", "forecast": None, "fixed": {}}
    return out


def dswp_tests(config):
    """Tests whose forecast record a scheme uses (every test if a scheme has forecast dswp). (list)"""
    dswp = any(
        s.get("forecast") == "dswp" for s in config["detection"]["schemes"].values()
    )
    return tests(config) if dswp else []


def forecast_settings(config):
    """The ``forecast`` section as the forecast rules pass it (without the measured records). (dict)"""
    fc = config["forecast"]
    return {
        "probe": {k: v for k, v in fc["probe"].items() if k != "records"},
        "predictor": dict(fc["predictor"]),
        "horizon_s": float(fc["horizon_s"]),
    }


def probe_record_inputs(config, test):
    """The measured probe record of a test and its train (``forecast.probe.records``). (dict)

    Empty when the test uses the virtual probe; else ``record`` (the file, a rule input so
    that a new file reruns the stage) and ``train`` (the test train it must cover).
    """
    record = config["forecast"]["probe"]["records"].get(test)
    if record is None:
        return {}
    return {"record": record, "train": f"results/waves/test_{test}.nc"}


def tuned_scheme(scheme):
    """The GA-tuned scheme whose parameters a detector uses (PSSC: the CSSC's P1). (str)"""
    return "cssc" if scheme == "pssc" else scheme


def fig_test(config):
    """The test shown in the single-test figures: ``gradual`` if defined, else the first. (str)"""
    return "gradual" if "gradual" in config["tests"] else next(iter(config["tests"]))


def wildcard_constraints(config, problems=()):
    """Global wildcard constraints of the workflow, built from the config's lists.

    Parameters
    ----------
    config : Mapping
    problems : iterable of str
        GA problem names.

    Returns
    -------
    dict
        Wildcard name -> regex.
    """
    return {
        "sea_state": _alternatives(config["sea_states"]),
        "test": _alternatives(config["tests"]),
        "seed": r"\d+",
        "duration": _alternatives(config["waves"]["durations"]),
        "controller": _alternatives(controllers(config)),
        "scheme": _alternatives(detection_schemes(config)),
        "problem": _alternatives(sorted(problems)),
        "g": r"\d{3}",
        "i": r"\d{3}",
    }


def synthesis(config):
    """Wave-synthesis settings shared by every train. (dict)"""
    return {k: config["waves"][k] for k in SYNTHESIS_KEYS}


def reference_trains(config):
    """(sea_state, seed) -> path of the reference (3h) train, in config order. (dict)"""
    return {
        (ss, seed): f"results/waves/trains/{ss}_seed{seed}_3h.nc"
        for ss in config["sea_states"]
        for seed in config["waves"]["seeds"]
    }


def config_values(config, keys: Iterable[str]):
    """The values of dotted config keys (``"waves.dt"``, ``"sea_states.SS1"``). (dict)"""
    return {k: get_config_value(config, k) for k in keys}


def provenance(config, keys: Iterable[str], *, values: Mapping | None = None):
    """Provenance attrs of a rule's outputs: exactly the config values the rule uses.

    A rule's ``params.provenance`` is part of Snakemake's ``params`` rerun trigger, so it
    holds the rule's own config values and nothing else: a change elsewhere in the config
    leaves the rule's outputs in place.

    Parameters
    ----------
    config : Mapping
    keys : iterable of str
        Dotted config keys the rule uses (their values are recorded).
    values : Mapping, optional
        Further resolved values (e.g. ``{"engine": "surrogate"}``, the engine that runs
        instead of ``engine.name: auto``).

    Returns
    -------
    dict
        Attributes for :func:`fowtwin.io.write_dataset` (:func:`fowtwin.io.provenance`).
    """
    keys = list(keys)
    section = {**config_values(config, keys), **dict(values or {})}
    return _provenance(", ".join(section), section)


#: Attributes naming the simulation engine behind a dataset (set by the engines).
ENGINE_ATTRS = ("engine", "engine_version")


#: Attributes :func:`provenance` writes, plus the engine's.
PROVENANCE_ATTRS = (
    "fowtwin_version",
    "config_section",
    "config_sha256",
    "config_yaml",
    *ENGINE_ATTRS,
)


def provenance_of(attrs):
    """The provenance attributes (:data:`PROVENANCE_ATTRS`) of a dataset's attrs. (dict)"""
    return {k: attrs[k] for k in PROVENANCE_ATTRS if k in attrs}


def inherit_engine(provenance_attrs, *sources):
    """Provenance attrs plus the engine attrs found in input datasets' attributes.

    Parameters
    ----------
    provenance_attrs : Mapping or None
        The rule's provenance (:func:`provenance`).
    *sources : Mapping
        Attributes of the input datasets (``ds.attrs``); the first that names an engine
        gives ``engine`` and ``engine_version``.

    Returns
    -------
    dict
    """
    out = dict(provenance_attrs or {})
    for attrs in sources:
        if "engine" in attrs:
            out.update({k: str(attrs[k]) for k in ENGINE_ATTRS if k in attrs})
            break
    return out
