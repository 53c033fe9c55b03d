"""DisturbanceSource through its ports."""

import dataclasses

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import DiagramBuilder

from quad_drake.plant.disturbance import DisturbanceSource, Impulse, Sinusoid
from quad_drake.plant.model import add_quadruped
from quad_drake.robot.config import Robot
from quad_drake.scenario import Scenario

TRUNK_BODY = "trunk"  # the paper robot's
PAPER_REAR_MIDDLE = [-0.75, 0.0, 0.0]


def make(weld_trunk=False, **kwargs):
    handles = add_quadruped(DiagramBuilder(), weld_trunk=weld_trunk)
    plant = handles.plant
    trunk = plant.GetBodyByName(TRUNK_BODY)
    push = kwargs.pop("push", None) or Sinusoid(**kwargs)
    if push.p_BQ is None:
        push = dataclasses.replace(push, p_BQ=PAPER_REAR_MIDDLE)
    system = DisturbanceSource(plant, trunk, push)
    return plant, trunk, system, system.CreateDefaultContext()


def posed_state(plant, trunk, X_WB):
    """The plant's default state with the trunk at X_WB, and its context."""
    context = plant.CreateDefaultContext()
    plant.SetFreeBodyPose(context, trunk, X_WB)
    return plant.GetPositionsAndVelocities(context), context


@pytest.mark.parametrize("t", [0.0, 0.1, 0.25, 0.6, 1.37])
def test_force_equals_its_formula_and_drakes_own_spatial_force(t):
    A, f, phi = 15.0, 1.0, 0.3
    direction = np.array([1.0, 2.0, 0.0])
    p_BQ = np.array([-0.75, 0.0, 0.0])
    plant, trunk, system, context = make(amplitude=A, frequency=f, phase=phi,
                                         direction_W=direction, p_BQ=p_BQ)
    X_WB = RigidTransform(RollPitchYaw(0.1, -0.2, 0.3), [0.5, 0.2, 1.0])
    state, plant_context = posed_state(plant, trunk, X_WB)
    system.plant_state_input.FixValue(context, state)
    context.SetTime(t)
    expected = A * np.sin(2 * np.pi * f * t + phi) * direction / np.linalg.norm(direction)
    np.testing.assert_allclose(system.f_ext_output.Eval(context), expected, atol=1e-12)
    np.testing.assert_allclose(system.p_WQ_output.Eval(context), X_WB @ p_BQ, atol=1e-12)
    # The generalized forces are what the force at Q does through the
    # plant's own Jacobian of Q.
    J_WQ = plant.CalcJacobianSpatialVelocity(
        plant_context, JacobianWrtVariable.kV, trunk.body_frame(), p_BQ,
        plant.world_frame(), plant.world_frame())
    np.testing.assert_allclose(system.generalized_forces_output.Eval(context),
                               J_WQ.T @ np.concatenate([np.zeros(3), expected]), atol=1e-12)


def test_an_unset_point_is_the_rear_middle_of_the_scenario_s_robot():
    assert Scenario().push().p_BQ == PAPER_REAR_MIDDLE
    assert Scenario(robot=Robot(model="a1")).push().p_BQ == [-0.183, 0.0, 0.0]
    handles = add_quadruped(DiagramBuilder())
    with pytest.raises(ValueError, match="p_BQ unset"):
        DisturbanceSource(handles.plant, handles.root, Sinusoid())


def test_paper_default_is_15N_forward_at_the_rear_middle():
    plant, trunk, system, context = make()
    context.SetTime(0.25)
    np.testing.assert_allclose(system.f_ext_output.Eval(context), [15.0, 0, 0], atol=1e-12)
    system.plant_state_input.FixValue(context, posed_state(plant, trunk, RigidTransform(
        [0.0, 0.0, 1.0]))[0])
    np.testing.assert_allclose(system.p_WQ_output.Eval(context), [-0.75, 0.0, 1.0], atol=1e-12)


def test_the_force_does_not_depend_on_the_state_and_a_welded_trunk_gets_none():
    plant, trunk, system, context = make()
    # No state is fixed: the push itself must not need one (no false loop).
    system.f_ext_output.Eval(context)
    assert not system.HasDirectFeedthrough(
        system.plant_state_input.get_index(), system.f_ext_output.get_index())
    plant, trunk, system, context = make(weld_trunk=True)
    system.plant_state_input.FixValue(context, np.zeros(plant.num_multibody_states()))
    context.SetTime(0.25)
    np.testing.assert_array_equal(system.generalized_forces_output.Eval(context), 0.0)
    np.testing.assert_allclose(system.p_WQ_output.Eval(context), [-0.75, 0.0, 1.0], atol=1e-12)


@pytest.mark.parametrize("kwargs", [
    {"direction_W": [0.0, 0.0, 0.0]},
    {"direction_W": [1.0, 0.0]},
    {"amplitude": float("nan")},
])
def test_bad_parameters_are_clear_errors(kwargs):
    with pytest.raises(ValueError):
        make(**kwargs)


def test_an_impulse_is_a_rectangular_pulse_of_its_impulse_toward_its_heading():
    push = Impulse(impulse_Ns=9.0, pulse_s=0.1, start_time=1.0, heading_deg=90.0)
    plant, trunk, system, context = make(push=push)
    times = np.arange(0.0, 2.0, 1e-3)
    forces = []
    for t in times:
        context.SetTime(t)
        forces.append(system.f_ext_output.Eval(context).copy())
    forces = np.array(forces)
    np.testing.assert_allclose(forces.sum(axis=0) * 1e-3, [0.0, 9.0, 0.0], atol=1e-9)
    on = np.linalg.norm(forces, axis=1) > 0
    assert times[on].min() == pytest.approx(1.0) and times[on].max() == pytest.approx(1.099)
    np.testing.assert_allclose(forces[on][0], [0.0, 90.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("push, name", [
    (Impulse(pulse_s=0.0), "pulse_s"), (Impulse(impulse_Ns=-1.0), "impulse_Ns"),
    (Impulse(p_BQ=[0.0, 0.0]), "p_BQ"), (Sinusoid(frequency=0.0), "frequency"),
])
def test_bad_pushes_name_their_field(push, name):
    with pytest.raises(ValueError, match=name):
        make(push=push)
