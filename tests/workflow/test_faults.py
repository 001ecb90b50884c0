"""Engine faults through the workflow (issue 8): ``engine.name: openfast`` with a fake executable.

One fake OpenFAST (tests/test_openfast_runner.py's script) serves every case; a JSON file next
to it maps a case id to the fault that case suffers: a crash (SIGSEGV), a hang past
``engine.openfast.timeout_s``, exit 0 with a truncated output, a NaN sample, a channel whose
unit is INVALID. Six ``results/runs/<case>.nc`` targets (five faulty, one healthy) are built
with ``--keep-going``: each fault fails its own job with a message naming the case and the log,
the healthy sibling finishes, and after the faults are removed a rerun runs only the five
failed cases, leaving the finished output untouched.
"""

import hashlib
import json
import re
import stat
import sys

import pytest

from fowtwin.engines import case_to_dataset
from fowtwin.io import read_dataset, write_dataset

from .conftest import TINY, run_snakemake

pytestmark = pytest.mark.slow

FAULTS = {
    "crash": "killed by signal",
    "hang": "timeout of 4.0 s",
    "truncated": "truncated or malformed",
    "nan": "NaN",
    "invalid": "unit INVALID",
}


def fake_openfast(folder):
    """The runner tests' fake OpenFAST, its fault chosen per case by ``modes.json``."""
    from test_openfast_runner import FAKE, UNITS  # tests/ is on sys.path

    src = FAKE.format(python=sys.executable, mode="__MODE__", units=UNITS)
    per_case = (
        "import json\n"
        "_modes = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'modes.json')\n"
        "_case = os.path.basename(os.path.dirname(os.path.abspath(sys.argv[-1])))\n"
        "MODE = json.load(open(_modes)).get(_case, 'ok') if os.path.exists(_modes) "
        "else 'ok'"
    )
    assert src.count("MODE = '__MODE__'") == 1
    exe = folder / "openfast_fake"
    exe.write_text(src.replace("MODE = '__MODE__'", per_case))
    exe.chmod(exe.stat().st_mode | stat.S_IXUSR)
    return exe


def openfast_config(path, exe, timeout_s=4.0):
    path.write_text(
        "engine:\n  name: openfast\n  openfast:\n"
        f"    executable: {json.dumps(str(exe))}\n"
        f"    timeout_s: {timeout_s}\n    retries: 0\n"
        "lookup:\n  ga:\n    mode: scatter\n"  # batch needs the surrogate (config check)
        "runs:\n  jobs: case\n"  # so do a test's runs in one job
    )
    return path


def write_cases(wd, names):
    """One short case file per name (distinct durations: distinct case ids)."""
    from test_openfast_runner import _case

    ids = {}
    for i, name in enumerate(names):
        case = _case(duration=10.0 + 2 * i)
        write_dataset(case_to_dataset(case), wd / "results" / "cases" / f"{name}.nc")
        ids[name] = case.case_id
    return ids


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_each_fault_fails_its_job_siblings_finish_rerun_redoes_only_failures(tmp_path):
    wd = tmp_path / "wd"
    exe = fake_openfast(tmp_path)
    names = [*FAULTS, "healthy"]
    ids = write_cases(wd, names)
    (tmp_path / "modes.json").write_text(
        json.dumps({ids[m]: m for m in FAULTS}), encoding="utf-8"
    )
    extra = openfast_config(tmp_path / "openfast.yaml", exe)
    targets = [f"results/runs/{n}.nc" for n in names]
    args = ["--configfile", str(TINY), str(extra), "--cores", "2", *targets]

    proc = run_snakemake(wd, "--keep-going", *args, check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out[-3000:]
    runs = wd / "results" / "runs"
    healthy = runs / "healthy.nc"
    assert healthy.is_file(), out[-4000:]
    assert read_dataset(healthy).attrs["case_id"] == ids["healthy"]
    for mode, reason in FAULTS.items():
        assert not (runs / f"{mode}.nc").exists(), f"{mode}: a result was written"
        log = wd / "logs" / "runs" / "simulate_case" / f"{mode}.log"
        text = log.read_text()
        error = [ln for ln in text.splitlines() if "EngineError" in ln or reason in ln]
        assert error, f"{mode}: the rule log does not give the reason:\n{text[-2000:]}"
        assert re.search(reason, text), (mode, text[-2000:])
        assert f"case {ids[mode]}" in text and "log: " in text, (mode, text[-2000:])
        # Snakemake names the failed job's log; OpenFAST's log and deck are kept
        assert f"logs/runs/simulate_case/{mode}.log" in out
        folder = runs / "openfast" / ids[mode]
        assert (folder / "case.fst").is_file() and (folder / "case.log").is_file()
        assert not (folder / "fowtwin_done.json").exists()
    done = (healthy.stat().st_mtime_ns, _sha(healthy))
    n_runs = (tmp_path / "runs.txt").read_text().count("run")
    assert n_runs == len(names)

    (tmp_path / "modes.json").unlink()  # the fault is gone
    rerun = run_snakemake(wd, *args)
    stats = rerun.stdout + rerun.stderr  # Snakemake's job stats: only the 5 failed runs
    assert re.search(r"simulate_case\s+5\b", stats), stats[-3000:]
    assert (healthy.stat().st_mtime_ns, _sha(healthy)) == done
    assert (tmp_path / "runs.txt").read_text().count("run") == n_runs + len(FAULTS)
    for mode in FAULTS:
        assert read_dataset(runs / f"{mode}.nc").attrs["case_id"] == ids[mode]
