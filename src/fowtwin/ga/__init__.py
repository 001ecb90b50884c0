"""A generic, resumable genetic algorithm whose state after every generation is a netCDF file.

A GA *problem* (:class:`Problem`) is a list of real genes with bounds, a population size, a
number of generations, the operators and a seed. The objective is minimised and is supplied
by the caller as a **batch evaluator**: a callable that takes the genes of several
individuals, shape ``(n, n_genes)``, and returns their objective values, shape ``(n,)``.
A population is therefore evaluated in one vectorised call (fast path); a per-individual
function can be wrapped with :func:`batch_from_function`, optionally with a parallel
``map``; and :func:`ask` / :func:`tell` split a generation so that each individual can be
evaluated by its own workflow job (scatter/gather).

Modules: :mod:`~fowtwin.ga.problem` (genes, operators, problem, settings from a config
block), :mod:`~fowtwin.ga.algorithm` (state, ask/tell, variation),
:mod:`~fowtwin.ga.checkpoint` (state <-> netCDF) and :mod:`~fowtwin.ga.steps` (one function
per workflow job). The Snakemake side (problem specs, paths and input functions of the
``results/ga/{problem}/`` chains) is :mod:`fowtwin.workflow.ga`; the generic rules are
``workflow/rules/ga.smk``.

References
----------
.. [1] F.-A. Fortin et al., "DEAP: Evolutionary Algorithms Made Easy", JMLR 13, 2171-2175,
"""

from fowtwin.ga.algorithm import (
    GAState,
    advance,
    ask,
    batch_from_function,
    initial_pending,
    initialize,
    pending_genes,
    tell,
)
from fowtwin.ga.checkpoint import (
    best_dataset,
    load_checkpoint,
    save_checkpoint,
    state_from_dataset,
    state_to_dataset,
)
from fowtwin.ga.problem import (
    CROSSOVERS,
    DEFAULT_GENS_PER_STEP,
    DEFAULT_MAX_FAILURE_SHARE,
    MUTATIONS,
    WORKFLOW_SETTINGS,
    FailurePolicy,
    Gene,
    Operators,
    Problem,
    failure_policy,
    problem_settings,
)
from fowtwin.ga.steps import (
    ENGINE_ATTRS,
    resolve_evaluator,
    run_ask_step,
    run_chain,
    run_checkpoint_step,
    run_individual_step,
    run_step,
    run_tell_step,
    write_best,
)

__all__ = [
    "CROSSOVERS",
    "DEFAULT_GENS_PER_STEP",
    "DEFAULT_MAX_FAILURE_SHARE",
    "ENGINE_ATTRS",
    "MUTATIONS",
    "WORKFLOW_SETTINGS",
    "FailurePolicy",
    "GAState",
    "Gene",
    "Operators",
    "Problem",
    "advance",
    "ask",
    "batch_from_function",
    "best_dataset",
    "failure_policy",
    "initial_pending",
    "initialize",
    "load_checkpoint",
    "pending_genes",
    "problem_settings",
    "resolve_evaluator",
    "run_ask_step",
    "run_chain",
    "run_checkpoint_step",
    "run_individual_step",
    "run_step",
    "run_tell_step",
    "save_checkpoint",
    "state_from_dataset",
    "state_to_dataset",
    "tell",
    "write_best",
]
