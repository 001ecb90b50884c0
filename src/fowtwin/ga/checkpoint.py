"""GA checkpoints: a :class:`~fowtwin.ga.algorithm.GAState` as a lossless netCDF dataset.

Both generator states are part of every checkpoint: the Mersenne-Twister state as its 625
integers (lossless), the NumPy state as JSON text (its 128-bit integers written exactly).
Resuming from a checkpoint is therefore bit-identical to an uninterrupted run, whatever the
number of generations per step.

References
----------
.. [1] F.-A. Fortin et al., "DEAP: Evolutionary Algorithms Made Easy", JMLR 13, 2171-2175,
   2012. Checkpointing after DEAP's tutorial ``doc/tutorials/advanced/checkpoint.rst``.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from fowtwin.ga.algorithm import GAState, new_logbook
from fowtwin.ga.problem import Gene, Operators, Problem
from fowtwin.io import read_dataset, write_dataset

__all__ = [
    "CHECKPOINT_VARIABLES",
    "best_dataset",
    "load_checkpoint",
    "save_checkpoint",
    "state_from_dataset",
    "state_to_dataset",
]

_MT_WORDS = 625  # Mersenne Twister: 624 state words + position
#: Variables every checkpoint holds (checked on reading).
CHECKPOINT_VARIABLES = ("ga_population", "ga_fitness", "ga_random_state")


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
    logbook = new_logbook()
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
    ds = read_dataset(path, required=CHECKPOINT_VARIABLES)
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
