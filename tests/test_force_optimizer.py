"""NeuralForceOptimizer through its ports and CalcTimeDerivatives."""

import numpy as np
import pytest

from conftest import named_scenario
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig

from quad_drake.simulation import simulate
from quad_drake.forces.distribution import (
    PAPER_F_MAX, PAPER_F_MIN, ForceDistributionProblem, paper_problem, solve_reference)
from quad_drake.statics import grasp_matrix
from quad_drake.forces.network import (
    CLOSED_LOOP_GAIN, METRIC_GAIN_SCALE, TERRAIN_HORIZONTAL_WEIGHT, ForceOptimizerConfig,
    NeuralForceOptimizer, horizontal_cost, network_simulator, weighted_cost)
from quad_drake.terrain import Slope, contact_frames

FEET = np.array([[0.8, 0.6, -1.0], [0.7, -0.65, -0.95],
                 [-0.75, 0.7, -1.05], [-0.8, -0.6, -1.0]])
W_STAND = np.array([-12.0, 4.0, 293.6, 3.0, -6.0, 2.0])


def inverse_sqrt_gram(G):
    eigenvalues, V = np.linalg.eigh(G @ G.T)
    return V @ np.diag(eigenvalues ** -0.5) @ V.T


def expected_derivatives(x, G, W, mu, Q, b, f_min, f_max, gain, precondition):
    """Eq. (22) written out, as documented: −2(QF + b), pyramid then upper
    then lower bound rows, and λ̇ = (GGᵀ)⁻¹ (W − GF) when preconditioned."""
    n = G.shape[1]
    mu_p = mu / np.sqrt(2)
    S_i = np.array([[1, 0, -mu_p], [-1, 0, -mu_p], [0, 1, -mu_p], [0, -1, -mu_p]])
    A = np.vstack([np.kron(np.eye(n // 3), S_i), np.eye(n), -np.eye(n)])
    c = np.concatenate([np.zeros(4 * n // 3), f_max, -f_min])
    F, mult, lam = x[:n], x[n:n + len(c)], x[n + len(c):]
    P = np.linalg.inv(G @ G.T) if precondition else np.eye(len(W))
    F_dot = -2 * (Q @ F + b) - A.T @ mult + G.T @ lam
    mult_dot = np.maximum(0.0, mult + A @ F - c) - mult
    lam_dot = P @ (W - G @ F)
    return gain * np.concatenate([F_dot, mult_dot, lam_dot])


def derivatives_at_a_random_state(system, rng, R_WC=None):
    """(context, x, G, W, the state derivatives) of ``system`` at a random
    state, the stance's feet and wrench perturbed, every foot loaded."""
    context = system.CreateDefaultContext()
    G = grasp_matrix(FEET + rng.normal(0, 0.05, FEET.shape), R_WC)
    W = W_STAND + rng.normal(0, 5, 6)
    system.W_input.FixValue(context, W)
    system.G_input.FixValue(context, G.ravel())
    system.load_input.FixValue(context, np.ones(4))
    x = rng.normal(0, 30, system.num_continuous_states())
    context.SetContinuousState(x)
    derivatives = system.AllocateTimeDerivatives()
    system.CalcTimeDerivatives(context, derivatives)
    return context, x, G, W, derivatives.get_vector().CopyToVector()


@pytest.mark.parametrize("precondition", [True, False])
@pytest.mark.parametrize("seed", range(4))
def test_time_derivatives_are_eq_22(precondition, seed):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(12, 12))
    Q = A @ A.T + 12 * np.eye(12)
    b = rng.normal(size=12)
    f_min, f_max = np.tile(PAPER_F_MIN, 4), np.tile(PAPER_F_MAX, 4)
    system = NeuralForceOptimizer(mu=0.6, Q=Q, b=b, f_min=f_min, f_max=f_max,
                                  gain=700.0, precondition=precondition)
    context, x, G, W, derivatives = derivatives_at_a_random_state(system, rng)
    np.testing.assert_allclose(
        derivatives,
        expected_derivatives(x, G, W, 0.6, Q, b, f_min, f_max, 700.0, precondition),
        rtol=1e-10, atol=1e-8)
    # The output is the state's F clipped per foot into the admissible set,
    # with no feedthrough from W or G; the load only zeroes the feet out of
    # the problem.
    F_des = system.F_des_output.get_index()
    assert not system.HasDirectFeedthrough(system.W_input.get_index(), F_des)
    assert not system.HasDirectFeedthrough(system.G_input.get_index(), F_des)
    F = x[:12].reshape(4, 3)
    f_n = np.clip(F[:, 2], 0.0, np.inf if f_max is None else f_max[2])
    limit = 0.6 / np.sqrt(2) * f_n
    lo = -limit if f_min is None else np.maximum(f_min[0], -limit)
    hi = limit if f_max is None else np.minimum(f_max[0], limit)
    expected = np.column_stack([np.clip(F[:, 0], lo, hi), np.clip(F[:, 1], lo, hi), f_n])
    np.testing.assert_allclose(system.F_des_output.Eval(context), expected.ravel(),
                               rtol=0, atol=1e-12)
    # An admissible state passes unchanged.
    x[:12] = np.tile([3.0, -2.0, 70.0], 4)
    context.SetContinuousState(x)
    np.testing.assert_array_equal(system.F_des_output.Eval(context), x[:12])


def test_cone_rows_use_the_papers_phi_gradient():
    system = NeuralForceOptimizer(mu=0.6, friction="cone", precondition=False,
                                  gain=1.0)
    context = system.CreateDefaultContext()
    G = grasp_matrix(FEET)
    system.W_input.FixValue(context, W_STAND)
    system.G_input.FixValue(context, G.ravel())
    system.load_input.FixValue(context, np.ones(4))
    rng = np.random.default_rng(3)
    x = rng.normal(0, 10, 12 + 4 + 6)
    context.SetContinuousState(x)
    derivatives = system.AllocateTimeDerivatives()
    system.CalcTimeDerivatives(context, derivatives)
    f, mult, lam = x[:12].reshape(4, 3), x[12:16], x[16:]
    mu_p = 0.6 / np.sqrt(2)
    rho = np.hypot(f[:, 0], f[:, 1])
    phi = rho - mu_p * f[:, 2]
    grad = np.column_stack([f[:, 0] / rho, f[:, 1] / rho, np.full(4, -mu_p)])
    expected = np.concatenate([
        -2 * x[:12] - (grad * mult[:, None]).ravel() + G.T @ lam,
        np.maximum(0, mult + phi) - mult,
        W_STAND - G @ x[:12]])
    np.testing.assert_allclose(derivatives.get_vector().CopyToVector(), expected,
                               rtol=1e-12, atol=1e-10)


def slope_frames(angle_deg):
    """Every foot's contact frame [o t n] on a slope rising toward +x."""
    a = np.radians(angle_deg)
    R = np.array([[np.cos(a), 0.0, -np.sin(a)], [0.0, 1.0, 0.0], [np.sin(a), 0.0, np.cos(a)]])
    return np.tile(R, (4, 1, 1))


@pytest.mark.parametrize("seed", range(3))
def test_metric_rates_are_eq_22_in_the_metric_of_q_inverse(seed):
    rng = np.random.default_rng(seed)
    R_WC = slope_frames(rng.uniform(0.0, 20.0))
    w = rng.uniform(2.0, 20.0)
    Q = horizontal_cost(w, R_WC)
    # ½ Fᵀ Q F is ½ (|horizontal|² + vertical²/w) of the feet's world forces.
    F = rng.normal(0, 30, 12)
    world = np.einsum("kij,kj->ki", R_WC, F.reshape(4, 3))
    assert 0.5 * F @ Q @ F == pytest.approx(
        0.5 * (np.sum(world[:, :2] ** 2) + np.sum(world[:, 2] ** 2) / w), rel=1e-12)
    system = NeuralForceOptimizer(mu=0.6, Q=Q, gain=700.0, metric_rates=True)
    _, x, G, W, derivatives = derivatives_at_a_random_state(system, rng, R_WC)
    H = np.linalg.inv(Q)
    mu_p = 0.6 / np.sqrt(2)
    S_i = np.array([[1, 0, -mu_p], [-1, 0, -mu_p], [0, 1, -mu_p], [0, -1, -mu_p]])
    A = np.kron(np.eye(4), S_i)
    # Each row scaled to its printed loop gain: a H aᵀ = |a|².
    A *= np.sqrt(np.sum(A * A, axis=1) / np.sum((A @ H) * A, axis=1))[:, None]
    np.testing.assert_allclose(np.sum((A @ H) * A, axis=1), 1 + mu_p**2, rtol=1e-12)
    F, mult, lam = x[:12], x[12:28], x[28:]
    expected = 700.0 * METRIC_GAIN_SCALE * np.concatenate([
        H @ (-2 * Q @ F - A.T @ mult + G.T @ lam),
        np.maximum(0.0, mult + A @ F) - mult,
        np.linalg.inv(G @ H @ G.T) @ (W - G @ F)])
    np.testing.assert_allclose(derivatives, expected,
                               rtol=1e-9, atol=1e-7)
    with pytest.raises(ValueError, match="block diagonal"):
        NeuralForceOptimizer(Q=np.eye(12) + 0.1 * np.eye(12, k=3) + 0.1 * np.eye(12, k=-3),
                             metric_rates=True)


def test_metric_rates_refuse_what_they_do_not_cover():
    Q = horizontal_cost(8.0, slope_frames(12.0))
    with pytest.raises(ValueError, match="pyramid"):
        NeuralForceOptimizer(Q=Q, friction="cone", metric_rates=True)
    with pytest.raises(ValueError, match="pyramid"):
        ForceOptimizerConfig(friction="cone", horizontal_weight=4.0).validate()
    with pytest.raises(ValueError, match="horizontal_weight"):
        ForceOptimizerConfig(horizontal_weight=0.5).validate()
    # Unset: the paper's Q on level ground and with the cone.
    assert ForceOptimizerConfig().cost_weight(None) is None
    assert ForceOptimizerConfig(friction="cone").cost_weight(slope_frames(12.0)) is None
    np.testing.assert_array_equal(ForceOptimizerConfig().cost_weight(slope_frames(12.0)),
                                  horizontal_cost(TERRAIN_HORIZONTAL_WEIGHT, slope_frames(12.0)))


def euler_network_forces(system, W, G, load, duration=3.0):
    """The network's F after ``duration`` s of explicit Euler at the
    closed loop's 1.5 ms, its inputs fixed."""
    simulator = Simulator(system)
    ApplySimulatorConfig(SimulatorConfig(integration_scheme="explicit_euler",
                                         max_step_size=1.5e-3), simulator)
    context = simulator.get_mutable_context()
    system.W_input.FixValue(context, W)
    system.G_input.FixValue(context, G.ravel())
    system.load_input.FixValue(context, load)
    simulator.AdvanceTo(duration)
    return system.network_forces(context)


def test_horizontal_weight_shares_a_slopes_pull_by_the_normal_forces():
    """`crawl_slope_down` at 7.75 s: three feet on a 10° slope walked down,
    the rear one higher, the CoM 8 cm inside the support triangle. The
    paper's Q = I shares the downhill pull about equally, which puts the
    light foot on its pyramid (μ/√2 = 0.42); w = 16 brings the three
    feet's friction ratios within 30 % of each other. The metric network,
    stepped as the closed loop steps it (explicit Euler, 1.5 ms, Λ = 500),
    converges to that optimum; the printed rates with the same Q do not."""
    p_CF = np.array([[0.572, 0.748, -0.941], [0.822, -0.553, -0.982], [-0.786, -0.554, -0.703]])
    W = np.array([-6.8, 4.7, 293.6, 0.0, 0.0, 0.0])
    R_WC = slope_frames(-10.0)[:3]
    G = grasp_matrix(p_CF, R_WC)
    ratios = {}
    for w in (1.0, 16.0):
        problem = ForceDistributionProblem(G=G, W=W, mu=0.6, Q=horizontal_cost(w, R_WC))
        F = solve_reference(problem).reshape(3, 3)
        ratios[w] = np.hypot(F[:, 0], F[:, 1]) / F[:, 2]
    assert ratios[1.0][1] > 0.4 and ratios[1.0].max() > 2.5 * ratios[1.0].min()
    assert ratios[16.0].max() < 1.3 * ratios[16.0].min()
    for metric, converges in ((True, True), (False, False)):
        system = NeuralForceOptimizer(num_feet=3, mu=0.6, Q=problem.Q, gain=CLOSED_LOOP_GAIN,
                                      metric_rates=metric)
        error = np.abs(euler_network_forces(system, W, G, np.ones(3), 0.5) - F.ravel()).max()
        assert (error < 1e-6 * np.linalg.norm(W)) == converges, error


def test_the_metric_network_converges_with_a_light_foot_beside_feet_at_their_bounds():
    """Joint PD falling on a 24° slope at a 45° heading (the slope sweep),
    the paper's bounds: one foot at load weight 0.04, two at their 30 N
    tangential bounds. At the full closed-loop gain explicit Euler diverges
    (hence METRIC_GAIN_SCALE); the metric network converges to the QP."""
    p_CF = np.array([[0.7408, 0.6176, -0.3322], [0.7380, -0.6161, -0.7051],
                     [-0.7581, 0.6028, -0.7733], [-0.7399, -0.6028, -1.1320]])
    W = np.array([14.989, 0.0, 293.608, 0.0, 2.555, 0.001])
    load = np.array([1.0, 0.04, 1.0, 1.0])
    slope = Slope(angle_deg=24.0, heading_deg=45.0)
    R_WC = contact_frames(slope, np.zeros((4, 2)))
    G = grasp_matrix(p_CF, R_WC)
    Q = horizontal_cost(16.0, R_WC)
    fields = dict(mu=0.6, f_min=np.tile(PAPER_F_MIN, 4), f_max=np.tile(PAPER_F_MAX, 4))
    F = solve_reference(ForceDistributionProblem(G=G, W=W, Q=weighted_cost(Q, load), **fields))
    F_net = euler_network_forces(NeuralForceOptimizer(
        Q=Q, metric_rates=True, gain=CLOSED_LOOP_GAIN, **fields), W, G, load)
    # (The light foot's mode is slow: its rate is scaled by its load.)
    np.testing.assert_allclose(F_net, F, rtol=0, atol=1e-3 * np.linalg.norm(W))
    F_full = euler_network_forces(NeuralForceOptimizer(
        Q=Q, metric_rates=True, gain=CLOSED_LOOP_GAIN / METRIC_GAIN_SCALE, **fields), W, G, load)
    assert not np.abs(F_full).max() < 1e3


def test_a_swing_foot_goes_to_zero_and_touchdown_brings_it_back():
    G = grasp_matrix(FEET)
    # The rear-right foot lifts; the others carry a wrench they can resist.
    W = np.array([0.0, 0.0, 200.0, 5.0, -3.0, 0.0])
    simulator, network = network_simulator(paper_problem(G, W))
    context = simulator.get_mutable_context()
    network.load_input.FixValue(context, [1.0, 1.0, 1.0, 0.0])
    simulator.AdvanceTo(0.1)
    F = network.F_des_output.Eval(context)
    np.testing.assert_allclose(F[9:], 0.0, atol=1e-9)
    F3 = solve_reference(paper_problem(grasp_matrix(FEET[:3]), W))
    np.testing.assert_allclose(F[:9], F3, rtol=0, atol=1e-4 * np.linalg.norm(F3))

    # Touchdown: the fourth foot rejoins through the network's dynamics.
    network.load_input.FixValue(context, np.ones(4))
    simulator.AdvanceTo(0.2)
    F = network.F_des_output.Eval(context)
    F4 = solve_reference(paper_problem(G, W))
    assert F4[11] > 10.0
    np.testing.assert_allclose(F, F4, rtol=0, atol=1e-4 * np.linalg.norm(F4))


def test_bad_parameters_are_value_errors():
    with pytest.raises(ValueError, match="gain"):
        NeuralForceOptimizer(gain=0.0)
    with pytest.raises(ValueError, match="Q"):
        NeuralForceOptimizer(Q=-np.eye(12))
    with pytest.raises(ValueError, match="mu"):
        NeuralForceOptimizer(mu=-1.0)


def test_closed_loop_network_tracks_the_qp_during_the_push(stand_push_logs):
    logs = stand_push_logs
    after = logs["t"] >= 0.1
    F_des, F_qp = logs["F_des"][after], logs["F_qp"][after]
    assert not np.isnan(F_qp).any()
    rms_error = np.sqrt(np.mean((F_des - F_qp) ** 2))
    rms_qp = np.sqrt(np.mean(F_qp ** 2))
    assert rms_error <= 0.005 * rms_qp
    # The push reaches the optimizer: the feet's summed f_o answers it, late
    # by the problem's 1 ms sample-and-hold plus the network's ramp lag 2/Λ (its
    # preconditioned equality modes are a double pole at −Λ); at the push's
    # peak rate 2π·15 N/s that bounds the difference.
    lag = 1e-3 + 2.0 / CLOSED_LOOP_GAIN
    np.testing.assert_allclose(F_des[:, 0::3].sum(axis=1), -logs["f_ext"][after, 0],
                               atol=2 * np.pi * 15.0 * lag)


def test_paper_network_tracks_its_problem_sampled_every_5_ms(paper_logs):
    logs = paper_logs
    after = logs["t"] >= 0.5
    F_des, F_qp = logs["F_des"][after], logs["F_qp"][after]
    # Euler at h Λ_rnn = 0.5 (the paper scenarios) keeps the 0.5 % of the
    # force-distribution issue, measured against the QP of the held problem.
    assert np.sqrt(np.mean((F_des - F_qp) ** 2)) <= 0.005 * np.sqrt(np.mean(F_qp ** 2))


def test_the_networks_problem_is_held_between_samples():
    scenario = named_scenario("paper", "{duration: 0.03, log_rate: 1000.0}")
    logs = simulate(scenario).logs
    W = logs["W"]
    # The log samples every plant step (1000 Hz rounded to the 1.5 ms step).
    period = round(scenario.force_optimizer.sample_period
                   / scenario.period_of(scenario.log_rate))
    changes = np.flatnonzero(np.any(np.diff(W, axis=0) != 0, axis=1)) + 1
    # W moves (the push grows), but only once per sample period.
    assert len(changes) >= 4
    np.testing.assert_array_equal(np.diff(changes), period)


@pytest.mark.parametrize("seed", range(10))
def test_the_compiled_network_kernels_are_the_numpy_references_to_1e_12(seed):
    from quad_drake.forces.network import (
        masked_if_admissible, masked_if_admissible_reference, network_rates,
        network_rates_reference)

    rng = np.random.default_rng(seed)
    n, m, r = 12, 20, 6
    size = n + m + r
    M, x, offset = rng.normal(size=(size, size)), rng.normal(size=size), rng.normal(size=size)
    rows, gain = (rng.random(m) > 0.3).astype(float), rng.uniform(1, 100)
    expected = network_rates_reference(M, x, offset, rows, n, gain)
    np.testing.assert_allclose(network_rates(M, x, offset, rows, n, gain), expected,
                               rtol=1e-12, atol=1e-12 * np.abs(expected).max())
    # Admissible (A F ≤ c with slack, f_n ≥ 0) and not, with feet unloaded.
    A = rng.normal(size=(m, n))
    load = np.where(rng.random(4) > 0.3, rng.random(4), 0.0)
    for c in (A @ x[:n] + 1.0, A @ x[:n] - 1.0):
        x[2:n:3] = np.abs(x[2:n:3])
        got, want = np.full(n, np.nan), np.full(n, np.nan)
        assert (masked_if_admissible(x, n, A, c, load, got)
                == masked_if_admissible_reference(x, n, A, c, load, want))
        np.testing.assert_array_equal(got, want)


@pytest.mark.parametrize("feet", [1, 2, 3, 4])
def test_the_compiled_equality_metric_is_the_svd_reference_to_1e_12(feet):
    from quad_drake.forces.network import (
        _inverse_if_well_conditioned, equality_metric, equality_metric_reference)
    from quad_drake.statics import grasp_matrix

    for seed in range(5):
        p = np.random.default_rng(seed).uniform(-1, 1, (feet, 3))
        G = grasp_matrix(p)
        expected = equality_metric_reference(G)
        np.testing.assert_allclose(equality_metric(G), expected, rtol=0,
                                   atol=1e-12 * np.abs(expected).max())
        # Three or more feet: the compiled Cholesky; fewer (rank < 6): the SVD.
        assert (_inverse_if_well_conditioned(G @ G.T, 1e-9) is not None) == (feet >= 3)


def test_the_push_observer_s_momentum_kernel_is_its_numpy_statement():
    # Random states (every leg moving, any stance), per-leg link masses:
    # the compiled momentum against the statement through A(q) and B(q).
    from quad_drake.forces.push_observer import (
        link_offsets, momentum_kernel, momentum_reference)

    rng = np.random.default_rng(3)
    for _ in range(50):
        args = (rng.normal(size=3), 0.3 * rng.normal(size=(4, 3)), rng.normal(size=(4, 3)),
                rng.random(4) < 0.7, rng.normal(size=12), rng.normal(size=12),
                0.3 * rng.normal(size=(4, 3)))
        lengths, masses = 0.3 * np.abs(rng.normal(size=(3, 4, 3))), np.abs(rng.normal(size=(3, 4)))
        rest = (np.diag([0.1, 0.3, 0.35]), 12.0, 0.05 * rng.normal(size=3))
        expected = momentum_reference(*args, lengths, masses, *rest)
        np.testing.assert_allclose(momentum_kernel(*args, link_offsets(lengths), masses, *rest),
                                   expected, rtol=0, atol=1e-12 * np.abs(expected).max())
