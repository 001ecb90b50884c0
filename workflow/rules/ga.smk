# Generic GA stage (fowtwin.ga, fowtwin.workflow.ga): GA_PROBLEMS (common.smk) maps a problem
# name to its fowtwin.workflow.GAProblemSpec; these rules build results/ga/{problem}/gen{g}.nc
# -> best.nc and its convergence figure for every problem, with no stage-specific rules.
# batch: ga_step advances gens_per_step generations per job. scatter: per generation g,
# ga_ask proposes the children (gen{g}_ask.nc), ga_evaluate_individual evaluates one child
# per job (gen{g}/ind{i}.nc) and ga_step gathers them into gen{g}.nc.


localrules:
    ga_ask,
    ga_best,


rule ga_step:
    input:
        unpack(lambda w: fw.step_inputs(GA_PROBLEMS, w.problem, int(w.g))),
    output:
        checkpoint="results/ga/{problem}/gen{g}.nc",
    log:
        "logs/ga/ga_step/{problem}/gen{g}.log",
    params:
        name=lambda w: w.problem,
        mode=lambda w: GA_PROBLEMS[w.problem].mode,
        problem=lambda w: GA_PROBLEMS[w.problem].settings,
        evaluator=lambda w: GA_PROBLEMS[w.problem].evaluator,
        options=lambda w: GA_PROBLEMS[w.problem].options,
        generation=lambda w: int(w.g),
        provenance=lambda w: GA_PROBLEMS[w.problem].provenance,
        max_failure_share=lambda w: GA_PROBLEMS[w.problem].failure.max_share,
    script:
        "../../scripts/ga_step.py"


rule ga_ask:
    input:
        unpack(lambda w: fw.ask_inputs(GA_PROBLEMS, w.problem, int(w.g))),
    output:
        ask="results/ga/{problem}/gen{g}_ask.nc",
    log:
        "logs/ga/ga_ask/{problem}/gen{g}.log",
    params:
        name=lambda w: w.problem,
        problem=lambda w: GA_PROBLEMS[w.problem].settings,
        generation=lambda w: int(w.g),
        provenance=lambda w: GA_PROBLEMS[w.problem].provenance,
    script:
        "../../scripts/ga_ask.py"


rule ga_evaluate_individual:
    input:
        unpack(lambda w: fw.individual_inputs(GA_PROBLEMS, w.problem, int(w.g))),
    output:
        individual="results/ga/{problem}/gen{g}/ind{i}.nc",
    log:
        "logs/ga/ga_evaluate_individual/{problem}/gen{g}/ind{i}.log",
    params:
        index=lambda w: int(w.i),
        evaluator=lambda w: GA_PROBLEMS[w.problem].evaluator,
        evaluator_options=lambda w: GA_PROBLEMS[w.problem].options,
        provenance=lambda w: GA_PROBLEMS[w.problem].provenance,
        penalty=lambda w: GA_PROBLEMS[w.problem].failure.penalty,
        retries=lambda w: GA_PROBLEMS[w.problem].failure.retries,
    script:
        "../../scripts/ga_individual.py"


# best.nc and its convergence figure in one (local) job.
rule ga_best:
    input:
        checkpoint=lambda w: fw.final_checkpoint(GA_PROBLEMS, w.problem),
    output:
        best="results/ga/{problem}/best.nc",
        figure=report(
            "results/figures/ga_{problem}.png",
            caption="../report/ga.rst",
            category="GA convergence",
        ),
    log:
        "logs/ga/ga_best/{problem}.log",
    params:
        provenance=lambda w: GA_PROBLEMS[w.problem].provenance,
    script:
        "../../scripts/ga_best.py"
