# Schedule stage (paper: eqs 8-10, fig 9, Table 5): K(t), C(t) of the three TMDs for every
# controller and test, and the engine case file that the runs stage simulates.
CONTROLLERS = config["schedule"]["controllers"]
FIG_TEST = "gradual" if "gradual" in config["tests"] else next(iter(config["tests"]))


rule tmd_schedule:
    input:
        lookup="results/lookup/lookup.nc",
        detection=lambda w: (
            []
            if w.controller == "fixed"
            else [f"results/detection/{w.controller}_{w.test}.nc"]
        ),
        calibration=(
            ["results/characterization/tmd_sid.nc"]
            if config["schedule"]["calibration"] == "characterization"
            else []
        ),
    output:
        schedule="results/schedules/{controller}_{test}.nc",
    log:
        "logs/schedule/tmd_schedule/{controller}_{test}.log",
    wildcard_constraints:
        controller="fixed|pssc|cssc|fssc",
    params:
        controller=lambda w: w.controller,
        mass=config["tmd"]["mass"],
        fixed_sea_state=config["schedule"]["fixed_sea_state"],
        provenance=prov("schedule", "lookup", "detection", "tmd"),
    script:
        "../../scripts/schedule_controller.py"


rule controller_case:
    input:
        test="results/waves/test_{test}.nc",
        schedule="results/schedules/{controller}_{test}.nc",
    output:
        case="results/cases/{controller}_{test}.nc",
    log:
        "logs/schedule/controller_case/{controller}_{test}.log",
    wildcard_constraints:
        controller="fixed|pssc|cssc|fssc",
    params:
        run=config["runs"],
        provenance=prov("schedule", "runs"),
    script:
        "../../scripts/schedule_case.py"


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
            test=config["tests"],
        ),
        rules.fig09_kc_schedule.output,
