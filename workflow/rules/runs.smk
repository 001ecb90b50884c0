# Runs stage (DESIGN sections 2.6 and 3): one simulation job per case file, with the engine
# of the config. A later stage requests a simulation by writing results/cases/{case}.nc
# (fowtwin.engines.case_to_dataset) and depending on results/runs/{case}.nc. OpenFAST case
# folders live under results/runs/openfast/{case_id}/ (finished ones are reused).
# RUN_ENGINE and RUN_OPTIONS (the resolved engine and its options) are set in common.smk.


rule simulate_case:
    input:
        case="results/cases/{case}.nc",
        model=["results/model/surrogate.nc"] if RUN_ENGINE == "surrogate" else [],
    output:
        run="results/runs/{case}.nc",
    log:
        "logs/runs/simulate_case/{case}.log",
    wildcard_constraints:
        case=r"[A-Za-z0-9][A-Za-z0-9_.-]*",
    retries: config["engine"]["openfast"]["retries"] if RUN_ENGINE == "openfast" else 0
    threads: 1
    resources:
        # in the rule (not only the profile) so that renamed sweep-point copies keep them
        runtime=int(config["engine"]["openfast"]["timeout_s"] // 60) + 10,
        mem_mb=4000,
    params:
        engine=RUN_ENGINE,
        settings=RUN_OPTIONS,
        provenance=prov("engine", "tmd"),
    script:
        "../../scripts/simulate_case.py"


# The runs of the study: every controller of the schedule stage on every test (the schedule
# stage writes their case files results/cases/{controller}_{test}.nc).
rule runs:
    input:
        expand(
            "results/runs/{controller}_{test}.nc",
            controller=config["schedule"]["controllers"],
            test=config["tests"],
        ),
