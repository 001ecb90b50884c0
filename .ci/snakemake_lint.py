"""Run `snakemake --lint` and fail on every lint except the conda/container one.

Why that one is accepted: fowtwin runs every script in the single environment that
`pip install -e .` creates (the package *is* the software), so a per-rule `conda:` file would
only duplicate pyproject.toml and drift from it (STYLE 7.9). Every other lint is fixed.
"""

import re
import subprocess
import sys
import tempfile

ACCEPTED = ("Specify a conda environment or container for each rule.",)

with tempfile.TemporaryDirectory() as wd:
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-s", "Snakefile", "-d", wd, "--lint"],
        capture_output=True,
        text=True,
    )
text = proc.stdout + proc.stderr
if "Error" in text and "Lints for" not in text:
    sys.exit(f"snakemake --lint failed:\n{text}")
problems, where = [], "?"
for line in text.splitlines():
    if line.startswith("Lints for"):
        where = line.removeprefix("Lints for ").rstrip(":")
    m = re.match(r"^\s+\* (.+):$", line)
    if m and m.group(1) not in ACCEPTED:
        problems.append(f"{where}: {m.group(1)}")
if problems:
    sys.exit("snakemake lints:\n  " + "\n  ".join(problems))
print(
    "snakemake --lint: clean (conda/container lint accepted, see .ci/snakemake_lint.py)"
)
