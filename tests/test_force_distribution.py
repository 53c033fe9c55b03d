"""Sec. III: pyramid, grasp matrix, the reference QP and the RNN against it."""

import numpy as np
import pytest

from quad_drake.bench.problems import random_feasible_problems
from quad_drake.forces.distribution import (
    ForceDistributionProblem, NotResistibleError, friction_pyramid, is_resistible,
    paper_problem, solve_reference, torque_limit_rows)
from quad_drake.statics import grasp_matrix
from quad_drake.forces.network import solve_rnn

STANCE_FEET = np.array([[0.75, 0.65, -1.0], [0.75, -0.65, -1.0],
                        [-0.75, 0.65, -1.0], [-0.75, -0.65, -1.0]])
WEIGHT = 29.96 * 9.8


def test_friction_pyramid_is_eq_10_with_mu_p_0_424():
    S = friction_pyramid(0.6, 2)
    mu_p = 0.6 / np.sqrt(2)
    assert mu_p == pytest.approx(0.424, abs=5e-4)
    S_i = np.array([[1, 0, -mu_p], [-1, 0, -mu_p], [0, 1, -mu_p], [0, -1, -mu_p]])
    np.testing.assert_allclose(S, np.block([[S_i, np.zeros((4, 3))],
                                            [np.zeros((4, 3)), S_i]]))


def test_grasp_matrix_against_hand_computed_values():
    G = grasp_matrix([[1.0, 2.0, 3.0], [-0.5, 0.0, -1.0]])
    expected = np.array([
        [1, 0, 0, 1, 0, 0],
        [0, 1, 0, 0, 1, 0],
        [0, 0, 1, 0, 0, 1],
        # [p]× columns: moment of a unit force along x, y, z at p.
        [0, -3, 2, 0, 1, 0],
        [3, 0, -1, -1, 0, 0.5],
        [-2, 1, 0, 0, -0.5, 0],
    ], dtype=float)
    np.testing.assert_allclose(G, expected)
    # A contact frame rotated 90° about z: its f_o points along world y.
    R = np.array([[[0, -1, 0], [1, 0, 0], [0, 0, 1]]], dtype=float)
    G_rot = grasp_matrix([[1.0, 0.0, 0.0]], R)
    np.testing.assert_allclose(G_rot[:3, 0], [0, 1, 0])
    np.testing.assert_allclose(G_rot[3:, 0], np.cross([1.0, 0, 0], [0, 1, 0]))


def kkt_residual(problem, F, active_tol=1e-6):
    """Stationarity residual of (15)–(18) at F with the best multipliers of
    the active constraints, and the most negative inequality multiplier."""
    constraints = problem.constraints()
    phi = constraints.phi(F)
    active = phi > -active_tol * max(1.0, np.abs(F).max())
    A_active = constraints.A[active]
    # ∇J + A_activeᵀ μ − Gᵀ λ = 0 with μ ≥ 0.
    M = np.hstack([A_active.T, -problem.G.T])
    grad = problem.Q @ F + problem.b
    multipliers, *_ = np.linalg.lstsq(M, -grad, rcond=None)
    residual = np.linalg.norm(M @ multipliers + grad)
    return residual, multipliers[:len(A_active)].min(initial=0.0)


@pytest.mark.parametrize("problem", random_feasible_problems(20, seed=11))
def test_solve_reference_is_feasible_and_optimal(problem):
    F = solve_reference(problem)
    equality, violation = problem.residuals(F)
    assert equality < 1e-6
    assert violation < 1e-6
    residual, min_multiplier = kkt_residual(problem, F)
    assert residual < 1e-5 * np.linalg.norm(F)
    assert min_multiplier > -1e-5


RNN_PROBLEMS = random_feasible_problems(50, seed=5)


def test_rnn_problem_set_covers_three_and_four_feet_and_moments():
    sizes = {p.num_feet for p in RNN_PROBLEMS}
    assert sizes == {3, 4}
    assert all(np.abs(p.W[3:]).max() > 1.0 for p in RNN_PROBLEMS)


@pytest.mark.parametrize("index", range(len(RNN_PROBLEMS)))
def test_solve_rnn_matches_the_reference_within_0_1_s(index):
    problem = RNN_PROBLEMS[index]
    F_ref = solve_reference(problem)
    F = solve_rnn(problem, duration=0.1)
    assert np.linalg.norm(F - F_ref) <= 1e-4 * np.linalg.norm(F_ref)


@pytest.mark.parametrize("problem", random_feasible_problems(5, seed=23, friction="cone"))
def test_cone_friction_both_solvers_agree(problem):
    F_ref = solve_reference(problem)
    f = F_ref.reshape(-1, 3)
    mu_p = problem.mu / np.sqrt(2)
    assert np.all(np.hypot(f[:, 0], f[:, 1]) <= mu_p * f[:, 2] + 1e-6)
    F = solve_rnn(problem, duration=0.1)
    assert np.linalg.norm(F - F_ref) <= 1e-4 * np.linalg.norm(F_ref)


INFEASIBLE = {
    # Four feet may carry at most 400 N under the paper's bounds.
    "too heavy for the bounds": paper_problem(
        grasp_matrix(STANCE_FEET), [0, 0, 450.0, 0, 0, 0]),
    # Half the weight sideways: μ_p = 0.424 gives at most 0.424 f_n.
    "too much shear": ForceDistributionProblem(
        G=grasp_matrix(STANCE_FEET), W=[0.5 * WEIGHT, 0, WEIGHT, 0, 0, 0], mu=0.6),
    # A roll moment of 1.2 · 0.65 m · weight puts the centre of pressure
    # outside the feet.
    "too large a moment": ForceDistributionProblem(
        G=grasp_matrix(STANCE_FEET), W=[0, 0, WEIGHT, 1.2 * 0.65 * WEIGHT, 0, 0],
        mu=0.6),
}


@pytest.mark.parametrize("name", INFEASIBLE)
def test_unresistible_wrenches_raise_in_both_solvers(name):
    problem = INFEASIBLE[name]
    assert not is_resistible(problem)
    with pytest.raises(NotResistibleError):
        solve_reference(problem)
    with pytest.raises(NotResistibleError):
        solve_rnn(problem)


def test_reasons_name_the_cause():
    with pytest.raises(NotResistibleError, match="too heavy"):
        solve_reference(INFEASIBLE["too heavy for the bounds"])
    with pytest.raises(NotResistibleError, match="too much shear"):
        solve_reference(INFEASIBLE["too much shear"])
    with pytest.raises(NotResistibleError, match="centre of pressure"):
        solve_reference(INFEASIBLE["too large a moment"])


def paper_literal_example(f_ext=15.0, d=1.0):
    """Sec. V as printed: 4×12 G, W = [0, f_ext, G_q, f_ext d]."""
    G = np.array([
        [1, 0, 0, -1, 0, 0, 1, 0, 0, -1, 0, 0],
        [0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0],
        [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1],
        [0, 0, 0.25, 0, 0, 0.25, 0, 0, 0.25, 0, 0, 0.25]])
    return paper_problem(G, [0.0, f_ext, WEIGHT, f_ext * d])


def test_paper_literal_example_is_not_resistible_in_both_solvers():
    problem = paper_literal_example()
    # The erratum of docs/design.md: row 4 = 0.25 · row 3, so G F = W needs
    # f_ext · d = 0.25 · G_q.
    np.testing.assert_allclose(problem.G[3], 0.25 * problem.G[2])
    with pytest.raises(NotResistibleError, match="not in the range of G"):
        solve_reference(problem)
    with pytest.raises(NotResistibleError):
        solve_rnn(problem)


@pytest.mark.parametrize("change, field", [
    (dict(mu=0.0), "mu"),
    (dict(mu=float("nan")), "mu"),
    (dict(Q=np.diag(np.tile([1.0, 0.0, 1.0], 4))), "Q"),  # the paper's diag[1, 0] kind
    (dict(Q=np.triu(np.ones((12, 12)))), "Q"),
    (dict(W=np.ones(5)), "W"),
    (dict(W=[0, 0, np.inf, 0, 0, 0]), "W"),
    (dict(G=np.ones((6, 11))), "G"),
    (dict(b=np.ones(3)), "b"),
    (dict(f_min=np.ones(12), f_max=np.zeros(12)), "f_min"),
    (dict(friction="ellipse"), "friction"),
])
def test_bad_inputs_raise_value_error_naming_the_field(change, field):
    fields = dict(G=grasp_matrix(STANCE_FEET), W=[0, 0, WEIGHT, 0, 0, 0], mu=0.6)
    fields.update(change)
    with pytest.raises(ValueError, match=field):
        ForceDistributionProblem(**fields)


def a1_stance_problem(extra_limits=None, W=None):
    """The A1's four feet at its stance: the belief's Jacobians and gravity
    torques, its weight as the wrench; with ``extra_limits`` (N·m, (4, 3))
    the torque-limit rows."""
    from quad_drake.control.kinematics import foot_jacobian, leg_gravity_torque
    from quad_drake.control.nominal_model import NominalModel
    from quad_drake.robot.config import Robot
    from quad_drake.robot.description import described

    nominal = NominalModel().resolve(described(Robot(model="a1")))
    q = nominal.stance_joint_positions().reshape(4, 3)
    J = foot_jacobian(q, nominal.theta())
    weights, off_axis = nominal.gravity_weights()
    tau_g = leg_gravity_torque(q, nominal.theta(), weights, off_axis=off_axis)
    p_CF = nominal.p_BH() + nominal.stance_feet_H() - [0.0, 0.0, nominal.foot_radius]
    G = grasp_matrix(p_CF - p_CF.mean(axis=0))
    if W is None:
        W = np.array([0.0, 0.0, nominal.total_mass() * nominal.gravity, 0.0, 0.0, 0.0])
    rows = None if extra_limits is None else torque_limit_rows(J, tau_g, extra_limits)
    return ForceDistributionProblem(G=G, W=W, mu=0.6, extra_rows=rows), J, tau_g


def joint_torques(F, J, tau_g):
    """u = −τ_g − Jᵀ f per foot (N·m, (4, 3))."""
    return -tau_g - np.einsum("lij,li->lj", J, F.reshape(4, 3))


def test_torque_limit_rows_bind_only_where_the_limits_are_reached():
    free, J, tau_g = a1_stance_problem()
    F_free = solve_reference(free)
    # The A1's 33.5 N·m are far from what its stance needs: nothing changes.
    limited = a1_stance_problem(np.full((4, 3), 33.5))[0]
    np.testing.assert_allclose(solve_reference(limited), F_free, atol=1e-6)
    # A wrench that leans on the front-left foot, and knees limited below
    # what the free optimum asks of it: the forces move to the other feet.
    W = np.array([0.0, 0.0, 122.0, 6.0, -8.0, 0.0])
    free, _, _ = a1_stance_problem(W=W)
    u_free = joint_torques(solve_reference(free), J, tau_g)
    limit = np.full((4, 3), 33.5)
    limit[:, 2] = 0.9 * np.abs(u_free[:, 2]).max()
    problem = a1_stance_problem(limit, W)[0]
    F = solve_reference(problem)
    np.testing.assert_allclose(problem.G @ F, W, atol=1e-6)
    assert np.all(np.abs(joint_torques(F, J, tau_g)) <= limit + 1e-6)
    assert np.abs(joint_torques(F, J, tau_g)[:, 2]).max() == pytest.approx(limit[0, 2], rel=1e-4)


def test_torque_limits_below_the_weight_s_are_not_resistible_and_say_why():
    with pytest.raises(NotResistibleError, match="torque limits"):
        solve_reference(a1_stance_problem(np.full((4, 3), 1.0))[0])
