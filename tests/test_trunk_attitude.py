"""The trunk's designed attitude (level or parallel to the terrain) and the
belief's rotations of world-frame quantities into the trunk frame, by the
design or by the IMU's estimate."""

import math

import numpy as np
import pytest
from pydrake.math import RollPitchYaw

from conftest import named_scenario
from quad_drake.control.computed_torque import ComputedTorqueController
from quad_drake.control.kinematics import joint_statics
from quad_drake.control.pd_gravity import JointPdGravityController
from quad_drake.conventions import rpy_of_rotation, tilt_rotation
from quad_drake.forces.frames import FeetForcesToTrunk
from quad_drake.forces.optimizer import initial_wrench_problem, stance_wrench_context
from quad_drake.forces.wrench import DesiredWrench
from quad_drake.scenario import ScenarioError
from quad_drake.simulation import simulate
from quad_drake.station import build_diagram, build_station
from quad_drake.terrain import Flat, Slope, Steps, contact_frame, designed_attitude

PARALLEL = "{trunk_attitude: terrain, attitude_source: imu, terrain: %s}"


@pytest.mark.parametrize("rpy", [(0.0, 0.0, 0.0), (0.3, -0.2, 0.0), (-0.1, 0.4, 0.0)])
def test_the_tilt_is_drakes_roll_pitch_yaw_without_yaw(rpy):
    R = RollPitchYaw(rpy).ToRotationMatrix().matrix()
    np.testing.assert_allclose(tilt_rotation(rpy), R, atol=1e-15)
    np.testing.assert_allclose(rpy_of_rotation(R), rpy, atol=1e-14)
    # Yaw is dropped: the belief keeps heading 0.
    np.testing.assert_allclose(tilt_rotation(np.add(rpy, [0.0, 0.0, 0.7])), R, atol=1e-15)


def test_the_design_is_level_except_parallel_to_a_slope():
    for terrain in (Flat(), Steps(), Slope(15.0, 30.0)):
        np.testing.assert_array_equal(designed_attitude(terrain, "level"), np.eye(3))
    np.testing.assert_array_equal(designed_attitude(Steps(), "terrain"), np.eye(3))
    slope = Slope(15.0, 30.0)
    R = designed_attitude(slope, "terrain")
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(R[:, 2], slope.normal_at(np.zeros(2)), atol=1e-15)
    # Yaw 0, as the belief's IMU attitude takes it: the trunk's x heads
    # along the world x.
    np.testing.assert_allclose(rpy_of_rotation(R)[2], 0.0, atol=1e-15)
    np.testing.assert_allclose(tilt_rotation(rpy_of_rotation(R)), R, atol=1e-15)
    # Along the fall line (heading 0) it is the slope's contact frame.
    along = Slope(15.0, 0.0)
    np.testing.assert_allclose(designed_attitude(along, "terrain"),
                               contact_frame(along, np.zeros(2)), atol=1e-15)
    with pytest.raises(ValueError, match="trunk_attitude: expected one of level, terrain"):
        designed_attitude(slope, "tilted")


@pytest.mark.parametrize("text, message", [
    ("{trunk_attitude: parallel}", "trunk_attitude: expected one of level, terrain"),
    ("{attitude_source: gyro}", "attitude_source: expected one of design, imu"),
])
def test_an_unusable_attitude_is_named(text, message):
    with pytest.raises(ScenarioError, match=message):
        named_scenario("slope_stand", text)


def test_the_parallel_crawl_plans_the_flat_walk_in_the_slopes_frame():
    # In the slope's frame the plane is flat ground: the feet relative to the
    # hips are the flat crawl's but for the trunk's shift, which moves the
    # CoM's projection along the leaning gravity inside the support.
    parallel = named_scenario("crawl_slope_parallel")
    plan = parallel.motion.make_motion(parallel.belief(), parallel.plant_step()).plan
    R_WP = parallel.belief().R_WB_design()
    start = plan.sample(0.0)
    np.testing.assert_allclose(start.p_WB, parallel.belief().stance_p_WB(), atol=1e-12)
    np.testing.assert_allclose(start.x.reshape(4, 3), parallel.belief().stance_feet_H(),
                               atol=1e-12)
    # The planned trunk walks up the slope along its own x at its height
    # over the plane.
    for t in (0.5 * plan.end_time, plan.end_time):
        sample = plan.sample(t)
        p_P, v_P = R_WP.T @ sample.p_WB, R_WP.T @ sample.v_WB
        assert p_P[2] == pytest.approx(parallel.belief().stance_height, abs=1e-9)
        assert abs(v_P[2]) < 1e-9
    assert p_P[:2] == pytest.approx([plan.distance, 0.0], abs=1e-9)
    # Each swing's support triangle holds the CoM's projection along gravity,
    # in the world, by the stability margin.
    from quad_drake.statics import support_margin
    for step in plan.steps[::3]:
        t = 0.5 * (step.lift_off + step.touchdown)
        feet, _, _, contact = plan.feet_P(t)
        p_WF = feet @ R_WP.T
        p_B = R_WP @ plan.trunk_P(t)[0]
        com_B = R_WP @ plan._com(plan._leg_joint_angles(
            (feet - plan.trunk_P(t)[0] - plan._p_BH)[None],
            plan._nominal.stance_joint_positions()[None])[0])
        com_W = p_B + com_B
        # Down along gravity onto each foot's height: the horizontal position.
        margin = support_margin(p_WF[contact > 0.5][:, :2], com_W[:2])
        assert margin > parallel.motion.stability_margin - 0.01, step


@pytest.mark.parametrize("robot, terrain", [
    ("paper", "!Slope {angle_deg: 15.0}"), ("paper", "!Slope {angle_deg: 12.0, heading_deg: 60.0}"),
    ("a1", "!Slope {angle_deg: 15.0, heading_deg: 90.0}")])
def test_a_parallel_stance_starts_on_the_slope_in_the_slopes_own_frame(robot, terrain):
    scenario = named_scenario("paper", "{robot: {model: %s}, %s" % (robot, PARALLEL[1:] % terrain))
    station = build_station(scenario)
    context = station.CreateDefaultContext()
    truth = scenario.terrain
    n = truth.normal_at(np.zeros(2))
    p_WF = station.GetOutputPort("p_WF").Eval(context).reshape(4, 3)
    for foot, radius in zip(p_WF, scenario.description().foot_radii):
        depth = (foot[2] - truth.height_at(foot[:2])) * n[2]
        assert depth == pytest.approx(radius, abs=1e-9)
    R_WB = RollPitchYaw(station.GetOutputPort("rpy_WB").Eval(context)).ToRotationMatrix().matrix()
    np.testing.assert_allclose(R_WB, designed_attitude(truth, "terrain"), atol=1e-12)
    # The stance height is measured along the normal, and in the trunk frame
    # the stance is the flat one: every foot straight below its hip.
    p_WB = station.GetOutputPort("p_WB").Eval(context)
    assert np.dot(p_WB, n) == pytest.approx(scenario.description().stance_height, abs=1e-12)
    x_foot = station.GetOutputPort("x_foot_true").Eval(context).reshape(4, 3)
    flat = named_scenario("paper", "{robot: {model: %s}}" % robot)
    np.testing.assert_allclose(x_foot, flat.belief().stance_feet_H(), atol=1e-9)


def test_a_level_belief_builds_no_rotation_and_reads_no_attitude():
    for name, text in (("paper", "{}"), ("slope_stand", "{}"), ("crawl_steps", "{trunk_attitude: terrain}")):
        built = build_diagram(named_scenario(name, text))
        names = {system.get_name() for system in built.diagram.GetSystems()}
        assert not names & {"F_des_to_trunk", "F_meas_to_trunk"}, name
        wrench = built.diagram.GetSubsystemByName("desired_wrench")
        assert not wrench.HasInputPort("rpy_WB_est"), name


def test_the_imu_source_reads_the_estimate_never_the_truth():
    built = build_diagram(named_scenario("slope_stand_parallel"))
    connections = {
        (sink.get_name(), sink.get_input_port(i).get_name()):
            (source.get_name(), source.get_output_port(j).get_name())
        for (sink, i), (source, j) in built.diagram.connection_map().items()}
    readers = [sink for sink, port in connections if port == "rpy_WB_est"]
    assert {"desired_wrench", "F_des_to_trunk", "F_meas_to_trunk"} <= set(readers)
    for name in readers:
        assert connections[(name, "rpy_WB_est")] == ("trunk_estimator", "rpy_WB_est"), name


def test_the_feet_forces_reach_the_trunk_frame_through_the_estimate():
    scenario = named_scenario("slope_stand_parallel")
    belief = scenario.belief()
    R_WC = belief.contact_frames()
    system = FeetForcesToTrunk(belief, R_WC)
    context = system.CreateDefaultContext()
    rpy = np.array([0.05, -0.25, 0.3])
    F_C = np.arange(12, dtype=float) - 4.0
    system.F_input.FixValue(context, F_C)
    system.GetInputPort("rpy_WB_est").FixValue(context, rpy)
    R_WB = tilt_rotation(rpy)
    expected = [R_WB.T @ R_WC[leg] @ F_C[3 * leg:3 * leg + 3] for leg in range(4)]
    np.testing.assert_allclose(system.F_B_output.Eval(context), np.ravel(expected), atol=1e-12)


def test_the_parallel_wrench_has_the_true_feet_turned_by_the_trunk():
    # Exact lengths: the belief's lever arms, turned into the world by the
    # designed attitude, span the plant's feet as they stand on the slope.
    scenario = named_scenario("slope_stand_parallel", "{kinematic_error: [0.0, 0.0, 0.0]}")
    belief = scenario.belief()
    R_WB = belief.R_WB_design()
    wrench = DesiredWrench(belief, scenario.push().p_BQ)
    context = stance_wrench_context(wrench, belief)
    # At the designed attitude, as the estimate reads it.
    np.testing.assert_allclose(wrench.GetInputPort("rpy_WB_est").Eval(context),
                               rpy_of_rotation(R_WB), atol=1e-15)
    p_CF = wrench.p_CF_output.Eval(context).reshape(4, 3)
    station = build_station(scenario)
    p_WF = station.GetOutputPort("p_WF").Eval(station.CreateDefaultContext()).reshape(4, 3)
    np.testing.assert_allclose(p_CF - p_CF[0], p_WF - p_WF[0], atol=1e-9)
    # The start's problem is the one the wrench gives: the weight in the world.
    problem = initial_wrench_problem(scenario.force_optimizer, belief, np.zeros(3),
                                     scenario.push().p_BQ)
    np.testing.assert_allclose(wrench.G_output.Eval(context).reshape(6, 12), problem.G, atol=1e-12)
    weight = belief.total_mass() * belief.gravity
    np.testing.assert_allclose(problem.W, [0.0, 0.0, weight, 0.0, 0.0, 0.0], atol=1e-9)


def test_gravity_reaches_the_hip_frames_through_the_estimate():
    scenario = named_scenario("slope_stand_parallel", "{controller: !PdGravity {}}")
    belief = scenario.belief()
    theta = belief.believed_lengths(scenario.kinematic_error)
    controller = JointPdGravityController(belief, theta)
    context = controller.CreateDefaultContext()
    q = belief.stance_joint_positions()
    controller.GetInputPort("q").FixValue(context, q)
    controller.GetInputPort("v").FixValue(context, np.zeros(12))
    controller.GetInputPort("F_des").FixValue(context, np.zeros(12))
    x_d = belief.stance_feet_H().ravel()
    controller.GetInputPort("x_des").FixValue(context, np.concatenate([x_d, np.zeros(24)]))
    rpy = np.array([0.1, -math.radians(15.0), 0.0])
    controller.GetInputPort("rpy_WB_est").FixValue(context, rpy)
    q_d, _ = controller.joint_targets(np.concatenate([x_d, np.zeros(24)]))
    weights, off_axis = belief.gravity_weights()
    g_B = tilt_rotation(rpy).T @ np.array([0.0, 0.0, -belief.gravity])
    feed_forward = joint_statics(q.reshape(4, 3), theta, weights, g_B,
                                 np.zeros((4, 3)), off_axis=off_axis).ravel()
    gains = controller._gains
    np.testing.assert_allclose(controller.tau_output.Eval(context),
                               gains.kp * (q_d - q) + feed_forward, atol=1e-9)
    # The level trunk's gravity differs: the test would see a lost rotation.
    level = joint_statics(q.reshape(4, 3), theta, weights,
                          np.array([0.0, 0.0, -belief.gravity]), np.zeros((4, 3)),
                          off_axis=off_axis).ravel()
    assert np.abs(level - feed_forward).max() > 0.1


def test_computed_torque_takes_gravity_as_its_model_would_under_the_tilt():
    # The model's gravity is the level trunk's; the correction must give
    # the inverse dynamics of a model whose gravity is R_WBᵀ g.
    parallel = named_scenario("slope_stand_parallel").belief()
    level = named_scenario("paper").belief()
    theta = parallel.theta()
    rpy = np.array([0.1, -math.radians(15.0), 0.0])
    tilted = ComputedTorqueController(parallel, theta)
    reference = ComputedTorqueController(level, theta)
    reference._plant.mutable_gravity_field().set_gravity_vector(
        tilt_rotation(rpy).T @ [0.0, 0.0, -level.gravity])
    rng = np.random.default_rng(3)
    inputs = {"q": level.stance_joint_positions() + 0.1 * rng.standard_normal(12),
              "v": rng.standard_normal(12), "F_des": 20.0 * rng.standard_normal(12),
              "x_foot": level.stance_feet_H().ravel(), "xdot_foot": np.zeros(12),
              "x_des": np.concatenate([level.stance_feet_H().ravel(), np.zeros(24)])}
    taus = []
    for system in (tilted, reference):
        context = system.CreateDefaultContext()
        for name, value in inputs.items():
            system.GetInputPort(name).FixValue(context, value)
        if system.HasInputPort("rpy_WB_est"):
            system.GetInputPort("rpy_WB_est").FixValue(context, rpy)
        taus.append(system.tau_output.Eval(context))
    np.testing.assert_allclose(taus[0], taus[1], atol=1e-9)


def test_the_push_observer_estimates_the_push_under_the_parallel_trunk():
    # Its lever arms and momentum turned into the world: the estimate is as
    # good as on the level trunk (5.3 N and 2.3 N·m RMS, the 1 Hz push's lag
    # through the observer's 12 1/s bandwidth), with no bias of the weight.
    result = simulate(named_scenario("slope_stand_parallel",
                                     "{duration: 3.0, push_knowledge: estimated}"))
    assert result.status == "completed"
    late = result.logs["t"] > 1.0
    error = result.logs["w_ext_error"][late]
    rms = np.sqrt(np.mean(error ** 2, axis=0))
    assert rms[0] < 7.0 and np.all(rms[1:3] < 0.5)
    assert rms[4] < 3.0 and rms[3] < 0.5 and rms[5] < 0.5


def test_the_oracle_row_gives_every_reader_of_the_estimate_the_truth():
    built = build_diagram(named_scenario("slope_stand_parallel", "{trunk_state_source: truth}"))
    for (sink, i), (source, j) in built.diagram.connection_map().items():
        if sink.get_input_port(i).get_name() == "rpy_WB_est":
            assert (source.get_name(), source.get_output_port(j).get_name()) == (
                "station", "rpy_WB"), sink.get_name()
