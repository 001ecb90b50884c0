# Schedule stage (paper: eqs 8-10, fig 9, Table 5): K(t), C(t) of the three TMDs for every
# controller and test, and the engine case file that the runs stage simulates.


localrules:
    fig09_kc_schedule,
    schedule,


# The schedule of one controller on one test and its engine case file in one job.
rule tmd_schedule:
    input:
        test="results/waves/test_{test}.nc",
        lookup="results/lookup/lookup.nc",
        detection=lambda w: (
            [f"results/detection/{w.controller}_{w.test}.nc"]
            if fw.is_detector(w.controller)
            else []
        ),
        calibration=list(fw.calibration_inputs(config).values()),
    output:
        schedule="results/schedules/{controller}_{test}.nc",
        case="results/cases/{controller}_{test}.nc",
    log:
        "logs/schedule/tmd_schedule/{controller}_{test}.log",
    params:
        controller=lambda w: w.controller,
        mass=config["tmd"]["mass"],
        passive_sea_state=config["schedule"]["passive_sea_state"],
        run=config["runs"],
        provenance=prov(
            "tmd.mass", "schedule.passive_sea_state", "schedule.calibration", "runs"
        ),
    script:
        "../../scripts/schedule_controller.py"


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
