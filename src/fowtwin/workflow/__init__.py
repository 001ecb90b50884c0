"""The workflow layer: what the Snakemake rule files need from the package (STYLE 1.1).

The rule files import only this package: the study's lists and wildcard constraints
(:mod:`~fowtwin.workflow.config_values`), the engine, its settings and its file inputs
(:mod:`~fowtwin.workflow.engines`), the GA problem specs (:mod:`~fowtwin.workflow.problems`)
and the GA chains' paths and input functions (:mod:`~fowtwin.workflow.ga`). Workflow
entries that read and write files live here too (:mod:`~fowtwin.workflow.detection`).

Names are loaded on first use (PEP 562 module ``__getattr__``): a job script that needs one
helper does not import the GA, archive and detection stacks with it (each costs start-up time
in every job process).
"""

import importlib

#: Public name -> the module that defines it.
_LAZY = {
    "run_characterization_tests": "fowtwin.workflow.characterization",
    "archive_name": "fowtwin.archive",
    "module_name": "fowtwin.sweeps",
    "point_config": "fowtwin.sweeps",
    "sweep_points": "fowtwin.sweeps",
    "ENGINE_ATTRS": "fowtwin.workflow.config_values",
    "SYNTHESIS_KEYS": "fowtwin.workflow.config_values",
    "config_values": "fowtwin.workflow.config_values",
    "controllers": "fowtwin.workflow.config_values",
    "detection_schemes": "fowtwin.workflow.config_values",
    "dswp_tests": "fowtwin.workflow.config_values",
    "scheme_specs": "fowtwin.workflow.config_values",
    "forecast_settings": "fowtwin.workflow.config_values",
    "probe_record_inputs": "fowtwin.workflow.config_values",
    "write_probe": "fowtwin.workflow.forecast",
    "write_forecast": "fowtwin.workflow.forecast",
    "forecast_dataset": "fowtwin.workflow.forecast",
    "fig_test": "fowtwin.workflow.config_values",
    "ga_schemes": "fowtwin.workflow.config_values",
    "inherit_engine": "fowtwin.workflow.config_values",
    "provenance": "fowtwin.workflow.config_values",
    "provenance_of": "fowtwin.workflow.config_values",
    "reference_trains": "fowtwin.workflow.config_values",
    "synthesis": "fowtwin.workflow.config_values",
    "tests": "fowtwin.workflow.config_values",
    "tuned_scheme": "fowtwin.workflow.config_values",
    "wildcard_constraints": "fowtwin.workflow.config_values",
    "committed_reference": "fowtwin.workflow.validation",
    "run_validation_compare": "fowtwin.workflow.validation",
    "run_cpu_seconds": "fowtwin.workflow.validation",
    "validation_case_names": "fowtwin.workflow.validation",
    "validation_openfast_settings": "fowtwin.workflow.validation",
    "validation_references": "fowtwin.workflow.validation",
    "ENGINE_INPUTS": "fowtwin.workflow.engines",
    "OPENFAST_WORK_DIR": "fowtwin.workflow.engines",
    "engine_inputs": "fowtwin.workflow.engines",
    "engine_settings": "fowtwin.workflow.engines",
    "resolved_engine": "fowtwin.workflow.engines",
    "run_retries": "fowtwin.workflow.engines",
    "runs_per_test": "fowtwin.workflow.engines",
    "simulated_case_pattern": "fowtwin.workflow.engines",
    "stroke_limit": "fowtwin.workflow.engines",
    "surrogate_engine_attrs": "fowtwin.workflow.engines",
    "GA_MODES": "fowtwin.workflow.ga",
    "GAProblemSpec": "fowtwin.workflow.ga",
    "ask_inputs": "fowtwin.workflow.ga",
    "ask_path": "fowtwin.workflow.ga",
    "chain_generations": "fowtwin.workflow.ga",
    "chain_outputs": "fowtwin.workflow.ga",
    "one_job_problems": "fowtwin.workflow.ga",
    "problem_pattern": "fowtwin.workflow.ga",
    "checkpoint_path": "fowtwin.workflow.ga",
    "final_checkpoint": "fowtwin.workflow.ga",
    "individual_inputs": "fowtwin.workflow.ga",
    "individual_path": "fowtwin.workflow.ga",
    "previous_generation": "fowtwin.workflow.ga",
    "step_inputs": "fowtwin.workflow.ga",
    "BATCH_ENGINES": "fowtwin.workflow.engines",
    "BATCH_ONLY": "fowtwin.workflow.engines",
    "batch_only_problem": "fowtwin.workflow.engines",
    "detection_problem": "fowtwin.workflow.problems",
    "ga_problems": "fowtwin.workflow.problems",
    "lookup_problem": "fowtwin.workflow.problems",
    "lookup_train": "fowtwin.workflow.problems",
    "calibration_inputs": "fowtwin.workflow.problems",
    "is_detector": "fowtwin.schedule",
    "lookup_checkpoints": "fowtwin.workflow.problems",
}


def __getattr__(name):
    try:
        module = _LAZY[name]
    except KeyError:
        raise AttributeError(
            f"module 'fowtwin.workflow' has no attribute {name!r}"
        ) from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted([*globals(), *_LAZY])


__all__ = [
    "run_characterization_tests",
    "archive_name",
    "module_name",
    "point_config",
    "sweep_points",
    "BATCH_ENGINES",
    "BATCH_ONLY",
    "ENGINE_ATTRS",
    "ENGINE_INPUTS",
    "GA_MODES",
    "OPENFAST_WORK_DIR",
    "SYNTHESIS_KEYS",
    "GAProblemSpec",
    "ask_inputs",
    "ask_path",
    "chain_generations",
    "chain_outputs",
    "checkpoint_path",
    "config_values",
    "controllers",
    "detection_problem",
    "detection_schemes",
    "dswp_tests",
    "engine_inputs",
    "forecast_settings",
    "engine_settings",
    "fig_test",
    "final_checkpoint",
    "ga_problems",
    "ga_schemes",
    "individual_inputs",
    "individual_path",
    "inherit_engine",
    "calibration_inputs",
    "lookup_checkpoints",
    "lookup_problem",
    "lookup_train",
    "one_job_problems",
    "previous_generation",
    "problem_pattern",
    "probe_record_inputs",
    "provenance",
    "provenance_of",
    "reference_trains",
    "resolved_engine",
    "run_retries",
    "runs_per_test",
    "scheme_specs",
    "simulated_case_pattern",
    "step_inputs",
    "stroke_limit",
    "surrogate_engine_attrs",
    "synthesis",
    "tests",
    "tuned_scheme",
    "wildcard_constraints",
    "committed_reference",
    "run_validation_compare",
    "run_cpu_seconds",
    "validation_case_names",
    "validation_openfast_settings",
    "validation_references",
    "forecast_dataset",
    "is_detector",
    "write_forecast",
    "write_probe",
    "batch_only_problem",
]
