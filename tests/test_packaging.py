"""A non-editable install carries the schema and the OpenFAST fragments as package data.

The schema (``config/schema.yaml``) and the deck fragments (``openfast_templates/``) live in
``src/fowtwin/``; the repository paths are relative symlinks to them. This test installs the
package with ``pip install --no-deps --target`` (a wheel built from a copy of the checkout)
and validates ``config/config.yaml`` with that installed copy, from a folder outside the
repository, so nothing can be found through the source tree.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow

_SKIP = shutil.ignore_patterns(
    ".git",
    ".venv",
    "results",
    ".snakemake",
    "build",
    "dist",
    "*.egg-info",
    "__pycache__",
)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """Folder holding a non-editable install of fowtwin (dependencies from this venv)."""
    root = tmp_path_factory.mktemp("wheel")
    src = root / "src"
    shutil.copytree(REPO, src, symlinks=True, ignore=_SKIP)
    target = root / "site"
    proc = subprocess.run(
        [sys.executable, "-m", "pip", "install", "-q", "--no-deps"]
        + ["--target", str(target), str(src)],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    if proc.returncode != 0:
        pytest.fail(f"pip install --no-deps failed:\n{proc.stdout}\n{proc.stderr}")
    return target


def _run(target, *args, cwd):
    env = {**os.environ, "PYTHONPATH": str(target)}
    return subprocess.run(
        [sys.executable, *args],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
        cwd=cwd,
        check=False,
    )


def test_installed_package_ships_schema_and_templates(installed, tmp_path):
    code = (
        "import fowtwin, fowtwin.config as c, fowtwin.engines.openfast_deck as d;"
        "print(fowtwin.__file__); print(c.DEFAULT_SCHEMA); print(d.TEMPLATES_DIR);"
        "print(sorted(p.name for p in d.TEMPLATES_DIR.iterdir()))"
    )
    proc = _run(installed, "-c", code, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    package, schema, templates, names = proc.stdout.splitlines()
    assert package.startswith(str(installed)), "the installed copy must be the one used"
    assert schema.startswith(str(installed)) and templates.startswith(str(installed))
    shipped = sorted(p.name for p in (REPO / "openfast_templates").iterdir())
    assert names == repr(shipped)


def test_installed_package_validates_the_study_config(installed, tmp_path):
    config = REPO / "config" / "config.yaml"
    proc = _run(
        installed, "-m", "fowtwin.cli", "check-config", str(config), cwd=tmp_path
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert proc.stdout.startswith("config OK:")
