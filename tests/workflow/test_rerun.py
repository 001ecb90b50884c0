"""Rerun triggers (issue 13, point 5): a rule's params.provenance holds exactly the config
values it uses, so a dry run after changing a key outside a rule's inputs has nothing to do
for that rule. Run with the rerun triggers of the shipped profiles, after one real run of
config/test.yaml (the smoke work dir)."""

import re

import pytest
import yaml

from fowtwin.workflow.run import REPO

from .conftest import TINY, run_snakemake

pytestmark = pytest.mark.slow


def _profile_triggers():
    triggers = [
        yaml.safe_load(
            (REPO / "workflow" / "profiles" / p / "config.yaml").read_text("utf-8")
        )["rerun-triggers"]
        for p in ("local", "slurm")
    ]
    assert triggers[0] == triggers[1], "the profiles disagree on rerun-triggers"
    assert "params" in triggers[0]
    return triggers[0]


def _would_run(workdir, tmp_path, override):
    """{rule: job count} of a dry run with ``override`` merged over the tiny config."""
    extra = tmp_path / "override.yaml"
    extra.write_text(yaml.safe_dump(override), encoding="utf-8")
    proc = run_snakemake(
        workdir,
        "--rerun-triggers",
        *_profile_triggers(),
        "--configfile",
        str(TINY),
        str(extra),
        "-n",
        "--quiet",
        "rules",
    )
    rows = re.findall(r"^(\w+)\s+(\d+)$", proc.stdout, flags=re.M)
    return {rule: int(n) for rule, n in rows if rule != "total"}


def test_rerun_after_nothing_changed_is_empty(smoke_workdir, tmp_path):
    assert _would_run(smoke_workdir, tmp_path, {}) == {}


def test_openfast_timeout_leaves_the_surrogate_model(smoke_workdir, tmp_path):
    jobs = _would_run(
        smoke_workdir, tmp_path, {"engine": {"openfast": {"timeout_s": 99}}}
    )
    assert "build_surrogate" not in jobs
    assert jobs == {}, jobs  # the surrogate study uses no OpenFAST setting at all


def test_new_wave_seed_leaves_the_lookup_ga_chains(smoke_workdir, tmp_path):
    jobs = _would_run(smoke_workdir, tmp_path, {"waves": {"seeds": [1, 2, 3]}})
    assert jobs.get("synthesize_wave_train") == 1, jobs  # only the new seed's trains
    for rule in ("lookup_table", "tmd_schedule", "simulate_case"):
        assert rule not in jobs, jobs
    assert not [rule for rule in jobs if rule.startswith("ga_")], jobs
