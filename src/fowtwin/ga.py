"""A generic, resumable genetic algorithm whose state after every generation is a netCDF file.

A GA *problem* (:class:`Problem`) is a list of real genes with bounds, a population size, a
number of generations, the operators and a seed. The objective is minimised and is supplied
by the caller as a **batch evaluator**: a callable that takes the genes of several
individuals, shape ``(n, n_genes)``, and returns their objective values, shape ``(n,)``.
A population is therefore evaluated in one vectorised call (fast path); a per-individual
function can be wrapped with :func:`batch_from_function`, optionally with a parallel
``map``; and :func:`ask` / :func:`tell` split a generation so that each individual can be
evaluated by its own workflow job (scatter/gather).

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

Workflow use (``workflow/rules/detection.smk``): a stage registers problems in the dict
``GA_PROBLEMS`` (problem name -> entry) and the generic rules build
``results/ga/{problem}/gen{g:03d}.nc`` -> ``best.nc``. An entry holds

* ``problem``: settings for :meth:`Problem.from_mapping` (``genes``, ``population``,
  ``generations``, ``seed``, ``gens_per_step``, operator fields); :func:`problem_settings`
  builds it from gene bounds and a config ``ga`` block;
* ``mode``: ``"batch"`` (a job advances ``gens_per_step`` generations, each population in one
  evaluator call) or ``"scatter"`` (per generation an ask job, one job per individual and a
  gather job; :func:`run_ask_step`, :func:`run_individual_step`, :func:`run_tell_step`);
* ``evaluator``: ``"package.module:factory"``, where ``factory(inputs, **options)`` returns a
  batch evaluator; ``inputs``: named input files (passed to the factory as paths);
  ``options``: plain keyword arguments of the factory; ``provenance``: file attributes.

References
----------
.. [1] F.-A. Fortin et al., "DEAP: Evolutionary Algorithms Made Easy", JMLR 13, 2171-2175,
   2012. Checkpointing after DEAP's tutorial ``doc/tutorials/advanced/checkpoint.rst``.
"""

from __future__ import annotations

import dataclasses
import importlib
import json
import logging
import random
import zlib
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
import xarray as xr
from deap import base, tools

from fowtwin.io import read_dataset, write_dataset

logger = logging.getLogger(__name__)

__all__ = [
    "GAState",
    "Gene",
    "Operators",
    "Problem",
    "advance",
    "ask",
    "ask_inputs",
    "ask_path",
    "batch_from_function",
    "best_dataset",
    "chain_generations",
    "checkpoint_path",
    "final_checkpoint",
    "individual_inputs",
    "individual_path",
    "initial_pending",
    "initialize",
    "load_checkpoint",
    "pending_genes",
    "previous_generation",
    "problem_settings",
    "resolve_evaluator",
    "run_ask_step",
    "run_checkpoint_step",
    "run_individual_step",
    "run_step",
    "run_tell_step",
    "save_checkpoint",
    "state_from_dataset",
    "state_to_dataset",
    "step_inputs",
    "tell",
    "write_best",
]

#: Crossover operators by name (the dict is the list of valid names).
CROSSOVERS = ("sbx", "blend")
#: Mutation operators by name.
MUTATIONS = ("polynomial",)

_MT_WORDS = 625  # Mersenne Twister: 624 state words + position


# --- problem definition ---------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Gene:
    """One real gene: a name, inclusive bounds and the unit of its values.

    Parameters
    ----------
    name : str
        Gene name (a coordinate label of dim ``gene``).
    low, high : float
        Bounds, ``low < high``. [gene units]
    units : str
        Unit of the gene's values (CF text, ``"1"`` if dimensionless).
    """

    name: str
    low: float
    high: float
    units: str = "1"

    def __post_init__(self):
        if (
            not np.isfinite(self.low)
            or not np.isfinite(self.high)
            or self.low >= self.high
        ):
            raise ValueError(
                f"gene {self.name!r}: bounds [{self.low}, {self.high}] must be finite with "
                "lower < upper"
            )


@dataclasses.dataclass(frozen=True)
class Operators:
    """Selection, crossover, mutation and elitism settings (see the module notes).

    Parameters
    ----------
    tournament_size : int
        Individuals per selection tournament. [-]
    crossover : {"sbx", "blend"}
        Crossover operator.
    crossover_probability : float
        Probability that a pair of neighbours is crossed. [-]
    crossover_eta : float
        SBX crowding degree (larger = children closer to the parents). [-]
    blend_alpha : float
        Blend-crossover extent. [-]
    mutation : {"polynomial"}
        Mutation operator (bounded polynomial).
    mutation_probability : float
        Probability that a child is mutated. [-]
    mutation_eta : float
        Polynomial-mutation crowding degree. [-]
    gene_mutation_probability : float or None
        Probability that each gene of a mutated child changes; None = 1/n_genes. [-]
    elite : int
        Best individuals of the hall of fame copied over the worst children. [-]
    """

    tournament_size: int = 3
    crossover: str = "sbx"
    crossover_probability: float = 0.9
    crossover_eta: float = 15.0
    blend_alpha: float = 0.5
    mutation: str = "polynomial"
    mutation_probability: float = 0.3
    mutation_eta: float = 20.0
    gene_mutation_probability: float | None = None
    elite: int = 1

    def __post_init__(self):
        if self.crossover not in CROSSOVERS:
            raise ValueError(
                f"crossover {self.crossover!r} is not known; choose one of {CROSSOVERS}"
            )
        if self.mutation not in MUTATIONS:
            raise ValueError(
                f"mutation {self.mutation!r} is not known; choose one of {MUTATIONS}"
            )
        for name in ("crossover_probability", "mutation_probability"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise ValueError(f"{name} = {v!r} must lie in [0, 1]")
        if self.tournament_size < 1:
            raise ValueError(f"tournament_size = {self.tournament_size!r} must be >= 1")
        if self.elite < 0:
            raise ValueError(f"elite = {self.elite!r} must be >= 0")


@dataclasses.dataclass(frozen=True)
class Problem:
    """A GA problem: what is searched, how long and with which operators.

    Parameters
    ----------
    name : str
        Problem name (the ``{problem}`` of ``results/ga/{problem}/``); enters the seeding.
    genes : sequence of Gene
        The genes, in the order of the evaluator's columns.
    population : int
        Individuals per generation (>= 2). [-]
    generations : int
        Generations after the initial one (>= 1). [-]
    seed : int
        Seed; with ``name`` it determines every random draw. [-]
    operators : Operators
        Operator settings.
    hall_of_fame : int
        Best distinct individuals kept (>= max(1, elite)). [-]
    gens_per_step : int
        Generations per workflow job (does not change the result). [-]
    """

    name: str
    genes: tuple[Gene, ...]
    population: int
    generations: int
    seed: int = 0
    operators: Operators = dataclasses.field(default_factory=Operators)
    hall_of_fame: int = 5
    gens_per_step: int = 10

    def __post_init__(self):
        object.__setattr__(self, "genes", tuple(self.genes))
        if not self.genes:
            raise ValueError(f"problem {self.name!r} has no genes")
        names = [g.name for g in self.genes]
        if len(set(names)) != len(names):
            raise ValueError(f"problem {self.name!r}: gene names repeat: {names}")
        if self.population < 2:
            raise ValueError(
                f"problem {self.name!r}: population = {self.population!r} must be >= 2"
            )
        if self.generations < 1 or self.gens_per_step < 1:
            raise ValueError(
                f"problem {self.name!r}: generations = {self.generations!r} and "
                f"gens_per_step = {self.gens_per_step!r} must be >= 1"
            )
        if self.operators.elite >= self.population:
            raise ValueError(
                f"problem {self.name!r}: elite = {self.operators.elite} must be smaller "
                f"than the population ({self.population})"
            )
        if self.hall_of_fame < max(1, self.operators.elite):
            raise ValueError(
                f"problem {self.name!r}: hall_of_fame = {self.hall_of_fame} must be >= "
                f"max(1, elite = {self.operators.elite})"
            )

    @property
    def gene_names(self):
        """Gene names in order. (list of str)"""
        return [g.name for g in self.genes]

    @property
    def low(self):
        """Lower bounds. (numpy.ndarray)"""
        return np.array([g.low for g in self.genes], dtype=float)

    @property
    def high(self):
        """Upper bounds. (numpy.ndarray)"""
        return np.array([g.high for g in self.genes], dtype=float)

    @classmethod
    def from_mapping(cls, name, spec):
        """Build a problem from plain values (as they come from the config).

        Parameters
        ----------
        name : str
            Problem name.
        spec : Mapping
            ``genes``: {name: [low, high]} or {name: {low, high, units}}; ``population``,
            ``generations``, ``seed``, ``hall_of_fame``, ``gens_per_step`` and the
            :class:`Operators` fields at the top level (unknown keys fail).

        Returns
        -------
        Problem
        """
        spec = dict(spec)
        genes = []
        for gname, b in dict(spec.pop("genes")).items():
            if isinstance(b, Mapping):
                genes.append(
                    Gene(gname, float(b["low"]), float(b["high"]), b.get("units", "1"))
                )
            else:
                lo, hi = b
                genes.append(Gene(gname, float(lo), float(hi)))
        op_fields = {f.name for f in dataclasses.fields(Operators)}
        ops = {k: spec.pop(k) for k in list(spec) if k in op_fields}
        allowed = {"population", "generations", "seed", "hall_of_fame", "gens_per_step"}
        unknown = sorted(set(spec) - allowed)
        if unknown:
            raise ValueError(
                f"problem {name!r}: unknown setting(s) {unknown}; allowed: "
                f"{sorted(allowed | op_fields | {'genes'})}"
            )
        return cls(name=name, genes=tuple(genes), operators=Operators(**ops), **spec)

    def to_json(self):
        """The definition as canonical JSON text, stored in checkpoints. (str)

        ``gens_per_step`` is left out: it does not change the result, so checkpoints of
        runs split into different steps are byte-identical.
        """
        d = dataclasses.asdict(self)
        d.pop("gens_per_step")
        return json.dumps(d, sort_keys=True)

    def _result_defining(self):
        """Definition without the settings that do not change the result."""
        d = dataclasses.asdict(self)
        d.pop("gens_per_step")
        d.pop("generations")  # extending a run keeps its history
        return d


# --- state ------------------------------------------------------------------------------------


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
    logbook = tools.Logbook()
    logbook.header = ["gen", "nevals", "min", "mean", "max", "std", "best"]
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
    for i in range(1, len(children), 2):
        if random.random() < ops.crossover_probability:
            a, b = children[i - 1], children[i]
            if ops.crossover == "sbx":
                tools.cxSimulatedBinaryBounded(a, b, ops.crossover_eta, low, up)
            else:
                tools.cxBlend(a, b, ops.blend_alpha)
                for c in (a, b):
                    c[:] = np.clip(c, low, up).tolist()
    indpb = ops.gene_mutation_probability or 1.0 / len(low)
    for c in children:
        if random.random() < ops.mutation_probability:
            tools.mutPolynomialBounded(c, ops.mutation_eta, low, up, indpb)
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


# --- checkpoints ------------------------------------------------------------------------------


def state_to_dataset(state):
    """The state as an ``xarray.Dataset`` (lossless; see :func:`state_from_dataset`).

    Parameters
    ----------
    state : GAState

    Returns
    -------
    xarray.Dataset
        On dims ``individual``, ``gene``, ``rank`` (hall of fame), ``generation`` (logbook)
        and ``mt_word`` (Python's Mersenne-Twister state).
    """
    p = state.problem
    version, words, gauss = state.random_state
    log = state.logbook
    data = {
        "ga_population": (("individual", "gene"), state.population),
        "ga_fitness": ("individual", state.fitness),
        "ga_hof_genes": (("rank", "gene"), state.hof_genes),
        "ga_hof_fitness": ("rank", state.hof_fitness),
        "ga_gene_lower": ("gene", p.low),
        "ga_gene_upper": ("gene", p.high),
        "ga_nevals": ("generation", np.array(log.select("nevals"), dtype=np.int64)),
        "ga_fitness_min": ("generation", np.array(log.select("min"), dtype=float)),
        "ga_fitness_mean": ("generation", np.array(log.select("mean"), dtype=float)),
        "ga_fitness_max": ("generation", np.array(log.select("max"), dtype=float)),
        "ga_fitness_std": ("generation", np.array(log.select("std"), dtype=float)),
        "ga_best_genes_history": (
            ("generation", "gene"),
            np.array(log.select("best"), dtype=float).reshape(len(log), len(p.genes)),
        ),
        "ga_random_state": ("mt_word", np.array(words, dtype=np.int64)),
        "ga_random_gauss_next": ((), np.nan if gauss is None else float(gauss)),
    }
    if state.pending:
        data["ga_offspring"] = (("individual", "gene"), state.offspring)
        data["ga_offspring_fitness"] = ("individual", state.offspring_fitness)
    ds = xr.Dataset(
        data,
        coords={
            "individual": np.arange(p.population),
            "gene": p.gene_names,
            "rank": np.arange(len(state.hof_fitness)),
            "generation": np.array(log.select("gen"), dtype=np.int64),
            "mt_word": np.arange(_MT_WORDS),
        },
    )
    ds["ga_random_gauss_next"].attrs["comment"] = "NaN means None (no cached value)"
    ds.attrs.update(
        ga_problem=p.name,
        ga_problem_json=p.to_json(),
        ga_generation=int(state.generation),
        ga_pending=int(state.pending),
        ga_random_version=int(version),
        ga_numpy_rng_state=json.dumps(state.numpy_state, sort_keys=True),
        ga_gene_units=json.dumps({g.name: g.units for g in p.genes}),
    )
    return ds


def _problem_from_json(text):
    d = json.loads(text)
    d["genes"] = tuple(Gene(**g) for g in d["genes"])
    d["operators"] = Operators(**d["operators"])
    return Problem(**d)


def state_from_dataset(ds, problem=None):
    """Rebuild a :class:`GAState` from :func:`state_to_dataset`'s dataset.

    Parameters
    ----------
    ds : xarray.Dataset
    problem : Problem, optional
        The problem the caller is running. When given, it must define the same search as
        the stored one (only ``generations`` and ``gens_per_step`` may differ) and it
        replaces the stored definition.

    Returns
    -------
    GAState

    Raises
    ------
    ValueError
        If ``problem`` differs from the checkpoint's problem.
    """
    stored = _problem_from_json(ds.attrs["ga_problem_json"])
    if problem is not None:
        if problem._result_defining() != stored._result_defining():
            raise ValueError(
                f"GA checkpoint of problem {stored.name!r} was made with another problem "
                f"definition:\n  stored:  {stored.to_json()}\n  current: {problem.to_json()}"
                f"\ndelete results/ga/{stored.name}/ to restart the GA"
            )
        stored = problem
    words = tuple(int(w) for w in ds["ga_random_state"].values)
    gauss = float(ds["ga_random_gauss_next"])
    rstate = (
        int(ds.attrs["ga_random_version"]),
        words,
        None if np.isnan(gauss) else gauss,
    )
    logbook = tools.Logbook()
    logbook.header = ["gen", "nevals", "min", "mean", "max", "std", "best"]
    for i, g in enumerate(ds["generation"].values):
        logbook.record(
            gen=int(g),
            nevals=int(ds["ga_nevals"].values[i]),
            min=float(ds["ga_fitness_min"].values[i]),
            mean=float(ds["ga_fitness_mean"].values[i]),
            max=float(ds["ga_fitness_max"].values[i]),
            std=float(ds["ga_fitness_std"].values[i]),
            best=ds["ga_best_genes_history"].values[i].tolist(),
        )
    pending = bool(int(ds.attrs["ga_pending"]))
    return GAState(
        problem=stored,
        generation=int(ds.attrs["ga_generation"]),
        population=ds["ga_population"].values.astype(float),
        fitness=ds["ga_fitness"].values.astype(float),
        hof_genes=ds["ga_hof_genes"].values.astype(float),
        hof_fitness=ds["ga_hof_fitness"].values.astype(float),
        logbook=logbook,
        random_state=rstate,
        numpy_state=json.loads(ds.attrs["ga_numpy_rng_state"]),
        offspring=ds["ga_offspring"].values.astype(float) if pending else None,
        offspring_fitness=ds["ga_offspring_fitness"].values.astype(float)
        if pending
        else None,
    )


def save_checkpoint(state, path, *, provenance=None):
    """Write a state atomically to netCDF (see :func:`fowtwin.io.write_dataset`).

    Parameters
    ----------
    state : GAState
    path : str or path-like
    provenance : Mapping, optional
        Global attributes (e.g. from :func:`fowtwin.io.provenance`).

    Returns
    -------
    pathlib.Path
    """
    return write_dataset(state_to_dataset(state), path, provenance=provenance)


def load_checkpoint(path, problem=None):
    """Read a checkpoint written by :func:`save_checkpoint`.

    Parameters
    ----------
    path : str or path-like
    problem : Problem, optional
        See :func:`state_from_dataset`.

    Returns
    -------
    GAState
    """
    ds = read_dataset(path, required=["ga_population", "ga_fitness", "ga_random_state"])
    return state_from_dataset(ds, problem)


def best_dataset(state):
    """The final checkpoint plus the best individual (``results/ga/{problem}/best.nc``).

    Parameters
    ----------
    state : GAState

    Returns
    -------
    xarray.Dataset
        :func:`state_to_dataset` plus ``ga_best_genes`` (gene) and ``ga_best_fitness``.
    """
    ds = state_to_dataset(state)
    ds["ga_best_genes"] = ("gene", state.best_genes)
    ds["ga_best_fitness"] = ((), state.best_fitness)
    return ds


# --- workflow helpers -------------------------------------------------------------------------


def chain_generations(generations, gens_per_step):
    """Generations that have a checkpoint: 0, s, 2s, ..., and the last one.

    Parameters
    ----------
    generations, gens_per_step : int

    Returns
    -------
    list of int
    """
    return sorted({0, *range(gens_per_step, generations, gens_per_step), generations})


def previous_generation(generation, gens_per_step):
    """The checkpoint a step that ends at ``generation`` starts from (None for 0).

    Parameters
    ----------
    generation, gens_per_step : int

    Returns
    -------
    int or None
    """
    if generation == 0:
        return None
    return ((generation - 1) // gens_per_step) * gens_per_step


def checkpoint_path(problem, generation, *, root="results/ga"):
    """Path of a checkpoint: ``{root}/{problem}/gen{generation:03d}.nc``. (str)"""
    return f"{root}/{problem}/gen{int(generation):03d}.nc"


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
    if not isinstance(problem, Problem):
        problem = Problem.from_mapping(name, problem)
    factory = resolve_evaluator(evaluator) if isinstance(evaluator, str) else evaluator
    evaluate = factory(dict(evaluator_inputs or {}), **dict(evaluator_options or {}))
    if checkpoint is None:
        state = initialize(problem, evaluate)
    else:
        state = load_checkpoint(Path(checkpoint), problem)
    state = advance(state, evaluate, until=int(generation))
    save_checkpoint(state, output, provenance=provenance)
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
    if not isinstance(problem, Problem):
        problem = Problem.from_mapping(name, problem)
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
    from fowtwin.errors import EngineError

    state = load_checkpoint(ask_path)
    if not state.pending:
        raise ValueError(
            f"{ask_path}: not a pending GA state (no children to evaluate)"
        )
    genes = state.offspring[index]
    value = state.offspring_fitness[index]
    evaluated = not np.isfinite(value)
    failed, reason = 0, ""
    if evaluated:
        factory = (
            resolve_evaluator(evaluator) if isinstance(evaluator, str) else evaluator
        )
        evaluate = factory(
            dict(evaluator_inputs or {}), **dict(evaluator_options or {})
        )
        for attempt in range(int(retries) + 1):
            try:
                value = _evaluate(state.problem, evaluate, genes[None, :])[0]
                break
            except EngineError as err:
                logger.warning(
                    "%s gen %d individual %d: attempt %d of %d failed: %s",
                    state.problem.name,
                    state.generation + 1,
                    index,
                    attempt + 1,
                    int(retries) + 1,
                    err,
                )
                if attempt == int(retries):
                    if penalty is None:
                        raise
                    value, failed, reason = float(penalty), 1, str(err)
    ds = xr.Dataset(
        {
            "ga_individual_genes": ("gene", genes),
            "ga_individual_fitness": ((), float(value)),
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
    write_dataset(ds, output, provenance=provenance)
    return float(value)


def run_tell_step(
    *, ask_path, individuals, output, provenance=None, max_failure_share=1.0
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
    from fowtwin.errors import EngineError

    state = load_checkpoint(ask_path)
    idx, genes = pending_genes(state)
    if len(individuals) != state.problem.population:
        raise ValueError(
            f"{len(individuals)} individual files for a population of "
            f"{state.problem.population}"
        )
    values, failures = [], []
    for i, row in zip(idx, genes, strict=True):
        ind = read_dataset(individuals[i], required=["ga_individual_fitness"])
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
    save_checkpoint(state, output, provenance=provenance)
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
    state = load_checkpoint(checkpoint)
    if state.pending or state.generation != state.problem.generations:
        raise ValueError(
            f"{checkpoint}: generation {state.generation} of "
            f"{state.problem.generations} (pending={state.pending}); best.nc needs the "
            "last, complete generation"
        )
    write_dataset(best_dataset(state), output, provenance=provenance)
    return state


def step_inputs(problems, name, generation, *, root="results/ga"):
    """Inputs of the workflow step that writes checkpoint ``generation`` of ``name``.

    Parameters
    ----------
    problems : Mapping
        Problem name -> entry with ``problem`` (settings incl. ``gens_per_step``) and
        ``inputs`` (named evaluator input files).
    name : str
        Problem name.
    generation : int
        Generation of the checkpoint to write.
    root : str
        Folder of the checkpoint chains.

    Returns
    -------
    dict
        The evaluator inputs plus ``checkpoint`` (the previous checkpoint), except for
        generation 0.

    Raises
    ------
    KeyError
        If the problem is not defined (the message lists the defined ones).
    ValueError
        If ``generation`` is beyond the problem's generations.
    """
    entry = _entry(problems, name)
    settings = entry["problem"]
    if not 0 <= generation <= settings["generations"]:
        raise ValueError(
            f"GA problem {name!r} has {settings['generations']} generations; no checkpoint "
            f"gen{generation:03d}"
        )
    if _mode(entry) == "scatter":
        return {
            "ask": ask_path(name, generation, root=root),
            "individuals": [
                individual_path(name, generation, i, root=root)
                for i in range(settings["population"])
            ],
        }
    out = dict(entry.get("inputs", {}))
    prev = previous_generation(generation, settings.get("gens_per_step", 10))
    if prev is not None:
        out["checkpoint"] = checkpoint_path(name, prev, root=root)
    return out


def ask_inputs(problems, name, generation, *, root="results/ga"):
    """Inputs of the scatter job that proposes generation ``generation``'s children. (dict)"""
    if _mode(_entry(problems, name)) != "scatter":
        raise ValueError(f"GA problem {name!r} is not in scatter mode")
    if generation == 0:
        return {}
    return {"checkpoint": checkpoint_path(name, generation - 1, root=root)}


def individual_inputs(problems, name, generation, *, root="results/ga"):
    """Inputs of the job that evaluates one child: evaluator inputs plus the ask file. (dict)"""
    entry = _entry(problems, name)
    return {**entry.get("inputs", {}), "ask": ask_path(name, generation, root=root)}


def ask_path(problem, generation, *, root="results/ga"):
    """Pending state of a scatter generation: ``{root}/{problem}/gen{g:03d}_ask.nc``. (str)"""
    return f"{root}/{problem}/gen{int(generation):03d}_ask.nc"


def individual_path(problem, generation, index, *, root="results/ga"):
    """One child's objective: ``{root}/{problem}/gen{g:03d}/ind{i:03d}.nc``. (str)"""
    return f"{root}/{problem}/gen{int(generation):03d}/ind{int(index):03d}.nc"


def _mode(entry):
    mode = entry.get("mode", "batch")
    if mode not in ("batch", "scatter"):
        raise ValueError(f"GA mode {mode!r} is not known; choose 'batch' or 'scatter'")
    return mode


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
    max_failure_share=1.0,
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


def final_checkpoint(problems, name, *, root="results/ga"):
    """Path of the last checkpoint of a problem (input of ``best.nc``). (str)"""
    return checkpoint_path(
        name, _entry(problems, name)["problem"]["generations"], root=root
    )


def _entry(problems, name):
    try:
        return problems[name]
    except KeyError:
        raise KeyError(
            f"GA problem {name!r} is not defined; defined problems: {sorted(problems)}"
        ) from None


#: Keys of a config ``ga`` block that steer the workflow, not the GA itself: ``mode``
#: (batch | scatter) and the failure handling of scatter mode (:func:`failure_settings`).
WORKFLOW_SETTINGS = (
    "mode",
    "failure_penalty",
    "max_failure_share",
    "evaluation_retries",
)


def failure_settings(settings: Mapping):
    """How a scatter-mode GA treats individuals whose engine run fails.

    Parameters
    ----------
    settings : Mapping
        A config ``ga`` block: ``failure_penalty`` (objective given to an individual whose
        evaluation still raises :class:`~fowtwin.errors.EngineError` after
        ``evaluation_retries`` more attempts; ``None`` = the job fails instead),
        ``max_failure_share`` (a generation with a larger share of failed individuals stops
        the GA with an error).

    Returns
    -------
    dict
        ``penalty``, ``retries`` for :func:`run_individual_step`, ``max_share`` for
        :func:`run_tell_step`.
    """
    s = dict(settings)
    return {
        "penalty": s.get("failure_penalty"),
        "retries": int(s.get("evaluation_retries", 0) or 0),
        "max_share": float(s.get("max_failure_share", 0.2)),
    }


def problem_settings(genes: Mapping, settings: Mapping, *, generations: int):
    """Merge gene bounds, shared GA settings and a generation count into one mapping.

    Parameters
    ----------
    genes : Mapping
        {name: [low, high]}.
    settings : Mapping
        GA settings (population, seed, operators, ...), e.g. a config ``ga`` block
        (its workflow-level keys :data:`WORKFLOW_SETTINGS` are dropped).
    generations : int

    Returns
    -------
    dict
        Input of :meth:`Problem.from_mapping`.
    """
    out = {
        k: v
        for k, v in dict(settings).items()
        if v is not None and k not in WORKFLOW_SETTINGS
    }
    out["genes"] = {
        k: dict(v) if isinstance(v, Mapping) else list(v)
        for k, v in dict(genes).items()
    }
    out["generations"] = int(generations)
    return out
