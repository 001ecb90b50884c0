"""The stage rule files share no globals: any include order after common.smk parses."""

import random
import re

import pytest

from fowtwin.workflow.run import REPO, run_snakemake

pytestmark = pytest.mark.slow

TINY = REPO / "config" / "test.yaml"


def _stage_includes(text):
    lines = re.findall(r'^include: "workflow/rules/(\w+)\.smk"$', text, flags=re.M)
    assert lines[0] == "common", "common.smk must come first"
    return lines[1:]


def _reordered_copy(tmp_path, order):
    """A copy of the repository's Snakefile with the stage files included in ``order``."""
    root = tmp_path / "repo"
    root.mkdir(parents=True)
    for name in ("config", "workflow", "scripts", "tests"):  # tests/data: the committed
        # OpenFAST references of the validation stage
        (root / name).symlink_to(REPO / name)
    text = (REPO / "Snakefile").read_text(encoding="utf-8")
    block = "\n".join(f'include: "workflow/rules/{s}.smk"' for s in order)
    first = text.index('include: "workflow/rules/common.smk"')
    last = text.rindex('include: "workflow/rules/')
    end = text.index("\n", last)
    text = text[:first] + 'include: "workflow/rules/common.smk"\n' + block + text[end:]
    (root / "Snakefile").write_text(text, encoding="utf-8")
    return root / "Snakefile"


def _jobs(proc):
    """Job counts of a dry run's stats table, {rule: count}."""
    rows = re.findall(r"^(\w+)\s+(\d+)$", proc.stdout, flags=re.M)
    return {rule: int(n) for rule, n in rows}


def test_shuffled_stage_includes_give_the_same_dag(tmp_path):
    stages = _stage_includes((REPO / "Snakefile").read_text(encoding="utf-8"))
    orders = [list(reversed(stages)), random.Random(13).sample(stages, len(stages))]
    wd = tmp_path / "wd"
    wd.mkdir()
    ref = _jobs(run_snakemake(wd, "--configfile", str(TINY), "-n", "--quiet", "rules"))
    assert ref.get("total", 0) > 50
    for i, order in enumerate(orders):
        snakefile = _reordered_copy(tmp_path / f"o{i}", order)
        got = run_snakemake(
            wd,
            "--configfile",
            str(TINY),
            "-n",
            "--quiet",
            "rules",
            snakefile=snakefile,
        )
        assert _jobs(got) == ref, order
