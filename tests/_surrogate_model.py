"""One surrogate model per test session (building it reads the deck and runs MoorDyn: ~25 s)."""

from functools import cache
from pathlib import Path

import yaml

#: The project's real config: the model's TMD mass comes from it, as in the workflow.
CONFIG = Path(__file__).resolve().parents[1] / "config" / "config.yaml"


def _config():
    return yaml.safe_load(CONFIG.read_text(encoding="utf-8"))


def config_tmd_mass():
    """``tmd.mass`` of config/config.yaml [kg]."""
    return float(_config()["tmd"]["mass"])


@cache
def built_model():
    """The model dataset of the default deck with the study's surrogate settings
    (``engine.surrogate`` of config/config.yaml; :func:`fowtwin.model.build.build_model`)."""
    from fowtwin.model.build import build_model

    return build_model(tmd_mass=config_tmd_mass(), **_config()["engine"]["surrogate"])
