"""FuzzyAdaptiveController: eq. (32) and the adaptive laws through its ports."""

import dataclasses

import numpy as np
import pytest

from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive, FuzzyAdaptiveController
from quad_drake.robot.similarity import scaled
from quad_drake.control.kinematics import foot_jacobian
from quad_drake.conventions import stance_feet_H, stance_joint_positions

TRUE_THETA = np.tile([0.4, 1.0, 1.0], (4, 1))
# Every gain stated (the fuzzy spans the paper robot's, scaled() fills them).
GAINS = scaled(FuzzyAdaptive(gamma1=70.0, gamma2=40.0, omega=3.0, K_f=2.0,
                             K_x=150.0, Lambda=100.0, K_force_integral=15.0))


def fixed_controller(seed):
    """A controller with random inputs and state; returns it, its context,
    and the inputs as (4, 3) arrays. Seeds below 10 draw wild inputs (the
    rates far outside the fuzzy centres), from 10 on inputs near the stance
    (the feet within millimetres of x_d, the rates inside the centres)."""
    rng = np.random.default_rng(seed)
    q_stance = stance_joint_positions()
    controller = FuzzyAdaptiveController(q_stance, 1.1 * TRUE_THETA, GAINS)
    context = controller.CreateDefaultContext()
    if seed < 10:
        x_foot, xdot_foot = rng.normal(0, 0.3, 12), rng.normal(0, 0.2, 12)
        x_des, v = rng.normal(0, 0.3, 36), rng.normal(0, 0.5, 12)
    else:
        stance = stance_feet_H(0.4).ravel()
        x_des = np.concatenate([stance, rng.normal(0, 0.01, 24)])
        x_foot, xdot_foot = stance + rng.normal(0, 1e-3, 12), rng.normal(0, 0.01, 12)
        v = rng.normal(0, 0.05, 12)
    inputs = {
        "q": q_stance + rng.normal(0, 0.1, 12), "v": v,
        "x_foot": x_foot, "xdot_foot": xdot_foot,
        "F_meas": rng.normal(0, 30, 12), "tau_contact": rng.normal(0, 20, 12),
        "F_des": rng.normal(0, 30, 12), "x_des": x_des,
        "load": np.array([1.0, 1.0, 1.0, 0.0])}
    for name, value in inputs.items():
        getattr(controller, f"{name}_input").FixValue(context, value)
    x = context.get_continuous_state_vector().CopyToVector()
    x[:-12] = rng.normal(0, 5, len(x) - 12)
    x[-12:] = (TRUE_THETA * rng.uniform(0.9, 1.1, (4, 3))).ravel()
    context.SetContinuousState(x)
    return controller, context, inputs


def reference_velocity(q, x, x_des, theta_hat):
    """q̇_r of eq. (24), written out."""
    x_d, xdot_d = x_des[:12].reshape(4, 3), x_des[12:24].reshape(4, 3)
    J = foot_jacobian(q.reshape(4, 3), theta_hat)
    e = x.reshape(4, 3) - x_d
    return np.stack([np.linalg.solve(J[i], xdot_d[i] - GAINS.Lambda * e[i])
                     for i in range(4)])


def fuzzy_bases(q, qdot_r, qddot_r, config=GAINS.fuzzy):
    """ξ¹(q̈_r, q), ξ²(q̇_r, q) of (27)–(28) written out: ν Gaussians per
    input, centres evenly over middle ± span (q about the stance), product
    inference over every pair, normalized; (12, ν²) each."""
    nu = config.num_memberships
    unit = np.linspace(-1.0, 1.0, nu)
    spacing = 2.0 / (nu - 1)

    def grades(u, middle, span):
        d = (u[:, None] - (middle[:, None] + span * unit)) / (config.width * span * spacing)
        # Shifted by the largest exponent, which cancels in the normalization.
        g = np.exp(-0.5 * d ** 2 + 0.5 * (d ** 2).min(axis=1, keepdims=True))
        return g / g.sum(axis=1, keepdims=True)

    zero = np.zeros(12)
    a = grades(q, stance_joint_positions(), config.q_span)
    rule = lambda b: (b[:, :, None] * a[:, None, :]).reshape(12, -1)  # noqa: E731
    return (rule(grades(qddot_r, zero, config.qddot_span)),
            rule(grades(qdot_r, zero, config.qdot_span)))


def qdot_r_along(controller, context, u, adapting=True):
    """h ↦ q̇_r by the test's own (24), h seconds along the measured motion,
    the desired trajectory and (if ``adapting``) θ̂ at the controller's θ̂̇."""
    theta_hat = controller.split_state(
        context.get_continuous_state_vector().CopyToVector())[3]
    derivatives = controller.AllocateTimeDerivatives()
    controller.CalcTimeDerivatives(context, derivatives)
    theta_dot = controller.split_state(derivatives.get_vector().CopyToVector())[3]
    xdot_d, xddot_d = u["x_des"][12:24], u["x_des"][24:]

    def at(h):
        x_des = np.concatenate([u["x_des"][:12] + h * xdot_d + 0.5 * h**2 * xddot_d,
                                xdot_d + h * xddot_d, xddot_d])
        return reference_velocity(u["q"] + h * u["v"], u["x_foot"] + h * u["xdot_foot"],
                                  x_des, theta_hat + (h * theta_dot if adapting else 0.0)
                                  ).ravel()
    return at


def independent_rates(controller, context, u, dt=1e-8):
    """(q̇_r, q̈_r): (24) and its central difference (accuracy: the test of
    q̈_r below)."""
    at = qdot_r_along(controller, context, u)
    return at(0.0), (at(dt) - at(-dt)) / (2 * dt)


@pytest.mark.parametrize("seed", [0, 1, 2, 10, 11])
def test_torque_is_the_documented_eq_32(seed):
    controller, context, u = fixed_controller(seed)
    Theta1, Theta2, eta, theta_hat = controller.split_state(
        context.get_continuous_state_vector().CopyToVector())
    J = foot_jacobian(u["q"].reshape(4, 3), theta_hat)
    qdot_r, qddot_r = independent_rates(controller, context, u)
    s = u["v"].reshape(4, 3) - qdot_r.reshape(4, 3)
    S_hat = np.einsum("lij,lj->li", J, s)
    xi1, xi2 = fuzzy_bases(u["q"], qdot_r, qddot_r)
    Xi_hat = (Theta1 * xi1).sum(1) + (Theta2 * xi2).sum(1)
    F, F_d = u["F_meas"].reshape(4, 3), u["F_des"].reshape(4, 3)
    e_J = np.einsum("lji,lj->li", J, F) - u["tau_contact"].reshape(4, 3)
    expected = (-np.einsum("lji,lj->li", J, GAINS.K_x * S_hat + F_d + eta)
                + Xi_hat.reshape(4, 3) - GAINS.K_f * e_J)
    # q̈_r by finite difference is good to ~1e-6 of its scale (below); with
    # these random inputs it is far outside ξ¹'s centres, where the basis is
    # flat, so the torque agrees to ~1e-9 of its scale.
    np.testing.assert_allclose(controller.tau_output.Eval(context), expected.ravel(),
                               rtol=0, atol=1e-8 * np.abs(expected).max())
    np.testing.assert_allclose(controller.e_J_output.Eval(context), e_J.ravel(),
                               rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("seed", [0, 1, 2, 10, 11])
def test_reference_acceleration_is_the_derivative_of_the_reference_velocity(seed):
    # q̈_r must be d/dt of (24) along the measured motion, the desired
    # trajectory and θ̂ as it adapts, by a central difference of the test's
    # own (24); θ̂̇ is the controller's state derivative (checked against
    # (41) below).
    controller, context, u = fixed_controller(seed)
    # θ̂̇ is large for these random inputs (up to 1.5e4 m/s): a small step.
    dt = 1e-8
    qddot_r = controller.compute_terms(context).qddot_r
    _, expected = independent_rates(controller, context, u, dt)
    scale = np.abs(expected).max()
    # Central differences of a smooth function: truncation ~ dt² (measured
    # 1.8e-6 of the scale at dt = 1e-7, 100× less at 1e-8), rounding
    # ~ 1e-16 · |q̇_r| / dt; both below 1e-6 of the scale.
    np.testing.assert_allclose(qddot_r, expected, rtol=0, atol=1e-6 * scale)
    # The θ̂̇ term is not negligible here: leaving it out misses by far more.
    frozen = qdot_r_along(controller, context, u, adapting=False)
    assert np.abs((frozen(dt) - frozen(-dt)) / (2 * dt) - expected).max() > 1e-3 * scale


@pytest.mark.parametrize("seed", [0, 1, 2, 10, 11])
def test_adaptive_laws_29_30_41(seed):
    controller, context, u = fixed_controller(seed)
    theta_hat = controller.split_state(
        context.get_continuous_state_vector().CopyToVector())[3]
    derivatives = controller.AllocateTimeDerivatives()
    controller.CalcTimeDerivatives(context, derivatives)
    Theta1_dot, Theta2_dot, eta_dot, theta_dot = controller.split_state(
        derivatives.get_vector().CopyToVector())
    qdot_r, qddot_r = independent_rates(controller, context, u)
    s = u["v"] - qdot_r
    xi1, xi2 = fuzzy_bases(u["q"], qdot_r, qddot_r)
    # ξ¹ is evaluated at a finite-difference q̈_r, good to ~1e-6 of its scale
    # (near the stance, where ξ¹ is steep in q̈_r, that is what Θ̇¹ sees).
    np.testing.assert_allclose(Theta1_dot, -GAINS.gamma1 * xi1 * s[:, None],
                               rtol=0, atol=1e-6 * np.abs(Theta1_dot).max())
    np.testing.assert_allclose(Theta2_dot, -GAINS.gamma2 * xi2 * s[:, None],
                               rtol=0, atol=1e-9 * np.abs(Theta2_dot).max())
    # The force integral takes the part of k_I (F_d − F) that exerts no net
    # wrench on the stance feet: η̇ balances nothing (G η̇ = 0) and differs
    # from k_I (F_d − F) by forces that do (a combination of Gᵀ's columns).
    # The swing foot's η decays at rate k_I.
    stance = np.arange(9)
    p_BF = np.array([[0.75, 0.25, 0.0], [0.75, -0.25, 0.0],
                     [-0.75, 0.25, 0.0]]) + u["x_foot"].reshape(4, 3)[:3]
    G = np.vstack([np.hstack([np.eye(3)] * 3), np.hstack([
        np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]]) for p in p_BF])])
    full = GAINS.K_force_integral * (u["F_des"] - u["F_meas"])[stance]
    np.testing.assert_allclose(G @ eta_dot.ravel()[stance], 0.0, atol=1e-9 * np.abs(full).max())
    y, *_ = np.linalg.lstsq(G.T, full - eta_dot.ravel()[stance], rcond=None)
    np.testing.assert_allclose(G.T @ y, full - eta_dot.ravel()[stance],
                               atol=1e-9 * np.abs(full).max())
    eta = controller.split_state(context.get_continuous_state_vector().CopyToVector())[2]
    np.testing.assert_allclose(eta_dot[3], -GAINS.K_force_integral * eta[3])
    # Z(q, s) θ = J(q; θ) s, so column k of Z is J(q; e_k) s.
    q, F = u["q"].reshape(4, 3), u["F_meas"].reshape(4, 3)
    expected = np.zeros((4, 3))
    for k in range(3):
        unit = np.zeros((4, 3))
        unit[:, k] = 1.0
        Zk = np.einsum("lij,lj->li", foot_jacobian(q, unit), s.reshape(4, 3))
        expected[:, k] = GAINS.omega * (1 + GAINS.K_f) * np.sum(Zk * F, axis=1)
    np.testing.assert_allclose(theta_dot, expected, rtol=1e-10, atol=1e-10)
    assert theta_hat.shape == (4, 3)


def test_theta_hat_is_a_state_output_and_starts_where_told():
    controller = FuzzyAdaptiveController(stance_joint_positions(), 1.1 * TRUE_THETA)
    context = controller.CreateDefaultContext()
    np.testing.assert_allclose(controller.theta_hat_output.Eval(context),
                               1.1 * TRUE_THETA.ravel())
    x = context.get_continuous_state_vector().CopyToVector()
    np.testing.assert_array_equal(x[:-12], 0.0)  # Θ(0) = 0, η(0) = 0
    for port in range(controller.num_input_ports()):
        assert not controller.HasDirectFeedthrough(
            port, controller.theta_hat_output.get_index())


def test_bad_gains_and_lengths_are_value_errors():
    with pytest.raises(ValueError, match="K_x"):
        FuzzyAdaptiveController(stance_joint_positions(), TRUE_THETA,
                                FuzzyAdaptive(K_x=0.4))
    with pytest.raises(ValueError, match="theta_hat0"):
        FuzzyAdaptiveController(stance_joint_positions(), -TRUE_THETA)


# Λ and K_x are per leg (a stance foot may take its own): each case's
# scalar draw times these, so that the legs differ.
LEG_FACTORS = np.array([1.0, 0.5, 2.0, 1.5])


def _sliding_arguments(rng):
    """Random arguments of ``kernels.sliding_terms``."""
    B = rng.normal(size=(2, 4, 3, 3, 3))
    B[0] += np.eye(3)[None, :, :, None]  # well-conditioned Ĵ
    return (B, rng.uniform(0.3, 1.2, (4, 3)), rng.normal(0, 0.3, 36),
            rng.normal(0, 10, (2, 4, 3)), rng.normal(size=(4, 3)), rng.normal(0, 30, (4, 3, 3)),
            rng.uniform(0, 0.1), rng.uniform(10, 200) * LEG_FACTORS,
            rng.normal(0, 5, (2, 12, 3)), rng.uniform(1, 30, 2),
            rng.dirichlet(np.ones(3), 12))


def _kernel_cases(rng):
    """(name, arguments) of every compiled kernel of the adaptive law."""
    from quad_drake.control.kinematics import JACOBIAN_TABLE, POSITION_TABLE

    sliding = _sliding_arguments(rng)
    torque = sliding + (rng.normal(size=(2, 12, 9)), rng.normal(size=(4, 3)),
                        rng.normal(0, 50, (4, 3)), rng.normal(0, 5, (4, 3)),
                        rng.uniform(1, 200) * LEG_FACTORS, rng.uniform(0, 20))
    return [
        ("sliding_terms", sliding),
        ("measured_terms", (rng.normal(0, 0.5, 12), rng.normal(0, 2, 12),
                            rng.normal(0, 0.3, 12), rng.normal(0, 1, 12),
                            rng.normal(0, 50, 12), np.array([1.0, -1.0, 1.0, -1.0]),
                            rng.uniform(10, 200) * LEG_FACTORS, rng.normal(0, 1, (12, 5)),
                            rng.uniform(0.1, 1), 1e-6, JACOBIAN_TABLE)),
        ("torque_terms", torque),
        ("torque", torque),
        ("state_derivatives", sliding + (rng.uniform(1, 200, 2), rng.normal(size=12))),
        ("foot_positions", (rng.normal(0, 1, 12), rng.uniform(0.1, 1.5, (4, 3)),
                            np.array([1.0, -1.0, 1.0, -1.0]), POSITION_TABLE)),
    ]


@pytest.mark.parametrize("seed", range(20))
def test_the_compiled_kernels_are_the_numpy_references_to_1e_12(seed):
    from quad_drake.control import kernels

    for name, args in _kernel_cases(np.random.default_rng(seed)):
        compiled = getattr(kernels, name)(*args)
        reference = getattr(kernels, name + "_reference")(*args)
        if isinstance(reference, np.ndarray):
            compiled, reference = [compiled], [reference]
        assert len(compiled) == len(reference)
        for got, expected in zip(compiled, reference):
            np.testing.assert_allclose(got, expected, rtol=1e-12,
                                       atol=1e-12 * np.abs(expected).max(), err_msg=name)


@pytest.mark.parametrize("seed", range(10))
def test_the_hybrid_laws_compiled_extensions_are_their_numpy_statements(seed):
    from quad_drake.control import kernels

    rng = np.random.default_rng(seed)
    # Some feet unloaded (the stance set varies), never all of them.
    load = rng.uniform(0.1, 1.0, 4) * (rng.uniform(size=4) < 0.7)
    load[seed % 4] = 0.5
    np.testing.assert_array_equal(kernels.stance_values(load, 100.0, 40.0),
                                  kernels.stance_values_reference(load, 100.0, 40.0))
    x_foot, p_BH = rng.normal(0, 0.1, 12) + [0, 0, -1] * 4, rng.normal(0, 0.4, (4, 3))
    stance, N = kernels.force_integral_terms(x_foot, p_BH, load)
    stance_ref, N_ref = kernels.force_integral_terms_reference(x_foot, p_BH, load)
    np.testing.assert_array_equal(stance, stance_ref)
    np.testing.assert_array_equal(N, N_ref)
    eta, F_des, F = rng.normal(size=12), rng.normal(0, 50, 12), rng.normal(0, 50, 12)
    np.testing.assert_allclose(kernels.force_integral_rate(eta, N, F_des, F, stance, 30.0),
                               kernels.force_integral_rate_reference(eta, N, F_des, F,
                                                                     stance, 30.0),
                               rtol=1e-12, atol=1e-12 * 30.0 * 100.0)
    theta_hat, rate = rng.uniform(0.5, 1.5, 12), rng.normal(size=12)
    low, high = np.full(12, 0.8), np.full(12, 1.2)
    held = kernels.held_at_box(theta_hat, rate, low, high)
    np.testing.assert_array_equal(held, kernels.held_at_box_reference(theta_hat, rate, low, high))
    # Only the entries pushing out of the box at its faces are held.
    outward = ((theta_hat >= high) & (rate > 0)) | ((theta_hat <= low) & (rate < 0))
    assert outward.any() and not outward.all()
    np.testing.assert_array_equal(held, np.where(outward, 0.0, rate))


@pytest.mark.parametrize("seed", [11, 12])
def test_omega_J_adds_the_descent_of_the_force_projection_error_to_theta_hat(seed):
    controller, context, u = fixed_controller(seed)
    omega_J = 2.0
    with_term = FuzzyAdaptiveController(stance_joint_positions(), 1.1 * TRUE_THETA,
                                        dataclasses.replace(GAINS, omega_J=omega_J))
    other = with_term.CreateDefaultContext()
    for name, value in u.items():
        getattr(with_term, f"{name}_input").FixValue(other, value)
    other.SetContinuousState(context.get_continuous_state_vector().CopyToVector())
    rates = [system.EvalTimeDerivatives(c).CopyToVector()[-12:]
             for system, c in ((controller, context), (with_term, other))]
    theta_hat = controller.split_state(
        context.get_continuous_state_vector().CopyToVector())[3]
    J_hat = foot_jacobian(u["q"].reshape(4, 3), theta_hat)
    e_J = np.einsum("lij,li->lj", J_hat, u["F_meas"].reshape(4, 3)) - u["tau_contact"].reshape(4, 3)
    # ∂(Ĵᵀ F)/∂θ̂: Ĵᵀ F is linear in θ̂, its Jacobian the (Fᵀ B) of each leg.
    F_B = np.stack([np.einsum("lij,li->lj", foot_jacobian(
        u["q"].reshape(4, 3), np.tile(np.eye(3)[k], (4, 1))), u["F_meas"].reshape(4, 3))
        for k in range(3)], axis=2)
    scale = omega_J / (1.0 + np.sum(F_B ** 2, axis=(1, 2)))
    np.testing.assert_allclose(rates[1] - rates[0], -(scale[:, None] * np.einsum(
        "ljk,lj->lk", F_B, e_J)).ravel(), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_theta_bound_stops_each_length_at_its_box_and_nothing_else(seed):
    controller, context, u = fixed_controller(seed)
    theta0 = 1.1 * TRUE_THETA.ravel()
    bound = 0.05
    bounded = FuzzyAdaptiveController(stance_joint_positions(), theta0,
                                      dataclasses.replace(GAINS, theta_bound=bound))
    other = bounded.CreateDefaultContext()
    for name, value in u.items():
        getattr(bounded, f"{name}_input").FixValue(other, value)
    x = context.get_continuous_state_vector().CopyToVector()
    free = controller.EvalTimeDerivatives(context).CopyToVector()
    rate = free[-12:]
    # Each length on the box edge its free rate leaves by, or the other.
    x_edge = x.copy()
    x_edge[-12:] = theta0 * np.where(np.arange(12) % 2 == 0, 1 + np.sign(rate) * bound,
                                     1 - np.sign(rate) * bound)
    context.SetContinuousState(x_edge)
    other.SetContinuousState(x_edge)
    free = controller.EvalTimeDerivatives(context).CopyToVector()
    projected = bounded.EvalTimeDerivatives(other).CopyToVector()
    np.testing.assert_array_equal(projected[:-12], free[:-12])
    theta_hat, rate = x_edge[-12:], free[-12:]
    leaving = (((theta_hat >= theta0 * (1 + bound)) & (rate > 0))
               | ((theta_hat <= theta0 * (1 - bound)) & (rate < 0)))
    assert leaving.sum() >= 3
    assert np.all(projected[-12:][leaving] == 0.0)
    np.testing.assert_array_equal(projected[-12:][~leaving], rate[~leaving])
    with pytest.raises(ValueError, match="theta_bound"):
        dataclasses.replace(GAINS, theta_bound=1.5).validate()


def test_without_a_torque_sensor_the_law_is_the_one_with_K_f_zero():
    controller, context, u = fixed_controller(12)
    blind = FuzzyAdaptiveController(stance_joint_positions(), 1.1 * TRUE_THETA, GAINS,
                                    torque_sensor=False)
    assert not blind.HasInputPort("tau_contact")
    reference = FuzzyAdaptiveController(stance_joint_positions(), 1.1 * TRUE_THETA,
                                        dataclasses.replace(GAINS, K_f=0.0))
    outputs = []
    for system in (blind, reference):
        c = system.CreateDefaultContext()
        for name, value in u.items():
            if system.HasInputPort(name):
                system.GetInputPort(name).FixValue(c, value)
        c.SetContinuousState(context.get_continuous_state_vector().CopyToVector())
        outputs.append((system.tau_output.Eval(c), system.EvalTimeDerivatives(c).CopyToVector()))
    np.testing.assert_allclose(outputs[0][0], outputs[1][0], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(outputs[0][1], outputs[1][1], rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("seed", [3, 13])
def test_stance_gains_act_on_the_feet_in_the_force_problem_only(seed):
    """With K_x_stance and Lambda_stance, each foot of load > 0 (here FL,
    FR, RL) takes them: its torque and sliding variable are those of a
    controller with those gains everywhere, the swing foot's (RR) those of
    the controller without them."""
    controller, context, inputs = fixed_controller(seed)
    x = context.get_continuous_state_vector().CopyToVector()

    def run(gains):
        other = FuzzyAdaptiveController(stance_joint_positions(), 1.1 * TRUE_THETA, gains)
        other_context = other.CreateDefaultContext()
        for name, value in inputs.items():
            getattr(other, f"{name}_input").FixValue(other_context, value)
        other_context.SetContinuousState(x)
        return other.tau_output.Eval(other_context), other.compute_terms(other_context).s

    stance = dataclasses.replace(GAINS, K_x=20.0, Lambda=8.0)
    mixed = dataclasses.replace(GAINS, K_x_stance=20.0, Lambda_stance=8.0)
    tau_mixed, s_mixed = run(mixed)
    tau_stance, s_stance = run(stance)
    tau_swing, s_swing = run(GAINS)
    np.testing.assert_allclose(tau_mixed[:9], tau_stance[:9], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(tau_mixed[9:], tau_swing[9:], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(s_mixed[:9], s_stance[:9], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(s_mixed[9:], s_swing[9:], rtol=1e-12, atol=1e-12)
    assert not np.allclose(tau_stance[:9], tau_swing[:9])
    with pytest.raises(ValueError, match="K_x_stance"):
        dataclasses.replace(GAINS, K_x_stance=0.3).validate()
