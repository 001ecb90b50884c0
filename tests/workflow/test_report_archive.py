"""Sweeps, HTML report and study archive on the tiny config's smoke run.

The smoke run (``smoke_workdir``) built ``rule all``, which includes the tiny config's active
sweep ``ramp_seed`` (tests.gradual.ramp_s x tests.gradual.seed, two values each). Tests that
add files work on a copy of that folder, so the smoke test's byte comparison is unaffected.
"""

import re
import shutil
import subprocess
import sys
import tarfile
import zipfile

import numpy as np
import pytest
import xarray as xr
import yaml

from .conftest import TINY, run_snakemake

pytestmark = pytest.mark.slow

SWEEP = yaml.safe_load(TINY.read_text())["sweeps"]["ramp_seed"]


@pytest.fixture(scope="module")
def copied_run(smoke_workdir, tmp_path_factory):
    """A copy of the smoke run's work dir (results, logs, Snakemake metadata)."""
    wd = tmp_path_factory.mktemp("copied") / "wd"
    shutil.copytree(smoke_workdir, wd, symlinks=True)
    return wd


def _jobs(dry_run_output):
    """Rule name -> count from the job table of a dry run."""
    table = dry_run_output.split("Job stats:", 1)[1].split("total", 1)[0]
    return {
        m.group(1): int(m.group(2))
        for m in re.finditer(r"^(\S+)\s+(\d+)$", table, flags=re.M)
    }


def test_sweep_aggregate_has_both_parameters_as_coordinates(smoke_workdir):
    ds = xr.load_dataset(smoke_workdir / "results" / "sweeps" / "ramp_seed.nc")
    params = SWEEP["parameters"]
    assert ds["Wave1Elev"].dims == ("ramp_s", "seed", "time")
    assert ds["ramp_s"].values.tolist() == params["ramp_s"]["values"]
    assert ds["seed"].values.tolist() == params["seed"]["values"]
    assert ds["ramp_s"].attrs["units"] == "s"
    for ramp in params["ramp_s"]["values"]:
        for seed in params["seed"]["values"]:
            point = (
                smoke_workdir
                / f"results/sweeps/ramp_seed/ramp_s~{ramp}_seed~{seed}/waves/test_gradual.nc"
            )
            one = xr.load_dataset(point)
            np.testing.assert_array_equal(
                ds["Wave1Elev"].sel(ramp_s=ramp, seed=seed).values,
                one["Wave1Elev"].values,
            )
    # the point with the base config's values reproduces the main workflow's train exactly
    base = yaml.safe_load(TINY.read_text())["tests"]["gradual"]
    main = xr.load_dataset(smoke_workdir / "results" / "waves" / "test_gradual.nc")
    np.testing.assert_array_equal(
        ds["Wave1Elev"].sel(ramp_s=base["ramp_s"], seed=base["seed"]).values,
        main["Wave1Elev"].values,
    )
    # different ramps and seeds really give different trains
    assert not np.array_equal(
        ds["Wave1Elev"][0, 0].values, ds["Wave1Elev"][1, 0].values
    )
    assert not np.array_equal(
        ds["Wave1Elev"][0, 0].values, ds["Wave1Elev"][0, 1].values
    )
    assert (
        (smoke_workdir / "results" / "figures" / "sweep_ramp_seed.png").stat().st_size
    )


def test_changing_one_value_reruns_only_its_points(smoke_workdir, tmp_path):
    old, new = SWEEP["parameters"]["ramp_s"]["values"][-1], 45
    values = [*SWEEP["parameters"]["ramp_s"]["values"][:-1], new]
    change = tmp_path / "change.yaml"
    change.write_text(
        yaml.safe_dump(
            {"sweeps": {"ramp_seed": {"parameters": {"ramp_s": {"values": values}}}}}
        )
    )
    proc = run_snakemake(
        smoke_workdir, "--configfile", str(TINY), str(change), "--cores", "2", "-n"
    )
    jobs = _jobs(proc.stdout)
    seeds = SWEEP["parameters"]["seed"]["values"]
    expected = {f"sweep_ramp_seed__ramp_s_{new}_seed_{s}__test_train" for s in seeds}
    assert set(jobs) == expected | {"sweep_aggregate", "sweep_figure", "all"}
    assert all(f"ramp_s_{old}_" not in name for name in jobs)


def test_report_has_every_figure_and_table(copied_run):
    run_snakemake(copied_run, "--configfile", str(TINY), "--report", "report.zip")
    with zipfile.ZipFile(copied_run / "report.zip") as z:
        items = {name.rsplit("/", 1)[-1] for name in z.namelist()}
        (page,) = [n for n in z.namelist() if n.endswith("report.html")]
        html = z.read(page).decode("utf-8")
    results = copied_run / "results"
    wanted = sorted(
        p.name for p in [*results.glob("figures/*.png"), *results.glob("tables/*.csv")]
    )
    assert wanted, "the smoke run made no figures or tables"
    missing = [name for name in wanted if name not in items]
    assert not missing, (
        f"not in the report (mark the rule's output with report(..., caption=...)): {missing}"
    )
    for n in (1, 2, 3, 4):
        assert f"Fig. {n} of the reference study" in html


def test_archive_bundles_outputs_and_verify_names_a_corrupt_file(copied_run, tmp_path):
    run_snakemake(copied_run, "--configfile", str(TINY), "--cores", "1", "archive")
    (archive,) = (copied_run / "results" / "archive").glob("fowtwin-*.tar.gz")
    study = yaml.safe_load(TINY.parent.joinpath("config.yaml").read_text())["study"]
    assert archive.name.startswith(f"fowtwin-{study}-")
    cli = [sys.executable, "-m", "fowtwin.cli", "verify"]
    ok = subprocess.run([*cli, str(archive)], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    with tarfile.open(archive, "r:gz") as tar:
        names = {ti.name.split("/", 1)[1] for ti in tar if ti.isfile()}
        tar.extractall(tmp_path, filter="data")
    results = copied_run / "results"
    for p in [*results.glob("figures/*.png"), *results.glob("tables/*.csv")]:
        assert f"results/{p.relative_to(results)}" in names
    assert {"results/waves/spectra.nc", "results/sweeps/ramp_seed.nc"} <= names
    # upstream datasets that rule all does not list, found through Snakemake's job records
    assert any(re.fullmatch(r"results/ga/.+/gen\d{3}\.nc", n) for n in names)
    assert "results/sweeps/ramp_seed/ramp_s~10_seed~11/waves/test_gradual.nc" in names
    assert {"config.yaml", "provenance.yaml", "MANIFEST.sha256"} <= names
    prov = yaml.safe_load(
        (tmp_path / archive.name[: -len(".tar.gz")] / "provenance.yaml").read_text()
    )
    assert prov["git"]["commit"] is None or re.fullmatch(
        r"[0-9a-f]{40}", prov["git"]["commit"]
    )
    assert prov["engine"]["configured"] == "surrogate"
    folder = tmp_path / archive.name[: -len(".tar.gz")]
    target = folder / "results" / "waves" / "spectra.nc"
    data = bytearray(target.read_bytes())
    data[len(data) // 2] ^= 0xFF
    target.write_bytes(bytes(data))
    bad = subprocess.run([*cli, str(folder)], capture_output=True, text=True)
    assert bad.returncode == 2
    assert "results/waves/spectra.nc: SHA-256 mismatch" in bad.stderr
    assert bad.stderr.count("SHA-256 mismatch") == 1
