"""The robot description against docs/design.md ("The robot") and the kinematics module."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from conftest import plant_foot_in_hip
from quad_drake.control.kinematics import (
    JACOBIAN_TABLES, POSITION_TABLES, foot_jacobian, foot_position, inverse_kinematics,
    kinematic_regressor, leg_gravity_torque, leg_lengths, link_vectors)
from quad_drake.conventions import (
    FOOT_RADIUS, JOINT_NAMES, LEG_NAMES, LEG_SIDES, P_BH, REDUCED_COLUMNS, STANCE_HEIGHT,
    stance_joint_positions)
from quad_drake.leg_chain import leg_kinematics
from quad_drake.control.nominal_model import NominalModel
from quad_drake.plant.model import add_quadruped

TRUNK_BODY = "trunk"  # the paper robot's

PAPER_LINKS = {  # mass (kg), length (m) of the paper's Sec. V
    "hip": (0.45, 0.4), "thigh": (1.74, 1.0), "shank": (1.3, 1.0)}
TRUE_THETA = np.tile([0.4, 1.0, 1.0], (4, 1))


def build(weld_trunk=False):
    builder = DiagramBuilder()
    handles = add_quadruped(builder, weld_trunk=weld_trunk)
    return handles, handles.plant.CreateDefaultContext()


def central_moments(plant, body_name):
    """Moments of inertia about the body's CoM, in the body frame (kg·m²)."""
    M_BBo = plant.GetBodyByName(body_name).default_spatial_inertia()
    return M_BBo.Shift(M_BBo.get_com()).CalcRotationalInertia().get_moments()


def test_model_parses_without_warnings(drake_warnings):
    build()
    assert [r.getMessage() for r in drake_warnings.records] == []


def test_masses_inertias_and_actuators_match_the_paper():
    handles, _ = build()
    plant = handles.plant
    for leg in LEG_NAMES:
        for link, (mass, _) in PAPER_LINKS.items():
            assert plant.GetBodyByName(f"{leg}_{link}").default_mass() == mass
        # The paper's I2zz, I2xx (link 2) and I3zz, I3xx (link 3), with the
        # pitch axis (our y) as the paper's z; see models/README.md.
        np.testing.assert_allclose(
            central_moments(plant, f"{leg}_thigh"), [0.735, 0.735, 0.435])
        np.testing.assert_allclose(
            central_moments(plant, f"{leg}_shank"), [0.549, 0.549, 0.325])
        np.testing.assert_allclose(
            central_moments(plant, f"{leg}_hip"), [0.018, 0.018, 0.018])
    total = sum(plant.GetBodyByName(name).default_mass()
                for name in [TRUNK_BODY] + [f"{leg}_{link}" for leg in LEG_NAMES
                                             for link in PAPER_LINKS])
    assert total == pytest.approx(29.96, abs=1e-12)
    names = [plant.get_joint_actuator(i).joint().name()
             for i in plant.GetJointActuatorIndices()]
    assert names == list(JOINT_NAMES)
    assert all(plant.get_joint_actuator(i).effort_limit() == 500.0
               for i in plant.GetJointActuatorIndices())


def test_link_lengths_match_the_paper():
    handles, context = build()
    plant = handles.plant
    plant.SetPositions(context, handles.instance,
                       np.r_[1, 0, 0, 0, 0, 0, 1.0, np.zeros(12)])
    for leg, p_BH in zip(LEG_NAMES, P_BH):
        hip = plant.GetFrameByName(f"{leg}_hip_frame")
        knee = plant.GetJointByName(f"{leg}_knee").frame_on_parent()
        pitch = plant.GetJointByName(f"{leg}_hip_pitch").frame_on_parent()
        foot = plant.GetFrameByName(f"{leg}_foot")
        trunk = plant.GetBodyByName(TRUNK_BODY).body_frame()
        np.testing.assert_allclose(
            plant.CalcPointsPositions(context, hip, [0, 0, 0], trunk).ravel(), p_BH)
        p_HP = plant.CalcPointsPositions(context, pitch, [0, 0, 0], hip).ravel()
        p_HK = plant.CalcPointsPositions(context, knee, [0, 0, 0], hip).ravel()
        p_HF = plant.CalcPointsPositions(context, foot, [0, 0, 0], hip).ravel()
        assert np.linalg.norm(p_HP) == pytest.approx(0.4)
        assert np.linalg.norm(p_HK - p_HP) == pytest.approx(1.0)
        assert np.linalg.norm(p_HF - p_HK) == pytest.approx(1.0)


def test_stance_puts_the_trunk_at_one_meter_with_four_feet_on_the_ground():
    handles, context = build()
    plant = handles.plant
    trunk = plant.GetBodyByName(TRUNK_BODY)
    assert plant.EvalBodyPoseInWorld(context, trunk).translation() == \
        pytest.approx([0, 0, STANCE_HEIGHT], abs=1e-12)
    for leg, p_BH in zip(LEG_NAMES, P_BH):
        p_WF = plant.CalcPointsPositions(
            context, plant.GetFrameByName(f"{leg}_foot"), [0, 0, 0],
            plant.world_frame()).ravel()
        # Straight below the hip-link end, touching the ground.
        np.testing.assert_allclose(
            p_WF, [p_BH[0], p_BH[1] + 0.4 * np.sign(p_BH[1]), FOOT_RADIUS],
            atol=1e-12)
    q = stance_joint_positions().reshape(4, 3)
    # docs/design.md: thigh ≈ 60° from vertical, knee ≈ 120°.
    np.testing.assert_allclose(np.degrees(np.abs(q[:, 1])), 60.99, atol=0.01)
    np.testing.assert_allclose(np.degrees(np.abs(q[:, 2])), 121.98, atol=0.01)


@pytest.mark.parametrize("seed", range(3))
def test_kinematics_module_matches_the_plant(seed):
    handles, context = build()
    plant = handles.plant
    rng = np.random.default_rng(seed)
    q = stance_joint_positions() + rng.uniform(-0.5, 0.5, 12)
    qdot = rng.normal(size=12)
    plant.SetPositions(context, handles.instance,
                       np.r_[1, 0, 0, 0, 0, 0, 1.0, q])
    plant.SetVelocities(context, handles.instance, np.r_[np.zeros(6), qdot])
    x = foot_position(q.reshape(4, 3), TRUE_THETA)
    J = foot_jacobian(q.reshape(4, 3), TRUE_THETA)
    Z = kinematic_regressor(q.reshape(4, 3), qdot.reshape(4, 3))
    for i, leg in enumerate(LEG_NAMES):
        p_HF, J_full = plant_foot_in_hip(plant, context, leg)
        np.testing.assert_allclose(x[i], p_HF, atol=1e-12)
        np.testing.assert_allclose(
            J[i], J_full[:, handles.v_index[3 * i:3 * i + 3]], atol=1e-12)
        # Property IV.1: ẋ = J q̇ = Z θ.
        np.testing.assert_allclose(Z[i] @ TRUE_THETA[i], J[i] @ qdot[3 * i:3 * i + 3],
                                   atol=1e-12)


def _widened_theta(rng):
    """A random θ of the widened class (4, 6): offsets of either sign."""
    return np.column_stack([rng.uniform(0.0, 0.15, 4), rng.uniform(-0.1, 0.1, 4),
                            rng.uniform(-0.1, 0.1, 4), rng.uniform(0.2, 0.4, 4),
                            rng.uniform(-0.1, 0.1, 4), rng.uniform(0.2, 0.4, 4)])


@pytest.mark.parametrize("seed", range(3))
def test_the_widened_kinematics_is_the_leg_chain_of_its_offsets(seed):
    # A(q) θ, J and Z of the six columns against the closed-form chain of
    # the vectors θ stands for (``leg_chain.leg_kinematics``, held to Drake
    # for the published robots in test_robot_description.py).
    rng = np.random.default_rng(seed)
    theta = _widened_theta(rng)
    q, qdot = rng.uniform(-np.pi, np.pi, (4, 3)), rng.normal(size=(4, 3))
    offsets = np.concatenate([np.zeros((4, 1, 3)), link_vectors(theta, LEG_SIDES)], axis=1)
    x_chain, J_chain = leg_kinematics(q.ravel(), offsets)
    np.testing.assert_allclose(foot_position(q, theta), x_chain, rtol=0, atol=1e-15)
    np.testing.assert_allclose(foot_jacobian(q, theta), J_chain, rtol=0, atol=1e-15)
    Z = kinematic_regressor(q, qdot, width=6)
    np.testing.assert_allclose(np.einsum("lij,lj->li", Z, theta),
                               np.einsum("lij,lj->li", J_chain, qdot), rtol=0, atol=1e-14)


def test_the_paper_theta_is_three_columns_of_the_widened_one():
    # The reduced tables are the widened tables' columns (w, L2, L3): a
    # robot without p1z, p2x, p3x computes exactly what it did.
    for tables in (POSITION_TABLES, JACOBIAN_TABLES):
        widened = tables[6].reshape(15, -1, 6)
        np.testing.assert_array_equal(tables[3].reshape(15, -1, 3),
                                      widened[:, :, list(REDUCED_COLUMNS)])
    rng = np.random.default_rng(3)
    theta = np.tile([0.4, 1.0, 1.0], (4, 1))
    full = np.zeros((4, 6))
    full[:, list(REDUCED_COLUMNS)] = theta
    q = rng.uniform(-np.pi, np.pi, (4, 3))
    np.testing.assert_allclose(foot_position(q, full), foot_position(q, theta), atol=1e-15)
    np.testing.assert_array_equal(leg_lengths(theta), theta[:, 1:])


@pytest.mark.parametrize("knee", [1.0, -1.0])
def test_the_widened_inverse_kinematics_returns_the_pose_on_its_knees_side(knee):
    rng = np.random.default_rng(5)
    theta = _widened_theta(rng)
    vectors = link_vectors(theta, LEG_SIDES)
    p2, p3 = vectors[:, 1, ::2], vectors[:, 2, ::2]
    # φ: p3's angle from p2's direction; the knee behind the pitch–foot
    # line (knee +1) for q3 < φ.
    phi = np.arctan2(p2[:, 0] * p3[:, 1] - p2[:, 1] * p3[:, 0], (p2 * p3).sum(axis=1))
    checked = 0
    while checked < 200:
        q = np.column_stack([rng.uniform(-0.5, 0.5, 4), rng.uniform(-1.0, 1.0, 4),
                             phi - knee * rng.uniform(0.2, 2.5, 4)])
        x = foot_position(q, theta)
        # The working range: the foot below the ab/ad axis in the leg's
        # plane (R_x(q1)ᵀ x has z < 0); above it is the other q1.
        below = -np.sin(q[:, 0]) * x[:, 1] + np.cos(q[:, 0]) * x[:, 2] < 0
        knees = np.full(4, knee)
        np.testing.assert_allclose(inverse_kinematics(x, theta, LEG_SIDES, knees)[below],
                                   q[below], rtol=0, atol=1e-9)
        checked += below.sum()


def test_leg_gravity_torque_matches_the_plant_on_the_welded_rig():
    handles, context = build(weld_trunk=True)
    plant = handles.plant
    q = stance_joint_positions() + np.random.default_rng(7).uniform(-0.4, 0.4, 12)
    plant.SetPositions(context, q)
    tau_g = plant.CalcGravityGeneralizedForces(context)[handles.v_index]
    weights, off_axis = NominalModel().resolve().gravity_weights()
    ours = leg_gravity_torque(q.reshape(4, 3), TRUE_THETA, weights, off_axis=off_axis)
    np.testing.assert_allclose(ours.ravel(), tau_g, atol=1e-10)


def _segment_distance(a0, a1, b0, b1, samples=401):
    """Smallest distance between segments a0a1 and b0b1 (m), sampled
    every ≤ 2.5 mm along 1 m links: at most 1.8 mm above the exact one."""
    s = np.linspace(0.0, 1.0, samples)[:, None]
    a, b = a0 + s * (a1 - a0), b0 + s * (b1 - b0)
    return np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(-1)).min()


def leg_segments(plant, context):
    """Per leg, the points hip joint, hip-link end, knee, foot in the world."""
    frames = ("hip_frame", "thigh", "shank", "foot")
    return [np.array([plant.CalcPointsPositions(
        context, plant.GetFrameByName(f"{leg}_{f}"), [0, 0, 0],
        plant.world_frame()).ravel() for f in frames]) for leg in LEG_NAMES]


def smallest_distance_between_legs(plant, context):
    legs = leg_segments(plant, context)
    return min(_segment_distance(p[k], p[k + 1], r[j], r[j + 1])
               for i, p in enumerate(legs) for r in legs[i + 1:]
               for k in range(3) for j in range(3))


def test_in_the_stance_no_link_comes_within_10cm_of_another_legs():
    handles, context = build()
    assert smallest_distance_between_legs(handles.plant, context) > 0.1 + 0.002
    # The check sees crossing legs: bent toward each other, the knees of a
    # side pass each other and the links touch.
    plant = handles.plant
    q = plant.GetPositions(context)
    crossed = stance_joint_positions().reshape(4, 3) * [1.0, -1.0, -1.0]
    q[handles.q_index] = crossed.ravel()
    plant.SetPositions(context, q)
    assert smallest_distance_between_legs(plant, context) < 0.05


def test_joint_pd_gains_arm_drakes_pd_on_every_actuator_and_hold_the_stance():
    from pydrake.systems.analysis import Simulator
    from quad_drake.conventions import NUM_JOINTS

    builder = DiagramBuilder()
    handles = add_quadruped(builder, joint_pd_gains=(3000.0, 100.0))
    plant = handles.plant
    gains = [plant.get_joint_actuator(index).get_controller_gains()
             for index in plant.GetJointActuatorIndices(handles.instance)]
    assert len(gains) == NUM_JOINTS and all((g.p, g.d) == (3000.0, 100.0) for g in gains)
    # Without feed-forward the PD alone holds the legs near the stance
    # (unarmed, the legs fold and the trunk drops onto the ground).
    builder.ExportInput(plant.get_actuation_input_port(), "u")
    builder.ExportInput(plant.get_desired_state_input_port(handles.instance), "x_d")
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    diagram.get_input_port(0).FixValue(context, np.zeros(NUM_JOINTS))
    diagram.get_input_port(1).FixValue(context, np.concatenate(
        [stance_joint_positions(), np.zeros(NUM_JOINTS)]))
    simulator.AdvanceTo(1.0)
    plant_context = plant.GetMyContextFromRoot(context)
    assert abs(plant.GetPositions(plant_context)[6] - 1.0) < 0.05
    assert plant.get_contact_results_output_port().Eval(plant_context).num_point_pair_contacts() == 4
