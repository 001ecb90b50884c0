"""Validation of the surrogate against OpenFAST on the project's own decks (issue #12).

- :mod:`fowtwin.validation.cases`: the reference cases of the ``validation`` config section
  (sea states at a light and a heavy TMD damping, a scheduled K/C case, locked free decays);
- :mod:`fowtwin.validation.compare`: the surrogate/OpenFAST comparison by frequency band.
"""

from fowtwin.validation.cases import (
    CASE_KINDS,
    case_names,
    compact_reference,
    reference_for_case,
    validation_case,
)

__all__ = [
    "CASE_KINDS",
    "case_names",
    "compact_reference",
    "reference_for_case",
    "validation_case",
]
