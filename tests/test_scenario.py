"""Scenario loading: every named scenario loads; errors name the culprit."""

import pytest

from quad_drake.scenario import ScenarioError, load_scenario, scenario_names
from conftest import SCENARIO_FILE, named_scenario


def test_every_named_scenario_loads_and_has_the_required_fields():
    names = scenario_names(SCENARIO_FILE)
    assert {"stand", "stand_push"} <= set(names)
    for name in names:
        s = named_scenario(name)
        assert s.duration > 0 and s.random_seed >= 0
        assert s.disturbance.amplitude >= 0 and s.disturbance.frequency > 0
    assert named_scenario("stand").disturbance.amplitude == 0.0
    push = named_scenario("stand_push").disturbance
    assert (push.amplitude, push.frequency) == (15.0, 1.0)


def test_scenario_text_overrides_only_what_it_names():
    s = named_scenario("stand_push", "{duration: 0.5, disturbance: {amplitude: 3.0}}")
    assert s.duration == 0.5
    assert s.disturbance.amplitude == 3.0
    assert s.disturbance.frequency == 1.0
    assert s.plant_config.time_step == 1e-3


@pytest.mark.parametrize("text, key", [
    ("{durration: 1.0}", "durration"),
    ("{disturbance: {amplitud: 1.0}}", "amplitud"),
    ("{duration: fast}", "duration"),
    ("{disturbance: {amplitude: [1, 2]}}", "amplitude"),
    ("{controller: magic}", "controller"),
    ("{duration: -1.0}", "duration"),
    ("{nominal_model: {trunk_mass: 0.0}}", "nominal_model"),
    ("{force_optimizer: {sample_period: -1.0e-3}}", "sample_period"),
])
def test_bad_fields_are_errors_that_name_the_key(text, key):
    with pytest.raises(ScenarioError, match=key):
        named_scenario("stand", text)


def test_numbers_in_exponent_notation_are_accepted():
    s = named_scenario("stand", "{simulator_config: {accuracy: 1e-6}, log_rate: 1e2}")
    assert s.simulator_config.accuracy == 1e-6
    assert s.log_rate == 100.0


def test_unknown_scenario_name_lists_the_available_ones():
    with pytest.raises(ScenarioError, match="no_such.*stand_push"):
        named_scenario("no_such")


def test_bad_key_in_a_file_names_the_file_and_key(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("mine:\n  duration: 1.0\n  log_rat: 10\n")
    with pytest.raises(ScenarioError, match="log_rat"):
        load_scenario(path, "mine")
    with pytest.raises(ScenarioError, match="cannot read"):
        load_scenario(tmp_path / "missing.yaml", "mine")
