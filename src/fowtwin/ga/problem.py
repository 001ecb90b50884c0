"""GA problem definition: genes, operators, the problem and its settings from a config block.

References
----------
.. [1] F.-A. Fortin et al., "DEAP: Evolutionary Algorithms Made Easy", JMLR 13, 2171-2175,
   2012.
.. [2] K. Deb and R. B. Agrawal, "Simulated binary crossover for continuous search space",
   Complex Systems 9(2), 115-148, 1995.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping

import numpy as np
from deap import tools

__all__ = [
    "CROSSOVERS",
    "DEFAULT_GENS_PER_STEP",
    "DEFAULT_MAX_FAILURE_SHARE",
    "MUTATIONS",
    "WORKFLOW_SETTINGS",
    "FailurePolicy",
    "Gene",
    "Operators",
    "Problem",
    "failure_policy",
    "problem_settings",
]

#: Generations per workflow job when a problem does not say (does not change the result).
DEFAULT_GENS_PER_STEP = 10
#: Largest share of failed evaluations in a scatter generation when a config does not say.
DEFAULT_MAX_FAILURE_SHARE = 0.2


def _sbx(a, b, ops, low, up):
    """Bounded simulated binary crossover [2]_ (DEAP ``cxSimulatedBinaryBounded``)."""
    tools.cxSimulatedBinaryBounded(a, b, ops.crossover_eta, low, up)


def _blend(a, b, ops, low, up):
    """Blend crossover (DEAP ``cxBlend``), children clipped to the bounds."""
    tools.cxBlend(a, b, ops.blend_alpha)
    for c in (a, b):
        c[:] = np.clip(c, low, up).tolist()


def _polynomial(child, ops, low, up, indpb):
    """Bounded polynomial mutation (DEAP ``mutPolynomialBounded``)."""
    tools.mutPolynomialBounded(child, ops.mutation_eta, low, up, indpb)


#: Crossover operators by name: ``f(a, b, operators, low, high)`` crosses a pair in place.
CROSSOVERS = {"sbx": _sbx, "blend": _blend}
#: Mutation operators by name: ``f(child, operators, low, high, indpb)`` mutates in place.
MUTATIONS = {"polynomial": _polynomial}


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
                f"crossover {self.crossover!r} is not known; choose one of {tuple(CROSSOVERS)}"
            )
        if self.mutation not in MUTATIONS:
            raise ValueError(
                f"mutation {self.mutation!r} is not known; choose one of {tuple(MUTATIONS)}"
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
    gens_per_step: int = DEFAULT_GENS_PER_STEP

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


WORKFLOW_SETTINGS = (
    "mode",
    "failure_penalty",
    "max_failure_share",
    "evaluation_retries",
)


@dataclasses.dataclass(frozen=True)
class FailurePolicy:
    """How a scatter-mode GA treats individuals whose engine run fails.

    Parameters
    ----------
    penalty : float or None
        Objective given to an individual whose evaluation still raises
        :class:`~fowtwin.errors.EngineError` after ``retries`` more attempts; ``None`` = the
        job fails instead. [objective units]
    retries : int
        Further attempts after a failed evaluation. [-]
    max_share : float
        A generation with a larger share of failed individuals stops the GA. [-]
    """

    penalty: float | None = None
    retries: int = 0
    max_share: float = DEFAULT_MAX_FAILURE_SHARE


def failure_policy(settings: Mapping):
    """The :class:`FailurePolicy` of a config ``ga`` block.

    Parameters
    ----------
    settings : Mapping
        A config ``ga`` block: ``failure_penalty``, ``evaluation_retries``,
        ``max_failure_share`` (missing or None = the :class:`FailurePolicy` defaults).

    Returns
    -------
    FailurePolicy
    """
    s = {k: v for k, v in dict(settings).items() if v is not None}
    return FailurePolicy(
        penalty=s.get("failure_penalty"),
        retries=int(s.get("evaluation_retries", 0)),
        max_share=float(s.get("max_failure_share", DEFAULT_MAX_FAILURE_SHARE)),
    )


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
