"""Uncertainty as belief ≠ truth: per-link kinematic errors, a wrong trunk
CoM and masses, the ground's true friction; none read by a controller."""

import dataclasses

import numpy as np
import pytest

from conftest import named_scenario
from quad_drake.control.computed_torque import ComputedTorque
from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive
from quad_drake.control.kinematics import foot_jacobian, foot_position
from quad_drake.control.nominal_model import NominalModel
from quad_drake.control.pd_gravity import PdGravity
from quad_drake.conventions import stance_feet_H, stance_joint_positions
from quad_drake.forces.wrench import DesiredWrench
from quad_drake.scenario import ScenarioError
from quad_drake.station import build_station

PER_LEG = np.array([[0.05, -0.10, 0.12], [-0.08, 0.15, -0.05],
                    [0.10, 0.02, -0.12], [-0.15, -0.07, 0.09]])
NOMINAL = NominalModel().resolve()


def believed(config):
    """The link lengths a controller made with PER_LEG errors reports."""
    system = config.make_controller(NOMINAL, PER_LEG.ravel())
    return system.GetOutputPort("theta_hat").Eval(system.CreateDefaultContext())


@pytest.mark.parametrize("config", [FuzzyAdaptive(), PdGravity(), ComputedTorque()])
def test_every_controller_believes_the_per_leg_per_link_lengths(config):
    np.testing.assert_allclose(believed(config).reshape(4, 3),
                               (1 + PER_LEG) * [0.4, 1.0, 1.0], rtol=1e-12)


def test_three_entries_are_every_legs_errors_and_bad_lists_name_the_key():
    s = named_scenario("paper", "{kinematic_error: [0.1, -0.2, 0.05]}")
    np.testing.assert_allclose(NOMINAL.believed_lengths(s.kinematic_error),
                               np.tile([0.44, 0.8, 1.05], (4, 1)))
    for text in ("{kinematic_error: [0.1, 0.1]}", "{kinematic_error: [-1.0, 0, 0]}"):
        with pytest.raises(ScenarioError, match="kinematic_error"):
            named_scenario("paper", text)


def test_the_joint_pd_targets_are_the_desired_feet_through_each_legs_believed_lengths():
    system = PdGravity().make_controller(NOMINAL, PER_LEG.ravel())
    theta = (1 + PER_LEG) * [0.4, 1.0, 1.0]
    rng = np.random.default_rng(2)
    x_d = foot_position(stance_joint_positions(theta).reshape(4, 3)
                        + rng.normal(0, 0.1, (4, 3)), theta)
    xdot_d = rng.normal(size=(4, 3))
    q_d, qdot_d = system.joint_targets(np.concatenate([x_d, xdot_d, np.zeros((4, 3))]).ravel())
    np.testing.assert_allclose(foot_position(q_d.reshape(4, 3), theta), x_d, atol=1e-12)
    np.testing.assert_allclose(np.einsum("lij,lj->li", foot_jacobian(
        q_d.reshape(4, 3), theta), qdot_d.reshape(4, 3)), xdot_d, atol=1e-12)
    # The stance's feet give the believed stance's joint angles.
    stance = stance_joint_positions(theta)
    q_d, _ = system.joint_targets(np.concatenate([
        foot_position(stance.reshape(4, 3), theta), np.zeros((8, 3))]).ravel())
    np.testing.assert_allclose(q_d, stance, atol=1e-12)


def test_a_believed_trunk_com_offset_moves_the_feet_relative_to_the_com():
    # W is about the believed CoM: a trunk CoM believed 3 cm forward moves
    # the whole robot's believed CoM forward by 16 kg · 3 cm / 29.96 kg, so
    # every foot's lever arm p_CF shifts back by as much.
    feet = {}
    for name, com in (("centred", [0.0, 0.0, 0.0]), ("forward", [0.03, 0.0, 0.0])):
        system = DesiredWrench(dataclasses.replace(NOMINAL, trunk_com_B=com).resolve(),
                               [-0.75, 0.0, 0.0])
        context = system.CreateDefaultContext()
        system.q_input.FixValue(context, stance_joint_positions())
        system.x_foot_input.FixValue(context, stance_feet_H(0.4).ravel())
        system.f_ext_input.FixValue(context, [15.0, 0.0, 0.0])
        feet[name] = system.p_CF_output.Eval(context).reshape(4, 3)
    shift = 16.0 * 0.03 / NOMINAL.total_mass()
    np.testing.assert_allclose(feet["forward"] - feet["centred"],
                               np.tile([-shift, 0.0, 0.0], (4, 1)), atol=1e-12)


def test_the_ground_friction_is_the_plants_and_only_the_plants():
    scenario = named_scenario("paper", "{ground_friction: 0.3}")
    station = build_station(scenario)
    plant, inspector = station.plant(), station.handles.scene_graph.model_inspector()
    ground = [g for g in inspector.GetAllGeometryIds() if inspector.GetName(g).endswith("ground")]
    friction = inspector.GetProximityProperties(ground[0]).GetProperty(
        "material", "coulomb_friction")
    assert (friction.static_friction(), friction.dynamic_friction()) == (0.3, 0.3)
    assert scenario.force_optimizer.mu == 0.6  # the belief is unchanged
    assert plant.num_actuators() == 12
