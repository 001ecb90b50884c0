"""The workflow layer: what the Snakemake rule files need from the package (STYLE 1.1).

The rule files import only this package: the study's lists and wildcard constraints
(:mod:`~fowtwin.workflow.config_values`), the engine, its settings and its file inputs
(:mod:`~fowtwin.workflow.engines`), the GA problem specs (:mod:`~fowtwin.workflow.problems`)
and the GA chains' paths and input functions (:mod:`~fowtwin.workflow.ga`). Workflow
entries that read and write files live here too (:mod:`~fowtwin.workflow.detection`).
"""

from fowtwin.archive import archive_name
from fowtwin.sweeps import module_name, point_config, sweep_points
from fowtwin.workflow.config_values import (
    ENGINE_ATTRS,
    SYNTHESIS_KEYS,
    config_values,
    controllers,
    detection_schemes,
    fig_test,
    ga_schemes,
    inherit_engine,
    provenance,
    provenance_of,
    reference_trains,
    synthesis,
    tests,
    tuned_scheme,
    wildcard_constraints,
)
from fowtwin.workflow.engines import (
    ENGINE_INPUTS,
    OPENFAST_WORK_DIR,
    engine_inputs,
    engine_settings,
    resolved_engine,
    run_retries,
    surrogate_engine_attrs,
)
from fowtwin.workflow.ga import (
    GA_MODES,
    GAProblemSpec,
    ask_inputs,
    ask_path,
    chain_generations,
    checkpoint_path,
    final_checkpoint,
    individual_inputs,
    individual_path,
    previous_generation,
    step_inputs,
)
from fowtwin.workflow.problems import (
    BATCH_ENGINES,
    detection_problem,
    ga_problems,
    lookup_problem,
    lookup_train,
)

__all__ = [
    "archive_name",
    "module_name",
    "point_config",
    "sweep_points",
    "BATCH_ENGINES",
    "ENGINE_ATTRS",
    "ENGINE_INPUTS",
    "GA_MODES",
    "OPENFAST_WORK_DIR",
    "SYNTHESIS_KEYS",
    "GAProblemSpec",
    "ask_inputs",
    "ask_path",
    "chain_generations",
    "checkpoint_path",
    "config_values",
    "controllers",
    "detection_problem",
    "detection_schemes",
    "engine_inputs",
    "engine_settings",
    "fig_test",
    "final_checkpoint",
    "ga_problems",
    "ga_schemes",
    "individual_inputs",
    "individual_path",
    "inherit_engine",
    "lookup_problem",
    "lookup_train",
    "previous_generation",
    "provenance",
    "provenance_of",
    "reference_trains",
    "resolved_engine",
    "run_retries",
    "step_inputs",
    "surrogate_engine_attrs",
    "synthesis",
    "tests",
    "tuned_scheme",
    "wildcard_constraints",
]
