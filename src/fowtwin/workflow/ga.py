"""The GA chains as Snakemake sees them: problem specs, result paths and input functions.

A GA problem of the workflow is a :class:`GAProblemSpec` (built by
:func:`fowtwin.workflow.problems.ga_problems`); the generic rules of
``workflow/rules/ga.smk`` build ``results/ga/{problem}/gen{g:03d}.nc`` -> ``best.nc`` for
every spec. batch mode: a ``ga_step`` job advances ``gens_per_step`` generations, and a
``ga_best`` job writes ``best.nc``; a chain of one step (``gens_per_step >= generations``, the
surrogate's usual case) is instead one ``ga_chain_{problem}`` job that writes its checkpoints
and ``best.nc`` (:attr:`GAProblemSpec.one_job`, :func:`chain_outputs`). scatter mode: per generation g, ``ga_ask`` proposes the children (``gen{g}_ask.nc``),
``ga_evaluate_individual`` evaluates one child per job (``gen{g}/ind{i}.nc``) and
``ga_step`` gathers them into ``gen{g}.nc``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

from fowtwin.ga.problem import DEFAULT_GENS_PER_STEP, FailurePolicy

__all__ = [
    "GA_MODES",
    "GAProblemSpec",
    "ask_inputs",
    "ask_path",
    "chain_generations",
    "chain_outputs",
    "checkpoint_path",
    "final_checkpoint",
    "individual_inputs",
    "individual_path",
    "one_job_problems",
    "previous_generation",
    "problem_pattern",
    "step_inputs",
]

#: How a GA's generations map to jobs (see the module notes).
GA_MODES = ("batch", "scatter")


@dataclasses.dataclass(frozen=True)
class GAProblemSpec:
    """One GA problem of the workflow: what the generic GA rules need to run its chain.

    Parameters
    ----------
    name : str
        Problem name, the ``{problem}`` of ``results/ga/{problem}/``.
    settings : Mapping
        Input of :meth:`fowtwin.ga.Problem.from_mapping` (genes, population, generations,
        seed, gens_per_step, operators).
    mode : {"batch", "scatter"}
        Jobs per generation (see the module notes).
    evaluator : str
        Evaluator factory ``"package.module:function"``, called as
        ``factory(inputs, **options)``.
    inputs : Mapping
        Named input files of the evaluator (paths relative to the work dir).
    options : Mapping
        Plain keyword options of the evaluator factory.
    provenance : Mapping
        File attributes of the chain's files (:func:`fowtwin.workflow.provenance`).
    failure : FailurePolicy
        Treatment of failed evaluations (scatter mode).

    Raises
    ------
    ValueError
        If ``mode`` is not one of :data:`GA_MODES`.
    """

    name: str
    settings: Mapping
    mode: str
    evaluator: str
    inputs: Mapping
    options: Mapping
    provenance: Mapping
    failure: FailurePolicy = dataclasses.field(default_factory=FailurePolicy)

    def __post_init__(self):
        if self.mode not in GA_MODES:
            raise ValueError(
                f"GA problem {self.name!r}: mode {self.mode!r} is not known; choose one "
                f"of {GA_MODES}"
            )

    @property
    def generations(self):
        """Generations after the initial one. (int)"""
        return int(self.settings["generations"])

    @property
    def population(self):
        """Individuals per generation. (int)"""
        return int(self.settings["population"])

    @property
    def gens_per_step(self):
        """Generations per batch-mode job. (int)"""
        return int(self.settings.get("gens_per_step", DEFAULT_GENS_PER_STEP))

    @property
    def one_job(self):
        """Whether the whole chain is one job: batch mode with a single step. (bool)"""
        return self.mode == "batch" and self.gens_per_step >= self.generations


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


def step_inputs(problems, name, generation, *, root="results/ga"):
    """Inputs of the workflow step that writes checkpoint ``generation`` of ``name``.

    Parameters
    ----------
    problems : Mapping
        Problem name -> :class:`GAProblemSpec`.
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
    spec = _spec(problems, name)
    if not 0 <= generation <= spec.generations:
        raise ValueError(
            f"GA problem {name!r} has {spec.generations} generations; no checkpoint "
            f"gen{generation:03d}"
        )
    if spec.mode == "scatter":
        return {
            "ask": ask_path(name, generation, root=root),
            "individuals": [
                individual_path(name, generation, i, root=root)
                for i in range(spec.population)
            ],
        }
    out = dict(spec.inputs)
    prev = previous_generation(generation, spec.gens_per_step)
    if prev is not None:
        out["checkpoint"] = checkpoint_path(name, prev, root=root)
    return out


def ask_inputs(problems, name, generation, *, root="results/ga"):
    """Inputs of the scatter job that proposes generation ``generation``'s children. (dict)"""
    if _spec(problems, name).mode != "scatter":
        raise ValueError(f"GA problem {name!r} is not in scatter mode")
    if generation == 0:
        return {}
    return {"checkpoint": checkpoint_path(name, generation - 1, root=root)}


def individual_inputs(problems, name, generation, *, root="results/ga"):
    """Inputs of the job that evaluates one child: evaluator inputs plus the ask file. (dict)"""
    spec = _spec(problems, name)
    return {**spec.inputs, "ask": ask_path(name, generation, root=root)}


def ask_path(problem, generation, *, root="results/ga"):
    """Pending state of a scatter generation: ``{root}/{problem}/gen{g:03d}_ask.nc``. (str)"""
    return f"{root}/{problem}/gen{int(generation):03d}_ask.nc"


def individual_path(problem, generation, index, *, root="results/ga"):
    """One child's objective: ``{root}/{problem}/gen{g:03d}/ind{i:03d}.nc``. (str)"""
    return f"{root}/{problem}/gen{int(generation):03d}/ind{int(index):03d}.nc"


def final_checkpoint(problems, name, *, root="results/ga"):
    """Path of the last checkpoint of a problem (input of ``best.nc``). (str)"""
    return checkpoint_path(name, _spec(problems, name).generations, root=root)


def one_job_problems(problems):
    """Names of the problems whose chain is one job (:attr:`GAProblemSpec.one_job`), sorted.
    (list of str)"""
    return sorted(name for name, spec in problems.items() if spec.one_job)


def problem_pattern(problems, *, one_job):
    """A regex matching exactly the problems whose chain is (or is not) one job. (str)

    The generic ``ga_step`` and ``ga_best`` rules take the others, so that no two rules can
    write the same checkpoint.
    """
    names = sorted(n for n, spec in problems.items() if spec.one_job == bool(one_job))
    return "|".join(names) or "(?!)"


def chain_outputs(problems, name, *, root="results/ga"):
    """Files of a one-job chain: its checkpoints (in generation order) and ``best.nc``.

    Parameters
    ----------
    problems : Mapping
        Problem name -> :class:`GAProblemSpec`.
    name : str
        Problem name.
    root : str
        Folder of the checkpoint chains.

    Returns
    -------
    dict
        ``checkpoints`` (list of str), ``generations`` (list of int, the same order) and
        ``best`` (str).

    Raises
    ------
    ValueError
        If the problem's chain is not one job.
    """
    spec = _spec(problems, name)
    if not spec.one_job:
        raise ValueError(
            f"GA problem {name!r} is not one job (mode {spec.mode!r}, {spec.generations} "
            f"generations, gens_per_step {spec.gens_per_step})"
        )
    gens = chain_generations(spec.generations, spec.gens_per_step)
    return {
        "checkpoints": [checkpoint_path(name, g, root=root) for g in gens],
        "generations": gens,
        "best": f"{root}/{name}/best.nc",
    }


def _spec(problems, name):
    try:
        return problems[name]
    except KeyError:
        raise KeyError(
            f"GA problem {name!r} is not defined; defined problems: {sorted(problems)}"
        ) from None


#: Keys of a config ``ga`` block that steer the workflow, not the GA itself: ``mode``
