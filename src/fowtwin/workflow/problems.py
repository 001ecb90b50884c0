"""The study's GA problems, built once from the config (``workflow/rules/common.smk``).

* ``detection_{scheme}_{test}``: the detector parameters of one GA-tuned scheme on one test
  (eqs 3-7, Table 2), evaluated by :func:`fowtwin.detection.ga_evaluator`;
* ``lookup_{sea_state}``: the damping ratio ζ of one sea-state block (eqs 8-9), evaluated by
  :func:`fowtwin.lookup.ga_evaluator` on the resolved engine.
"""

from __future__ import annotations

from collections.abc import Mapping

from fowtwin.detection import PARAMETER_UNITS
from fowtwin.errors import ConfigError
from fowtwin.ga.problem import failure_policy, problem_settings
from fowtwin.workflow.config_values import provenance, scheme_specs, tests
from fowtwin.workflow.engines import (
    batch_only_problem,
    engine_inputs,
    engine_settings,
    resolved_engine,
    stroke_limit,
)
from fowtwin.workflow.ga import GAProblemSpec, chain_generations, checkpoint_path

__all__ = [
    "detection_problem",
    "ga_problems",
    "calibration_inputs",
    "lookup_checkpoints",
    "lookup_problem",
    "lookup_train",
]

#: The characterization's TMD calibration (eq. 10, Table 5) that
#: ``schedule.calibration: characterization`` commands through.
CALIBRATION_FILE = "results/characterization/tmd_sid.nc"


def calibration_inputs(config):
    """``{"calibration": path}`` for ``schedule.calibration: characterization``, else empty
    (the ideal calibration, eq. 8, needs no file). (dict)"""
    if config["schedule"]["calibration"] == "characterization":
        return {"calibration": CALIBRATION_FILE}
    return {}


#: Engines that evaluate a whole GA population in one call (``mode: batch``); any other
#: engine needs ``mode: scatter`` (one job per individual).
#: Config keys of the lookup GA (besides the engine's settings).
_LOOKUP_KEYS = (
    "lookup.seed",
    "lookup.ga",
    "lookup.generations",
    "lookup.n_waves",
    "lookup.ramp_s",
    "lookup.dt",
    "lookup.fidelity",
    "lookup.weights",
    "lookup.zeta_bounds",
    "lookup.stroke_exceedance",
    "tmd.mass",
    "tmd.stroke_limit_m",
    "schedule.calibration",
)


def lookup_train(config, sea_state):
    """The 1 h block train the lookup GA of ``sea_state`` runs on (seed ``lookup.seed``). (str)"""
    return f"results/waves/trains/{sea_state}_seed{config['lookup']['seed']}_1h.nc"


def lookup_checkpoints(problems, sea_state):
    """Every checkpoint of the lookup GA of ``sea_state`` (each generation in scatter mode,
    each step's in batch mode): the populations of :func:`fowtwin.lookup.landscape`.
    (list of str)"""
    spec = problems[f"lookup_{sea_state}"]
    gens = (
        range(spec.generations + 1)
        if spec.mode == "scatter"
        else chain_generations(spec.generations, spec.gens_per_step)
    )
    return [checkpoint_path(spec.name, g) for g in gens]


def detection_problem(config: Mapping, scheme: str, test: str):
    """The GA tuning one detector (``detection.schemes.{scheme}``) on one test.

    Returns
    -------
    GAProblemSpec
    """
    det = config["detection"]
    spec = det["schemes"][scheme]
    bounds = {
        k: {"low": float(lo), "high": float(hi), "units": PARAMETER_UNITS[k]}
        for k, (lo, hi) in dict(spec["genes"]).items()
    }
    run = scheme_specs(config)[scheme]
    fixed = run["fixed"]
    future_max = fixed.get("P3", bounds["P3"]["high"] if "P3" in bounds else 0.0)
    for gene in fixed:
        del bounds[gene]
    keys = [
        f"detection.schemes.{scheme}",
        "detection.ga",
        "detection.update_interval_s",
        "detection.min_waves",
    ]
    if run["detector"] == "fssc":  # only the fssc schemes read the fixed P3
        keys.append("detection.future_window_s")
    inputs = {"train": f"results/waves/test_{test}.nc"}
    options = {
        "scheme": run["detector"],
        "gene_names": list(bounds),
        "update_interval_s": float(det["update_interval_s"]),
        "past_max_s": bounds["P1"]["high"],
        "future_max_s": future_max,
        "min_waves": int(det["min_waves"]),
        "fixed_genes": fixed,
    }
    if run["forecast"] == "dswp":
        evaluator = "fowtwin.forecast.fssc:ga_evaluator"
        inputs["forecast"] = f"results/forecast/{test}.nc"
    else:
        evaluator = "fowtwin.detection:ga_evaluator"
        options["forecast"] = run["forecast"] or "designed"
    return GAProblemSpec(
        name=f"detection_{scheme}_{test}",
        settings=problem_settings(bounds, det["ga"], generations=spec["generations"]),
        mode=det["ga"].get("mode", "batch"),
        evaluator=evaluator,
        inputs=inputs,
        options=options,
        provenance=provenance(config, keys),
        failure=failure_policy(det["ga"]),
    )


def lookup_problem(config: Mapping, sea_state: str, *, engine: str):
    """The GA finding ζ of one sea-state block on ``engine``.

    ``lookup.ga.mode`` says how the population is evaluated; ``batch`` needs an engine of
    :data:`~fowtwin.workflow.engines.BATCH_ENGINES`
    (:func:`~fowtwin.workflow.engines.batch_only_problem`; the config check catches
    ``engine.name: openfast``, this ``auto`` resolving to OpenFAST).

    Returns
    -------
    GAProblemSpec

    Raises
    ------
    ConfigError
        If ``lookup.ga.mode`` is ``batch`` and ``engine`` cannot evaluate a population in one
        call.
    """
    lk = config["lookup"]
    mode = lk["ga"].get("mode", "batch")
    problem = batch_only_problem(config, "lookup.ga.mode", engine)
    if problem:
        raise ConfigError(problem)
    lo, hi = lk["zeta_bounds"]
    genes = {"zeta": {"low": float(lo), "high": float(hi), "units": "1"}}
    settings = engine_settings(config, engine)
    return GAProblemSpec(
        name=f"lookup_{sea_state}",
        settings=problem_settings(genes, lk["ga"], generations=lk["generations"]),
        mode=mode,
        evaluator="fowtwin.lookup:ga_evaluator",
        inputs={
            "train": lookup_train(config, sea_state),
            **calibration_inputs(config),
            **engine_inputs(engine),
        },
        options={
            "sea_state": sea_state,
            "n_waves": int(lk["n_waves"]),
            "ramp_s": float(lk["ramp_s"]),
            "mass": float(config["tmd"]["mass"]),
            "dt": float(lk["dt"]),
            "fidelity": lk["fidelity"],
            "weights": dict(lk["weights"]) if lk["weights"] else None,
            "stroke_limit": stroke_limit(config),
            "stroke_exceedance": float(lk["stroke_exceedance"]),
            "engine": engine,
            "engine_settings": settings,
        },
        provenance=provenance(
            config,
            _LOOKUP_KEYS,
            values={"engine": engine, "engine_settings": settings},
        ),
        failure=failure_policy(lk["ga"]),
    )


def ga_problems(config: Mapping, *, engine: str | None = None):
    """Every GA problem of the study, by name.

    Parameters
    ----------
    config : Mapping
        The validated config.
    engine : str, optional
        The resolved engine of the lookup GAs (default: :func:`resolved_engine`).

    Returns
    -------
    dict of str to GAProblemSpec
    """
    engine = engine or resolved_engine(config)
    specs = [
        detection_problem(config, scheme, test)
        for scheme in config["detection"]["schemes"]
        for test in tests(config)
    ]
    specs += [lookup_problem(config, ss, engine=engine) for ss in config["sea_states"]]
    return {s.name: s for s in specs}
