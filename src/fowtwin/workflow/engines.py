"""The engine of the study's simulations, its settings and the files it needs as inputs.

Contract with :mod:`fowtwin.engines`: ``get_engine(name, **settings)`` returns an engine
object with ``name``, ``version``, ``simulate(case)``, ``simulate_batch(cases)`` and
``simulate_constant(...)``. The settings of a rule are :func:`engine_settings` (plain
values, no file paths) plus the rule's inputs named in :data:`ENGINE_INPUTS` (file paths
relative to the work dir), so no rule or caller branches on the engine name.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

__all__ = [
    "BATCH_ENGINES",
    "BATCH_ONLY",
    "ENGINE_INPUTS",
    "OPENFAST_WORK_DIR",
    "batch_only_problem",
    "engine_inputs",
    "engine_settings",
    "resolved_engine",
    "run_retries",
    "runs_per_test",
    "simulate_cases",
    "simulated_case_pattern",
    "stroke_limit",
    "surrogate_engine_attrs",
]

#: Engines whose runs are cheap enough to chain in one process: a GA population evaluated in
#: one call, a test's runs in one job.
BATCH_ENGINES = ("surrogate",)

#: The settings only a batch engine can honour: config key -> (that value, what it makes
#: one job do, the value every engine allows, what that does).
BATCH_ONLY = {
    "lookup.ga.mode": (
        "batch",
        "evaluate a lookup GA's whole population in one call",
        "scatter",
        "one job per individual",
    ),
    "runs.jobs": (
        "test",
        "run every controller of a test one after another in one job",
        "case",
        "one job per run, parallel under SLURM",
    ),
}

#: Folder of the OpenFAST case folders of the runs (finished ones are reused).
OPENFAST_WORK_DIR = "results/runs/openfast"

#: Engine name -> {settings key: file} that the engine needs as rule inputs.
ENGINE_INPUTS = {
    "surrogate": {"model": "results/model/surrogate.nc"},
    "openfast": {},
}


def resolved_engine(config):
    """The engine every simulation runs on (``engine.name: auto`` resolved once). (str)

    Raises
    ------
    fowtwin.errors.EngineError
        For ``openfast`` when no executable is found.
    """
    from fowtwin.engines import resolve_engine

    return resolve_engine(
        config["engine"]["name"], config["engine"]["openfast"]["executable"]
    )


def surrogate_engine_attrs(model):
    """``engine`` and ``engine_version`` of outputs computed on the surrogate model directly.

    Parameters
    ----------
    model : path-like
        ``results/model/surrogate.nc``.

    Returns
    -------
    dict
    """
    from fowtwin.engines.surrogate import load_model

    return {"engine": "surrogate", "engine_version": load_model(model).version}


def engine_inputs(engine):
    """The files ``engine`` takes as rule inputs, {settings key: path}. (dict)

    Raises
    ------
    KeyError
        For an engine without an :data:`ENGINE_INPUTS` entry.
    """
    try:
        return dict(ENGINE_INPUTS[engine])
    except KeyError:
        raise KeyError(
            f"engine {engine!r} has no entry in ENGINE_INPUTS; known: {sorted(ENGINE_INPUTS)}"
        ) from None


def stroke_limit(config):
    """The TMD stroke limit L [m]: ``tmd.stroke_limit_m``, or (null) the smaller stop
    distance of fowtwin's StC template (:func:`fowtwin.deck.stc_stop_positions`). (float)"""
    value = config["tmd"].get("stroke_limit_m")
    if value is not None:
        return float(value)
    from fowtwin.deck import stc_stop_positions

    psp, nsp = stc_stop_positions()
    return float(min(psp, -nsp))


def _openfast_settings(config):
    return {
        **{k: v for k, v in config["engine"]["openfast"].items() if k != "retries"},
        "work_dir": OPENFAST_WORK_DIR,
        "deck_dir": config["engine"]["deck_dir"],
        "tmd_mass": config["tmd"]["mass"],
        "stc_files": config["tmd"].get("stc_files"),
        "stroke_limit": stroke_limit(config),
        "stop_stiffness": float(config["tmd"]["stop_stiffness"]),
        "stop_damping": float(config["tmd"]["stop_damping"]),
    }


def _surrogate_settings(config):
    return {"tmd_mass": config["tmd"]["mass"], "stroke_limit": stroke_limit(config)}


#: Engine name -> its settings from the config (see :func:`engine_settings`).
_SETTINGS = {"surrogate": _surrogate_settings, "openfast": _openfast_settings}


#: Engine name -> the retries of a failed simulation job (engine.openfast.retries).
_RETRIES = {
    "surrogate": lambda config: 0,
    "openfast": lambda config: int(config["engine"]["openfast"]["retries"]),
}


def batch_only_problem(config: Mapping, key: str, engine: str):
    """Why ``engine`` cannot honour the :data:`BATCH_ONLY` setting ``key`` of ``config``.

    The one statement of the rule, used by the config check (``engine.name`` given) and by
    the workflow once ``engine.name: auto`` is resolved.

    Parameters
    ----------
    config : Mapping
        The config, schema defaults filled in (a missing key is not checked).
    key : str
        A key of :data:`BATCH_ONLY`.
    engine : str
        The engine the runs go to.

    Returns
    -------
    str or None
        The message (naming the key, the value, the engine and what to set instead), or
        ``None`` when the setting is fine.
    """
    value, does, other, other_does = BATCH_ONLY[key]
    node = config
    for part in key.split("."):
        node = node.get(part, {}) if isinstance(node, Mapping) else {}
    if node != value or engine in BATCH_ENGINES:
        return None
    name = config.get("engine", {}).get("name", engine)
    via = "" if name == engine else f" (engine.name: {name})"
    return (
        f"config key {key!r}: bad value {value!r}: the {engine!r} engine{via} runs one case "
        f"per job, so it cannot {does}; set {key}: {other!r} ({other_does}), or "
        f"engine.name to one of {list(BATCH_ENGINES)}"
    )


def runs_per_test(config: Mapping, engine: str):
    """Whether the study's runs of one test are one job (``runs.jobs: test``). (bool)

    Raises
    ------
    fowtwin.errors.ConfigError
        For ``runs.jobs: test`` on an engine outside :data:`BATCH_ENGINES`
        (:func:`batch_only_problem`; the config check catches ``engine.name: openfast``, this
        ``auto`` resolving to OpenFAST).
    """
    from fowtwin.errors import ConfigError

    problem = batch_only_problem(config, "runs.jobs", engine)
    if problem:
        raise ConfigError(problem)
    return config["runs"].get("jobs", "case") == "test"


def simulate_cases(cases, runs, *, engine, settings, files, provenance=None):
    """Workflow entry of the runs: simulate case files one after another, write each run.

    Parameters
    ----------
    cases, runs : sequence of path-like
        ``results/cases/{case}.nc`` to read and ``results/runs/{case}.nc`` to write, in the
        same order.
    engine : str
        Engine name (:func:`resolved_engine`).
    settings : Mapping
        :func:`engine_settings`.
    files : Mapping
        The engine's file inputs (:data:`ENGINE_INPUTS`, e.g. the surrogate's ``model``).
    provenance : Mapping, optional
        Attributes of the written runs.

    Returns
    -------
    list of str
        The case names simulated.
    """
    from fowtwin.engines import case_from_dataset, get_engine
    from fowtwin.io import read_dataset, write_dataset

    sim = get_engine(engine, **dict(settings), **dict(files))
    names = []
    for case_path, run_path in zip(cases, runs, strict=True):
        case = case_from_dataset(read_dataset(case_path))
        write_dataset(sim.simulate(case), run_path, provenance=provenance)
        names.append(case.name)
    return names


def simulated_case_pattern(controllers, tests, *, per_test, suffix=".nc"):
    """Regex of the ``{case}`` wildcard of the per-case rule ``results/runs/{case}.nc``.

    Any case name, except (``per_test``) the study's ``{controller}_{test}`` runs, which the
    per-test rule writes, so that no two rules can write the same run. Case names may hold
    dots, so the exclusion looks past the name at the path's ``suffix``.

    Parameters
    ----------
    controllers, tests : sequence of str
    per_test : bool
        :func:`runs_per_test`.
    suffix : str
        What follows ``{case}`` in the rule's output path (the end of the path).

    Returns
    -------
    str
    """
    name = r"[A-Za-z0-9][A-Za-z0-9_.-]*"
    if not per_test or not controllers or not tests:
        return name
    study = "(?:{})_(?:{})".format("|".join(controllers), "|".join(tests))
    return rf"(?!{study}{re.escape(suffix)}$){name}"


def run_retries(config: Mapping, engine: str):
    """Snakemake ``retries:`` of a simulation job on ``engine``. (int)"""
    return _RETRIES[engine](config)


def engine_settings(config: Mapping, engine: str):
    """Settings of ``get_engine(engine, **settings)``, without the file inputs. (dict)

    surrogate: ``tmd_mass`` (checked against the model file) and ``stroke_limit`` (its
    excursions are flagged); openfast: the ``engine.openfast`` keys except ``retries``, plus
    ``work_dir``, ``deck_dir``, ``tmd_mass``, ``stc_files``, ``stroke_limit``,
    ``stop_stiffness`` and ``stop_damping``.
    """
    return _SETTINGS[engine](config)
