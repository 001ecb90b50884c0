"""YAML text to Python values with libyaml's C parser where PyYAML has it.

``yaml.safe_load`` parses in pure Python: 0.10 s for ``variables.yaml``, which every job
process reads when it imports :mod:`fowtwin.io`, and 0.15 s for the schema, which every
Snakemake start and every sweep check reads. ``yaml.CSafeLoader`` builds the same values
(the safe tag set) ten times faster. Writing stays with PyYAML's Python emitter
(``yaml.safe_dump``): the config hashes in every file's provenance are taken over its text.
"""

from __future__ import annotations

import yaml

__all__ = ["YAMLError", "safe_load"]

#: The parser: libyaml's when PyYAML was built with it, else PyYAML's own.
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

YAMLError = yaml.YAMLError


def safe_load(text):
    """Python values of a YAML document, as ``yaml.safe_load`` builds them.

    Parameters
    ----------
    text : str
        One YAML document.

    Returns
    -------
    object
        ``None`` for an empty document.

    Raises
    ------
    yaml.YAMLError
        If the text is not valid YAML (the message gives the line and column).
    """
    return yaml.load(text, Loader=_LOADER)  # noqa: S506 (a safe loader)
