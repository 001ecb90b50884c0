"""Study archive: determinism, contents, provenance and verification (fowtwin.archive)."""

import gzip
import hashlib
import io
import subprocess
import tarfile
from importlib.metadata import version
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from fowtwin.archive import (
    LOCK_FILE,
    MANIFEST,
    ArchiveError,
    archive_name,
    collect_provenance,
    recorded_upstream,
    verify_archive,
    write_archive,
)
from fowtwin.cli import main
from fowtwin.io import write_dataset
from fowtwin.workflow.run import run_snakemake

CONFIG = {"study": "demo", "engine": {"name": "surrogate"}, "waves": {"dt": 0.5}}


@pytest.fixture
def outputs(tmp_path):
    """A small results tree: a dataset with engine attrs, a table and a 'figure'."""
    root = tmp_path / "wd"
    rng = np.random.default_rng(3)
    ds = xr.Dataset(
        {"PtfmPitch": ("time", rng.normal(size=200))}, coords={"time": np.arange(200.0)}
    )
    ds["time"].attrs = {"units": "s", "long_name": "time"}
    write_dataset(
        ds,
        root / "results/runs/fixed_gradual.nc",
        provenance={"engine": "surrogate", "engine_version": "0.1.0+model.abc"},
    )
    (root / "results/tables").mkdir(parents=True)
    (root / "results/tables/table7_weighted.csv").write_text("a,b\n1,2\n")
    (root / "results/figures").mkdir(parents=True)
    (root / "results/figures/fig16_ratio.png").write_bytes(bytes(range(256)) * 40)
    return {
        str(p.relative_to(root)): p
        for p in sorted((root / "results").rglob("*"))
        if p.is_file()
    }


def _write(tmp_path, outputs, name=None):
    prov = collect_provenance(outputs.values(), config=CONFIG, repo=tmp_path)
    path = tmp_path / "out" / (name or archive_name("demo", CONFIG))
    return write_archive(path, outputs, config=CONFIG, provenance=prov)


def _members(path):
    with tarfile.open(path, "r:gz") as tar:
        return {ti.name: tar.extractfile(ti).read() for ti in tar if ti.isfile()}


def test_name_carries_study_and_config_hash():
    name = archive_name("demo", CONFIG)
    assert name.startswith("fowtwin-demo-") and name.endswith(".tar.gz")
    other = archive_name("demo", {**CONFIG, "waves": {"dt": 0.25}})
    assert other != name and len(name) == len("fowtwin-demo-") + 12 + len(".tar.gz")


def test_contents_manifest_and_provenance(tmp_path, outputs):
    path = _write(tmp_path, outputs)
    root = path.name[: -len(".tar.gz")]
    members = _members(path)
    names = {n.split("/", 1)[1] for n in members}
    assert names == {*outputs, "config.yaml", "provenance.yaml", MANIFEST}
    assert all(n.startswith(root + "/") for n in members)
    # the manifest is sha256sum's format and matches the bytes on disk
    lines = members[f"{root}/{MANIFEST}"].decode().splitlines()
    listed = dict(reversed(line.split("  ", 1)) for line in lines)
    assert set(listed) == names - {MANIFEST}
    for name, src in outputs.items():
        assert listed[name] == hashlib.sha256(src.read_bytes()).hexdigest()
    assert yaml.safe_load(members[f"{root}/config.yaml"]) == CONFIG
    prov = yaml.safe_load(members[f"{root}/provenance.yaml"])
    assert prov["engine"]["configured"] == "surrogate"
    assert prov["engine"]["used"] == [
        {"engine": "surrogate", "engine_version": "0.1.0+model.abc"}
    ]
    assert prov["packages"]["numpy"] == np.__version__
    assert prov["platform"]["host"] and prov["python"]
    assert set(prov["run_time"]) == {
        "outputs_first_written_utc",
        "outputs_last_written_utc",
        "archive_created_utc",
        "jobs",
    }
    assert verify_archive(path) == sorted(names - {MANIFEST})


def test_git_commit_recorded(tmp_path, outputs):
    repo = tmp_path / "repo"
    repo.mkdir()
    git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run([*git, "init", "-q"], check=True)
    (repo / "f").write_text("x")
    subprocess.run([*git, "add", "f"], check=True)
    subprocess.run([*git, "commit", "-q", "-m", "c"], check=True)
    head = subprocess.run([*git, "rev-parse", "HEAD"], capture_output=True, text=True)
    prov = collect_provenance(outputs.values(), config=CONFIG, repo=repo)
    assert prov["git"] == {"commit": head.stdout.strip(), "dirty": False}
    (repo / "f").write_text("y")
    assert collect_provenance([], config=CONFIG, repo=repo)["git"]["dirty"] is True
    assert collect_provenance([], config=CONFIG, repo=tmp_path / "none")["git"] == {
        "commit": None,
        "dirty": None,
    }


def test_lock_file_recorded_with_installed_differences(tmp_path):
    repo = tmp_path / "repo"
    repo.mkdir()
    numpy_v = version("numpy")
    text = (
        "# generated\n"
        f"numpy=={numpy_v} \\\n    --hash=sha256:{'0' * 64}\n"
        "pyyaml==0.0.1 \\\n    --hash=sha256:" + "1" * 64 + "\n"
        "not-a-package-fowtwin==1.0\n"
    )
    (repo / LOCK_FILE).write_text(text)
    lock = collect_provenance([], config=CONFIG, repo=repo)["lock"]
    assert lock["file"] == LOCK_FILE
    assert lock["sha256"] == hashlib.sha256(text.encode()).hexdigest()
    assert lock["packages"] == 3
    assert lock["differs"] == {
        "not-a-package-fowtwin": {"locked": "1.0", "installed": None},
        "pyyaml": {"locked": "0.0.1", "installed": version("pyyaml")},
    }
    assert collect_provenance([], config=CONFIG, repo=tmp_path / "none")["lock"] is None


def test_repository_lock_pins_the_dependencies():
    """The committed lock pins every runtime dependency of pyproject.toml."""
    repo = Path(__file__).resolve().parents[1]
    lock = (repo / LOCK_FILE).read_text()
    for name in ("snakemake", "numpy", "scipy", "xarray", "netcdf4", "pytest", "deap"):
        assert f"\n{name}==" in lock.lower(), name


def test_deterministic_with_source_date_epoch(tmp_path, outputs, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    a = _write(tmp_path, outputs, "fowtwin-demo-a.tar.gz").read_bytes()
    b = _write(tmp_path, dict(reversed(outputs.items())), "fowtwin-demo-a.tar.gz")
    assert a == b.read_bytes()
    with tarfile.open(b, "r:gz") as tar:
        assert {ti.mtime for ti in tar} == {1700000000}
        assert {(ti.uid, ti.gid, ti.mode) for ti in tar} == {(0, 0, 0o644)}


def test_member_names_must_be_relative(tmp_path, outputs):
    src = next(iter(outputs.values()))
    prov = collect_provenance([], config=CONFIG)
    for bad in ("/etc/passwd", "../x.nc", MANIFEST, "config.yaml"):
        with pytest.raises(ArchiveError):
            write_archive(
                tmp_path / "a.tar.gz", {bad: src}, config=CONFIG, provenance=prov
            )


def _rewrite(path, change):
    """Copy of an archive with member bytes changed by ``change(name, data)``."""
    out = path.with_name("altered.tar.gz")
    with tarfile.open(path, "r:gz") as src, tarfile.open(out, "w:gz") as dst:
        for ti in src:
            data = change(ti.name, src.extractfile(ti).read())
            if data is None:
                continue
            ti.size = len(data)
            dst.addfile(ti, io.BytesIO(data))
    return out


def _flip(data, at=None):
    at = len(data) // 2 if at is None else at
    return data[:at] + bytes([data[at] ^ 0x01]) + data[at + 1 :]


def test_one_corrupt_byte_is_named(tmp_path, outputs):
    path = _write(tmp_path, outputs)
    bad = _rewrite(path, lambda n, d: _flip(d) if n.endswith("fixed_gradual.nc") else d)
    with pytest.raises(
        ArchiveError, match=r"results/runs/fixed_gradual\.nc: SHA-256 mismatch"
    ) as info:
        verify_archive(bad)
    assert "table7" not in str(info.value)  # only the altered file is named


def test_missing_and_unlisted_files_are_named(tmp_path, outputs):
    path = _write(tmp_path, outputs)
    gone = _rewrite(path, lambda n, d: None if n.endswith("table7_weighted.csv") else d)
    with pytest.raises(
        ArchiveError, match="table7_weighted.csv: listed in .* but missing"
    ):
        verify_archive(gone)


def test_extracted_folder_verifies_and_names_corruption(tmp_path, outputs):
    path = _write(tmp_path, outputs)
    with tarfile.open(path, "r:gz") as tar:
        tar.extractall(tmp_path / "x", filter="data")
    folder = tmp_path / "x" / path.name[: -len(".tar.gz")]
    assert len(verify_archive(folder)) == len(outputs) + 2
    png = folder / "results/figures/fig16_ratio.png"
    png.write_bytes(_flip(png.read_bytes(), 5))
    (folder / "results/extra.txt").write_text("?")
    with pytest.raises(ArchiveError) as info:
        verify_archive(folder)
    assert "results/figures/fig16_ratio.png: SHA-256 mismatch" in str(info.value)
    assert "results/extra.txt: present but not listed" in str(info.value)


def test_damaged_compressed_stream_fails(tmp_path, outputs):
    path = _write(tmp_path, outputs)
    raw = path.read_bytes()
    header = 10  # gzip header; damage the deflate stream in the middle
    path.write_bytes(_flip(raw, header + (len(raw) - header) // 2))
    with pytest.raises(ArchiveError, match="failed verification"):
        verify_archive(path)


def test_cli_verify(tmp_path, outputs, capsys):
    path = _write(tmp_path, outputs)
    assert main(["verify", str(path)]) == 0
    assert "OK, 5 files" in capsys.readouterr().out
    bad = _rewrite(path, lambda n, d: _flip(d) if n.endswith(".csv") else d)
    assert main(["verify", str(bad)]) == 2
    assert (
        "results/tables/table7_weighted.csv: SHA-256 mismatch"
        in capsys.readouterr().err
    )


def test_gzip_header_has_no_name_or_time(tmp_path, outputs):
    path = _write(tmp_path, outputs)
    raw = path.read_bytes()
    assert raw[:2] == b"\x1f\x8b" and raw[4:8] == b"\x00\x00\x00\x00"  # MTIME = 0
    assert not raw[3] & 0x08  # no FNAME
    assert gzip.decompress(raw)


def test_recorded_upstream_follows_snakemake_job_records(tmp_path):
    """A real two-step Snakemake run: the target's recorded inputs are found, logs are not."""
    (tmp_path / "Snakefile").write_text(
        "rule a:\n"
        "    output: 'results/a.nc'\n"
        "    log: 'logs/a.log'\n"
        "    shell: 'echo a > {output}; echo > {log}'\n"
        "rule b:\n"
        "    input: 'results/a.nc'\n"
        "    output: 'results/' + 'd' * 60 + '/' + 'e' * 60 + '/' + 'f' * 60 + '/b.csv'\n"
        "    shell: 'cat {input} > {output}'\n"
        "rule c:\n"
        "    input: rules.b.output\n"
        "    output: 'results/c.png'\n"
        "    shell: 'cat {input} > {output}'\n"
    )
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "stale.nc").write_text("from an earlier config")
    run_snakemake(
        tmp_path, "--cores", "1", "results/c.png", snakefile=tmp_path / "Snakefile"
    )
    files, jobs = recorded_upstream(["results/c.png"], workdir=tmp_path)
    deep = (
        f"results/{'d' * 60}/{'e' * 60}/{'f' * 60}/b.csv"  # its record name > NAME_MAX
    )
    assert files == ["results/c.png", "results/a.nc", deep]
    assert jobs["n_jobs"] == 3 and jobs["job_seconds"] >= 0
    assert recorded_upstream(["results/x.nc"], workdir=tmp_path) == (
        ["results/x.nc"],
        {"n_jobs": 0},
    )
