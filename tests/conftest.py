"""Shared fixtures."""

import copy
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo():
    """Repository root."""
    return REPO


@pytest.fixture(scope="session")
def _base_config():
    return yaml.safe_load((REPO / "config" / "config.yaml").read_text())


@pytest.fixture
def base_config(_base_config):
    """A fresh deep copy of config/config.yaml (not yet validated)."""
    return copy.deepcopy(_base_config)


@pytest.fixture(scope="session")
def table1():
    """The sea-state blocks of Table 1 as written in config/config.yaml."""
    return yaml.safe_load((REPO / "config" / "config.yaml").read_text())["sea_states"]
