"""The station of a robot other than the paper's: its sensors read the
canonical joints and the feet as Drake does, its actuation input is
leg-major canonical whatever the model's actuator order and joint signs,
and it stands at its own stance."""

import numpy as np
import pytest
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.analysis import Simulator

from quad_drake.robot.config import Robot
from quad_drake.scenario import Scenario
from quad_drake.station import build_station

from robot_models import unseen_robot_field, unseen_urdf


@pytest.fixture(scope="module", params=["a1", "unseen"])
def station(request, tmp_path_factory):
    if request.param == "unseen":
        robot = Robot(**unseen_robot_field(unseen_urdf(
            tmp_path_factory.mktemp("model") / "unseen.urdf")))
    else:
        robot = Robot(model=request.param)
    return build_station(Scenario(robot=robot).validate())


def _random_state(station, rng):
    context = station.CreateDefaultContext()
    plant = station.plant()
    plant_context = plant.GetMyContextFromRoot(context)
    q = plant.GetPositions(plant_context)
    handles = station.handles
    q[handles.q_index] += rng.uniform(-0.3, 0.3, 12)
    plant.SetPositions(plant_context, q)
    v = rng.normal(size=plant.num_velocities())
    plant.SetVelocities(plant_context, v)
    return context, plant, plant_context


def test_the_sensors_read_the_canonical_joints_and_the_feet_as_drake_does(station):
    handles = station.handles
    description = handles.description
    context, plant, plant_context = _random_state(station, np.random.default_rng(0))
    signs = description.joint_signs
    np.testing.assert_array_equal(station.GetOutputPort("q").Eval(context),
                                  signs * plant.GetPositions(plant_context)[handles.q_index])
    np.testing.assert_array_equal(station.GetOutputPort("v").Eval(context),
                                  signs * plant.GetVelocities(plant_context)[handles.v_index])
    B = handles.trunk.body_frame()
    x = station.GetOutputPort("x_foot_sensor").Eval(context).reshape(4, 3)
    xdot = station.GetOutputPort("xdot_foot_sensor").Eval(context).reshape(4, 3)
    v = plant.GetVelocities(plant_context)
    for leg, (body, p_BodyF) in enumerate(zip(description.foot_bodies,
                                              description.p_foot_in_body)):
        frame = plant.GetBodyByName(body).body_frame()
        p_BF = plant.CalcPointsPositions(plant_context, frame, p_BodyF, B)[:, 0]
        np.testing.assert_allclose(x[leg], p_BF - description.p_BH[leg], atol=1e-12)
        J = plant.CalcJacobianTranslationalVelocity(
            plant_context, JacobianWrtVariable.kV, frame, p_BodyF, B, B)
        leg_v = handles.v_index[3 * leg:3 * leg + 3]
        np.testing.assert_allclose(xdot[leg], J[:, leg_v] @ v[leg_v], atol=1e-12)


def test_actuation_is_leg_major_canonical_whatever_the_model_s_order(station):
    handles = station.handles
    context, plant, plant_context = _random_state(station, np.random.default_rng(1))
    tau = np.linspace(-1.0, 1.0, 12)
    station.GetInputPort("actuation").FixValue(context, tau)
    applied = plant.get_actuation_input_port().Eval(plant_context)
    # Each canonical joint's torque reaches that joint, with the model's sign.
    u_joint = plant.MakeActuationMatrix() @ applied
    np.testing.assert_allclose(u_joint[handles.v_index],
                               handles.description.joint_signs * tau, atol=0)
    # The plant's applied torques (after a step), back in the canonical order.
    simulator = Simulator(station, context)
    simulator.AdvanceTo(plant.time_step())
    np.testing.assert_allclose(station.GetOutputPort("tau_applied").Eval(context), tau,
                               atol=0)


def test_the_default_state_is_the_robot_s_stance(station):
    handles = station.handles
    description = handles.description
    context = station.CreateDefaultContext()
    np.testing.assert_allclose(station.GetOutputPort("q").Eval(context),
                               description.stance_joint_positions(), atol=1e-15)
    p_WF = station.GetOutputPort("p_WF").Eval(context).reshape(4, 3)
    np.testing.assert_allclose(p_WF[:, 2], description.foot_radii, atol=1e-12)
    np.testing.assert_allclose(station.GetOutputPort("p_WB").Eval(context),
                               [0.0, 0.0, description.stance_height], atol=0)
