"""fowtwin.ga: optimum of analytic functions, checkpoints, bit-identical resume, ask/tell."""

import concurrent.futures
import hashlib
import logging
import random

import numpy as np
import pytest
import xarray as xr

from fowtwin import ga
from fowtwin import workflow as fw
from fowtwin.config import _check_ga

OPT = np.array([1.234, -2.5, 700.0])


def shifted_sphere(x):
    """Minimum 0 at OPT; the third gene is scaled like a window length in seconds."""
    x = np.atleast_2d(x)
    scale = np.array([1.0, 1.0, 100.0])
    return (((x - OPT) / scale) ** 2).sum(1)


def rosenbrock(x):
    """Minimum 0 at (1, 1)."""
    x = np.atleast_2d(x)
    return (1 - x[:, 0]) ** 2 + 100 * (x[:, 1] - x[:, 0] ** 2) ** 2


def _problem(name="sphere", generations=6, population=10, **kw):
    return ga.Problem.from_mapping(
        name,
        {
            "genes": {"x": [-5, 5], "y": [-5, 5], "z": [100, 3600]},
            "population": population,
            "generations": generations,
            "seed": 7,
            **kw,
        },
    )


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_ga_finds_optimum_of_shifted_sphere():
    problem = _problem(generations=80, population=40)
    state = ga.advance(ga.initialize(problem, shifted_sphere), shifted_sphere, until=80)
    np.testing.assert_allclose(state.best_genes, OPT, atol=0.0, rtol=2e-2)
    assert state.best_fitness < 1e-3


def test_ga_finds_optimum_of_rosenbrock():
    problem = ga.Problem.from_mapping(
        "rosenbrock",
        {"genes": {"a": [-2, 2], "b": [-1, 3]}, "population": 60, "generations": 120},
    )
    state = ga.advance(ga.initialize(problem, rosenbrock), rosenbrock, until=120)
    np.testing.assert_allclose(state.best_genes, [1.0, 1.0], atol=0.1)
    assert state.best_fitness < 1e-2


def test_ga_best_fitness_never_increases():
    problem = _problem(generations=15)
    state = ga.advance(ga.initialize(problem, shifted_sphere), shifted_sphere, until=15)
    best = np.minimum.accumulate(state.logbook.select("min"))
    # elitism: the population minimum is the running best
    np.testing.assert_array_equal(state.logbook.select("min"), best)


def test_ga_is_reproducible_and_seed_dependent():
    a = ga.advance(ga.initialize(_problem(), shifted_sphere), shifted_sphere, until=6)
    b = ga.advance(ga.initialize(_problem(), shifted_sphere), shifted_sphere, until=6)
    c = ga.advance(
        ga.initialize(_problem(name="other"), shifted_sphere), shifted_sphere, until=6
    )
    np.testing.assert_array_equal(a.population, b.population)
    assert not np.array_equal(a.population, c.population)


def test_checkpoint_round_trip_is_identical(tmp_path):
    state = ga.advance(
        ga.initialize(_problem(), shifted_sphere), shifted_sphere, until=3
    )
    ga.save_checkpoint(state, tmp_path / "g.nc")
    back = ga.load_checkpoint(tmp_path / "g.nc", _problem())
    xr.testing.assert_identical(ga.state_to_dataset(back), ga.state_to_dataset(state))
    assert back.random_state == state.random_state
    assert back.numpy_state == state.numpy_state
    # the restored Mersenne-Twister state draws the same numbers
    r1, r2 = random.Random(), random.Random()
    r1.setstate(state.random_state)
    r2.setstate(back.random_state)
    assert [r1.random() for _ in range(5)] == [r2.random() for _ in range(5)]


def test_resume_from_checkpoints_is_bit_identical(tmp_path):
    problem = _problem(generations=7)
    full = ga.advance(ga.initialize(problem, shifted_sphere), shifted_sphere, until=7)
    ga.save_checkpoint(full, tmp_path / "full.nc")
    state = ga.initialize(problem, shifted_sphere)
    for g in (3, 5, 7):  # "kill" after each step: only the file carries the state
        state = ga.advance(state, shifted_sphere, until=g)
        ga.save_checkpoint(state, tmp_path / f"gen{g:03d}.nc")
        random.seed(12345)  # whatever happens to the module-level RNG in between
        state = ga.load_checkpoint(tmp_path / f"gen{g:03d}.nc", problem)
    assert _sha(tmp_path / "gen007.nc") == _sha(tmp_path / "full.nc")


def _shifted_factory(inputs, *, shift):
    """Evaluator factory of the step tests: the shifted sphere moved by ``shift``."""
    return lambda x: shifted_sphere(x - shift)


def test_run_checkpoint_step_chain_is_independent_of_gens_per_step(tmp_path):
    spec = {
        "genes": {"x": [-5, 5], "y": [-5, 5], "z": [100, 3600]},
        "population": 8,
        "generations": 6,
        "seed": 3,
    }
    files = {}
    for step in (1, 4, 6):
        problem = {**spec, "gens_per_step": step}
        chain = fw.chain_generations(6, step)
        for g in chain:
            prev = fw.previous_generation(g, step)
            ga.run_checkpoint_step(
                problem=problem,
                name="chain",
                evaluator=_shifted_factory,
                evaluator_options={"shift": 0.1},
                generation=g,
                checkpoint=None
                if prev is None
                else tmp_path / f"s{step}_{prev:03d}.nc",
                output=tmp_path / f"s{step}_{g:03d}.nc",
            )
        files[step] = _sha(tmp_path / f"s{step}_006.nc")
    assert len(set(files.values())) == 1


def test_one_job_chain_writes_the_step_chains_files(tmp_path):
    """run_chain (one job) = the chain of run_checkpoint_step jobs + write_best, byte for
    byte, and it refuses a chain that does not span the problem."""
    spec = {
        "genes": {"x": [-5, 5], "y": [-5, 5], "z": [100, 3600]},
        "population": 8,
        "generations": 5,
        "seed": 4,
        "gens_per_step": 2,
    }
    kw = {
        "name": "c",
        "evaluator": _shifted_factory,
        "evaluator_options": {"shift": 0.2},
    }
    chain = fw.chain_generations(5, 2)
    for g in chain:
        prev = fw.previous_generation(g, 2)
        ga.run_checkpoint_step(
            problem=spec,
            generation=g,
            checkpoint=None if prev is None else tmp_path / f"step_{prev:03d}.nc",
            output=tmp_path / f"step_{g:03d}.nc",
            provenance={"p": 1},
            **kw,
        )
    ga.write_best(
        tmp_path / "step_005.nc", tmp_path / "step_best.nc", provenance={"p": 1}
    )
    state = ga.run_chain(
        problem=spec,
        checkpoints={g: tmp_path / f"one_{g:03d}.nc" for g in chain},
        best=tmp_path / "one_best.nc",
        provenance={"p": 1},
        **kw,
    )
    assert state.generation == 5
    for g in chain:
        assert _sha(tmp_path / f"one_{g:03d}.nc") == _sha(tmp_path / f"step_{g:03d}.nc")
    assert _sha(tmp_path / "one_best.nc") == _sha(tmp_path / "step_best.nc")
    with pytest.raises(ValueError, match="must run from generation 0 to 5"):
        ga.run_chain(
            problem=spec,
            checkpoints={0: tmp_path / "x0.nc", 4: tmp_path / "x4.nc"},
            best=tmp_path / "x.nc",
            **kw,
        )


def test_ask_tell_scatter_gather_equals_batch():
    problem = _problem(generations=4)
    batch = ga.advance(ga.initialize(problem, shifted_sphere), shifted_sphere, until=4)
    state = ga.initialize(problem, shifted_sphere)
    while state.generation < 4:
        state = ga.ask(state)
        idx, genes = ga.pending_genes(state)
        # one "job" per individual, finishing in any order
        results = {
            int(i): float(shifted_sphere(g)[0]) for i, g in zip(idx, genes, strict=True)
        }
        state = ga.tell(state, [results[int(i)] for i in idx])
    xr.testing.assert_identical(ga.state_to_dataset(state), ga.state_to_dataset(batch))


def test_pending_state_round_trips(tmp_path):
    state = ga.ask(ga.initialize(_problem(), shifted_sphere))
    ga.save_checkpoint(state, tmp_path / "p.nc")
    back = ga.load_checkpoint(tmp_path / "p.nc")
    assert back.pending
    np.testing.assert_array_equal(back.offspring, state.offspring)
    _, genes = ga.pending_genes(back)
    done = ga.tell(back, shifted_sphere(genes))
    ref = ga.tell(state, shifted_sphere(genes))
    xr.testing.assert_identical(ga.state_to_dataset(done), ga.state_to_dataset(ref))


def test_batch_from_function_with_parallel_map():
    problem = _problem(generations=3)
    one = lambda g: float(shifted_sphere(g)[0])  # noqa: E731
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        evaluate = ga.batch_from_function(one, map=pool.map)
        a = ga.advance(ga.initialize(problem, evaluate), evaluate, until=3)
    b = ga.advance(ga.initialize(problem, shifted_sphere), shifted_sphere, until=3)
    np.testing.assert_array_equal(a.population, b.population)


def test_module_random_state_is_left_alone():
    random.seed(99)
    before = random.getstate()
    ga.advance(ga.initialize(_problem(), shifted_sphere), shifted_sphere, until=2)
    assert random.getstate() == before


def test_genes_stay_within_bounds():
    problem = _problem(generations=10)
    state = ga.initialize(problem, shifted_sphere)
    for g in range(1, 11):
        state = ga.advance(state, shifted_sphere, until=g)
        assert (state.population >= problem.low).all()
        assert (state.population <= problem.high).all()


@pytest.mark.parametrize("crossover", ["sbx", "blend"])
def test_both_crossovers_converge(crossover):
    problem = _problem(generations=40, population=30, crossover=crossover)
    state = ga.advance(ga.initialize(problem, shifted_sphere), shifted_sphere, until=40)
    assert state.best_fitness < 0.05


def test_one_log_line_per_generation(caplog):
    with caplog.at_level(logging.INFO, logger="fowtwin.ga"):
        ga.advance(ga.initialize(_problem(), shifted_sphere), shifted_sphere, until=3)
    lines = [r.getMessage() for r in caplog.records if "generation" in r.getMessage()]
    assert len(lines) == 4  # initial population + 3 generations
    assert "min" in lines[-1] and "mean" in lines[-1] and "z=" in lines[-1]


def test_checkpoint_of_another_problem_is_refused(tmp_path):
    state = ga.initialize(_problem(), shifted_sphere)
    ga.save_checkpoint(state, tmp_path / "g.nc")
    other = _problem(population=12)
    with pytest.raises(ValueError, match="another problem definition"):
        ga.load_checkpoint(tmp_path / "g.nc", other)
    # more generations (extending the run) is the same search
    ga.load_checkpoint(tmp_path / "g.nc", _problem(generations=20))


def test_non_finite_objective_is_an_error():
    with pytest.raises(ValueError, match="must be finite"):
        ga.initialize(_problem(), lambda x: np.full(len(x), np.nan))


def test_wrong_number_of_objectives_is_an_error():
    with pytest.raises(ValueError, match="returned 1 values for 10"):
        ga.initialize(_problem(), lambda x: np.zeros(1))


@pytest.mark.parametrize(
    "change,match",
    [
        ({"population": 1}, "population = 1 must be >= 2"),
        ({"genes": {"x": [1, 1]}}, "lower < upper"),
        ({"crossover": "uniform"}, "crossover 'uniform' is not known"),
        ({"elite": 10}, "elite = 10 must be smaller"),
        ({"colour": 3}, "unknown setting"),
    ],
)
def test_problem_validation(change, match):
    spec = {"genes": {"x": [-1, 1]}, "population": 10, "generations": 2, **change}
    with pytest.raises(ValueError, match=match):
        ga.Problem.from_mapping("bad", spec)


def _spec(name, settings, mode, inputs):
    return fw.GAProblemSpec(
        name=name,
        settings=settings,
        mode=mode,
        evaluator="fowtwin.ga:batch_from_function",
        inputs=inputs,
        options={},
        provenance={},
    )


def test_spec_rejects_unknown_mode():
    with pytest.raises(ValueError, match="mode 'fan' is not known"):
        _spec("m", {"generations": 1}, "fan", {})


def test_failure_policy_defaults_once():
    assert ga.failure_policy({}) == ga.FailurePolicy()
    assert ga.failure_policy({"max_failure_share": None}).max_share == (
        ga.DEFAULT_MAX_FAILURE_SHARE
    )
    p = ga.failure_policy({"failure_penalty": 1e6, "evaluation_retries": 2})
    assert (p.penalty, p.retries) == (1e6, 2)


def test_chain_generations_and_previous():
    assert fw.chain_generations(40, 10) == [0, 10, 20, 30, 40]
    assert fw.chain_generations(3, 2) == [0, 2, 3]
    assert [fw.previous_generation(g, 2) for g in (0, 2, 3)] == [None, 0, 2]
    problems = {"p": _spec("p", {"generations": 3, "gens_per_step": 2}, "batch", {})}
    assert fw.step_inputs(problems, "p", 3) == {"checkpoint": "results/ga/p/gen002.nc"}
    assert fw.final_checkpoint(problems, "p") == "results/ga/p/gen003.nc"
    with pytest.raises(KeyError, match="defined problems: \\['p'\\]"):
        fw.step_inputs(problems, "q", 0)
    scatter = {
        "s": _spec(
            "s", {"generations": 2, "population": 2}, "scatter", {"train": "t.nc"}
        )
    }
    assert fw.step_inputs(scatter, "s", 1) == {
        "ask": "results/ga/s/gen001_ask.nc",
        "individuals": [
            "results/ga/s/gen001/ind000.nc",
            "results/ga/s/gen001/ind001.nc",
        ],
    }
    assert fw.ask_inputs(scatter, "s", 0) == {}
    assert fw.ask_inputs(scatter, "s", 2) == {"checkpoint": "results/ga/s/gen001.nc"}
    assert fw.individual_inputs(scatter, "s", 1) == {
        "train": "t.nc",
        "ask": "results/ga/s/gen001_ask.nc",
    }


def test_one_job_problems_and_their_rule_patterns():
    problems = {
        "one": _spec("one", {"generations": 4, "gens_per_step": 4}, "batch", {}),
        "steps": _spec("steps", {"generations": 4, "gens_per_step": 2}, "batch", {}),
        "scat": _spec("scat", {"generations": 1, "population": 2}, "scatter", {}),
    }
    assert fw.one_job_problems(problems) == ["one"]
    assert fw.problem_pattern(problems, one_job=True) == "one"
    assert fw.problem_pattern(problems, one_job=False) == "scat|steps"
    assert fw.problem_pattern({}, one_job=True) == "(?!)"
    assert fw.chain_outputs(problems, "one") == {
        "checkpoints": ["results/ga/one/gen000.nc", "results/ga/one/gen004.nc"],
        "generations": [0, 4],
        "best": "results/ga/one/best.nc",
    }
    with pytest.raises(ValueError, match="'steps' is not one job"):
        fw.chain_outputs(problems, "steps")


def test_resolve_evaluator():
    assert (
        ga.resolve_evaluator("fowtwin.ga:batch_from_function") is ga.batch_from_function
    )
    with pytest.raises(ValueError, match="has no 'nope'"):
        ga.resolve_evaluator("fowtwin.ga:nope")
    with pytest.raises(ValueError, match="must look like"):
        ga.resolve_evaluator("fowtwin.ga")


def test_config_check_ga_blocks():
    msgs = list(_check_ga({"lookup": {"ga": {"population": 1}}}))
    assert msgs and "lookup.ga.population" in msgs[0]
    msgs = list(
        _check_ga(
            {
                "detection": {
                    "schemes": {"cssc": {"genes": {"P1": [3600, 100], "P2": [0, 1]}}}
                }
            }
        )
    )
    assert msgs and "detection.schemes.cssc.genes.P1" in msgs[0]
    assert not list(_check_ga({"detection": {"ga": {"population": 60, "elite": 1}}}))


def test_scatter_file_steps_equal_batch(tmp_path):
    spec = {"genes": {"x": [-5, 5], "y": [-5, 5], "z": [100, 3600]}, "population": 6}
    spec.update(generations=3, seed=5)

    def factory(inputs):
        return shifted_sphere

    prev, evaluated = None, []
    for g in range(4):
        ask = tmp_path / f"gen{g:03d}_ask.nc"
        ga.run_ask_step(
            problem=spec, name="sc", generation=g, output=ask, checkpoint=prev
        )
        inds = [tmp_path / f"gen{g:03d}_ind{i:03d}.nc" for i in range(6)]
        for i in reversed(range(6)):  # any order
            ga.run_individual_step(
                ask_path=ask, index=i, evaluator=factory, output=inds[i]
            )
            evaluated.append(int(xr.load_dataset(inds[i]).attrs["ga_evaluated"]))
        prev = tmp_path / f"gen{g:03d}.nc"
        ga.run_tell_step(ask_path=ask, individuals=inds, output=prev)
    problem = ga.Problem.from_mapping("sc", spec)
    ref = ga.advance(ga.initialize(problem, shifted_sphere), shifted_sphere, until=3)
    got = ga.load_checkpoint(prev)
    xr.testing.assert_identical(ga.state_to_dataset(got), ga.state_to_dataset(ref))
    assert sum(evaluated) == sum(
        ref.logbook.select("nevals")
    )  # unchanged children skipped


def test_scatter_tell_refuses_stale_individual(tmp_path):
    spec = {"genes": {"x": [-5, 5]}, "population": 3, "generations": 2, "seed": 1}
    square = lambda x: (np.atleast_2d(x) ** 2).sum(1)  # noqa: E731
    ask = tmp_path / "ask.nc"
    ga.run_ask_step(problem=spec, name="st", generation=0, output=ask)
    inds = [tmp_path / f"i{i}.nc" for i in range(3)]
    for i in range(3):
        ga.run_individual_step(
            ask_path=ask, index=i, evaluator=lambda inputs: square, output=inds[i]
        )
    with pytest.raises(ValueError, match="does not hold child 0"):
        ga.run_tell_step(
            ask_path=ask,
            individuals=[inds[1], inds[1], inds[2]],
            output=tmp_path / "g.nc",
        )


def _flaky_factory(fail_on, attempts):
    """Evaluator factory whose engine fails for genes x > fail_on (counting attempts)."""
    from fowtwin.errors import EngineError

    def factory(inputs):
        def evaluate(genes):
            genes = np.atleast_2d(genes)
            attempts.append(float(genes[0, 0]))
            if genes[0, 0] > fail_on:
                raise EngineError(
                    "fake engine crashed", case_id="x", log_path="run.log"
                )
            return (genes**2).sum(1)

        return evaluate

    return factory


def test_scatter_failed_individual_gets_penalty_and_reason(tmp_path):
    spec = {"genes": {"x": [-5, 5]}, "population": 6, "generations": 1, "seed": 2}
    ask = tmp_path / "ask.nc"
    state = ga.run_ask_step(problem=spec, name="fl", generation=0, output=ask)
    _, genes = ga.pending_genes(state)
    attempts = []
    factory = _flaky_factory(
        fail_on=np.sort(genes[:, 0])[-2], attempts=attempts
    )  # top one fails
    inds = [tmp_path / f"i{i}.nc" for i in range(6)]
    values = [
        ga.run_individual_step(
            ask_path=ask,
            index=i,
            evaluator=factory,
            output=inds[i],
            penalty=1e6,
            retries=2,
        )
        for i in range(6)
    ]
    failed = [int(xr.load_dataset(p).attrs["ga_failed"]) for p in inds]
    assert sum(failed) == 1 and values[failed.index(1)] == 1e6
    assert (
        "fake engine crashed"
        in xr.load_dataset(inds[failed.index(1)]).attrs["ga_failure_reason"]
    )
    assert (
        len(attempts) == 5 + 3
    )  # five good evaluations, the bad one tried 1 + 2 times
    out = ga.run_tell_step(
        ask_path=ask, individuals=inds, output=tmp_path / "g.nc", max_failure_share=0.2
    )
    assert (
        out.fitness.max() == 1e6 and np.sort(out.fitness)[0] < 25
    )  # the rest is intact


def test_scatter_too_many_failures_stop_the_ga(tmp_path):
    from fowtwin.errors import EngineError

    spec = {"genes": {"x": [-5, 5]}, "population": 6, "generations": 1, "seed": 2}
    ask = tmp_path / "ask.nc"
    ga.run_ask_step(problem=spec, name="fl", generation=0, output=ask)
    factory = _flaky_factory(fail_on=-10, attempts=[])  # everything fails
    inds = [tmp_path / f"i{i}.nc" for i in range(6)]
    for i in range(6):
        ga.run_individual_step(
            ask_path=ask, index=i, evaluator=factory, output=inds[i], penalty=1e6
        )
    with pytest.raises(EngineError, match="6 of 6 evaluations failed"):
        ga.run_tell_step(
            ask_path=ask,
            individuals=inds,
            output=tmp_path / "g.nc",
            max_failure_share=0.5,
        )
    assert not (tmp_path / "g.nc").exists()


def test_scatter_failure_without_penalty_fails_the_job(tmp_path):
    from fowtwin.errors import EngineError

    spec = {"genes": {"x": [-5, 5]}, "population": 2, "generations": 1, "seed": 2}
    ask = tmp_path / "ask.nc"
    ga.run_ask_step(problem=spec, name="fl", generation=0, output=ask)
    with pytest.raises(EngineError, match="fake engine crashed"):
        ga.run_individual_step(
            ask_path=ask,
            index=0,
            evaluator=_flaky_factory(-10, []),
            output=tmp_path / "i0.nc",
        )
    assert not (tmp_path / "i0.nc").exists()
