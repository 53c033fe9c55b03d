"""The paper's method on robots of its leg class other than its own: the A1
stands `a1_stand_push`, and so do the Go1 and a URDF the project never
shipped with only `robot` changed (every gain the scenario leaves unset
scaled by dynamic similarity)."""

import json

import numpy as np
import pytest

from conftest import named_scenario
from quad_drake.analysis.metrics import run_metrics
from quad_drake.robot.config import Robot
from quad_drake.robot.similarity import PAPER, Similarity, scaled
from quad_drake.robot.description import described
from quad_drake.simulation import simulate

from robot_models import published_robot_params, unseen_robot_field, unseen_urdf


def stood(scenario):
    result = simulate(scenario)
    assert result.status == "completed", result.status
    logs = result.logs
    metrics = run_metrics(logs, 1.0, scenario.description().effort_limits)
    return logs, metrics


def check_stood(logs, metrics):
    # The bounds: tilt ≤ 3°, slip ≤ 1 cm per stance, commanded
    # torques over the limits at ≤ 0.1 % of samples, never 10 ms at a time;
    # and four feet down throughout.
    assert metrics["max_tilt_deg"] <= 3.0
    assert metrics["max_slip_m"] <= 0.01
    assert metrics["torque_over_limit_fraction"] <= 0.001
    assert metrics["torque_over_limit_longest_s"] <= 0.01
    assert np.all(logs["contact"][logs["t"] > 0.1] > 0.5)


def test_the_a1_stands_its_push_10_s():
    scenario = named_scenario("a1_stand_push")
    logs, metrics = stood(scenario)
    check_stood(logs, metrics)
    # Measured 2026-12-18: tilt 0.008°, feet < 0.05 mm, 5.2 N·m at most of
    # 33.5; the bounds are 10× those (the feet: 1 mm), far inside the issue's.
    assert metrics["max_tilt_deg"] < 0.08
    assert metrics["foot_rms_m"] < 1e-3
    assert metrics["peak_torque_Nm"] < 33.5
    # The figures' desired angles are the A1's (its lengths, not the
    # paper's): the feet track to < 1 mm, so the angles agree to 0.01 rad.
    from quad_drake.analysis.figures import desired_joint_angles
    q_des = desired_joint_angles(logs, scenario.description())
    assert np.abs(q_des - logs["q"])[logs["t"] > 0.1].max() < 0.01


@pytest.mark.parametrize("robot", ["go1", "unseen"])
def test_other_robots_stand_the_same_scenario_with_only_robot_changed(robot, tmp_path):
    from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive

    if robot == "unseen":
        field = unseen_robot_field(unseen_urdf(tmp_path / "unseen.urdf"))
    else:
        field = {"model": robot}
    scenario = named_scenario("a1_stand_push", "{duration: 5.0, robot: %s}" % json.dumps(field))
    # Neither has a tuning family: only the law's k_I stated, every other
    # gain the defaults' rule's (the issue's user, on a URDF of their own).
    scenario.controller = FuzzyAdaptive(K_force_integral=20.0)
    logs, metrics = stood(scenario.validate())
    check_stood(logs, metrics)


def test_unset_gains_scale_by_dynamic_similarity_and_are_the_paper_s_on_it():
    from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive
    from quad_drake.control.pd_gravity import PdGravity

    a1 = Similarity.of(described(Robot(model="a1")))
    assert a1.mass == pytest.approx(12.453 / 29.96)
    assert a1.length == pytest.approx(0.2)
    # N·m/rad: μℓ; N·s/m: μ/√ℓ; 1/s: 1/√ℓ.
    assert scaled(PdGravity(), a1).kp == pytest.approx(3000.0 * a1.mass * a1.length)
    law = scaled(FuzzyAdaptive(K_x=80.0), a1)
    assert law.K_x == 80.0  # a gain the config states is used as given
    assert law.Lambda == pytest.approx(100.0 / np.sqrt(0.2))
    assert law.fuzzy.qddot_span == pytest.approx(20.0 / 0.2)
    # On the paper robot every factor is exactly 1.
    paper = Similarity.of(described(Robot()))
    assert (paper.mass, paper.length) == (PAPER.mass, PAPER.length) == (1.0, 1.0)
    assert scaled(FuzzyAdaptive()) == FuzzyAdaptive(
        gamma1=100.0, gamma2=100.0, omega=0.003, K_x=150.0, Lambda=100.0,
        K_force_integral=0.0, omega_J=0.0, fuzzy=scaled(FuzzyAdaptive().fuzzy))


def test_leg_damping_the_rule_fills_in_is_capped_at_the_control_step(tmp_path):
    from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive
    from quad_drake.control.pd_gravity import PdGravity
    from quad_drake.robot.similarity import STEP_FRACTION
    from quad_drake.scenario import scenario_from_yaml

    field = unseen_robot_field(unseen_urdf(tmp_path / "unseen.urdf"))
    unseen = scenario_from_yaml("{robot: %s}" % json.dumps(field)).description()
    # Its 0.3 kg calf without a rotor: the lightest task-space inertia is
    # 0.098 kg, the A1's (with its 0.01 kg·m² rotor) 0.32 kg.
    assert unseen.leg_task_masses.min() == pytest.approx(0.0985, abs=1e-3)
    free, capped = (Similarity.of(unseen, step) for step in (None, 1e-3))
    K_x = scaled(FuzzyAdaptive(), free).K_x
    assert K_x == pytest.approx(150.0 * free.mass / np.sqrt(free.length))
    cap = STEP_FRACTION * unseen.leg_task_masses.min() / 1e-3
    assert K_x > cap and scaled(FuzzyAdaptive(), capped).K_x == pytest.approx(cap)
    assert scaled(FuzzyAdaptive(K_x=150.0), capped).K_x == 150.0  # stated: as given
    # A joint PD keeps its ratio kp / kd when capped.
    pd_free, pd = scaled(PdGravity(), free), scaled(PdGravity(), capped)
    assert pd.kd == pytest.approx(STEP_FRACTION * unseen.leg_joint_inertias.min() / 1e-3)
    assert pd.kp / pd.kd == pytest.approx(pd_free.kp / pd_free.kd)
    # The shipped robots at 1 ms, and the paper robot at 1.5 ms, are below it.
    for robot, step in (("a1", 1e-3), ("go1", 1e-3), ("paper", 1.5e-3)):
        description = described(Robot(model=robot))
        assert scaled(FuzzyAdaptive(), Similarity.of(description, step)) == scaled(
            FuzzyAdaptive(), Similarity.of(description))


def walked(scenario):
    """The walk's logs and metrics, checked against the issue's bounds: 3
    cycles at ≥ 90 % of the commanded speed, the margin > 0 throughout, no
    support foot lost, slip ≤ 1 cm per stance, tilt ≤ 3°, the commanded
    torques within the limits."""
    logs, metrics = stood(scenario)
    crawl = scenario.motion.for_robot(scenario.description())
    assert crawl.cycles == 3
    assert metrics["mean_speed_mps"] >= 0.9 * crawl.forward_speed
    assert metrics["distance_m"] >= 0.9 * crawl.cycles * crawl.step_length
    assert metrics["min_stability_margin_m"] > 0.0
    assert metrics["lost_support_time_s"] == 0.0
    assert metrics["max_slip_m"] <= 0.01
    assert metrics["max_tilt_deg"] <= 3.0
    assert metrics["torque_over_limit_fraction"] <= 0.001
    assert metrics["torque_over_limit_longest_s"] <= 0.01
    return logs, metrics


@pytest.mark.parametrize("name", ["a1_crawl", "go1_crawl", "a1_payload"])
def test_the_shipped_robots_crawl_three_cycles(name):
    # Measured 2026-12-19: 96 % of the speed, margins ≥ 1.7 cm, slip ≤ 1.1 mm,
    # tilt ≤ 0.25°, at most 16 N·m (a1_payload: the unknown 6 kg on board).
    logs, metrics = walked(named_scenario(name))
    assert metrics["max_slip_m"] < 0.005
    assert metrics["max_tilt_deg"] < 1.0


def test_an_unseen_urdf_crawls_with_the_defaults_rule(tmp_path):
    from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive
    from quad_drake.motion.crawl import Crawl

    field = unseen_robot_field(unseen_urdf(tmp_path / "unseen.urdf"))
    scenario = named_scenario("a1_crawl", "{robot: %s}" % json.dumps(field))
    # Only these two stated: every other gain and crawl field is the rule's.
    scenario.controller = FuzzyAdaptive(K_force_integral=20.0)
    scenario.motion = Crawl()
    walked(scenario.validate())


@pytest.mark.parametrize("name", published_robot_params())
def test_the_published_robots_stand_their_push_from_their_own_files(name):
    # 2 s of each `erd_<name>_stand_push` (the docs run 10 s): the file as
    # example-robot-data installs it, the rule's gains, no per-foot bounds.
    scenario = named_scenario(f"{name}_stand_push", "{duration: 2.0}")
    assert scenario.robot.model == name and scenario.force_problem().paper_bounds is False
    logs, metrics = stood(scenario)
    check_stood(logs, metrics)
    # Measured over 10 s (docs/results.md): tilt ≤ 0.02°, slip ≤ 0.05 mm.
    assert metrics["max_tilt_deg"] < 0.2
    assert metrics["max_slip_m"] < 1e-3


@pytest.mark.parametrize("name", [p for p in published_robot_params()
                                  if p.values[0] in ("erd_go2", "erd_anymal_c")])
def test_a_published_robot_with_mesh_feet_or_widened_legs_crawls_its_first_cycle(name):
    # The Go2's feet are meshes (a sphere given), ANYmal C's legs of the
    # widened class (its θ̂ 24 wide; the rule's Ω 0 there).
    from quad_drake.analysis.metrics import contact_lost

    scenario = named_scenario(f"{name}_crawl", "{duration: 6.0}")
    result = simulate(scenario)
    assert result.status == "completed", result.status
    metrics = run_metrics(result.logs, 1.0, scenario.description().effort_limits)
    assert not contact_lost(result.logs)
    assert metrics["min_stability_margin_m"] > 0.0
    assert metrics["max_slip_m"] < 0.01
    crawl = scenario.motion.for_robot(scenario.description())
    # By 6 s at least one cycle is walked (at 90 % of the planned speed).
    assert metrics["distance_m"] > 0.9 * crawl.step_length
    theta_hat = result.logs["theta_hat"]
    if scenario.description().theta.shape[1] == 6:
        # No length adaptation on the widened class: θ̂ holds θ̂(0).
        assert np.array_equal(theta_hat[-1], theta_hat[0])
    else:
        assert not np.array_equal(theta_hat[-1], theta_hat[0])


@pytest.mark.parametrize("name", [p for p in published_robot_params()
                                  if p.values[0] == "erd_anymal_c"])
def test_the_rule_turns_the_length_adaptation_off_on_legs_of_the_widened_class(name):
    # Three torque readings a leg do not pin six parameters: under (41)
    # ANYmal C's estimates ran to their box's edges and its crawl lost its
    # support (docs/results.md); Ω unset is 0 there, a stated Ω is kept,
    # and a robot of the paper's θ keeps the scaled Ω.
    from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive

    widened = named_scenario(f"{name}_crawl")
    assert widened.description().theta.shape[1] == 6
    assert widened.filled_in()["controller.omega"] == 0.0
    stated = FuzzyAdaptive(K_force_integral=20.0, omega=1e-4)
    assert stated.for_robot(widened.description()).omega == 1e-4
    reduced = named_scenario("a1_crawl", "{controller: !FuzzyAdaptive {_replace: true}}")
    description = reduced.description()
    assert description.theta.shape[1] == 3
    assert reduced.filled_in()["controller.omega"] == pytest.approx(
        0.003 * Similarity.of(description).factor((-1, 0, 2)), rel=1e-12)


@pytest.mark.parametrize("name", [p for p in published_robot_params()
                                  if p.values[0] == "erd_go2"])
def test_a_published_robot_keeps_all_its_collision_geometry_when_asked(name):
    # Go2's collision meshes are STL, which Drake's point contact cannot
    # read: `collision: all` converts them (once, into the user's cache).
    from pydrake.systems.framework import DiagramBuilder

    from quad_drake.plant.model import add_quadruped

    counts = {}
    for policy in ("feet", "all"):
        handles = add_quadruped(DiagramBuilder(), robot=Robot(model=name, collision=policy))
        counts[policy] = handles.plant.num_collision_geometries()
    # The ground's box and the four foot spheres; with all, the file's seven
    # meshes off the foot groups too (the trunk's, the thighs', two hips'):
    # a foot group (calf and foot) is its sphere either way.
    assert counts["feet"] == 5
    assert counts["all"] == 12
    scenario = named_scenario(f"{name}_stand_push", "{duration: 1.0, robot: {collision: all}}")
    logs, metrics = stood(scenario)
    check_stood(logs, metrics)
