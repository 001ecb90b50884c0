"""Workflow smoke test (STYLE 7.7): the DAG resolves on the real config, runs on the tiny one,
writes labelled datasets with provenance, does nothing on a rerun, and gives the same bytes
whatever --cores."""

import hashlib

import pytest
import xarray as xr

from .conftest import TINY, run_snakemake

pytestmark = pytest.mark.slow


def _digests(root):
    return {
        str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted((root / "results").rglob("*"))
        if p.is_file()
    }


def test_dry_run_real_config_resolves(tmp_path):
    proc = run_snakemake(tmp_path, "-n", "--cores", "2")
    assert "rule all" in proc.stdout or "all" in proc.stdout


def test_outputs_labelled_with_provenance(smoke_workdir):
    nc = sorted((smoke_workdir / "results").rglob("*.nc"))
    assert nc, "the smoke run wrote no datasets"
    for path in nc:
        ds = xr.open_dataset(path)
        try:
            assert "fowtwin_version" in ds.attrs, path
            assert "config_sha256" in ds.attrs, path
            for name, var in ds.variables.items():
                assert "units" in var.attrs and "long_name" in var.attrs, (path, name)
        finally:
            ds.close()
    assert (smoke_workdir / "results" / "waves" / "test_gradual.nc").is_file()
    assert (smoke_workdir / "results" / "figures" / "fig04_test_design.png").is_file()


def test_rerun_does_nothing(smoke_workdir):
    proc = run_snakemake(smoke_workdir, "--configfile", str(TINY), "--cores", "2", "-n")
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_cores_1_gives_identical_bytes(smoke_workdir, tmp_path):
    run_snakemake(tmp_path, "--configfile", str(TINY), "--cores", "1")
    a, b = _digests(smoke_workdir), _digests(tmp_path)
    assert a.keys() == b.keys()
    differing = [k for k in a if a[k] != b[k]]
    assert not differing, f"files differ between --cores 2 and --cores 1: {differing}"
