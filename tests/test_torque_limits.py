"""The actuators' effort limits as rows of the force problem: the reference
QP, the network (22) through its ports, the resistible-wrench fallback and
the closed loop on the A1."""

import numpy as np
import pytest

from conftest import named_scenario
from quad_drake.control.nominal_model import NominalModel
from quad_drake.forces.distribution import (
    ForceDistributionProblem, NotResistibleError, solve_reference)
from quad_drake.forces.feasibility import ResistibleWrench
from quad_drake.forces.network import ForceOptimizerConfig, NeuralForceOptimizer
from quad_drake.forces.torque_limits import LegStatics, TorqueLimits
from quad_drake.robot.config import Robot
from quad_drake.robot.description import described
from quad_drake.simulation import simulate
from quad_drake.statics import grasp_matrix

A1 = NominalModel().resolve(described(Robot(model="a1")))
FEET = np.arange(4)
# The A1's stance: its believed statics at the stance joint angles.
STATICS = LegStatics(A1).statics(A1.stance_joint_positions(), np.tile(A1.theta()[0], 4))
P_CF = A1.p_BH() + A1.stance_feet_H() - [0.0, 0.0, A1.foot_radius]
G = grasp_matrix(P_CF - P_CF.mean(axis=0))
WEIGHT = np.array([0.0, 0.0, A1.total_mass() * A1.gravity, 0.0, 0.0, 0.0])
# A wrench that leans on the front-left foot.
LEANING = np.array([0.0, 0.0, 122.0, 6.0, -8.0, 0.0])


def joint_torques(F, statics=STATICS):
    """u = −τ_g − Ĵᵀ f per foot (N·m, (4, 3))."""
    s = statics.reshape(4, 12)
    J, tau_g = s[:, :9].reshape(4, 3, 3), s[:, 9:]
    return -tau_g - np.einsum("lij,li->lj", J, F.reshape(4, 3))


def limits_of(knee, other=33.5):
    limits = np.full((4, 3), other)
    limits[:, 2] = knee
    return TorqueLimits(limits=limits, joints=np.ones((4, 3), dtype=bool))


def fallback_at(W, torque_limits=None):
    """A ResistibleWrench (with ``torque_limits``' rows) and its context at
    the A1's stance with every foot down and the wrench ``W``."""
    resistible = ResistibleWrench(torque_limits=torque_limits)
    context = resistible.CreateDefaultContext()
    resistible.W_input.FixValue(context, W)
    resistible.G_input.FixValue(context, G.ravel())
    resistible.load_input.FixValue(context, np.ones(4))
    if torque_limits is not None:
        resistible.leg_statics_input.FixValue(context, STATICS)
    return resistible, context


def problem(W, torque_limits=None, **fields):
    rows = None if torque_limits is None else torque_limits.rows(STATICS, FEET)
    return ForceDistributionProblem(G=G, W=W, mu=0.6, extra_rows=rows, **fields)


def test_leg_statics_are_the_belief_s_jacobian_and_gravity_torque():
    from quad_drake.control.kinematics import foot_jacobian, leg_gravity_torque
    q = A1.stance_joint_positions().reshape(4, 3)
    weights, off_axis = A1.gravity_weights()
    s = STATICS.reshape(4, 12)
    np.testing.assert_allclose(s[:, :9].reshape(4, 3, 3), foot_jacobian(q, A1.theta()),
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(s[:, 9:], leg_gravity_torque(q, A1.theta(), weights,
                                                           off_axis=off_axis), atol=1e-15)


def test_rows_bind_only_where_the_limits_are_reached():
    F_free = solve_reference(problem(WEIGHT))
    # The A1's 33.5 N·m are far from what its stance needs: nothing changes.
    np.testing.assert_allclose(solve_reference(problem(WEIGHT, limits_of(33.5))), F_free,
                               atol=1e-6)
    # Knees limited below what the free optimum asks of the leaning wrench:
    # the load moves to the other feet, the worst knee held at its limit.
    u_free = joint_torques(solve_reference(problem(LEANING)))
    knee = 0.9 * np.abs(u_free[:, 2]).max()
    F = solve_reference(problem(LEANING, limits_of(knee)))
    np.testing.assert_allclose(G @ F, LEANING, atol=1e-6)
    assert np.all(np.abs(joint_torques(F)) <= limits_of(knee).limits + 1e-6)
    assert np.abs(joint_torques(F)[:, 2]).max() == pytest.approx(knee, rel=1e-4)


def test_limits_below_the_weight_s_are_not_resistible_and_say_why():
    with pytest.raises(NotResistibleError, match="torque limits"):
        solve_reference(problem(WEIGHT, limits_of(1.0, 1.0)))


def test_a_limit_the_leg_s_own_weight_exceeds_keeps_zero_force_admissible():
    # Limits below the legs' own gravity torques (1e-3 N·m): no force can
    # meet them, and the rows then ask only for no more torque than f = 0.
    tiny = limits_of(1e-3, 1e-3)
    A, c, _ = tiny.rows(STATICS, FEET)
    assert np.all(c >= 0.0) and np.any(c == 0.0)
    resistible, context = fallback_at(WEIGHT, tiny)
    assert resistible.feasible_output.Eval(context)[0] == 0.0
    assert np.all(np.isfinite(resistible.W_output.Eval(context)))


def test_only_rows_that_can_bind_are_kept():
    config = ForceOptimizerConfig()
    # The paper robot's 500 N·m cannot be reached with the paper's bounds.
    assert config.torque_rows(NominalModel().resolve()) is None
    rows = config.torque_rows(A1)
    assert rows.joints.all()
    np.testing.assert_allclose(rows.limits, 0.8 * 33.5)
    # Without bounds any force may be asked: every joint's rows stay.
    assert ForceOptimizerConfig(paper_bounds=False).torque_rows(
        NominalModel().resolve()).joints.all()
    assert ForceOptimizerConfig(torque_limits=False).torque_rows(A1) is None
    with pytest.raises(ValueError, match="torque_reserve"):
        ForceOptimizerConfig(torque_reserve=1.0).validate()


def network_at(torque_limits, W, duration=0.1):
    """The network with ``torque_limits`` run alone on (W, G, STATICS) for
    ``duration`` s from rest; returns (network, context)."""
    from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
    from quad_drake.forces.network import default_simulator_config
    network = NeuralForceOptimizer(mu=0.6, gain=5000.0, torque_limits=torque_limits)
    simulator = Simulator(network)
    context = simulator.get_mutable_context()
    network.W_input.FixValue(context, W)
    network.G_input.FixValue(context, G.ravel())
    network.load_input.FixValue(context, np.ones(4))
    network.leg_statics_input.FixValue(context, STATICS)
    ApplySimulatorConfig(default_simulator_config(), simulator)
    simulator.AdvanceTo(duration)
    return network, context


def test_the_network_converges_to_the_qp_with_torque_rows():
    u_free = joint_torques(solve_reference(problem(LEANING)))
    limits = limits_of(0.9 * np.abs(u_free[:, 2]).max())
    network, context = network_at(limits, LEANING)
    F_qp = solve_reference(problem(LEANING, limits))
    np.testing.assert_allclose(network.network_forces(context), F_qp, atol=1e-4)
    F_des = network.F_des_output.Eval(context)
    np.testing.assert_allclose(F_des, F_qp, atol=1e-4)


def test_f_des_is_scaled_into_the_torque_rows_during_a_transient():
    limits = limits_of(1.5)
    network, context = network_at(limits, WEIGHT, duration=0.0)
    # A transient state: the weight shared equally, more knee torque than allowed.
    F = np.tile([0.0, 0.0, WEIGHT[2] / 4.0], 4)
    assert np.abs(joint_torques(F)[:, 2]).min() > 1.5
    x = context.get_continuous_state_vector().CopyToVector()
    x[:12] = F
    context.SetContinuousState(x)
    F_des = network.F_des_output.Eval(context)
    u = joint_torques(F_des)
    assert np.all(np.abs(u) <= limits.limits + 1e-9)
    # Scaled toward zero along each foot's own direction, the friction kept.
    for f, f_des in zip(F.reshape(4, 3), F_des.reshape(4, 3)):
        assert 0.0 < f_des[2] < f[2] and np.allclose(f_des[:2], 0.0)


def test_the_fallback_replaces_a_wrench_the_torque_limits_cannot_resist():
    limits = limits_of(1.5)
    resistible, context = fallback_at(WEIGHT, limits)
    assert resistible.feasible_output.Eval(context)[0] == 0.0
    W = resistible.W_output.Eval(context)
    # What replaces it is resistible within the limits, and below the weight.
    F = solve_reference(problem(W, limits))
    assert np.all(np.abs(joint_torques(F)) <= limits.limits + 1e-6)
    assert 0.0 < W[2] < WEIGHT[2]
    # Without the rows the weight passes.
    unlimited, context = fallback_at(WEIGHT)
    assert unlimited.feasible_output.Eval(context)[0] == 1.0


def test_in_closed_loop_the_feet_ask_no_more_than_the_believed_limits():
    # The A1 believed to have 6.3 N·m actuators (its own 33.5 N·m stay the
    # truth): 5.04 N·m after the reserve, below what its rear knees hold at
    # the unlimited optimum with θ̂ 10 % long, above what the weight needs
    # in all (at 6.0 N·m it is not resistible).
    scenario = named_scenario("a1_stand_push", "{duration: 3.0, nominal_model: "
                              "{effort_limits: [6.3, 6.3, 6.3]}}")
    result = simulate(scenario)
    assert result.status == "completed"
    logs = result.logs
    after = logs["t"] > 0.5
    assert np.all(logs["feasible"][after] == 1.0)
    u = np.array([joint_torques(F, s) for F, s in
                  zip(logs["F_des"][after], logs["leg_statics"][after])])
    limit = 0.8 * 6.3
    assert np.abs(u).max() <= limit * (1 + 1e-9)
    # The rows bind, and the network tracks the QP that has them: measured
    # 0.51 N RMS per foot (of ≈ 30 N), the multipliers catching up as the
    # rows move with q every 5 ms sample.
    assert np.abs(u).max() >= limit * (1 - 1e-3)
    error = np.linalg.norm((logs["F_des"] - logs["F_qp"])[after].reshape(-1, 4, 3), axis=2)
    assert np.sqrt(np.mean(error**2)) < 1.0
