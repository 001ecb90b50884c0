"""The GA itself: state, initial population, ask/tell generations and their variation.

Algorithm (one generation, DEAP operators [1]_):

1. tournament selection of ``population`` parents (``tools.selTournament``);
2. pairwise crossover of neighbours with probability ``crossover_probability``: bounded
   simulated binary crossover (``"sbx"``, ``tools.cxSimulatedBinaryBounded``, crowding
   ``crossover_eta``) or blend crossover (``"blend"``, ``tools.cxBlend`` with
   ``blend_alpha``, then clipped to the bounds);
3. bounded polynomial mutation (``tools.mutPolynomialBounded``, crowding ``mutation_eta``) of
   each child with probability ``mutation_probability``, each gene with
   ``gene_mutation_probability`` (default 1/n_genes);
4. children whose genes differ from their parent's are evaluated, the others keep the
   parent's objective (the objective is assumed deterministic);
5. elitism: the ``elite`` worst children are replaced by the best ``elite`` individuals of
   the hall of fame when these are better (ties keep the child);
6. hall of fame (the ``hall_of_fame`` best distinct individuals ever seen) and logbook
   (``tools.Logbook``: gen, nevals, min, mean, max, std) are updated and one INFO line is
   logged.

Randomness: the initial population is drawn from a NumPy generator; DEAP's operators draw from
Python's module-level :mod:`random`. Both are seeded from ``(seed, problem name)`` through
:class:`numpy.random.SeedSequence`, so problems sharing a config seed get independent
streams. The module-level :mod:`random` state is swapped in for the duration of a
generation and the caller's state is restored afterwards. Both generator states are part of
every checkpoint: the Mersenne-Twister state as its 625 integers (lossless), the NumPy state
as JSON text (its 128-bit integers written exactly). Resuming from a checkpoint is therefore
bit-identical to an uninterrupted run, whatever the number of generations per step.

References
----------
.. [1] F.-A. Fortin et al., "DEAP: Evolutionary Algorithms Made Easy", JMLR 13, 2171-2175,
   2012.
"""

from __future__ import annotations

import dataclasses
import logging
import random
import zlib

import numpy as np
from deap import base, tools

from fowtwin.ga.problem import CROSSOVERS, MUTATIONS, Problem

logger = logging.getLogger(__name__)

__all__ = [
    "GAState",
    "advance",
    "ask",
    "batch_from_function",
    "initial_pending",
    "initialize",
    "pending_genes",
    "tell",
]


class _FitnessMin(base.Fitness):
    weights = (-1.0,)


class _Individual(list):
    """A list of gene values with a DEAP fitness (what DEAP's operators expect)."""

    def __init__(self, genes, value=None):
        super().__init__(float(x) for x in genes)
        self.fitness = _FitnessMin()
        if value is not None and np.isfinite(value):
            self.fitness.values = (float(value),)


@dataclasses.dataclass
class GAState:
    """Everything needed to continue a run exactly (one checkpoint).

    Attributes
    ----------
    problem : Problem
    generation : int
        Generations completed (0 = initial population evaluated).
    population : numpy.ndarray, shape (population, n_genes)
    fitness : numpy.ndarray, shape (population,)
    hof_genes : numpy.ndarray, shape (k, n_genes)
        Hall of fame, best first.
    hof_fitness : numpy.ndarray, shape (k,)
    logbook : deap.tools.Logbook
        One record per generation: gen, nevals, min, mean, max, std, best (genes).
    random_state : tuple
        ``random.getstate()`` to use for the next generation.
    numpy_state : dict
        ``numpy.random.Generator.bit_generator.state``.
    offspring, offspring_fitness : numpy.ndarray or None
        Children of generation ``generation + 1`` awaiting evaluation (after :func:`ask`);
        NaN fitness marks those still to evaluate.
    """

    problem: Problem
    generation: int
    population: np.ndarray
    fitness: np.ndarray
    hof_genes: np.ndarray
    hof_fitness: np.ndarray
    logbook: tools.Logbook
    random_state: tuple
    numpy_state: dict
    offspring: np.ndarray | None = None
    offspring_fitness: np.ndarray | None = None

    @property
    def pending(self):
        """True between :func:`ask` and :func:`tell`. (bool)"""
        return self.offspring is not None

    @property
    def best_genes(self):
        """Genes of the best individual found so far. (numpy.ndarray)"""
        return self.hof_genes[0].copy()

    @property
    def best_fitness(self):
        """Objective of the best individual found so far. (float)"""
        return float(self.hof_fitness[0])


def _seeds(problem):
    ss = np.random.SeedSequence([int(problem.seed), zlib.crc32(problem.name.encode())])
    py_seed, np_seed = ss.spawn(2)
    return int(py_seed.generate_state(2, np.uint64)[0]), np_seed


def _check_fitness(problem, genes, values):
    values = np.asarray(values, dtype=float).reshape(-1)
    if values.shape != (len(genes),):
        raise ValueError(
            f"problem {problem.name!r}: the evaluator returned {values.shape[0]} values for "
            f"{len(genes)} individuals"
        )
    bad = ~np.isfinite(values)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"problem {problem.name!r}: the evaluator returned {values[i]!r} for genes "
            f"{dict(zip(problem.gene_names, genes[i].tolist(), strict=True))}; objectives "
            "must be finite (return a large penalty for infeasible individuals)"
        )
    return values


def _evaluate(problem, evaluate, genes):
    if len(genes) == 0:
        return np.empty(0)
    return _check_fitness(problem, genes, evaluate(np.array(genes, dtype=float)))


def _update_hof(problem, hof_genes, hof_fit, genes, fit):
    """Best distinct individuals of (hall of fame, new); ties keep the older entry."""
    all_g = np.concatenate([hof_genes, genes])
    all_f = np.concatenate([hof_fit, fit])
    _, first = np.unique(all_g, axis=0, return_index=True)
    first = np.sort(first)  # keep the order of appearance among distinct rows
    order = first[np.argsort(all_f[first], kind="stable")][: problem.hall_of_fame]
    return all_g[order], all_f[order]


def _record(state, nevals):
    f = state.fitness
    state.logbook.record(
        gen=state.generation,
        nevals=int(nevals),
        min=float(f.min()),
        mean=float(f.mean()),
        max=float(f.max()),
        std=float(f.std()),
        best=state.hof_genes[0].tolist(),
    )
    genes = ", ".join(
        f"{n}={v:.6g}"
        for n, v in zip(state.problem.gene_names, state.hof_genes[0], strict=True)
    )
    logger.info(
        "GA %s generation %d/%d: min %.6g, mean %.6g, %d evaluations; best %s (%.6g)",
        state.problem.name,
        state.generation,
        state.problem.generations,
        f.min(),
        f.mean(),
        nevals,
        genes,
        state.hof_fitness[0],
    )


#: Fields of every logbook record (one per generation).
LOGBOOK_HEADER = ("gen", "nevals", "min", "mean", "max", "std", "best")


def new_logbook():
    """An empty DEAP logbook with :data:`LOGBOOK_HEADER`. (deap.tools.Logbook)"""
    logbook = tools.Logbook()
    logbook.header = list(LOGBOOK_HEADER)
    return logbook


def initial_pending(problem):
    """The initial population, drawn but not evaluated (a pending state at generation -1).

    :func:`tell` with its objectives gives generation 0, exactly as :func:`initialize`.

    Parameters
    ----------
    problem : Problem

    Returns
    -------
    GAState
    """
    py_seed, np_seed = _seeds(problem)
    rng = np.random.default_rng(np_seed)
    genes = rng.uniform(
        problem.low, problem.high, (problem.population, len(problem.genes))
    )
    logbook = new_logbook()
    nan = np.full(problem.population, np.nan)
    return GAState(
        problem=problem,
        generation=-1,
        population=genes.copy(),
        fitness=nan.copy(),
        hof_genes=np.empty((0, len(problem.genes))),
        hof_fitness=np.empty(0),
        logbook=logbook,
        random_state=random.Random(py_seed).getstate(),
        numpy_state=rng.bit_generator.state,
        offspring=genes,
        offspring_fitness=nan,
    )


def initialize(problem, evaluate):
    """Draw and evaluate the initial population (generation 0).

    Parameters
    ----------
    problem : Problem
    evaluate : callable
        Batch evaluator ``(n, n_genes) -> (n,)``.

    Returns
    -------
    GAState
    """
    state = initial_pending(problem)
    _, genes = pending_genes(state)
    return tell(state, _evaluate(problem, evaluate, genes))


def _vary(problem, population, fitness):
    """Selection, crossover and mutation with the module-level ``random`` (DEAP)."""
    ops = problem.operators
    low, up = problem.low.tolist(), problem.high.tolist()
    inds = [_Individual(g, f) for g, f in zip(population, fitness, strict=True)]
    parents = tools.selTournament(inds, len(inds), ops.tournament_size)
    children = [_Individual(p, p.fitness.values[0]) for p in parents]
    crossover, mutate = CROSSOVERS[ops.crossover], MUTATIONS[ops.mutation]
    for i in range(1, len(children), 2):
        if random.random() < ops.crossover_probability:
            crossover(children[i - 1], children[i], ops, low, up)
    indpb = ops.gene_mutation_probability or 1.0 / len(low)
    for c in children:
        if random.random() < ops.mutation_probability:
            mutate(c, ops, low, up, indpb)
    genes = np.array(children, dtype=float)
    parent_genes = np.array(parents, dtype=float)
    parent_fit = np.array([p.fitness.values[0] for p in parents])
    changed = np.any(genes != parent_genes, axis=1)
    return genes, np.where(changed, np.nan, parent_fit)


def ask(state):
    """Propose the children of the next generation (selection, crossover, mutation).

    Parameters
    ----------
    state : GAState
        A complete (not pending) state.

    Returns
    -------
    GAState
        A new, pending state: ``offspring`` holds the children and ``offspring_fitness`` is
        NaN for those to evaluate (see :func:`pending_genes`); the random state has advanced.

    Raises
    ------
    ValueError
        If ``state`` is already pending.
    """
    if state.pending:
        raise ValueError(
            f"GA {state.problem.name!r} generation {state.generation}: already pending; "
            "call tell() first"
        )
    outer = random.getstate()
    try:
        random.setstate(state.random_state)
        genes, fit = _vary(state.problem, state.population, state.fitness)
        new_random = random.getstate()
    finally:
        random.setstate(outer)
    return dataclasses.replace(
        state,
        logbook=_copy_logbook(state.logbook),
        random_state=new_random,
        offspring=genes,
        offspring_fitness=fit,
    )


def pending_genes(state):
    """Indices and genes of the children still to evaluate.

    Parameters
    ----------
    state : GAState
        A pending state (from :func:`ask`).

    Returns
    -------
    tuple of numpy.ndarray
        ``(index (m,), genes (m, n_genes))``.
    """
    if not state.pending:
        raise ValueError(
            f"GA {state.problem.name!r}: no pending generation; call ask()"
        )
    idx = np.flatnonzero(np.isnan(state.offspring_fitness))
    return idx, state.offspring[idx].copy()


def tell(state, values):
    """Complete a pending generation with the objective values of its new children.

    Parameters
    ----------
    state : GAState
        A pending state (from :func:`ask`).
    values : array-like, shape (m,)
        Objectives of :func:`pending_genes`'s individuals, in the same order.

    Returns
    -------
    GAState
        The state after generation ``state.generation + 1``.
    """
    idx, genes = pending_genes(state)
    problem = state.problem
    values = _check_fitness(problem, genes, values)
    fit = state.offspring_fitness.copy()
    fit[idx] = values
    pop = state.offspring.copy()
    n_elite = min(problem.operators.elite, len(state.hof_fitness))
    if n_elite:
        worst = np.argsort(-fit, kind="stable")[:n_elite]
        elites_g = state.hof_genes[:n_elite]
        elites_f = state.hof_fitness[:n_elite]
        # the best elite replaces the worst child, the next elite the next-worst, ...
        better = elites_f < fit[worst]
        pop[worst[better]] = elites_g[better]
        fit[worst[better]] = elites_f[better]
    hof_g, hof_f = _update_hof(problem, state.hof_genes, state.hof_fitness, pop, fit)
    new = dataclasses.replace(
        state,
        generation=state.generation + 1,
        population=pop,
        fitness=fit,
        hof_genes=hof_g,
        hof_fitness=hof_f,
        logbook=_copy_logbook(state.logbook),
        offspring=None,
        offspring_fitness=None,
    )
    _record(new, len(idx))
    return new


def advance(state, evaluate, *, until):
    """Run generations until ``state.generation == until``.

    Parameters
    ----------
    state : GAState
        A complete state.
    evaluate : callable
        Batch evaluator ``(n, n_genes) -> (n,)``.
    until : int
        Target generation (``state.generation <= until <= problem.generations``).

    Returns
    -------
    GAState
    """
    if not state.generation <= until <= state.problem.generations:
        raise ValueError(
            f"GA {state.problem.name!r}: cannot advance from generation "
            f"{state.generation} to {until} (the problem has "
            f"{state.problem.generations} generations)"
        )
    while state.generation < until:
        state = ask(state)
        _, genes = pending_genes(state)
        state = tell(state, _evaluate(state.problem, evaluate, genes))
    return state


def batch_from_function(function, *, map=map):  # noqa: A002 (the familiar name)
    """Turn a per-individual objective into a batch evaluator.

    Parameters
    ----------
    function : callable
        ``function(genes (n_genes,)) -> float``.
    map : callable
        A ``map``-like callable, e.g. ``concurrent.futures.Executor.map`` or
        ``multiprocessing.Pool.map`` to evaluate individuals in parallel.

    Returns
    -------
    callable
        ``evaluate(genes (n, n_genes)) -> numpy.ndarray (n,)``.
    """

    def evaluate(genes):
        return np.fromiter(map(function, list(np.asarray(genes))), dtype=float)

    return evaluate


def _copy_logbook(logbook):
    new = tools.Logbook()
    new.header = list(logbook.header) if logbook.header else None
    for rec in logbook:
        new.record(**rec)
    return new
