"""Dynamic gaits on the convex MPC: the gait's timing, footholds and swings,
the MPC's prediction and constraints, and the A1 trotting in closed loop."""

import subprocess
import sys

import numpy as np
import pytest

from conftest import named_scenario
from quad_drake.analysis.metrics import run_metrics
from quad_drake.forces.convex_mpc import (
    ConvexMpc, MpcProblem, MpcSolver, condensed, continuous_dynamics, discretized)
from quad_drake.forces.distribution import friction_pyramid
from quad_drake.forces.network import ForceOptimizerConfig
from quad_drake.motion.gait import PATTERNS, Gait, raibert_foothold, swing_point
from quad_drake.scenario import ScenarioError
from quad_drake.simulation import simulate


def test_trot_pairs_the_diagonals_and_the_pace_the_sides():
    trot = Gait(pattern="trot", period=0.4).timing()
    pace = Gait(pattern="pace", period=0.4).timing()
    bound = Gait(pattern="bound", period=0.4).timing()
    for t in np.linspace(0.5, 1.5, 41):
        c = trot.contact(t)
        assert c[0] == c[3] and c[1] == c[2] and c[0] != c[1]  # FL+RR, FR+RL
        c = pace.contact(t)
        assert c[0] == c[2] and c[1] == c[3]  # left side, right side
        c = bound.contact(t)
        assert c[0] == c[1] and c[2] == c[3]  # front pair, rear pair
    # Before the start every foot stands; each foot's stance lasts β T.
    assert trot.contact(0.2).tolist() == [1.0] * 4
    times = np.arange(0.5, 2.5, 1e-4)
    stance = np.mean([trot.contact(t)[1] for t in times])
    assert stance == pytest.approx(PATTERNS["trot"][1], abs=2e-3)


def test_raibert_foothold_is_its_formula():
    hip = np.array([0.18, 0.13])
    v, v_cmd, omega, t_rem, T_st, k, h, g = (np.array([0.4, 0.1]), np.array([0.5, 0.0]), 0.5,
                                             0.08, 0.18, 0.03, 0.3, 9.8)
    expected = (hip + v_cmd * t_rem + v * T_st / 2 + k * (v - v_cmd)
                + 0.5 * h / g * np.cross(np.append(v, 0.0), [0.0, 0.0, omega])[:2])
    got = raibert_foothold(hip, v, v_cmd, omega, t_rem, T_st, k, h, g, max_offset=1.0)
    np.testing.assert_allclose(got, expected, atol=1e-15)
    # The offset from the hip's touchdown point is clamped per axis.
    clamped = raibert_foothold(hip, np.array([3.0, -3.0]), v_cmd, 0.0, t_rem, T_st, k, h, g,
                               max_offset=0.1)
    np.testing.assert_allclose(clamped - hip - v_cmd * t_rem, [0.1, -0.1], atol=1e-15)


def test_swing_starts_and_ends_at_rest_and_clears_its_height():
    p0, p1, height, T = np.array([0.1, 0.1, 0.02]), np.array([0.2, 0.12, 0.02]), 0.06, 0.18
    for s, point in ((0.0, p0), (1.0, p1)):
        p, v, _ = swing_point(p0, p1, height, s, T)
        np.testing.assert_allclose(p, point, atol=1e-15)
        np.testing.assert_allclose(v, 0.0, atol=1e-15)
    p, _, _ = swing_point(p0, p1, height, 0.5, T)
    assert p[2] == pytest.approx(0.02 + height)
    # The rates are the path's derivatives (central differences).
    s, ds = 0.3, 1e-6
    plus, minus = (swing_point(p0, p1, height, s + d, T) for d in (ds, -ds))
    _, v, a = swing_point(p0, p1, height, s, T)
    np.testing.assert_allclose(v, (plus[0] - minus[0]) / (2 * ds * T), rtol=1e-6)
    np.testing.assert_allclose(a, (plus[1] - minus[1]) / (2 * ds * T), rtol=1e-5)


def _problem(rng, contact):
    r_CF = np.array([[0.18, 0.13, -0.3], [0.18, -0.13, -0.3], [-0.18, 0.13, -0.3],
                     [-0.18, -0.13, -0.3]]) + 0.02 * rng.standard_normal((4, 3))
    # Roll, pitch small; the yaw the model is linearised about.
    x0 = np.concatenate([0.05 * rng.standard_normal(2), [0.3], [0.0, 0.0, 0.3],
                         0.05 * rng.standard_normal(3), [0.3, 0.0, 0.0], [9.8]])
    x_ref = np.tile(np.concatenate([[0.0, 0.0, 0.3], [0.0, 0.0, 0.3], np.zeros(3),
                                    [0.5, 0.0, 0.0], [9.8]]), (len(contact), 1))
    return MpcProblem(x0=x0, x_ref=x_ref, contact=contact, r_CF=r_CF, yaw=0.3,
                      w_ext=np.array([3.0, 0.0, 0.0, 0.0, 0.5, 0.0]))


def test_mpc_prediction_is_a_rollout_of_its_own_forces():
    """The condensed prediction against the model integrated with RK4 at
    a hundredth of the step, the forces held per step: the discretisation
    is exact (A³ = 0), so they agree to rounding. Against the nonlinear
    rigid body (rotation integrated, inertia turning with the trunk) over
    the same horizon they agree within the small-angle error."""
    rng = np.random.default_rng(0)
    mass, I_B = 12.5, np.diag([0.07, 0.26, 0.28])
    contact = np.tile([True, False, False, True], (10, 1))
    problem = _problem(rng, contact)
    config = ConvexMpc(dt=0.03, replan_period=0.01, max_position_error=0.1).validate()
    U, predicted = MpcSolver(config, mass, I_B, f_max=200.0).solve(problem)
    A, B, c = continuous_dynamics(problem.yaw, problem.r_CF, mass, I_B, problem.w_ext)
    A_qp, B_qp, c_qp = condensed(*discretized(A, B, c, config.dt), config.horizon)
    np.testing.assert_allclose(
        predicted, (A_qp @ problem.x0 + B_qp @ U.ravel() + c_qp).reshape(config.horizon, 13),
        rtol=1e-12, atol=1e-12)

    def f(x, u):
        return A @ x + B @ u + c

    x, h = problem.x0.copy(), config.dt / 100
    for k in range(config.horizon):
        u = U[k].ravel()
        for _ in range(100):
            k1 = f(x, u)
            k2 = f(x + h / 2 * k1, u)
            k3 = f(x + h / 2 * k2, u)
            k4 = f(x + h * k3, u)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        np.testing.assert_allclose(predicted[k], x, atol=1e-10)
    # The nonlinear rigid body: Ṙ = [ω]× R, I_W = R I_B Rᵀ, the same
    # forces at the same points (held in the world, as the model holds them).
    from pydrake.math import RollPitchYaw, RotationMatrix
    R = RollPitchYaw(problem.x0[:3]).ToRotationMatrix().matrix()
    p, w, v = problem.x0[3:6].copy(), problem.x0[6:9].copy(), problem.x0[9:12].copy()
    h = config.dt / 1000
    for k in range(config.horizon):
        F = U[k]
        for _ in range(1000):
            I_W = R @ I_B @ R.T
            torque = np.cross(problem.r_CF, F).sum(axis=0) + problem.w_ext[3:]
            w_dot = np.linalg.solve(I_W, torque - np.cross(w, I_W @ w))
            v_dot = F.sum(axis=0) / mass + problem.w_ext[:3] / mass - [0.0, 0.0, 9.8]
            theta = np.linalg.norm(w) * h
            if theta > 0:
                R = _rodrigues(w / np.linalg.norm(w), theta) @ R
            p, v, w = p + h * v, v + h * v_dot, w + h * w_dot
        rpy = RollPitchYaw(RotationMatrix(R)).vector()
        # The model holds the yaw and drops ω × I ω: from rates of a few
        # 0.01 rad/s over 0.3 s the attitude stays within 2 mrad, the
        # position and velocity (the forces' alone) within 1 mm and 1 mm/s.
        np.testing.assert_allclose(predicted[k, 3:6], p, atol=1e-3)
        np.testing.assert_allclose(predicted[k, 9:12], v, atol=1e-3)
        np.testing.assert_allclose(predicted[k, :3], rpy, atol=2e-3)


def _rodrigues(axis, angle):
    K = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]],
                  [-axis[1], axis[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


@pytest.mark.parametrize("seed", range(5))
def test_every_mpc_solution_keeps_its_constraints(seed):
    rng = np.random.default_rng(seed)
    contact = rng.random((10, 4)) < 0.6
    contact[0] = [True, False, False, True]
    problem = _problem(rng, contact)
    config = ConvexMpc(dt=0.03, replan_period=0.01, max_position_error=0.1,
                       mu=0.5).validate()
    R_WC = np.array([np.eye(3)] * 4)
    U, _ = MpcSolver(config, 12.5, np.diag([0.07, 0.26, 0.28]), R_WC,
                     f_max=80.0).solve(problem)
    S = friction_pyramid(config.mu, 1, config.friction_facets)
    for k in range(config.horizon):
        for foot in range(4):
            f = U[k, foot]
            if not contact[k, foot]:
                assert np.all(f == 0.0)
                continue
            assert np.all(S @ f <= 1e-7)
            assert -1e-7 <= f[2] <= 80.0 + 1e-7


@pytest.mark.parametrize("seed", range(3))
def test_the_fixed_pattern_qp_has_the_reduced_one_s_solution(seed):
    # Every foot's variables, a swing foot's normal force bounded to 0 (the
    # form a solver that updates its data takes): the same optimum.
    import daqp

    rng = np.random.default_rng(seed)
    contact = rng.random((10, 4)) < 0.6
    problem = _problem(rng, contact)
    config = ConvexMpc(dt=0.03, replan_period=0.01, max_position_error=0.1).validate()
    solver = MpcSolver(config, 12.5, np.diag([0.07, 0.26, 0.28]), f_max=80.0)
    U, _ = solver.solve(problem)
    H, f, A, upper, lower, active = solver.qp(problem, every_foot=True)
    assert active.all() and H.shape == (120, 120)
    x, _, exitflag, _ = daqp.solve(H, f, A, upper, lower)
    assert exitflag >= 1
    np.testing.assert_allclose(np.reshape(x, U.shape), U, atol=1e-6)


def test_force_problem_union_keeps_untagged_maps_and_reads_the_mpc():
    paper = named_scenario("paper", "{force_optimizer: {gain: 400.0}}")
    assert type(paper.force_optimizer) is ForceOptimizerConfig
    assert paper.force_optimizer.gain == 400.0
    trot = named_scenario("a1_trot", "{force_optimizer: {horizon: 8}}")
    assert type(trot.force_optimizer) is ConvexMpc and trot.force_optimizer.horizon == 8


@pytest.mark.parametrize("text, message", [
    ("{motion: !Gait {pattern: gallop}}", "motion.pattern: expected one of trot"),
    ("{motion: !Gait {duty_factor: 1.2}}", "motion.duty_factor: must lie in (0, 1)"),
    ("{motion: !Gait {velocity_schedule: [[1.0, 0.5, 0, 0], [0.5, 0, 0, 0]]}}",
     "motion.velocity_schedule: times must increase"),
    ("{force_optimizer: !ConvexMpc {horizon: 0}}", "force_optimizer.horizon: must be"),
    ("{force_optimizer: !ConvexMpc {contact: sensed}}", "force_optimizer.contact: expected"),
    ("{controller: !BalanceQp {}}", "controller: the balance QP"),
])
def test_bad_gait_and_mpc_fields_are_named(text, message):
    with pytest.raises(ScenarioError, match=f"^.*{message}".replace("(", r"\(").replace(
            ")", r"\)").replace("[", r"\[")):
        named_scenario("a1_trot", text)


def test_a_bad_gait_field_exits_2_with_one_line():
    result = subprocess.run(
        [sys.executable, "-m", "quad_drake.cli", "simulate", "--scenario_name", "a1_trot",
         "--scenario_text", "{motion: !Gait {pattern: gallop}}", "--no-recording"],
        capture_output=True, text=True)
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1
    assert "motion.pattern" in result.stderr


@pytest.fixture(scope="module")
def a1_trot_run():
    """4 s of `a1_trot`: the stance until 0.5 s, then 3.5 s of trotting."""
    return simulate(named_scenario("a1_trot", "{duration: 4.0}"))


def test_a1_trots_at_its_command(a1_trot_run):
    """After 2 s the mean forward speed is within 10 % of 0.5 m/s, the
    trunk tilts under 5°, no stance foot slips a centimetre, the MPC never
    fails and the commanded torques stay within the limits (Done-when of
    the dynamic gaits)."""
    result = a1_trot_run
    assert result.status == "completed"
    scenario = named_scenario("a1_trot")
    metrics = run_metrics(result.logs, 1.0, scenario.description().effort_limits)
    assert metrics["speed_forward_mps"] == pytest.approx(0.5, rel=0.1)
    # The command in the true heading frame: cos(yaw) of a few mrad.
    assert metrics["speed_command_mps"] == pytest.approx(0.5, rel=1e-4)
    assert metrics["max_tilt_deg"] < 5.0
    assert metrics["max_slip_m"] < 0.01
    assert metrics["lateral_drift_fraction"] < 0.1
    assert metrics["torque_over_limit_fraction"] <= 0.001
    mpc = result.built.diagram.GetSubsystemByName("force_optimizer")
    assert mpc.GetOutputPort("mpc_failures").Eval(
        mpc.GetMyContextFromRoot(result.context))[0] == 0
    # The feet follow the gait: planned swings are truly off the ground for
    # most of their time (a foot dragged through its swing would not be).
    logs = result.logs
    swing = (logs["contact_planned"] < 0.5) & (logs["t"] > 1.0)[:, None]
    assert np.mean(logs["contact"][swing] < 0.5) > 0.8


def test_the_gait_exports_its_footholds_on_the_ground(a1_trot_run):
    result = a1_trot_run
    motion = result.built.diagram.GetSubsystemByName("motion")
    context = motion.GetMyContextFromRoot(result.context)
    footholds = motion.GetOutputPort("footholds").Eval(context).reshape(4, 3)
    radius = named_scenario("a1_trot").belief().foot_radius
    np.testing.assert_allclose(footholds[:, 2], radius, atol=1e-12)
    # Every foothold near its hip's stance point at the trunk's position.
    p_WB = result.logs["p_WB_est"][-1]
    assert np.all(np.abs(footholds[:, 0] - p_WB[0]) < 0.4)


def test_the_mpc_forces_turn_with_the_heading():
    """The legs apply F_des in the heading frame: a world force along y is
    the trunk's −x at yaw −90°, its +x at +90°; at yaw 0 the world's."""
    from quad_drake.forces.convex_mpc import heading_forces
    F_W = np.tile([0.0, 10.0, 60.0], (4, 1))
    np.testing.assert_allclose(heading_forces(F_W, 0.0), F_W, atol=1e-15)
    np.testing.assert_allclose(heading_forces(F_W, np.pi / 2)[0], [10.0, 0.0, 60.0], atol=1e-12)
    np.testing.assert_allclose(heading_forces(F_W, -np.pi / 2)[0], [-10.0, 0.0, 60.0],
                               atol=1e-12)


@pytest.mark.parametrize("name, text", [
    ("a1_trot_push", "{duration: 3.0, disturbance: {start_time: 2.0}}"),
    ("a1_trot_slope", "{duration: 2.5}"),
])
def test_pushed_and_sloped_trots_complete(name, text):
    """The push (5 N·s sideways, unknown) and the 10° slope: no fall, no
    stance slip of a centimetre."""
    scenario = named_scenario(name, text)
    result = simulate(scenario)
    assert result.status == "completed"
    metrics = run_metrics(result.logs, 1.0, scenario.description().effort_limits)
    assert metrics["max_slip_m"] < 0.01


def test_a1_trot_turns_at_its_yaw_rate():
    """0.5 m/s and 0.5 rad/s: after 2 s the mean yaw rate within 10 % and
    the forward speed within 10 % of the command (4 s of a 10 s scenario)."""
    scenario = named_scenario("a1_trot_turn", "{duration: 4.0}")
    result = simulate(scenario)
    assert result.status == "completed"
    metrics = run_metrics(result.logs, 1.0, scenario.description().effort_limits)
    assert metrics["yaw_rate_command_radps"] == pytest.approx(0.5, rel=1e-9)
    assert metrics["yaw_rate_mean_radps"] == pytest.approx(0.5, rel=0.1)
    assert metrics["speed_forward_mps"] == pytest.approx(0.5, rel=0.1)


def test_the_recording_shows_the_footholds_and_the_mpc_path(tmp_path):
    from quad_drake.simulation import run_scenario
    summary = run_scenario(named_scenario("a1_trot", "{duration: 0.6}"), tmp_path,
                           progress=False, figures=True)
    assert summary["status"] == "completed"
    import base64
    import re
    html = (tmp_path / "recording.html").read_text()
    # The scene travels as base64 data URIs (as test_outputs reads it).
    scene = b"".join(base64.b64decode(blob) for blob in
                     re.findall(r'base64,([A-Za-z0-9+/=]+)"', html))
    for path in (b"/plan/foothold_0", b"/plan/foothold_3", b"/plan/mpc_0", b"/plan/mpc_9"):
        assert path in scene
    assert (tmp_path / "figures" / "gait_velocity.png").stat().st_size > 0
    assert summary["force_problem"]["mpc_failures"] == 0
    # The gait's period and the MPC's step as the rule chose them for the A1.
    assert summary["filled_in"]["motion.period"] == pytest.approx(0.8 * np.sqrt(0.2), rel=0.01)
    assert summary["filled_in"]["force_optimizer.dt"] == pytest.approx(0.06 * np.sqrt(0.2),
                                                                       rel=0.01)
    assert summary["force_problem"]["mpc_solve_time_median_s"] > 0


def test_the_paper_law_trots_on_the_mpc_forces():
    """`a1_trot_paper_law` (the hybrid law, its stance feet force-controlled,
    (41) off) tracking the MPC's forces: the same targets as the leg
    controller's over 4 s."""
    scenario = named_scenario("a1_trot_paper_law", "{duration: 4.0}")
    result = simulate(scenario)
    assert result.status == "completed"
    metrics = run_metrics(result.logs, 1.0, scenario.description().effort_limits)
    assert metrics["speed_forward_mps"] == pytest.approx(0.5, rel=0.1)
    assert metrics["max_tilt_deg"] < 5.0
    assert metrics["max_slip_m"] < 0.01
    assert metrics["torque_over_limit_fraction"] <= 0.001


def test_cost_of_transport_is_its_formula():
    """∫ Σ |τ q̇| dt / (m g d) on a made-up log: 2 s of one joint at
    τ q̇ = −3 W (braking counts) and another at +1 W, 1 m of travel, 12 kg."""
    from quad_drake.analysis.metrics import GRAVITY, cost_of_transport
    t = np.linspace(0.0, 2.0, 201)
    tau, v = np.zeros((201, 12)), np.zeros((201, 12))
    tau[:, 1], v[:, 1] = 3.0, -1.0
    tau[:, 4], v[:, 4] = 0.5, 2.0
    p = np.zeros((201, 3))
    p[:, 0] = np.linspace(0.0, 1.0, 201)
    logs = {"t": t, "tau_applied": tau, "v": v, "p_WB": p}
    # Each sample stands for the interval to the next: 200 of 0.01 s.
    assert cost_of_transport(logs, 12.0) == pytest.approx(4.0 * 2.0 / (12.0 * GRAVITY * 1.0))
    assert np.isnan(cost_of_transport(logs, None))


def test_touchdown_timing_matches_each_planned_touchdown_to_the_nearest_true_one():
    from quad_drake.analysis.metrics import touchdown_timing
    t = np.arange(0.0, 1.0, 0.005)
    planned = np.ones((len(t), 4))
    true = np.ones((len(t), 4))
    # FL planned down again at 0.3 s and 0.7 s, truly down 20 ms late and
    # 10 ms early; the other feet stand.
    planned[(t >= 0.2) & (t < 0.3), 0] = 0.0
    planned[(t >= 0.6) & (t < 0.7), 0] = 0.0
    true[(t >= 0.2) & (t < 0.32), 0] = 0.0
    true[(t >= 0.6) & (t < 0.69), 0] = 0.0
    rms, late = touchdown_timing({"t": t, "contact_planned": planned, "contact": true})
    assert rms == pytest.approx(np.sqrt((0.02 ** 2 + 0.01 ** 2) / 2))
    assert late == pytest.approx(0.02)
