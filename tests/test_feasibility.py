"""ResistibleWrench and the bounded network: unresistible wrenches, fewer
than three feet, and pushes beyond the force bounds in closed loop."""

import re

import numpy as np
import pytest

from conftest import named_scenario
from quad_drake.bench.problems import random_feasible_problems
from quad_drake.forces.distribution import (
    PAPER_F_MAX, PAPER_F_MIN, is_resistible, paper_problem)
from quad_drake.statics import grasp_matrix
from quad_drake.forces.feasibility import ResistibleWrench
from quad_drake.simulation import simulate

FEET = np.array([[0.75, 0.65, -1.0], [0.75, -0.65, -1.0],
                 [-0.75, 0.65, -1.0], [-0.75, -0.65, -1.0]])
WEIGHT = 29.96 * 9.8


def through_ports(W, G, contact, mu=0.6):
    system = ResistibleWrench(mu=mu, f_min=np.tile(PAPER_F_MIN, 4),
                              f_max=np.tile(PAPER_F_MAX, 4))
    context = system.CreateDefaultContext()
    system.W_input.FixValue(context, W)
    system.G_input.FixValue(context, np.asarray(G).ravel())
    system.load_input.FixValue(context, contact)
    return system.W_output.Eval(context), system.feasible_output.Eval(context)[0]


@pytest.mark.parametrize("problem", [p for p in random_feasible_problems(20, seed=3)
                                     if p.num_feet == 4 and p.f_max is not None][:4])
def test_a_resistible_wrench_passes_unchanged(problem):
    W, feasible = through_ports(problem.W, problem.G, np.ones(4), mu=problem.mu)
    np.testing.assert_array_equal(W, problem.W)
    assert feasible == 1.0


@pytest.mark.parametrize("W, contact", [
    # 150 N of shear against 4 × 30 N of bound.
    ([150.0, 0.0, WEIGHT, 0.0, 0.0, 0.0], [1, 1, 1, 1]),
    # Two diagonal feet cannot hold the pitch moment of a forward push.
    ([15.0, 0.0, WEIGHT, 0.0, 15.0, 0.0], [1, 0, 0, 1]),
    # Two front feet cannot carry the weight (2 × 100 N), however they push.
    ([-148.6, 0.0, WEIGHT, 0.0, -27.0, 0.0], [1, 1, 0, 0]),
    # One foot alone.
    ([0.0, 0.0, WEIGHT, 2.0, 1.0, 0.0], [0, 0, 1, 0]),
])
def test_an_unresistible_wrench_becomes_the_closest_resistible_one(W, contact):
    G = grasp_matrix(FEET)
    W = np.array(W)
    feet = np.flatnonzero(contact)
    G_k = grasp_matrix(FEET[feet])
    assert not is_resistible(paper_problem(G_k, W))
    W_closest, feasible = through_ports(W, G, np.array(contact, float))
    assert feasible == 0.0
    assert is_resistible(paper_problem(G_k, W_closest))
    # No admissible force supplies a wrench closer to W: random admissible
    # forces (scaled into the bounds and the pyramid) all do worse.
    rng = np.random.default_rng(0)
    gap = np.linalg.norm(W_closest - W)
    for _ in range(2000):
        f = rng.uniform([-30, -30, 0], [30, 30, 100], (len(feet), 3))
        f[:, :2] = np.clip(f[:, :2], -0.6 / np.sqrt(2) * f[:, 2:], 0.6 / np.sqrt(2) * f[:, 2:])
        assert np.linalg.norm(G_k @ f.ravel() - W) >= gap - 1e-6 * np.linalg.norm(W)


def test_no_foot_in_contact_asks_for_nothing():
    W, feasible = through_ports(np.array([0, 0, WEIGHT, 0, 0, 0.0]), grasp_matrix(FEET),
                                np.zeros(4))
    np.testing.assert_array_equal(W, 0.0)
    assert feasible == 0.0


@pytest.mark.parametrize("text", [
    "{duration: 1.5, disturbance: {amplitude: 150.0}}",
    "{duration: 1.5, disturbance: {amplitude: 100.0, direction_W: [0.0, 1.0, 0.0]}}"])
def test_a_push_beyond_the_bounds_keeps_F_des_admissible_and_is_flagged(text):
    result = simulate(named_scenario("paper_hybrid", text))
    logs = result.logs
    assert result.status == "completed" or result.status.startswith("stopped: trunk fell")
    for key, value in logs.items():
        # NaN by definition: F_qp where the QP has no solution, the margin
        # with no foot on the ground, the friction ratio of a foot not down.
        if key not in ("F_qp", "stability_margin", "friction_ratio_measured"):
            assert np.all(np.isfinite(value)), key
    F = logs["F_des"].reshape(-1, 4, 3)
    assert np.all(F[..., 2] >= 0.0) and np.all(F[..., 2] <= 100.0)
    assert np.all(np.abs(F[..., :2]) <= np.minimum(30.0, 0.6 / np.sqrt(2) * F[..., 2:]) + 1e-9)
    # Resistible while the push is small, flagged once it needs more shear
    # than 4 × 30 N (before the feet slide, which the 0.25 s mark precedes).
    t, push = logs["t"], np.linalg.norm(logs["f_ext"], axis=1)
    assert np.all(logs["feasible"][t < 0.05] == 1.0)
    beyond = (push > 125.0) & (t < 0.3)
    if beyond.any():
        assert np.all(logs["feasible"][beyond] == 0.0)


def test_a_wrench_unresistible_for_longer_than_stated_stops_the_run_naming_why():
    # The sideways push lifts two feet for longer than 0.2 s.
    result = simulate(named_scenario(
        "paper_hybrid", "{duration: 1.5, infeasible_after: 0.2, disturbance: "
        "{amplitude: 100.0, direction_W: [0.0, 1.0, 0.0]}}"))
    assert result.status.startswith("infeasible: the desired wrench was not resistible by "
                                    "the stance feet from t = "), result.status
    since, until = (float(x) for x in re.findall(r"t = ([\d.]+) s to ([\d.]+) s",
                                                   result.status)[0])
    assert until - since == pytest.approx(0.2, abs=0.01)
    assert np.all(result.logs["feasible"][result.logs["t"] >= since + 0.01] == 0.0)


@pytest.mark.parametrize("feet", [1, 2, 3, 4])
def test_the_flat_ground_grasp_matrix_is_that_of_world_aligned_contact_frames(feet):
    p_RF = np.random.default_rng(feet).normal(0, 1, (feet, 3))
    np.testing.assert_array_equal(grasp_matrix(p_RF),
                                  grasp_matrix(p_RF, np.tile(np.eye(3), (feet, 1, 1))))


@pytest.mark.parametrize("seed", range(10))
def test_the_compiled_kernels_of_the_sampled_problem_are_the_numpy_references(seed):
    from quad_drake.forces.contact_load import next_loads, next_loads_reference
    from quad_drake.forces.distribution import ForceDistributionProblem
    from quad_drake.forces.feasibility import (
        least_norm_force_is_admissible, least_norm_force_is_admissible_reference)

    rng = np.random.default_rng(seed)
    state = rng.uniform(-0.2, 1.2, 8)
    contact = rng.integers(0, 2, 4).astype(float)
    planned = np.where(rng.random(4) < 0.3, 0.0, rng.uniform(-0.5, 1.5, 4))
    np.testing.assert_array_equal(next_loads(state, contact, planned, 0.04),
                                  next_loads_reference(state, contact, planned, 0.04))
    # Resistible and not (a large shear), with 4, 3 and 2 feet (rank 5).
    for feet in (4, 3, 2):
        G = grasp_matrix(FEET[:feet])
        constraints = ForceDistributionProblem(
            G=G, W=np.zeros(6), mu=0.6, f_max=np.tile([30.0, 30.0, 1e4], feet)).constraints()
        weight = np.array([0.0, 0.0, WEIGHT, 0.0, 0.0, 0.0])
        for W in (weight + rng.normal(0, 5, 6), weight + [200.0, 0, 0, 0, 0, 0]):
            assert (least_norm_force_is_admissible(G, W, constraints.A, constraints.c)
                    == least_norm_force_is_admissible_reference(G, W, constraints.A,
                                                                constraints.c))
