"""The validation stage's case list, OpenFAST settings and committed references (issue #12)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

__all__ = [
    "COMMITTED_DIR",
    "VALIDATION_WORK_DIR",
    "committed_reference",
    "validation_case_names",
    "validation_openfast_settings",
]

#: Folder of the validation's OpenFAST case folders (finished ones are reused).
VALIDATION_WORK_DIR = "results/validation/openfast/cases"

#: Repository folder of the committed compact references.
COMMITTED_DIR = Path("tests") / "data" / "validation"


def validation_case_names(config: Mapping):
    """Names of the validation cases of the config (:func:`fowtwin.validation.case_names`)."""
    from fowtwin.validation import case_names

    return case_names(config["validation"])


def validation_openfast_settings(config: Mapping):
    """``get_engine("openfast", **settings)`` of the validation's reference runs. (dict)"""
    from fowtwin.workflow.engines import engine_settings

    return {**engine_settings(config, "openfast"), "work_dir": VALIDATION_WORK_DIR}


def committed_reference(basedir, vcase):
    """Path of the committed compact reference of ``vcase`` in the repository. (str)"""
    return str(Path(basedir) / COMMITTED_DIR / f"{vcase}.nc")
