# Post-processing stage (paper: "Irregular Wave Sea-State Varying Tests", "CSSC/FSSC v. fix",
# "CSSC v. FSSC", figs 14-18, eqs 11-14, Table 7).


localrules:
    postpro_outputs,
    control_cost,
    postpro,


rule postpro_responses:
    input:
        runs=expand("results/runs/{controller}_{{test}}.nc", controller=CONTROLLERS),
        test="results/waves/test_{test}.nc",
    output:
        responses="results/postpro/responses_{test}.nc",
        csv=report(
            "results/tables/table7_weighted_{test}.csv",
            caption="../report/table7_test.rst",
            category="Post-processing",
        ),
        md="results/tables/table7_weighted_{test}.md",
        provenance="results/tables/table7_weighted_{test}.provenance.yaml",
    log:
        "logs/postpro/postpro_responses/{test}.log",
    priority: 5
    params:
        controllers=CONTROLLERS,
        dofs=config["postpro"]["dofs"],
        options={
            "dofs": config["postpro"]["dofs"],
            "segment_s": config["postpro"]["segment_s"],
            "threshold": config["postpro"]["threshold"],
            "bin_width": config["postpro"]["bin_width_hz"],
            "skip_s": config["postpro"]["skip_s"],
        },
        provenance=prov(
            "schedule.controllers",
            "postpro.dofs",
            "postpro.segment_s",
            "postpro.threshold",
            "postpro.bin_width_hz",
            "postpro.skip_s",
        ),
    script:
        "../../scripts/postpro_responses.py"


# Responses of one test and its Table 7 in one job (above); the figure test's steepness
# statistics, the study's Table 7 and figs 14-18 in one job (below).
rule postpro_outputs:
    input:
        responses=f"results/postpro/responses_{FIG_TEST}.nc",
        test=f"results/waves/test_{FIG_TEST}.nc",
        locked=f"results/runs/locked_{FIG_TEST}.nc",
    output:
        steepness=f"results/postpro/steepness_{FIG_TEST}.nc",
        csv=report(
            "results/tables/table7_weighted.csv",
            caption="../report/table7.rst",
            category="Post-processing",
        ),
        md="results/tables/table7_weighted.md",
        provenance="results/tables/table7_weighted.provenance.yaml",
        fig14=report(
            "results/figures/fig14_split_response.png",
            caption="../report/fig14.rst",
            category="Post-processing",
        ),
        fig15=report(
            "results/figures/fig15_rao.png",
            caption="../report/fig15.rst",
            category="Post-processing",
        ),
        fig16=report(
            "results/figures/fig16_ratio_vs_baselines.png",
            caption="../report/fig16.rst",
            category="Post-processing",
        ),
        fig17=report(
            "results/figures/fig17_steepness.png",
            caption="../report/fig17.rst",
            category="Post-processing",
        ),
        fig18=report(
            "results/figures/fig18_ratio_squares.png",
            caption="../report/fig18.rst",
            category="Post-processing",
        ),
    log:
        "logs/postpro/postpro_outputs.log",
    priority: 5
    params:
        window=config["postpro"]["steepness_window"],
        provenance=prov("postpro.steepness_window"),
    script:
        "../../scripts/postpro_outputs.py"


# What control costs (stroke against the stops, damper power, retuning): one table over
# every controller and test.
rule control_cost:
    input:
        runs=expand(
            "results/runs/{controller}_{test}.nc", controller=CONTROLLERS, test=TESTS
        ),
        schedules=expand(
            "results/schedules/{controller}_{test}.nc",
            controller=CONTROLLERS,
            test=TESTS,
        ),
    output:
        csv=report(
            "results/tables/control_cost.csv",
            caption="../report/control_cost.rst",
            category="Post-processing",
        ),
        md="results/tables/control_cost.md",
        provenance="results/tables/control_cost.provenance.yaml",
    log:
        "logs/postpro/control_cost.log",
    params:
        cases=[[c, t] for c in CONTROLLERS for t in TESTS],
        stroke_limit=fw.stroke_limit(config),
        skip_s=config["postpro"]["skip_s"],
        provenance=prov("schedule.controllers", "tmd.stroke_limit_m", "postpro.skip_s"),
    script:
        "../../scripts/control_cost.py"


rule postpro:
    input:
        expand("results/postpro/responses_{test}.nc", test=TESTS),
        expand(
            "results/tables/table7_weighted_{test}.{ext}",
            test=TESTS,
            ext=["csv", "md", "provenance.yaml"],
        ),
        rules.postpro_outputs.output,
        rules.control_cost.output,
