"""Workflow steps of the GA: one function per Snakemake job kind (checkpoint, ask, individual,
tell, best), each reading and writing netCDF files.

A step's evaluator is a factory ``factory(inputs, **options)`` returning a batch evaluator
``(n, n_genes) -> (n,)``, given as a callable or as its ``"package.module:function"`` name.
An evaluator may carry a ``provenance`` mapping (e.g. ``engine``, ``engine_version`` of the
simulation engine it runs); the steps add it to the attributes of the files they write, and
``best.nc`` inherits them from the last checkpoint.

batch mode: :func:`run_checkpoint_step` advances ``gens_per_step`` generations per job, or
:func:`run_chain` runs a problem's whole chain in one job (its checkpoints and ``best.nc``,
the same files as the chain of step jobs). scatter mode: per generation :func:`run_ask_step`
proposes the children, :func:`run_individual_step` evaluates one child per job and
:func:`run_tell_step` gathers them. :func:`run_step` is the checkpoint job of either mode.

References
----------
.. [1] F.-A. Fortin et al., "DEAP: Evolutionary Algorithms Made Easy", JMLR 13, 2171-2175,
   2012.
"""

from __future__ import annotations

import importlib
import logging
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from fowtwin.errors import EngineError
from fowtwin.ga.algorithm import (
    _evaluate,
    advance,
    ask,
    initial_pending,
    initialize,
    pending_genes,
    tell,
)
from fowtwin.ga.checkpoint import (
    CHECKPOINT_VARIABLES,
    best_dataset,
    load_checkpoint,
    save_checkpoint,
    state_from_dataset,
)
from fowtwin.ga.problem import DEFAULT_MAX_FAILURE_SHARE, Problem
from fowtwin.io import read_dataset, write_dataset

logger = logging.getLogger(__name__)

__all__ = [
    "ENGINE_ATTRS",
    "resolve_evaluator",
    "run_ask_step",
    "run_chain",
    "run_checkpoint_step",
    "run_individual_step",
    "run_step",
    "run_tell_step",
    "write_best",
]

#: File attributes naming the simulation engine behind the objective values.
ENGINE_ATTRS = ("engine", "engine_version")


def _engine_attrs(attrs):
    """The :data:`ENGINE_ATTRS` present in a mapping of file attributes. (dict)"""
    return {k: attrs[k] for k in ENGINE_ATTRS if k in attrs}


def _problem(problem, name):
    return (
        problem if isinstance(problem, Problem) else Problem.from_mapping(name, problem)
    )


def _factory_evaluator(evaluator, inputs, options):
    """The batch evaluator of a factory (or its name) and its provenance attrs."""
    factory = resolve_evaluator(evaluator) if isinstance(evaluator, str) else evaluator
    evaluate = factory(dict(inputs or {}), **dict(options or {}))
    return evaluate, dict(getattr(evaluate, "provenance", None) or {})


def resolve_evaluator(spec):
    """Import an evaluator factory given as ``"package.module:function"``.

    Parameters
    ----------
    spec : str

    Returns
    -------
    callable

    Raises
    ------
    ValueError
        If the text is not of that form, or the module or function does not exist.
    """
    module_name, sep, func_name = str(spec).partition(":")
    if not sep or not module_name or not func_name:
        raise ValueError(f"evaluator {spec!r} must look like 'package.module:function'")
    try:
        module = importlib.import_module(module_name)
    except ImportError as err:
        raise ValueError(
            f"evaluator {spec!r}: cannot import {module_name!r}: {err}"
        ) from err
    try:
        return getattr(module, func_name)
    except AttributeError:
        public = [n for n in dir(module) if not n.startswith("_")]
        raise ValueError(
            f"evaluator {spec!r}: {module_name} has no {func_name!r}; it has {public}"
        ) from None


def run_checkpoint_step(
    *,
    problem: Mapping | Problem,
    name: str,
    evaluator: str | Callable,
    generation: int,
    output,
    checkpoint=None,
    evaluator_inputs: Mapping | None = None,
    evaluator_options: Mapping | None = None,
    provenance=None,
):
    """One workflow step: load a checkpoint (or start), advance, write the next checkpoint.

    Parameters
    ----------
    problem : Mapping or Problem
        The problem (a mapping goes through :meth:`Problem.from_mapping`).
    name : str
        Problem name.
    evaluator : str or callable
        Factory ``factory(inputs, **options) -> batch evaluator``, or its
        ``"module:function"`` name (see :func:`resolve_evaluator`).
    generation : int
        Generation of the checkpoint to write.
    output : path-like
        Checkpoint to write.
    checkpoint : path-like, optional
        Checkpoint to start from (None = initial population).
    evaluator_inputs, evaluator_options : Mapping, optional
        Passed to the factory (input file paths and plain options).
    provenance : Mapping, optional
        Attributes of the written file.

    Returns
    -------
    GAState
    """
    problem = _problem(problem, name)
    evaluate, attrs = _factory_evaluator(evaluator, evaluator_inputs, evaluator_options)
    if checkpoint is None:
        state = initialize(problem, evaluate)
    else:
        state = load_checkpoint(Path(checkpoint), problem)
    state = advance(state, evaluate, until=int(generation))
    save_checkpoint(state, output, provenance={**(provenance or {}), **attrs})
    return state


def run_chain(
    *,
    problem: Mapping | Problem,
    name: str,
    evaluator: str | Callable,
    checkpoints: Mapping,
    best,
    evaluator_inputs: Mapping | None = None,
    evaluator_options: Mapping | None = None,
    provenance=None,
):
    """A whole batch-mode GA in one job: every checkpoint of its chain, then ``best.nc``.

    The files are those of the chain of :func:`run_checkpoint_step` jobs followed by
    :func:`write_best`: each step continues from the checkpoint just written (read back, as a
    step job would), only the evaluator is built once.

    Parameters
    ----------
    problem, name, evaluator, evaluator_inputs, evaluator_options, provenance
        See :func:`run_checkpoint_step`.
    checkpoints : Mapping
        Generation (int) -> checkpoint path, for every checkpoint of the chain (generation 0
        and the last one included; :func:`fowtwin.workflow.ga.chain_generations`).
    best : path-like
        ``best.nc`` to write.

    Returns
    -------
    GAState
        The last generation's state.

    Raises
    ------
    ValueError
        If the chain does not start at generation 0 or does not end at the problem's last
        generation.
    """
    problem = _problem(problem, name)
    chain = sorted((int(g), path) for g, path in dict(checkpoints).items())
    if not chain or chain[0][0] != 0 or chain[-1][0] != problem.generations:
        raise ValueError(
            f"GA problem {name!r}: the checkpoints {[g for g, _ in chain]} must run from "
            f"generation 0 to {problem.generations}"
        )
    evaluate, attrs = _factory_evaluator(evaluator, evaluator_inputs, evaluator_options)
    attrs = {**(provenance or {}), **attrs}
    previous = None
    for generation, path in chain:
        if previous is None:
            state = initialize(problem, evaluate)
        else:
            state = load_checkpoint(Path(previous), problem)
            state = advance(state, evaluate, until=generation)
        save_checkpoint(state, path, provenance=attrs)
        logger.info("%s: generation %d written to %s", name, generation, path)
        previous = path
    write_best(previous, best, provenance=provenance)
    return state


def run_ask_step(
    *, problem, name, generation, output, checkpoint=None, provenance=None
):
    """Scatter step 1: write the pending state of generation ``generation`` (``gen{g}_ask.nc``).

    Parameters
    ----------
    problem : Mapping or Problem
    name : str
    generation : int
        Generation whose children are proposed (0 = the initial population).
    output : path-like
    checkpoint : path-like, optional
        Checkpoint of generation ``generation - 1`` (None for generation 0).
    provenance : Mapping, optional

    Returns
    -------
    GAState
        The pending state.
    """
    problem = _problem(problem, name)
    if generation == 0:
        state = initial_pending(problem)
    else:
        state = load_checkpoint(Path(checkpoint), problem)
        if state.generation != generation - 1:
            raise ValueError(
                f"{checkpoint}: generation {state.generation}, expected {generation - 1}"
            )
        state = ask(state)
    save_checkpoint(state, output, provenance=provenance)
    return state


def _evaluate_with_retries(state, evaluate, index, *, retries, penalty):
    """Objective of child ``index``, failed flag and failure reason after up to ``retries``
    further attempts (see :func:`run_individual_step`)."""
    genes = state.offspring[index][None, :]
    attempts = int(retries) + 1
    for attempt in range(1, attempts + 1):
        try:
            return float(_evaluate(state.problem, evaluate, genes)[0]), 0, ""
        except EngineError as err:
            logger.warning(
                "%s gen %d individual %d: attempt %d of %d failed: %s",
                state.problem.name,
                state.generation + 1,
                index,
                attempt,
                attempts,
                err,
            )
            if attempt == attempts and penalty is None:
                raise
            reason = str(err)
    return float(penalty), 1, reason


def run_individual_step(
    *,
    ask_path,
    index,
    evaluator,
    output,
    evaluator_inputs=None,
    evaluator_options=None,
    provenance=None,
    penalty=None,
    retries=0,
):
    """Scatter step 2: evaluate one child of a pending state (one job per individual).

    A child that did not change keeps its parent's objective and is not evaluated. An
    evaluation that raises :class:`~fowtwin.errors.EngineError` is tried ``retries`` more
    times; if it still fails and ``penalty`` is set, the child gets the penalty objective and
    the failure's message is recorded (``ga_failed`` = 1, ``ga_failure_reason``), so one
    failed engine run does not stop the generation.

    Parameters
    ----------
    ask_path : path-like
        ``gen{g}_ask.nc``.
    index : int
        Individual index.
    evaluator : str or callable
        Evaluator factory (see :func:`run_checkpoint_step`).
    output : path-like
        ``gen{g}/ind{index:03d}.nc``.
    evaluator_inputs, evaluator_options : Mapping, optional
    provenance : Mapping, optional
    penalty : float, optional
        Objective of a child whose evaluation fails; ``None`` re-raises the error.
    retries : int
        Further attempts after a failed evaluation. [-]

    Returns
    -------
    float
        The objective.

    Raises
    ------
    EngineError
        If the evaluation fails on every attempt and no penalty is set.
    """
    state = load_checkpoint(ask_path)
    if not state.pending:
        raise ValueError(
            f"{ask_path}: not a pending GA state (no children to evaluate)"
        )
    value = float(state.offspring_fitness[index])
    evaluated = not np.isfinite(value)
    failed, reason, attrs = 0, "", {}
    if evaluated:
        evaluate, attrs = _factory_evaluator(
            evaluator, evaluator_inputs, evaluator_options
        )
        value, failed, reason = _evaluate_with_retries(
            state, evaluate, index, retries=retries, penalty=penalty
        )
    ds = xr.Dataset(
        {
            "ga_individual_genes": ("gene", state.offspring[index]),
            "ga_individual_fitness": ((), value),
        },
        coords={"gene": state.problem.gene_names},
        attrs={
            "ga_problem": state.problem.name,
            "ga_generation": int(state.generation + 1),
            "ga_individual": int(index),
            "ga_evaluated": int(evaluated),
            "ga_failed": int(failed),
            "ga_failure_reason": reason,
        },
    )
    write_dataset(ds, output, provenance={**(provenance or {}), **attrs})
    return value


def run_tell_step(
    *,
    ask_path,
    individuals,
    output,
    provenance=None,
    max_failure_share=DEFAULT_MAX_FAILURE_SHARE,
):
    """Scatter step 3: gather the children's objectives and write the next checkpoint.

    Parameters
    ----------
    ask_path : path-like
        ``gen{g}_ask.nc``.
    individuals : sequence of path-like
        One ``ind{i:03d}.nc`` per individual, in index order.
    output : path-like
        ``gen{g}.nc``.
    provenance : Mapping, optional
    max_failure_share : float
        Largest share of the evaluated children that may have failed (penalty objective);
        above it the GA stops. [-]

    Returns
    -------
    GAState

    Raises
    ------
    ValueError
        If the individual files do not match the pending children (count, index or genes).
    EngineError
        If more than ``max_failure_share`` of the evaluated children failed (the message lists
        them with their reasons).
    """
    state = load_checkpoint(ask_path)
    idx, genes = pending_genes(state)
    if len(individuals) != state.problem.population:
        raise ValueError(
            f"{len(individuals)} individual files for a population of "
            f"{state.problem.population}"
        )
    values, failures, attrs = [], [], {}
    for i, row in zip(idx, genes, strict=True):
        ind = read_dataset(individuals[i], required=["ga_individual_fitness"])
        attrs.update(_engine_attrs(ind.attrs))
        if int(ind.attrs["ga_individual"]) != int(i) or not np.array_equal(
            ind["ga_individual_genes"].values, row
        ):
            raise ValueError(
                f"{individuals[i]} does not hold child {i} of {ask_path}; delete it and "
                "rerun"
            )
        values.append(float(ind["ga_individual_fitness"]))
        if int(ind.attrs.get("ga_failed", 0)):
            failures.append(
                f"individual {i}: {ind.attrs.get('ga_failure_reason', '?')}"
            )
    if len(idx) and len(failures) / len(idx) > max_failure_share:
        raise EngineError(
            f"{state.problem.name} generation {state.generation + 1}: {len(failures)} of "
            f"{len(idx)} evaluations failed, more than max_failure_share = "
            f"{max_failure_share:g}; the GA stops:\n  " + "\n  ".join(failures)
        )
    if failures:
        logger.warning(
            "%s generation %d: %d failed evaluation(s) got the penalty objective",
            state.problem.name,
            state.generation + 1,
            len(failures),
        )
    state = tell(state, np.array(values))
    save_checkpoint(state, output, provenance={**(provenance or {}), **attrs})
    return state


def write_best(checkpoint, output, *, provenance=None):
    """Write ``best.nc`` (:func:`best_dataset`) from a problem's last checkpoint.

    Parameters
    ----------
    checkpoint, output : path-like
    provenance : Mapping, optional

    Returns
    -------
    GAState
        The state read.

    Raises
    ------
    ValueError
        If the checkpoint is pending or has not reached the problem's last generation.
    """
    ds = read_dataset(checkpoint, required=CHECKPOINT_VARIABLES)
    state = state_from_dataset(ds)
    if state.pending or state.generation != state.problem.generations:
        raise ValueError(
            f"{checkpoint}: generation {state.generation} of "
            f"{state.problem.generations} (pending={state.pending}); best.nc needs the "
            "last, complete generation"
        )
    attrs = {**(provenance or {}), **_engine_attrs(ds.attrs)}
    write_dataset(best_dataset(state), output, provenance=attrs)
    return state


def run_step(
    *,
    mode,
    name,
    problem,
    evaluator,
    generation,
    output,
    inputs,
    options=None,
    provenance=None,
    max_failure_share=DEFAULT_MAX_FAILURE_SHARE,
):
    """The workflow's checkpoint step in either mode (what ``scripts/ga_step.py`` calls).

    Parameters
    ----------
    mode : {"batch", "scatter"}
        ``batch``: advance from the previous checkpoint, evaluating whole populations with
        the evaluator (:func:`run_checkpoint_step`). ``scatter``: gather the objectives of
        the per-individual jobs of this generation (:func:`run_tell_step`).
    name, problem, evaluator, generation, output, options, provenance
        See :func:`run_checkpoint_step`.
    inputs : Mapping
        The rule's named inputs (:func:`step_inputs`).
    max_failure_share : float
        See :func:`run_tell_step` (scatter mode).

    Returns
    -------
    GAState
    """
    inputs = dict(inputs)
    if mode == "scatter":
        return run_tell_step(
            ask_path=inputs["ask"],
            individuals=list(inputs["individuals"]),
            output=output,
            provenance=provenance,
            max_failure_share=max_failure_share,
        )
    return run_checkpoint_step(
        problem=problem,
        name=name,
        evaluator=evaluator,
        generation=generation,
        output=output,
        checkpoint=inputs.pop("checkpoint", None),
        evaluator_inputs=inputs,
        evaluator_options=options,
        provenance=provenance,
    )
