"""Shared helpers: scenarios from the project's own scenario file."""

import logging
from pathlib import Path

import pytest

from quad_drake.scenario import load_scenario
from quad_drake.simulation import simulate

SCENARIO_FILE = Path(__file__).resolve().parents[1] / "diagrams" / "scenarios.yaml"


def plant_foot_in_hip(plant, context, leg_name):
    """The plant's own p_HF (3,) and J_HF (3 × nv) of a foot, hip frame."""
    from pydrake.multibody.tree import JacobianWrtVariable

    hip = plant.GetFrameByName(f"{leg_name}_hip_frame")
    foot = plant.GetFrameByName(f"{leg_name}_foot")
    p_HF = plant.CalcPointsPositions(context, foot, [0, 0, 0], hip).ravel()
    J_HF = plant.CalcJacobianTranslationalVelocity(
        context, JacobianWrtVariable.kV, foot, [0, 0, 0], hip, hip)
    return p_HF, J_HF


def named_scenario(name, text="{}"):
    """A scenario of diagrams/scenarios.yaml with YAML overrides."""
    return load_scenario(SCENARIO_FILE, name, text)


@pytest.fixture
def drake_warnings(caplog):
    """Records what Drake logs at WARNING or above (pydrake routes its
    spdlog messages to the Python logger "drake")."""
    caplog.set_level(logging.WARNING, logger="drake")
    return caplog


@pytest.fixture(scope="session")
def stand_logs():
    """2 s of the stand scenario (no push), pd_gravity baseline."""
    return _short_run("stand", 2.0)


@pytest.fixture(scope="session")
def stand_push_logs():
    """2 s of the paper's 15 N push, pd_gravity baseline."""
    return _short_run("stand_push", 2.0)


def _short_run(name, duration=2.5):
    result = simulate(named_scenario(name, f"{{duration: {duration}}}"))
    assert result.status == "completed", result.status
    return result.logs


@pytest.fixture(scope="session")
def paper_logs():
    """2.5 s of the paper scenario (fuzzy adaptive controller, push)."""
    return _short_run("paper")


@pytest.fixture(scope="session")
def paper_sway_logs():
    """2.5 s of the paper scenario with the ±5 cm trunk sway."""
    return _short_run("paper_sway")


@pytest.fixture(scope="session")
def paper_sway_hybrid_logs():
    """2.5 s of paper_sway with integral force feedback (our extension)."""
    return _short_run("paper_sway_hybrid")


@pytest.fixture(scope="session")
def paper_hybrid_logs():
    """2.5 s of paper with integral force feedback (our extension)."""
    return _short_run("paper_hybrid")


def _short_run_with(name, text, duration=2.5):
    result = simulate(named_scenario(name, f"{{duration: {duration}, {text}}}"))
    assert result.status == "completed", result.status
    return result.logs


@pytest.fixture(scope="session")
def paper_realistic_exact_logs():
    """2.5 s of paper_realistic (the paper's law) with the feet sensed as
    the paper assumes (foot_sensing: exact)."""
    return _short_run_with("paper_realistic", "foot_sensing: exact")


@pytest.fixture(scope="session")
def paper_realistic_hybrid_exact_logs():
    """The same with integral force feedback."""
    return _short_run_with("paper_realistic_hybrid", "foot_sensing: exact")


@pytest.fixture(scope="session")
def paper_realistic_hybrid_logs():
    """2.5 s of paper_realistic_hybrid as shipped: the feet from the
    encoders through the believed lengths."""
    return _short_run("paper_realistic_hybrid")
