"""Paths (issue 8): spaces and quotes in folder names work; no config value reaches a shell.

End to end, a work dir, a base deck folder (rosco's deck copied as symbolic links) and the
OpenFAST executable (the fake of tests/workflow/test_faults.py) all live under names with
spaces, single and double quotes; the storm test train and one OpenFAST run of a case built
from that deck are made. Statically: no rule has a ``shell:`` section with an unquoted
placeholder, and no package or script code starts a shell (engines pass argument lists).
"""

import json
import re

import pytest

from fowtwin.io import read_dataset

from .conftest import REPO, TINY, run_snakemake
from .test_faults import fake_openfast, write_cases

WEIRD = 'it\'s a "quoted" dir'


def _rule_files():
    return [REPO / "Snakefile", *sorted((REPO / "workflow" / "rules").glob("*.smk"))]


def test_no_shell_section_interpolates_unquoted():
    """Every placeholder in a shell: command is quoted ({x:q}); today there are none."""
    unquoted = []
    for path in _rule_files():
        text = path.read_text()
        for m in re.finditer(
            r"^\s*shell:\s*\n?((?:\s+.*\n?)+?)(?=^\s*\w+:|\Z)", text, re.M
        ):
            for field in re.findall(r"(?<!\{)\{([^{}]+)\}(?!\})", m.group(1)):
                if not field.endswith(":q"):
                    unquoted.append(f"{path.name}: {{{field}}}")
    assert not unquoted, unquoted


def test_no_code_starts_a_shell():
    """Engines and scripts run programs with argument lists, never through a shell."""
    offenders = []
    for path in [*(REPO / "src").rglob("*.py"), *(REPO / "scripts").glob("*.py")]:
        text = path.read_text()
        for pattern in ("shell=True", "os.system(", "os.popen(", "commands.getoutput"):
            if pattern in text:
                offenders.append(f"{path.relative_to(REPO)}: {pattern}")
    assert not offenders, offenders


@pytest.mark.slow
def test_spaces_and_quotes_in_work_deck_and_executable_paths(tmp_path):
    from test_reliability_inputs import linked_deck  # tests/ is on sys.path

    root = tmp_path / WEIRD
    wd = root / "work dir"
    deck = linked_deck(root / "base deck 'v1'")
    exe_dir = root / 'bin "x"'
    exe_dir.mkdir(parents=True)
    exe = fake_openfast(exe_dir)
    ids = write_cases(wd, ["demo"])
    extra = tmp_path / "paths.yaml"
    extra.write_text(
        "engine:\n  name: openfast\n"
        f"  deck_dir: {json.dumps(str(deck))}\n"
        f"  openfast:\n    executable: {json.dumps(str(exe))}\n    retries: 0\n"
        "lookup:\n  ga:\n    mode: scatter\n"
        "runs:\n  jobs: case\n"
    )
    targets = ["results/waves/test_storm.nc", "results/runs/demo.nc"]
    run_snakemake(wd, "--configfile", str(TINY), str(extra), "--cores", "2", *targets)
    run = read_dataset(wd / "results" / "runs" / "demo.nc")
    assert run.attrs["case_id"] == ids["demo"] and run.attrs["engine"] == "openfast"
    folder = wd / "results" / "runs" / "openfast" / ids["demo"]
    assert (folder / "fowtwin_done.json").is_file()
    # the case deck references the base deck under its quoted, spaced name
    assert any(str(deck) in p.read_text(errors="replace") for p in folder.glob("*.dat"))
    assert read_dataset(wd / "results" / "waves" / "test_storm.nc").sizes["time"] > 0
    plan = run_snakemake(wd, "--configfile", str(TINY), str(extra), "-n", *targets)
    assert "Nothing to be done" in plan.stdout + plan.stderr
