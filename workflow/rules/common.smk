# Workflow plumbing only: the study's lists, the engine, the GA problems, wildcard constraints
# and provenance, all from fowtwin.workflow. Every stage file uses these names and defines
# none that another stage file uses, so the stage files can be included in any order.
import fowtwin.workflow as fw

CONTROLLERS = fw.controllers(config)
# the controllers that follow a sea-state detector (their schedules read its detection)
DETECTORS = [c for c in CONTROLLERS if fw.is_detector(c)]
TESTS = fw.tests(config)
SEA_STATES = list(config["sea_states"])
GA_SCHEMES = fw.ga_schemes(config)
DETECTION_SCHEMES = fw.detection_schemes(config)
# scheme -> detector, forecast source (designed | dswp) and fixed parameters
SCHEME_SPECS = fw.scheme_specs(config)
# tests whose forecast record a dswp scheme reads, and the forecast settings
DSWP_TESTS = fw.dswp_tests(config)
FORECAST = fw.forecast_settings(config)
FIG_TEST = fw.fig_test(config)
SYNTHESIS = fw.synthesis(config)
SYNTHESIS_KEYS = [f"waves.{k}" for k in fw.SYNTHESIS_KEYS]
# The engine every simulation runs on (engine.name: auto resolved once, with a logged warning
# when it falls back to the surrogate), its files as rule inputs and its get_engine settings.
ENGINE = fw.resolved_engine(config)
ENGINE_INPUTS = fw.engine_inputs(ENGINE)
RUN_SETTINGS = fw.engine_settings(config, ENGINE)
# runs.jobs: test -> the study's runs of one test are one job (runs.smk)
RUNS_PER_TEST = fw.runs_per_test(config, ENGINE)
# GA problem name -> fowtwin.workflow.GAProblemSpec (detection and lookup; rules in ga.smk).
GA_PROBLEMS = fw.ga_problems(config, engine=ENGINE)


wildcard_constraints:
    **fw.wildcard_constraints(config, GA_PROBLEMS),


def prov(*keys, **values):
    """Provenance of a rule's outputs: exactly the config keys it uses (plus resolved values)."""
    return fw.provenance(config, keys, values=values)
