# Generic GA stage (fowtwin.ga, fowtwin.workflow.ga): GA_PROBLEMS (common.smk) maps a problem
# name to its fowtwin.workflow.GAProblemSpec; these rules build results/ga/{problem}/gen{g}.nc
# -> best.nc and its convergence figure for every problem, with no stage-specific rules.
# batch: ga_step advances gens_per_step generations per job; a chain of one step (the
# surrogate's usual case) is one ga_chain_{problem} job instead (checkpoints and best.nc).
# scatter: per generation g, ga_ask proposes the children (gen{g}_ask.nc),
# ga_evaluate_individual evaluates one child per job (gen{g}/ind{i}.nc) and ga_step gathers
# them into gen{g}.nc. ga_figures plots every problem's convergence in one job.


localrules:
    ga_ask,
    ga_best,
    ga_figures,


# One rule per one-job chain: its checkpoint names depend on the problem's generations, and a
# rule's outputs must share their wildcards.
for _name in fw.one_job_problems(GA_PROBLEMS):
    _spec, _files = GA_PROBLEMS[_name], fw.chain_outputs(GA_PROBLEMS, _name)

    rule:
        name:
            f"ga_chain_{_name}"
        input:
            **_spec.inputs,
        output:
            checkpoints=_files["checkpoints"],
            best=_files["best"],
        log:
            f"logs/ga/ga_chain/{_name}.log",
        priority: 5
        params:
            name=_name,
            problem=_spec.settings,
            evaluator=_spec.evaluator,
            options=_spec.options,
            generations=_files["generations"],
            provenance=_spec.provenance,
        script:
            "../../scripts/ga_chain.py"


rule ga_step:
    input:
        unpack(lambda w: fw.step_inputs(GA_PROBLEMS, w.problem, int(w.g))),
    output:
        checkpoint="results/ga/{problem}/gen{g}.nc",
    log:
        "logs/ga/ga_step/{problem}/gen{g}.log",
    wildcard_constraints:
        problem=fw.problem_pattern(GA_PROBLEMS, one_job=False),
    priority: 5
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


rule ga_best:
    input:
        checkpoint=lambda w: fw.final_checkpoint(GA_PROBLEMS, w.problem),
    output:
        best="results/ga/{problem}/best.nc",
    log:
        "logs/ga/ga_best/{problem}.log",
    wildcard_constraints:
        problem=fw.problem_pattern(GA_PROBLEMS, one_job=False),
    params:
        provenance=lambda w: GA_PROBLEMS[w.problem].provenance,
    script:
        "../../scripts/ga_best.py"


rule ga_figures:
    input:
        best=expand("results/ga/{problem}/best.nc", problem=sorted(GA_PROBLEMS)),
    output:
        figures=[
            report(path, caption="../report/ga.rst", category="GA convergence")
            for path in expand(
                "results/figures/ga_{problem}.png", problem=sorted(GA_PROBLEMS)
            )
        ],
    log:
        "logs/ga/ga_figures.log",
    script:
        "../../scripts/ga_figures.py"
