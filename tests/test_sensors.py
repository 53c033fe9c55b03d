"""QuadrupedSensors against the plant's own contact results and Jacobians."""

import numpy as np
import pytest
from pydrake.common import RandomDistribution, RandomGenerator
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import RandomSource

from conftest import named_scenario, plant_foot_in_hip
from quad_drake.station import build_diagram
from quad_drake.conventions import LEG_NAMES, stance_joint_positions
from quad_drake.plant.model import add_quadruped

TRUNK_BODY = "trunk"  # the paper robot's
from quad_drake.plant.sensors import GroundTruth, QuadrupedSensors, SensorNoise


def sensed_rig(weld_trunk, noise=None):
    """Plant + sensors with zero actuation; contact results computed from
    the current state (unsampled ports) so a test can pose the robot."""
    builder = DiagramBuilder()
    config = MultibodyPlantConfig(
        time_step=1e-3, discrete_contact_approximation="sap",
        contact_model="point", use_sampled_output_ports=False)
    handles = add_quadruped(builder, config, weld_trunk=weld_trunk)
    plant = handles.plant
    sensors = builder.AddSystem(QuadrupedSensors(handles, noise))
    builder.Connect(plant.get_state_output_port(), sensors.plant_state_input)
    builder.Connect(plant.get_contact_results_output_port(),
                    sensors.contact_results_input)
    truth = builder.AddNamedSystem("ground_truth", GroundTruth(handles))
    builder.Connect(plant.get_state_output_port(), truth.plant_state_input)
    builder.Connect(plant.get_contact_results_output_port(), truth.contact_results_input)
    if noise is not None:
        source = builder.AddSystem(RandomSource(
            RandomDistribution.kGaussian, sensors.noise_input.size(), 1e-3))
        builder.Connect(source.get_output_port(), sensors.noise_input)
    builder.ExportInput(plant.get_actuation_input_port(), "u")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    diagram.get_input_port(0).FixValue(context, np.zeros(12))
    return diagram, handles, sensors, context


@pytest.fixture(scope="module")
def standing():
    """The stand scenario's diagram after 0.2 s: four feet loaded."""
    built = build_diagram(named_scenario("stand"))
    simulator = Simulator(built.diagram)
    simulator.AdvanceTo(0.2)
    station = built.station
    return (built.diagram, station.handles, station.GetSubsystemByName("sensors"),
            simulator.get_context())


def test_foot_forces_match_the_plant_contact_results_by_geometry_name(standing):
    diagram, handles, sensors, context = standing
    plant = handles.plant
    plant_context = plant.GetMyContextFromRoot(context)
    results = plant.get_contact_results_output_port().Eval(plant_context)
    inspector = handles.scene_graph.model_inspector()
    expected = np.zeros((4, 3))
    for i in range(results.num_point_pair_contacts()):
        info = results.point_pair_contact_info(i)
        names = (inspector.GetName(info.point_pair().id_A),
                 inspector.GetName(info.point_pair().id_B))
        for sign, name in zip((-1.0, 1.0), names):
            for leg, leg_name in enumerate(LEG_NAMES):
                if name.endswith(f"{leg_name}_foot"):
                    expected[leg] += sign * info.contact_force()
    sensor_context = sensors.GetMyContextFromRoot(context)
    F_meas = sensors.F_meas_output.Eval(sensor_context).reshape(4, 3)
    assert results.num_point_pair_contacts() == 4
    np.testing.assert_allclose(F_meas, expected, atol=1e-9)
    assert np.all(F_meas[:, 2] > 0)  # the ground pushes up
    truth = diagram.GetSubsystemByName("station").GetSubsystemByName("ground_truth")
    np.testing.assert_array_equal(
        truth.contact_true_output.Eval(truth.GetMyContextFromRoot(context)), 1.0)


def test_tau_contact_is_the_world_jacobian_transpose_times_the_force(standing):
    diagram, handles, sensors, context = standing
    plant = handles.plant
    plant_context = plant.GetMyContextFromRoot(context)
    sensor_context = sensors.GetMyContextFromRoot(context)
    F = sensors.F_meas_output.Eval(sensor_context).reshape(4, 3)
    assert np.all(F[:, 2] > 50.0)  # each foot carries about 73 N
    expected = np.zeros(12)
    for leg, name in enumerate(LEG_NAMES):
        J_WF = plant.CalcJacobianTranslationalVelocity(
            plant_context, JacobianWrtVariable.kV,
            plant.GetFrameByName(f"{name}_foot"), np.zeros(3),
            plant.world_frame(), plant.world_frame())
        cols = handles.v_index[3 * leg:3 * leg + 3]
        expected[3 * leg:3 * leg + 3] = J_WF[:, cols].T @ F[leg]
    np.testing.assert_allclose(
        sensors.tau_contact_output.Eval(sensor_context), expected, atol=1e-9)


def test_a_lifted_foot_reads_zero_force_and_no_true_contact():
    diagram, handles, sensors, context = sensed_rig(weld_trunk=True)
    plant = handles.plant
    q = stance_joint_positions()
    q[0] = 0.3  # FL hip ab/adduction swings the foot up and out
    plant.SetPositions(plant.GetMyContextFromRoot(context), q)
    Simulator(diagram, context).AdvanceTo(0.002)
    sensor_context = sensors.GetMyContextFromRoot(context)
    F = sensors.F_meas_output.Eval(sensor_context).reshape(4, 3)
    np.testing.assert_array_equal(F[0], 0.0)
    truth = diagram.GetSubsystemByName("ground_truth")
    np.testing.assert_array_equal(
        truth.contact_true_output.Eval(truth.GetMyContextFromRoot(context)),
        [0.0, 1.0, 1.0, 1.0])


def test_joint_and_foot_signals_equal_the_plant_state_without_noise():
    diagram, handles, sensors, context = sensed_rig(weld_trunk=True)
    plant = handles.plant
    plant_context = plant.GetMyContextFromRoot(context)
    rng = np.random.default_rng(3)
    q, v = stance_joint_positions() + rng.normal(0, 0.1, 12), rng.normal(size=12)
    plant.SetPositions(plant_context, q)
    plant.SetVelocities(plant_context, v)
    sensor_context = sensors.GetMyContextFromRoot(context)
    np.testing.assert_array_equal(sensors.q_output.Eval(sensor_context), q)
    np.testing.assert_array_equal(sensors.v_output.Eval(sensor_context), v)
    x = sensors.x_foot_sensor_output.Eval(sensor_context).reshape(4, 3)
    xdot = sensors.xdot_foot_sensor_output.Eval(sensor_context).reshape(4, 3)
    truth = diagram.GetSubsystemByName("ground_truth")
    x_true = truth.x_foot_true_output.Eval(truth.GetMyContextFromRoot(context)).reshape(4, 3)
    for leg, name in enumerate(LEG_NAMES):
        p_HF, J_HF = plant_foot_in_hip(plant, plant_context, name)
        np.testing.assert_allclose(x[leg], p_HF, atol=1e-12)
        np.testing.assert_allclose(x_true[leg], p_HF, atol=1e-12)
        np.testing.assert_allclose(xdot[leg], J_HF @ v, atol=1e-12)


def noise_samples(seed, noise, steps=100):
    diagram, handles, sensors, context = sensed_rig(True, noise)
    diagram.SetRandomContext(context, RandomGenerator(seed))
    simulator = Simulator(diagram, context)
    plant_context = handles.plant.GetMyContextFromRoot(context)
    sensor_context = sensors.GetMyContextFromRoot(context)
    errors = []
    for k in range(1, steps + 1):
        simulator.AdvanceTo(k * 1e-3)
        errors.append(sensors.q_output.Eval(sensor_context)
                      - handles.plant.GetPositions(plant_context))
    return np.array(errors)


def test_noise_is_seeded_by_the_context_and_has_the_configured_std():
    noise = SensorNoise(q_std=0.01)
    a, b, c = noise_samples(1, noise), noise_samples(1, noise), noise_samples(2, noise)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    # 1200 samples: the std estimate is within 10 % with overwhelming odds
    # (its relative standard error is 1/sqrt(2·1200) ≈ 2 %).
    assert np.std(a) == pytest.approx(0.01, rel=0.1)
    assert abs(np.mean(a)) < 4 * 0.01 / np.sqrt(a.size)


def test_encoder_noise_reaches_the_feet_through_the_jacobian():
    # One noisy sample: x_foot − p_HF(q_true) = J (q_meas − q_true) to first
    # order (0.01 rad noise: second-order terms ~ |L| · 1e-4 ≈ 1e-4 m).
    diagram, handles, sensors, context = sensed_rig(True, SensorNoise(q_std=0.01))
    diagram.SetRandomContext(context, RandomGenerator(4))
    Simulator(diagram, context).AdvanceTo(2e-3)
    plant = handles.plant
    plant_context = plant.GetMyContextFromRoot(context)
    sensor_context = sensors.GetMyContextFromRoot(context)
    dq = sensors.q_output.Eval(sensor_context) - plant.GetPositions(plant_context)
    x = sensors.x_foot_sensor_output.Eval(sensor_context).reshape(4, 3)
    for leg, name in enumerate(LEG_NAMES):
        p_HF, J_HF = plant_foot_in_hip(plant, plant_context, name)
        moved = J_HF[:, handles.v_index] @ dq
        assert np.linalg.norm(moved) > 1e-3  # the noise is visible
        np.testing.assert_allclose(x[leg] - p_HF, moved, atol=3e-4)


def test_the_gyro_reads_the_trunk_angular_velocity_in_its_frame():
    diagram, handles, sensors, context = sensed_rig(False)
    plant = handles.plant
    plant_context = plant.GetMyContextFromRoot(context)
    v = plant.GetVelocities(plant_context)
    v[:3] = [0.3, -0.2, 0.5]  # the floating base's angular velocity (in W)
    plant.SetVelocities(plant_context, v)
    q = plant.GetPositions(plant_context)
    yaw = 0.7
    q[:4] = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]  # trunk yawed
    plant.SetPositions(plant_context, q)
    R_WB = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
    omega_B = sensors.omega_B_output.Eval(sensors.GetMyContextFromRoot(context))
    np.testing.assert_allclose(omega_B, R_WB.T @ [0.3, -0.2, 0.5], atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_the_closed_form_kinematics_is_the_plant_s_to_1e_12(seed):
    from pydrake.multibody.tree import JacobianWrtVariable
    from quad_drake.leg_chain import leg_kinematics
    from quad_drake.plant.leg_kinematics import LegGeometry, trunk_rotation

    handles = add_quadruped(DiagramBuilder())
    plant = handles.plant
    geometry = LegGeometry.from_plant(handles)
    context = plant.CreateDefaultContext()
    # Any state, the quaternion not normalized (Drake normalizes it).
    plant.SetPositionsAndVelocities(context, np.random.default_rng(seed).normal(
        size=plant.num_multibody_states()))
    state = plant.GetPositionsAndVelocities(context)
    x, J = leg_kinematics(state[handles.q_index], geometry.offsets)
    for leg, name in enumerate(LEG_NAMES):
        F, H = (plant.GetFrameByName(f"{name}_{frame}") for frame in ("foot", "hip_frame"))
        np.testing.assert_allclose(x[leg], plant.CalcPointsPositions(
            context, F, np.zeros(3), H)[:, 0], rtol=0, atol=1e-12)
        np.testing.assert_allclose(J[leg], plant.CalcJacobianTranslationalVelocity(
            context, JacobianWrtVariable.kV, F, np.zeros(3), H, H)[
                :, handles.v_index.reshape(4, 3)[leg]], rtol=0, atol=1e-12)
    trunk = plant.GetBodyByName(TRUNK_BODY)
    quaternion, omega_WB = geometry.trunk.quaternion(state), geometry.trunk.omega(state)
    np.testing.assert_allclose(trunk_rotation(quaternion), plant.EvalBodyPoseInWorld(
        context, trunk).rotation().matrix(), rtol=0, atol=1e-12)
    np.testing.assert_allclose(omega_WB, plant.EvalBodySpatialVelocityInWorld(
        context, trunk).rotational(), rtol=0, atol=1e-12)


def test_ground_truth_is_the_plant_s_own(standing):
    from pydrake.math import RollPitchYaw

    diagram, handles, _, context = standing
    plant = handles.plant
    plant_context = plant.GetMyContextFromRoot(context)
    truth = diagram.GetSubsystemByName("station").GetSubsystemByName("ground_truth")
    truth_context = truth.GetMyContextFromRoot(context)
    X_WB = plant.EvalBodyPoseInWorld(plant_context, plant.GetBodyByName(TRUNK_BODY))
    np.testing.assert_allclose(truth.p_WB_output.Eval(truth_context), X_WB.translation(),
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(truth.rpy_WB_output.Eval(truth_context),
                               RollPitchYaw(X_WB.rotation()).vector(), rtol=0, atol=1e-12)
    np.testing.assert_allclose(truth.p_WF_output.Eval(truth_context), np.concatenate([
        plant.CalcPointsPositions(plant_context, plant.GetFrameByName(f"{leg}_foot"),
                                  np.zeros(3), plant.world_frame())[:, 0]
        for leg in LEG_NAMES]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(truth.p_WCoM_output.Eval(truth_context),
                               plant.CalcCenterOfMassPositionInWorld(
                                   plant_context, [handles.instance]), rtol=0, atol=1e-12)


def test_the_measurement_kernel_writes_the_layout_of_MEASUREMENTS():
    from quad_drake.leg_chain import leg_kinematics
    from quad_drake.plant.leg_kinematics import LegGeometry, trunk_rotation
    from quad_drake.plant.sensors import MEASUREMENTS, measurement_vector

    geometry = LegGeometry.from_plant(add_quadruped(DiagramBuilder()))
    rng = np.random.default_rng(0)
    q, v = rng.normal(size=12), rng.normal(size=12)
    forces = rng.normal(size=(4, 3))
    forces[2] = 0.0  # a foot in the air
    quaternion, omega_WB = rng.normal(size=4), rng.normal(size=3)
    bias = np.array([0.01, -0.02, 0.03])
    out = measurement_vector(q, v, forces, geometry.offsets, quaternion, omega_WB,
                             np.zeros(39), bias)
    x, J = leg_kinematics(q, geometry.offsets)
    R_WB = trunk_rotation(quaternion)
    expected = {"q": q, "v": v, "F_meas": forces.ravel(), "x_foot_sensor": x.ravel(),
                "xdot_foot_sensor": np.einsum("lij,lj->li", J, v.reshape(4, 3)).ravel(),
                "tau_contact": np.einsum("lij,li->lj", J, forces @ R_WB).ravel(),
                "omega_B": R_WB.T @ omega_WB + bias}
    start = 0
    for name, size in MEASUREMENTS:
        np.testing.assert_allclose(out[start:start + size], expected[name], rtol=0,
                                   atol=1e-12, err_msg=name)
        start += size
    assert start == len(out)
