# Sea-state detection stage (paper: "SS detection scheme and optimization", eqs 3-7,
# Tables 2-3, figs 5-6): GA-tuned CSSC/FSSC detectors per test, PSSC with the CSSC's P1,
# Table 3, fig 6 and one GA convergence figure per problem.
#
# Generic GA chain (fowtwin.ga): GA_PROBLEMS maps a problem name to its settings, mode
# (batch | scatter), evaluator factory ("module:function"), named input files, evaluator
# options and provenance. Any later stage adds its problems with GA_PROBLEMS.update({...})
# and gets results/ga/{problem}/gen{g}.nc -> best.nc from the rules below, with no new rules.
# batch: ga_step advances gens_per_step generations per job. scatter: per generation g,
# ga_ask proposes the children (gen{g}_ask.nc), ga_evaluate_individual evaluates one child
# per job (gen{g}/ind{i}.nc) and ga_step gathers them into gen{g}.nc.
from fowtwin.detection import ga_problem as detection_ga_problem
from fowtwin.ga import ask_inputs, final_checkpoint, individual_inputs, step_inputs

GA_PROBLEMS = {}
GA_PROBLEMS.update(
    {
        f"detection_{scheme}_{test}": {
            **detection_ga_problem(
                scheme,
                f"results/waves/test_{test}.nc",
                genes=spec["genes"],
                generations=spec["generations"],
                ga_settings=config["detection"]["ga"],
                update_interval_s=config["detection"]["update_interval_s"],
                min_waves=config["detection"]["min_waves"],
                forecast=config["detection"]["forecast"],
            ),
            "provenance": prov("detection", "tests", "sea_states", "waves"),
        }
        for scheme, spec in config["detection"]["schemes"].items()
        for test in config["tests"]
    }
)
DETECTION_SCHEMES = [*config["detection"]["schemes"], "pssc"]
FIG06_TEST = "gradual" if "gradual" in config["tests"] else next(iter(config["tests"]))


rule ga_step:
    input:
        unpack(lambda w: step_inputs(GA_PROBLEMS, w.problem, int(w.g))),
    output:
        checkpoint="results/ga/{problem}/gen{g}.nc",
    log:
        "logs/ga/ga_step/{problem}/gen{g}.log",
    wildcard_constraints:
        problem=r"[A-Za-z0-9_]+",
        g=r"\d{3}",
    params:
        name=lambda w: w.problem,
        mode=lambda w: GA_PROBLEMS[w.problem].get("mode", "batch"),
        problem=lambda w: GA_PROBLEMS[w.problem]["problem"],
        evaluator=lambda w: GA_PROBLEMS[w.problem]["evaluator"],
        options=lambda w: GA_PROBLEMS[w.problem]["options"],
        generation=lambda w: int(w.g),
        provenance=lambda w: GA_PROBLEMS[w.problem]["provenance"],
        max_failure_share=lambda w: GA_PROBLEMS[w.problem]
        .get("failure", {})
        .get("max_share", 1.0),
    script:
        "../../scripts/ga_step.py"


rule ga_ask:
    input:
        unpack(lambda w: ask_inputs(GA_PROBLEMS, w.problem, int(w.g))),
    output:
        ask="results/ga/{problem}/gen{g}_ask.nc",
    log:
        "logs/ga/ga_ask/{problem}/gen{g}.log",
    wildcard_constraints:
        problem=r"[A-Za-z0-9_]+",
        g=r"\d{3}",
    params:
        name=lambda w: w.problem,
        problem=lambda w: GA_PROBLEMS[w.problem]["problem"],
        generation=lambda w: int(w.g),
        provenance=lambda w: GA_PROBLEMS[w.problem]["provenance"],
    script:
        "../../scripts/ga_ask.py"


rule ga_evaluate_individual:
    input:
        unpack(lambda w: individual_inputs(GA_PROBLEMS, w.problem, int(w.g))),
    output:
        individual="results/ga/{problem}/gen{g}/ind{i}.nc",
    log:
        "logs/ga/ga_evaluate_individual/{problem}/gen{g}/ind{i}.log",
    wildcard_constraints:
        problem=r"[A-Za-z0-9_]+",
        g=r"\d{3}",
        i=r"\d{3}",
    params:
        index=lambda w: int(w.i),
        evaluator=lambda w: GA_PROBLEMS[w.problem]["evaluator"],
        evaluator_options=lambda w: GA_PROBLEMS[w.problem]["options"],
        provenance=lambda w: GA_PROBLEMS[w.problem]["provenance"],
        penalty=lambda w: GA_PROBLEMS[w.problem].get("failure", {}).get("penalty"),
        retries=lambda w: GA_PROBLEMS[w.problem].get("failure", {}).get("retries", 0),
    script:
        "../../scripts/ga_individual.py"


rule ga_best:
    input:
        checkpoint=lambda w: final_checkpoint(GA_PROBLEMS, w.problem),
    output:
        best="results/ga/{problem}/best.nc",
    log:
        "logs/ga/ga_best/{problem}.log",
    wildcard_constraints:
        problem=r"[A-Za-z0-9_]+",
    params:
        provenance=lambda w: GA_PROBLEMS[w.problem]["provenance"],
    script:
        "../../scripts/ga_best.py"


rule ga_figure:
    input:
        best="results/ga/{problem}/best.nc",
    output:
        figure=report(
            "results/figures/ga_{problem}.png",
            caption="../report/ga.rst",
            category="GA convergence",
        ),
    log:
        "logs/ga/ga_figure/{problem}.log",
    wildcard_constraints:
        problem=r"[A-Za-z0-9_]+",
    script:
        "../../scripts/ga_figure.py"


rule detect_sea_state:
    input:
        train="results/waves/test_{test}.nc",
        best=lambda w: "results/ga/detection_{}_{}/best.nc".format(
            "cssc" if w.scheme == "pssc" else w.scheme, w.test
        ),
    output:
        detection="results/detection/{scheme}_{test}.nc",
    log:
        "logs/detection/detect_sea_state/{scheme}_{test}.log",
    wildcard_constraints:
        scheme="pssc|cssc|fssc",
    params:
        scheme=lambda w: w.scheme,
        test=lambda w: w.test,
        update_interval_s=config["detection"]["update_interval_s"],
        min_waves=config["detection"]["min_waves"],
        forecast=config["detection"]["forecast"],
        provenance=prov("detection", "tests", "sea_states", "waves"),
    script:
        "../../scripts/detection_run.py"


rule table3_detection:
    input:
        detections=expand(
            "results/detection/{scheme}_{test}.nc",
            scheme=DETECTION_SCHEMES,
            test=config["tests"],
        ),
    output:
        csv=report(
            "results/tables/table3_detection.csv",
            caption="../report/table3.rst",
            category="Detection",
        ),
        md="results/tables/table3_detection.md",
    log:
        "logs/detection/table3_detection.log",
    script:
        "../../scripts/detection_table.py"


rule fig06_estimated_period:
    input:
        detections=expand(
            "results/detection/{scheme}_{test}.nc",
            scheme=DETECTION_SCHEMES,
            test=FIG06_TEST,
        ),
    output:
        figure=report(
            "results/figures/fig06_estimated_period.png",
            caption="../report/fig06.rst",
            category="Detection",
        ),
    log:
        "logs/detection/fig06_estimated_period.log",
    script:
        "../../scripts/detection_figure.py"


rule detection:
    input:
        rules.table3_detection.output,
        rules.fig06_estimated_period.output,
        expand(
            "results/figures/ga_detection_{scheme}_{test}.png",
            scheme=config["detection"]["schemes"],
            test=config["tests"],
        ),
