# Schedule stage (paper: eqs 8-10, fig 9, Table 5): K(t), C(t) of the three TMDs for every
# controller and test, and the engine case file that the runs stage simulates.


localrules:
    fig09_kc_schedule,
    schedule,


# The schedules of every controller on one test and their engine case files in one job.
rule tmd_schedule:
    input:
        test="results/waves/test_{test}.nc",
        lookup="results/lookup/lookup.nc",
        detections=expand(
            "results/detection/{controller}_{{test}}.nc", controller=DETECTORS
        ),
        calibration=list(fw.calibration_inputs(config).values()),
    output:
        schedules=expand(
            "results/schedules/{controller}_{{test}}.nc", controller=CONTROLLERS
        ),
        cases=expand("results/cases/{controller}_{{test}}.nc", controller=CONTROLLERS),
    log:
        "logs/schedule/tmd_schedule/{test}.log",
    priority: 5
    params:
        controllers=CONTROLLERS,
        detectors=DETECTORS,
        mass=config["tmd"]["mass"],
        passive_sea_state=config["schedule"]["passive_sea_state"],
        run={k: config["runs"][k] for k in ("fidelity", "dt")},
        provenance=prov(
            "tmd.mass",
            "schedule.passive_sea_state",
            "schedule.calibration",
            "runs.fidelity",
            "runs.dt",
        ),
    script:
        "../../scripts/schedule_test.py"


rule fig09_kc_schedule:
    input:
        schedules=expand(
            "results/schedules/{controller}_{test}.nc",
            controller=CONTROLLERS,
            test=FIG_TEST,
        ),
        test=f"results/waves/test_{FIG_TEST}.nc",
    output:
        figure=report(
            "results/figures/fig09_kc_schedule.png",
            caption="../report/fig09.rst",
            category="Lookup and schedules",
        ),
    log:
        "logs/schedule/fig09_kc_schedule.log",
    params:
        controllers=CONTROLLERS,
    script:
        "../../scripts/schedule_figure.py"


rule schedule:
    input:
        expand(
            "results/schedules/{controller}_{test}.nc",
            controller=CONTROLLERS,
            test=TESTS,
        ),
        rules.fig09_kc_schedule.output,
