"""Scenario loading: every named scenario loads; errors name the culprit."""

import pytest

from conftest import SCENARIO_FILE, named_scenario
from quad_drake.control.computed_torque import ComputedTorque
from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive
from quad_drake.control.pd_gravity import PdGravity
from quad_drake.controllers import ControllerConfig
from quad_drake.motion.registry import MotionConfig
from quad_drake.motion.stance import Stance, Sway
from quad_drake.plant.disturbance import Impulse
from quad_drake.scenario import (
    Scenario, ScenarioError, load_scenario, scenario_names, scenario_to_yaml)
from quad_drake.simulation import simulate


def test_every_named_scenario_loads_and_has_the_required_fields():
    names = scenario_names(SCENARIO_FILE)
    assert {"stand", "stand_push"} <= set(names)
    for name in names:
        s = named_scenario(name)
        assert s.duration > 0 and s.random_seed >= 0
        if isinstance(s.disturbance, Impulse):
            assert s.disturbance.impulse_Ns >= 0 and s.disturbance.pulse_s > 0
        else:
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
    ("{controller: !Magic {}}", "controller: unknown type !Magic"),
    ("{controller: !PdGravity {K_f: 1.0}}", "controller.K_f: unknown key"),
    ("{controller: !FuzzyAdaptive {K_x: 0.1}}", "controller.K_x"),
    ("{controller: !FuzzyAdaptive {fuzzy: {width: 0.0}}}", "controller.fuzzy.width"),
    ("{motion: !Sway {frequency: 0.0}}", "motion.frequency"),
    ("{motion: {amplitude: 0.1}}", "motion.amplitude: unknown key"),
    ("{disturbance: !Stance {}}", "disturbance: unknown type !Stance"),
    ("{sensor_noise: !Stance {}}", "sensor_noise: takes no type tag"),
    ("{disturbance: {direction_W: [0.0, 0.0, 0.0]}}", "disturbance.direction_W"),
    ("{duration: -1.0}", "duration"),
    ("{nominal_model: {trunk_mass: 0.0}}", "nominal_model"),
    ("{force_optimizer: {sample_period: -1.0e-3}}", "sample_period"),
])
def test_bad_fields_are_errors_that_name_the_key(text, key):
    with pytest.raises(ScenarioError, match=key):
        named_scenario("stand", text)


def test_the_controller_is_chosen_by_its_tag_with_its_own_gains():
    paper = named_scenario("paper")
    assert type(paper.controller) is FuzzyAdaptive
    assert (paper.controller.K_f, paper.controller.omega) == (1.0, 0.003)
    # The hybrid variant merges its integral gain onto the paper's law.
    hybrid = named_scenario("paper_hybrid").controller
    assert (hybrid.K_f, hybrid.omega, hybrid.K_force_integral) == (1.0, 0.003, 20.0)
    # An untagged override changes the scenario's own controller's gains.
    tuned = named_scenario("paper", "{controller: {K_x: 200.0}}").controller
    assert (tuned.K_x, tuned.K_f) == (200.0, 1.0)
    assert named_scenario("stand", "{controller: {kp: 10.0}}").controller == \
        PdGravity(kp=10.0)
    # A tag replaces the controller, with that type's defaults.
    assert named_scenario("paper", "{controller: !PdGravity {kp: 10.0}}").controller \
        == PdGravity(kp=10.0)
    assert named_scenario("stand", "{controller: !ComputedTorque {kp: 100.0}}").controller \
        == ComputedTorque(kp=100.0)
    assert named_scenario("stand").motion == Stance()
    assert named_scenario("paper_sway").motion == Sway(amplitude=0.05, frequency=0.5)


def test_every_controller_type_has_a_config_with_the_registry_contract():
    # Untagged YAML means the union's first type: it must be the default.
    assert ControllerConfig.__args__[0] is type(Scenario().controller)
    assert MotionConfig.__args__[0] is type(Scenario().motion)
    for config_type in ControllerConfig.__args__:
        config = config_type()
        assert config.validate() is config
        assert callable(config.make_controller)


def test_a_resolved_scenario_reloads_to_itself(tmp_path):
    for name in scenario_names(SCENARIO_FILE):
        scenario = named_scenario(name)
        path = tmp_path / f"{name}.yaml"
        path.write_text("resolved:\n" + "".join(
            f"  {line}\n" for line in scenario_to_yaml(scenario).splitlines()))
        # Drake's config structs compare by identity: compare the YAML.
        assert scenario_to_yaml(load_scenario(path, "resolved")) == \
            scenario_to_yaml(scenario), name


@pytest.mark.parametrize("name", scenario_names(SCENARIO_FILE))
def test_every_named_scenario_builds_and_runs(name):
    # As Drake's hardware_sim tests run each of their scenarios briefly.
    result = simulate(named_scenario(name, "{duration: 0.05}"))
    assert result.status == "completed", result.status
    assert len(result.logs["t"]) >= 2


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


def test_replace_gives_a_config_its_types_defaults_and_the_fields_given():
    """`_replace: true` starts a tagged config afresh (the rule's gains for a
    new robot, but this one); without it the scenario's own gains stay."""
    kept = named_scenario("a1_stand_push", "{controller: !FuzzyAdaptive {K_force_integral: 20.0}}")
    fresh = named_scenario("a1_stand_push",
                           "{controller: !FuzzyAdaptive {_replace: true, K_force_integral: 20.0}}")
    assert kept.controller.K_x == pytest.approx(278.8293176615976)
    assert fresh.controller == FuzzyAdaptive(K_force_integral=20.0)
    # Untagged, the scenario's own type afresh; the rest of the scenario kept.
    untagged = named_scenario("a1_stand_push", "{controller: {_replace: true, K_f: 2.0}}")
    assert untagged.controller == FuzzyAdaptive(K_f=2.0)
    assert untagged.disturbance == kept.disturbance
    # The resolved scenario reloads to the same (Drake's config structs
    # compare by identity: compared as YAML).
    from quad_drake.scenario import scenario_from_yaml
    assert scenario_to_yaml(scenario_from_yaml(scenario_to_yaml(fresh))) == \
        scenario_to_yaml(fresh)
    with pytest.raises(ScenarioError, match=r"controller\._replace: expected true or false"):
        named_scenario("a1_stand_push", "{controller: {_replace: 3}}")


def test_filled_in_names_every_value_the_rule_chose():
    from quad_drake.motion.crawl import Crawl
    crawl = named_scenario("a1_crawl")
    filled = crawl.filled_in()
    ruled = Crawl().for_robot(crawl.description())
    for name in ("forward_speed", "step_length", "stability_margin", "load_ramp"):
        assert filled[f"motion.{name}"] == getattr(ruled, name)
    # The A1's tuned law sets every gain: none is the rule's.
    assert not any(key.startswith("controller.") for key in filled)
    # A stated field is not listed; an unset gain is, nested ones too.
    stated = named_scenario("a1_crawl", "{motion: !Crawl {forward_speed: 0.05}, "
                                        "controller: !FuzzyAdaptive {_replace: true}}")
    assert "motion.forward_speed" not in stated.filled_in()
    assert {"controller.K_x", "controller.fuzzy.qdot_span"} <= set(stated.filled_in())
