# Runs stage (DESIGN sections 2.6 and 3): one simulation job per case file, with the engine
# of the config. A later stage requests a simulation by writing results/cases/{case}.nc
# (fowtwin.engines.case_to_dataset) and depending on results/runs/{case}.nc. OpenFAST case
# folders live under results/runs/openfast/{case_id}/ (finished ones are reused).
# ENGINE, ENGINE_INPUTS (its files) and RUN_SETTINGS (its get_engine settings) are set in common.smk.
# runs.jobs: test (RUNS_PER_TEST, the surrogate's cheap runs) writes the study's runs of one
# test in one simulate_test job; simulate_case then takes every other case.


localrules:
    runs,


rule simulate_case:
    input:
        **ENGINE_INPUTS,
        case="results/cases/{case}.nc",
    output:
        run="results/runs/{case}.nc",
    log:
        "logs/runs/simulate_case/{case}.log",
    wildcard_constraints:
        case=fw.simulated_case_pattern(CONTROLLERS, TESTS, per_test=RUNS_PER_TEST),
    priority: 5
    retries: fw.run_retries(config, ENGINE)
    threads: 1
    resources:
        # in the rule (not only the profile) so that renamed sweep-point copies keep them
        runtime=int(config["engine"]["openfast"]["timeout_s"] // 60) + 10,
        mem_mb=4000,
    params:
        engine=ENGINE,
        settings=RUN_SETTINGS,
        provenance=prov(engine=ENGINE, settings=RUN_SETTINGS),
    script:
        "../../scripts/simulate_case.py"


if RUNS_PER_TEST:

    rule simulate_test:
        input:
            **ENGINE_INPUTS,
            cases=expand(
                "results/cases/{controller}_{{test}}.nc", controller=CONTROLLERS
            ),
        output:
            runs=expand("results/runs/{controller}_{{test}}.nc", controller=CONTROLLERS),
        log:
            "logs/runs/simulate_test/{test}.log",
        priority: 5
        threads: 1
        resources:
            mem_mb=4000,
        params:
            engine=ENGINE,
            settings=RUN_SETTINGS,
            provenance=prov(engine=ENGINE, settings=RUN_SETTINGS),
        script:
            "../../scripts/simulate_test.py"


# The runs of the study: every controller of the schedule stage on every test (the schedule
# stage writes their case files results/cases/{controller}_{test}.nc).
rule runs:
    input:
        expand(
            "results/runs/{controller}_{test}.nc",
            controller=CONTROLLERS,
            test=TESTS,
        ),
