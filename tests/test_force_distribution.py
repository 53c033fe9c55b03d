"""Sec. III: pyramid, grasp matrix, the reference QP and the RNN against it."""

import numpy as np
import pytest

from quad_drake.bench.problems import random_feasible_problems
from quad_drake.forces.distribution import (
    ForceDistributionProblem, NotResistibleError, friction_pyramid, is_resistible,
    paper_problem, solve_reference)
from quad_drake.statics import grasp_matrix, null_space_projector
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


@pytest.mark.parametrize("feet", [[0], [0, 3], [0, 1, 2], [0, 1, 2, 3]])
def test_the_null_space_projector_keeps_exactly_the_forces_without_net_wrench(feet):
    """N = I − G⁺G: symmetric, idempotent, G N = 0, and of rank 3k − rank G
    (one foot: 0; two: the squeeze along their line, 1; three or four
    feet: 3k − 6)."""
    p = STANCE_FEET[feet] + [0.03, -0.02, 0.1]
    N, G = null_space_projector(p), grasp_matrix(p)
    np.testing.assert_allclose(N, N.T, atol=1e-12)
    np.testing.assert_allclose(N @ N, N, atol=1e-12)
    np.testing.assert_allclose(G @ N, 0.0, atol=1e-12)
    assert round(np.trace(N)) == 3 * len(feet) - np.linalg.matrix_rank(G)
    assert round(np.trace(N)) == {1: 0, 2: 1, 3: 3, 4: 6}[len(feet)]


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
