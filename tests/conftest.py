"""Shared helpers: scenarios from the project's own scenario file."""

import logging
from pathlib import Path

import pytest

from quad_drake.scenario import load_scenario

SCENARIO_FILE = Path(__file__).resolve().parents[1] / "diagrams" / "scenarios.yaml"


def named_scenario(name, text="{}"):
    """A scenario of diagrams/scenarios.yaml with YAML overrides."""
    return load_scenario(SCENARIO_FILE, name, text)


@pytest.fixture
def drake_warnings(caplog):
    """Records what Drake logs at WARNING or above (pydrake routes its
    spdlog messages to the Python logger "drake")."""
    caplog.set_level(logging.WARNING, logger="drake")
    return caplog
