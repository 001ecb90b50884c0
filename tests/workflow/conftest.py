"""Workflow-level fixtures: run the Snakemake DAG on the tiny config once per session."""

from pathlib import Path

import pytest

from fowtwin.workflow.run import run_snakemake  # noqa: F401  (used by the workflow tests)

REPO = Path(__file__).resolve().parents[2]
TINY = REPO / "config" / "test.yaml"


@pytest.fixture(scope="session")
def smoke_workdir(tmp_path_factory):
    """Work dir in which the whole DAG ran on config/test.yaml with --cores 2."""
    wd = tmp_path_factory.mktemp("smoke2")
    run_snakemake(wd, "--configfile", str(TINY), "--cores", "2")
    return wd
