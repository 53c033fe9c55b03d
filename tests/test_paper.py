"""Theorem IV.1 checked in closed loop, on short horizons (README: 10 s)."""

import numpy as np
import pytest
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator

from conftest import named_scenario
from quad_drake.robot.similarity import scaled
from quad_drake.station import build_diagram
from quad_drake.simulation import simulate

TRUE_THETA = np.tile([0.4, 1.0, 1.0], 4)


def after(logs, t0):
    return logs["t"] >= t0


@pytest.mark.parametrize("name", ["paper_logs", "paper_sway_logs"])
def test_the_robot_stands_through_the_push(name, request):
    logs = request.getfixturevalue(name)
    sway = 0.05 if name == "paper_sway_logs" else 0.0
    assert np.abs(logs["p_WB"][:, 2] - 1.0).max() < 0.02 + sway
    assert np.degrees(np.abs(logs["rpy_WB"][:, :2])).max() < 2.0
    loaded = after(logs, 0.01)
    assert np.all(logs["contact"][loaded] == 1.0)
    p_WF = logs["p_WF"].reshape(-1, 4, 3)[loaded]
    assert np.linalg.norm(p_WF[:, :, :2] - p_WF[0, :, :2], axis=2).max() < 0.005


@pytest.mark.parametrize("name, bound", [("paper_logs", 0.002), ("paper_sway_logs", 0.005)])
def test_foot_tracking_after_2s(name, bound, request):
    logs = request.getfixturevalue(name)
    late = after(logs, 2.0)
    error = logs["x_foot"][late] - logs["x_des"][late]
    assert np.sqrt(np.mean(error ** 2)) <= bound
    if name == "paper_sway_logs":  # the feet really move 10 cm peak to peak
        assert np.ptp(logs["x_des"][:, 2]) > 0.09


def test_theta_hat_stays_bounded_and_moves_toward_the_truth(paper_sway_logs):
    theta = paper_sway_logs["theta_hat"]
    assert np.all(np.isfinite(theta))
    assert np.all((theta > 0.5 * TRUE_THETA) & (theta < 1.5 * TRUE_THETA))
    start = np.abs(theta[0] - TRUE_THETA).sum()
    assert np.abs(theta[-1] - TRUE_THETA).sum() < start


def test_force_projection_error_decreases(paper_sway_logs):
    # e_J = (Ĵ − J)ᵀ F shrinks as θ̂ approaches θ.
    logs = paper_sway_logs
    e_J = logs["e_J"]
    early, late = after(logs, 0.1) & (logs["t"] < 0.6), after(logs, 2.0)
    assert np.sqrt(np.mean(e_J[late] ** 2)) < np.sqrt(np.mean(e_J[early] ** 2))


FOOT_SHARE = 29.96 * 9.8 / 4  # N


def force_error_per_foot(logs, t0=2.0):
    late = after(logs, t0)
    error = (logs["F_meas"][late] - logs["F_des"][late]).reshape(-1, 4, 3)
    return np.sqrt(np.mean(np.sum(error ** 2, axis=2), axis=0))


def test_the_papers_law_tracks_normal_forces_but_not_tangential_ones(paper_logs):
    # Documents the finding of the README: the normal components follow
    # F_d within 1 N, the tangential ones carry the feet's internal squeeze.
    late = after(paper_logs, 2.0)
    error = (paper_logs["F_meas"][late] - paper_logs["F_des"][late]).reshape(-1, 4, 3)
    assert np.sqrt(np.mean(error[:, :, 2] ** 2)) < 1.0
    assert force_error_per_foot(paper_logs).max() > 0.05 * FOOT_SHARE


def test_integral_force_feedback_meets_the_force_bound(paper_sway_hybrid_logs):
    logs = paper_sway_hybrid_logs
    assert force_error_per_foot(logs).max() <= 0.05 * FOOT_SHARE
    late = after(logs, 2.0)
    assert np.sqrt(np.mean((logs["x_foot"][late] - logs["x_des"][late]) ** 2)) <= 0.005
    assert np.all(logs["contact"][after(logs, 0.01)] == 1.0)


def test_free_legs_on_the_welded_rig_converge():
    # The theorem's setting: legs in free space (F = F_d = 0, so e_J = 0 and
    # θ̂ is still), swaying 3 cm; only the fuzzy system adapts.
    scenario = named_scenario("paper", (
        "{duration: 2.5, weld_trunk: true, disturbance: {amplitude: 0.0},"
        " motion: !Sway {lift: 0.1, amplitude: 0.03, frequency: 1.0}}"))
    result = simulate(scenario)
    assert result.status == "completed"
    logs = result.logs
    assert np.all(logs["contact"][after(logs, 0.2)] == 0.0)
    np.testing.assert_allclose(logs["theta_hat"], 1.1 * TRUE_THETA[None, :].repeat(
        len(logs["t"]), 0), rtol=1e-9)
    error = np.linalg.norm((logs["x_foot"] - logs["x_des"]).reshape(-1, 4, 3), axis=2)

    def rms(t0):  # over one 1 s sway period
        return np.sqrt(np.mean(error[after(logs, t0) & (logs["t"] < t0 + 1.0)] ** 2))

    # The adaptation keeps shrinking the error period after period (measured
    # 1.12 → 0.93 mm); a 5 % drop is far above the period-to-period noise.
    assert rms(1.5) < 0.95 * rms(0.5)
    assert rms(1.5) < 0.002


RIG = ("{weld_trunk: true, disturbance: {amplitude: 0.0},"
       " motion: !Sway {lift: 0.1, amplitude: 0.03, frequency: 1.0}}")


def rig_samples(duration):
    """The free-leg rig, sampled at every plant step: the controller's terms
    and state with the plant's true M(q) and Ξ = M q̈_r + C(q, q̇) q̇_r − τ_g
    of (26) (truth, for the test only), all in the controller's joint order."""
    scenario = named_scenario("paper", RIG)
    dt = scenario.plant_config.time_step
    built = build_diagram(scenario)
    simulator = Simulator(built.diagram)
    ApplySimulatorConfig(scenario.simulator_config, simulator)
    root = simulator.get_mutable_context()
    controller, plant = built.controller, built.station.plant()
    controller_context = controller.GetMyContextFromRoot(root)
    plant_context = plant.GetMyContextFromRoot(root)
    scratch = plant.CreateDefaultContext()
    joints = built.station.handles.v_index
    samples = []
    simulator.Initialize()
    for k in range(1, int(round(duration / dt)) + 1):
        simulator.AdvanceTo(k * dt)
        terms = controller.compute_terms(controller_context)
        q, v = plant.GetPositions(plant_context), plant.GetVelocities(plant_context)
        M = plant.CalcMassMatrix(plant_context)
        # C(q, v) w by polarization of the bias term c(q, v) = C(q, v) v,
        # which is quadratic in v: C(q, v) w = (c(v + w) − c(v − w)) / 4.
        w = np.zeros_like(v)
        w[joints] = terms.qdot_r
        plant.SetPositions(scratch, q)
        bias = []
        for sign in (1.0, -1.0):
            plant.SetVelocities(scratch, v + sign * w)
            bias.append(plant.CalcBiasTerm(scratch))
        Xi = (M[:, joints] @ terms.qddot_r + 0.25 * (bias[0] - bias[1])
              - plant.CalcGravityGeneralizedForces(plant_context))
        samples.append({
            "t": k * dt, "s": terms.s, "S_hat": terms.S_hat.ravel(),
            "features": terms.xi.transpose(1, 0, 2).reshape(12, -1),
            "Theta": controller.split_state(
                controller_context.get_continuous_state_vector().CopyToVector())[:2],
            "M": M[np.ix_(joints, joints)], "Xi": Xi[joints]})
    return scenario, {key: np.array([sample[key] for sample in samples])
                      for key in samples[0]}


def test_lyapunov_function_of_eq_35_decreases_on_the_rig():
    # Theorem IV.1's setting: legs in free space, F = F_d = 0, θ̂ still.
    # V = ½ sᵀ M s + ½ Σ_j Θ̃_jᵀ Γ⁻¹ Θ̃_j (35) with Θ̃ = Θ − Θ* for a constant
    # Θ*, and the implemented law gives V̇ = −Ŝᵀ K_x Ŝ − sᵀ ε with
    # ε = Ξ − Θ*ᵀ ξ (module docstring). Any constant Θ* makes this an
    # identity; the theorem's is the best approximant, here a ridge
    # least-squares fit of Ξ on the visited states (the bases are nearly
    # collinear there, so the plain fit has enormous, meaningless entries).
    scenario, r = rig_samples(1.3)
    gains = scaled(scenario.controller)  # the paper robot's: unset gains as printed
    window = r["t"] >= 0.3  # after lift-off
    A, b = r["features"][window], r["Xi"][window]
    Theta_star = np.stack([np.linalg.solve(A[:, j].T @ A[:, j] + np.eye(A.shape[2]),
                                           A[:, j].T @ b[:, j]) for j in range(12)])
    eps = r["Xi"] - np.einsum("njr,jr->nj", r["features"], Theta_star)
    Theta = np.concatenate([r["Theta"][:, 0], r["Theta"][:, 1]], axis=2)
    Gamma = np.repeat([gains.gamma1, gains.gamma2], Theta.shape[2] // 2)
    V = (0.5 * np.einsum("ni,nij,nj->n", r["s"], r["M"], r["s"])
         + 0.5 * np.sum((Theta - Theta_star) ** 2 / Gamma, axis=(1, 2)))
    V_dot = -gains.K_x * np.sum(r["S_hat"] ** 2, axis=1) - np.sum(r["s"] * eps, axis=1)
    dt = np.diff(r["t"])
    dV = np.diff(V)[window[1:]]
    predicted = (0.5 * (V_dot[1:] + V_dot[:-1]) * dt)[window[1:]]
    # Non-increasing at every plant step: measured, every 1.5 ms step
    # decreases V by at least 9.6e-3 (V: 28.0 → 20.1 over the second); with
    # the printed sign of (29)–(30) every step increases it.
    assert np.all(dV < 0.0)
    # And the derivation holds: the decrease is the predicted one (ε is 5 %
    # of Ξ here). A sign error in (29)–(30) would add ±2 Σ Θ̃ᵀ ξ s and miss
    # by far; the discrete plant and Euler steps leave 0.5 % (measured).
    np.testing.assert_allclose(dV.sum(), predicted.sum(), rtol=0.03)
    assert V[-1] < 0.85 * V[window][0]
