"""The crawl: its plan (schedule, CoM margin, swing and load profiles), the
load weights, the load-bounded force problem, and one cycle in closed loop."""

import dataclasses
import re
import subprocess
import sys

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from conftest import named_scenario
from quad_drake.analysis.metrics import contact_lost
from quad_drake.control.computed_torque import believed_legs
from quad_drake.control.nominal_model import NominalModel
from quad_drake.conventions import LEG_NAMES, NUM_LEGS, P_BH, stance_feet_H
from quad_drake.forces.contact_load import ContactLoad
from quad_drake.forces.distribution import ForceDistributionProblem, ReferenceSolver
from quad_drake.forces.network import network_simulator, weighted_cost
from quad_drake.forces.wrench import NominalCom
from quad_drake.motion.crawl import LEG_ORDER, Crawl, CrawlPlan
from quad_drake.robot.similarity import Similarity
from quad_drake.simulation import simulate
from quad_drake.statics import grasp_matrix, support_margin

NOMINAL = NominalModel().resolve()
# The crawl as the plan uses it: every unset field the paper robot's.
CONFIG = Crawl(stability_margin=0.08).for_robot(NOMINAL.description)


@pytest.fixture(scope="module")
def plan():
    return CrawlPlan(CONFIG, NOMINAL)


def test_support_margin_is_the_signed_distance_to_the_polygon():
    square = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    assert support_margin(square, [0.0, 0.0]) == pytest.approx(1.0)
    assert support_margin(square, [0.7, 0.2]) == pytest.approx(0.3)
    assert support_margin(square, [2.0, 0.0]) == pytest.approx(-1.0)
    assert support_margin(square, [2.0, 2.0]) == pytest.approx(-np.sqrt(2))
    # A triangle: the point on the hypotenuse has margin 0.
    assert support_margin(square[:3], [0.0, 0.0]) == pytest.approx(0.0, abs=1e-15)
    # Two feet: a segment, minus the distance to it.
    assert support_margin(square[:2], [0.0, 0.5]) == pytest.approx(-0.5)
    assert np.isnan(support_margin(np.zeros((0, 2)), [0.0, 0.0]))


def test_legs_swing_one_at_a_time_in_the_lateral_sequence(plan):
    legs = [step.leg for step in plan.steps]
    names = [LEG_NAMES[leg] for leg in legs]
    assert names[:4] == ["RL", "FL", "RR", "FR"]
    assert all(leg == LEG_ORDER[i % 4] for i, leg in enumerate(legs))
    T = CONFIG.cycle_time()
    for a, b in zip(plan.steps, plan.steps[1:]):
        # A four-leg phase between swings, at least the two load ramps long.
        assert b.lift_off - a.touchdown >= 2 * CONFIG.load_ramp - 1e-12
    for step in plan.steps:
        assert step.touchdown - step.lift_off == pytest.approx((1 - CONFIG.duty_factor) * T)
    # In steady state each foot is on the ground duty_factor of a cycle.
    steps_RL = [s for s in plan.steps if s.leg == LEG_NAMES.index("RL")]
    assert steps_RL[1].lift_off - steps_RL[0].lift_off == pytest.approx(T)


def test_the_planned_com_is_inside_every_three_leg_support_by_the_margin(plan):
    # Every 10 ms from each foot's unloading to its touchdown, over the
    # whole walk (three cycles and the closing steps).
    worst = np.inf
    for step in plan.steps:
        for t in np.arange(step.lift_off - CONFIG.load_ramp, step.touchdown, 0.01):
            feet, _, _, contact = plan.feet_P(t)
            others = [leg for leg in range(NUM_LEGS) if leg != step.leg]
            worst = min(worst, support_margin(feet[others, :2], plan.com_P(t)))
    assert worst >= CONFIG.stability_margin


def test_the_planned_zmp_is_inside_every_three_leg_support_by_the_margin():
    # A fast swing (0.51 s; the swinging leg alone moves the ZMP by up to
    # 14 cm): the ZMP of the legs' planned motion, from Drake's momentum
    # below, and the trunk's path, on the path's grid within each window.
    config = Crawl(forward_speed=0.104, step_length=0.397, duty_factor=0.867,
                   load_ramp=0.131, cycles=1, stability_margin=0.08).for_robot(
                       NOMINAL.description)
    plan = CrawlPlan(config, NOMINAL)
    mass, weight = NOMINAL.total_mass(), NOMINAL.total_mass() * NOMINAL.gravity
    worst, farthest = np.inf, 0.0
    for step in plan.steps:
        for t in np.arange(step.lift_off - config.load_ramp, step.touchdown, 0.02):
            p, _, a = plan.trunk_P(t)
            com = np.append(plan.com_P(t), 0.0)  # on the level ground
            height = plan._height + NominalCom(NOMINAL)(legs_at(plan, t))[2]
            w = plan.legs_wrench(t)
            # Newton–Euler about the ZMP on the ground: the ground's moment
            # there has no horizontal part.
            force = mass * a + w[:3] + [0.0, 0.0, weight]
            zmp = com[:2] + (np.array([-w[4], w[3]]) - height * force[:2]) / force[2]
            feet, _, _, _ = plan.feet_P(t)
            others = [leg for leg in range(NUM_LEGS) if leg != step.leg]
            worst = min(worst, support_margin(feet[others, :2], zmp))
            farthest = max(farthest, np.linalg.norm(zmp - com[:2]))
    assert farthest > 0.05
    # The path's grid and its spline, and the ZMP here of the CoM's height
    # at rest: within the program's 5 mm buffer.
    assert worst >= config.stability_margin - 0.005


def legs_at(plan, t):
    """The plan's joint angles (12) at t, by the nominal lengths."""
    p = plan.trunk_P(t)[0]
    x_H = plan.feet_P(t)[0] - p - plan._p_BH
    return plan._leg_joint_angles(x_H[None], NOMINAL.stance_joint_positions()[None])[0]


def test_the_legs_planned_momentum_rate_is_drakes():
    # The legs' momentum [P; L about the whole CoM] in Drake's believed
    # legs (the trunk held: the trunk's own translation adds m a_B to P
    # and no moment about the CoM), differentiated at times of one swing,
    # against the plan's point masses and spins (the same fast swing).
    config = Crawl(forward_speed=0.104, step_length=0.397, duty_factor=0.867,
                   load_ramp=0.131, cycles=1).for_robot(NOMINAL.description)
    plan = CrawlPlan(config, NOMINAL)
    legs = believed_legs(NOMINAL, NOMINAL.theta())
    context = legs.CreateDefaultContext()
    com = NominalCom(NOMINAL)

    def momentum(t, dt=1e-4):
        q = legs_at(plan, t)
        legs.SetPositions(context, q)
        legs.SetVelocities(context, (legs_at(plan, t + dt) - legs_at(plan, t - dt)) / (2 * dt))
        h = legs.CalcSpatialMomentumInWorldAboutPoint(context, com(q))
        return np.concatenate([h.translational(), h.rotational()])

    step = plan.steps[1]
    errors, peaks = [], []
    for t in np.linspace(step.lift_off + 0.05, step.touchdown - 0.05, 9):
        dt = 0.005
        rate = (momentum(t + dt) - momentum(t - dt)) / (2 * dt)
        errors.append(plan.legs_wrench(t) - rate)
        peaks.append(rate)
    errors, peaks = np.abs(errors).max(axis=0), np.abs(peaks).max(axis=0)
    # The pitching moment the swing needs, 45 N·m, to 2 % of it (measured
    # 0.3 N·m: the 10 ms grid's differences); a leg lumped into one point
    # mass is 3 N·m off, the links' spin left out 20 N·m.
    assert peaks[4] > 40.0
    assert np.all(errors <= 0.02 * peaks.max()), (errors, peaks)


def test_the_walk_starts_and_ends_in_the_stance_and_advances_the_distance(plan):
    stance = stance_feet_H(NOMINAL.link_lengths[0]).ravel()
    for t in (0.0, plan.end_time, plan.end_time + 1.0):
        sample = plan.sample(t)
        np.testing.assert_allclose(sample.x, stance, atol=1e-12)
        np.testing.assert_array_equal(sample.xdot, 0.0)
        np.testing.assert_array_equal(sample.contact, 1.0)
        np.testing.assert_array_equal(sample.load, 1.0)
    assert plan.distance == pytest.approx(CONFIG.forward_speed * CONFIG.cycles
                                          * CONFIG.cycle_time())
    np.testing.assert_allclose(plan.trunk_P(plan.end_time)[0][:2], [plan.distance, 0.0])
    feet, _ = plan.footholds_at(plan.end_time)
    np.testing.assert_allclose(feet[:, 0] - P_BH[:, 0], plan.distance)


def test_the_desired_feet_are_smooth_and_their_rates_are_derivatives(plan):
    dt = 1e-5
    times = np.arange(0.5, plan.end_time, 0.0137)
    for t in times:
        xdot, xddot = plan.sample(t).xdot, plan.sample(t).xddot
        later, earlier = plan.sample(t + dt), plan.sample(t - dt)
        np.testing.assert_allclose(xdot, (later.x - earlier.x) / (2 * dt), atol=1e-6)
        np.testing.assert_allclose(xddot, (later.xdot - earlier.xdot) / (2 * dt), atol=5e-4)
    # Zero velocity relative to the ground at lift-off and touchdown.
    for step in plan.steps:
        for t in (step.lift_off, step.touchdown):
            _, v, _, _ = plan.feet_P(t)
            np.testing.assert_allclose(v[step.leg], 0.0, atol=1e-12)
    # The swing foot reaches step_height at mid-swing, and no stance foot
    # moves in the plan frame.
    step = plan.steps[4]
    feet, v, _, contact = plan.feet_P((step.lift_off + step.touchdown) / 2)
    assert feet[step.leg, 2] == pytest.approx(NOMINAL.foot_radius + CONFIG.step_height)
    np.testing.assert_array_equal(v[contact > 0.5], 0.0)


def test_a_foot_is_unloaded_before_lift_off_and_loaded_after_touchdown(plan):
    step = plan.steps[2]
    ramp = CONFIG.load_ramp
    loads = [plan.load(t)[step.leg] for t in np.linspace(step.lift_off - ramp,
                                                         step.lift_off, 50)]
    assert loads[0] == pytest.approx(1.0) and loads[-1] == 0.0
    assert np.all(np.diff(loads) <= 0)
    assert plan.load((step.lift_off + step.touchdown) / 2)[step.leg] == 0.0
    assert plan.load(step.touchdown + ramp / 2)[step.leg] == pytest.approx(0.5)
    assert plan.load(step.touchdown + ramp)[step.leg] == 1.0


def test_an_unreachable_margin_and_bad_fields_are_clear_errors():
    with pytest.raises(ValueError, match="stability_margin"):
        # Beyond the inscribed radius of any support triangle (0.41 m).
        CrawlPlan(Crawl(stability_margin=0.45), NOMINAL)
    with pytest.raises(ValueError, match="reach"):
        CrawlPlan(Crawl(step_length=2.0), NOMINAL)
    with pytest.raises(ValueError, match="reach"):
        CrawlPlan(Crawl(step_height=1.2), NOMINAL)
    with pytest.raises(ValueError, match="duty_factor"):
        Crawl(duty_factor=0.7).validate()
    with pytest.raises(ValueError, match="load_ramp"):
        Crawl(load_ramp=0.5).for_robot(NOMINAL.description)
    with pytest.raises(ValueError, match="cycles"):
        Crawl(cycles=0).validate()


def _offered(message):
    """{field: (low, high)} of the values a refusal offers for each field."""
    out = {}
    for name, sense, value in re.findall(r"(\w+) (<=|>=) ([0-9.e+-]+)", message):
        out[name] = (0.0, float(value)) if sense == "<=" else (float(value), np.inf)
    for name, low, high in re.findall(r"(\w+) in \[([0-9.e+-]+), ([0-9.e+-]+)\]", message):
        out[name] = (float(low), float(high))
    return out


@pytest.mark.parametrize("fields, broken", [
    # The swing (1 − 0.9) · 0.3 / 0.1 = 0.3 s, under 0.5 s.
    (dict(forward_speed=0.1, step_length=0.3, duty_factor=0.9, load_ramp=0.1), ["swing"]),
    # (4 · 0.8 − 3) · 5 / 2 − 0.2 = 0.3 s to cross in, under 0.35 s.
    (dict(forward_speed=0.06, step_length=0.3, duty_factor=0.8, load_ramp=0.1),
     ["crossing"]),
    # Both: a 0.4 s swing, 0.2 s to cross in.
    (dict(forward_speed=0.1, step_length=0.25, duty_factor=0.84, load_ramp=0.1),
     ["swing", "crossing"]),
])
def test_a_crawl_outside_the_gaits_envelope_is_refused_with_values_that_fit(fields, broken):
    def refusal(**changes):
        try:
            Crawl(**fields | changes).for_robot(NOMINAL.description)
        except ValueError as e:
            return str(e)
        return None

    message = refusal()
    assert "\n" not in message
    assert message.startswith("forward_speed, step_length, duty_factor, load_ramp:")
    assert all(f"min_{phase}_time" in message for phase in broken)
    offered = _offered(message)
    # The cycle's fields always; the ramp where the swing fits.
    assert {"forward_speed", "step_length"} <= set(offered)
    assert ("load_ramp" in offered) == (broken == ["crossing"])
    # Each value offered fits, alone, at its end; 1 % beyond it does not.
    for name, (low, high) in offered.items():
        for end, beyond in ((low, 0.99), (high, 1.01)):
            if 0.0 < end < np.inf:
                assert refusal(**{name: end}) is None, (name, end)
                assert "min_" in refusal(**{name: end * beyond}), (name, end)
    # The envelope unchecked when asked.
    assert refusal(min_swing_time=0.0, min_crossing_time=0.0) is None


@pytest.mark.parametrize("terrain", ["terrain", "believed_terrain"])
def test_a_crawl_on_a_slope_steeper_than_it_is_held_to_is_refused_naming_both_fields(terrain):
    from quad_drake.scenario import ScenarioError

    # At 20° and its 8 cm margin `crawl` lost its support for 18 ms; at
    # 17.5° it kept +6.2 cm (docs/results.md): 17.5° is the bound.
    slope = "!Slope {angle_deg: %s, heading_deg: 0.0}"
    with pytest.raises(ScenarioError) as refused:
        named_scenario("crawl", "{%s: %s}" % (terrain, slope % 17.6))
    message = str(refused.value)
    assert "\n" not in message
    assert message.startswith(f"{terrain}.angle_deg, motion.max_slope_deg:")
    assert "angle_deg <= 17.5 fits" in message
    assert named_scenario("crawl", "{%s: %s}" % (terrain, slope % 17.5)).motion.max_slope_deg \
        == 17.5
    # Unchecked when asked; a bound below zero is not a bound.
    named_scenario("crawl", "{%s: %s, motion: !Crawl {max_slope_deg: 0.0}}"
                   % (terrain, slope % 20.0))
    with pytest.raises(ScenarioError, match=r"motion\.max_slope_deg: must be >= 0"):
        named_scenario("crawl", "{motion: !Crawl {max_slope_deg: -1.0}}")


def test_the_gaits_envelope_scales_with_the_robot():
    # On the A1 (ℓ = 0.2) times scale by √ℓ: its 0.3 s swing is the paper
    # robot's 0.67 s, inside the envelope.
    a1 = named_scenario("a1_crawl").description()
    scale = np.sqrt(Similarity.of(a1).length)
    crawl = Crawl(forward_speed=0.05, step_length=0.1).for_robot(a1)
    assert crawl.min_swing_time == pytest.approx(0.5 * scale)
    assert crawl.min_crossing_time == pytest.approx(0.35 * scale)
    assert (1 - crawl.duty_factor) * crawl.cycle_time() == pytest.approx(0.3)
    with pytest.raises(ValueError, match="min_swing_time"):
        Crawl(forward_speed=0.05, step_length=0.1, load_ramp=0.05).for_robot(
            NOMINAL.description)


@pytest.mark.parametrize("crawl, field", [
    ("{stability_margin: 0.6}", "stability_margin"),
    ("{step_length: 2.0}", "step_length"),
])
def test_a_crawl_that_cannot_be_planned_exits_2_with_one_line(crawl, field, tmp_path):
    """The plan's own checks (a path keeping the margin, every foot within
    reach) are the scenario's errors: one line naming the field, exit 2,
    before anything is simulated."""
    result = subprocess.run(
        [sys.executable, "-m", "quad_drake.cli", "simulate", "--scenario_name", "crawl",
         "--scenario_text", f"{{motion: !Crawl {crawl}}}", "--no-recording", "--no-figures",
         "--out", str(tmp_path)],
        capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [result.stderr.strip()]
    assert result.stderr.startswith("quad-drake: scenario error: motion: crawl:")
    assert field in result.stderr
    assert not (tmp_path / "crawl" / "log.npz").exists()


def load_after(contact_sequence, planned_sequence, period=0.01, ramp=0.05):
    """ContactLoad's output after each of its samples, the inputs fixed per
    sample, from the start (r = 1)."""
    system = ContactLoad(period, ramp)
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    out = []
    for k, (contact, planned) in enumerate(zip(contact_sequence, planned_sequence)):
        system.contact_input.FixValue(context, contact)
        system.load_planned_input.FixValue(context, planned)
        simulator.AdvanceTo((k + 0.5) * period)
        out.append(system.load_output.Eval(context).copy())
    return np.array(out)


def test_contact_load_ramps_feet_in_and_out_at_a_bounded_rate():
    up, down = np.array([0.0, 1, 1, 1]), np.ones(4)
    swing, stance = np.array([0.0, 1, 1, 1]), np.ones(4)
    # Planned touchdown at sample 2; the foot lands late, at sample 5: its
    # load then rises over the 5 samples of the ramp, from 0.
    loads = load_after([up] * 5 + [down] * 7, [swing] * 2 + [stance] * 10)
    np.testing.assert_allclose(loads[:5, 0], 0.0)
    np.testing.assert_allclose(loads[5:10, 0], [0.2, 0.4, 0.6, 0.8, 1.0])
    np.testing.assert_allclose(loads[:, 1:], 1.0)
    # Down early (sample 1) while the plan still swings: no load until the
    # plan's own ramp (here a step to 0.5 at sample 3), then the lesser.
    planned = [swing] * 3 + [np.array([0.5, 1, 1, 1])] * 3
    loads = load_after([up] + [down] * 5, planned)
    np.testing.assert_allclose(loads[:3, 0], 0.0)
    np.testing.assert_allclose(loads[3:, 0], [0.2, 0.4, 0.5])
    # A stance foot that chatters keeps most of its load; one that stays
    # off the ground is unloaded over the ramp.
    loads = load_after([down, up, down, up, down], [stance] * 5)
    np.testing.assert_allclose(loads[:, 0], [1.0, 0.8, 1.0, 0.8, 1.0])
    loads = load_after([up] * 6, [stance] * 6)
    np.testing.assert_allclose(loads[:, 0], [0.8, 0.6, 0.4, 0.2, 0.0, 0.0], atol=1e-12)


def test_a_load_weight_moves_a_foots_force_continuously_to_zero():
    feet = P_BH + stance_feet_H(0.4) + [0.0, 0.0, -0.03]
    G = grasp_matrix(feet - [0.1, -0.1, 0.0])
    W = np.array([5.0, -3.0, 294.0, 1.0, -2.0, 0.5])
    solver = ReferenceSolver(ForceDistributionProblem(G=G, W=W, mu=0.6))
    full = previous = solver.solve()
    for load in np.linspace(1.0, 0.0, 21)[1:-1]:
        F = solver.solve(G, W, weighted_cost(np.eye(12), [load, 1.0, 1.0, 1.0]))
        np.testing.assert_allclose(G @ F, W, atol=1e-6)
        # Σ |f_i|²/ℓ_i: the foot's share shrinks with ℓ, by at most 10 N per
        # 5 % step of ℓ (its four-leg share is ≈ 75 N; the steepest part is
        # near ℓ = 0, where the ramp's smoothstep moves slowest).
        assert F[2] < previous[2]
        assert np.abs(F - previous).max() <= 10.0
        previous = F
    # At ℓ = 5 % the foot keeps under a fifth of its full-load force.
    assert np.linalg.norm(previous[:3]) < 0.2 * np.linalg.norm(full[:3])
    # The network (22) converges to the same weighted optimum.
    problem = ForceDistributionProblem(G=G, W=W, mu=0.6)
    simulator, network = network_simulator(problem)
    network.load_input.FixValue(simulator.get_mutable_context(), [0.3, 1.0, 1.0, 1.0])
    simulator.AdvanceTo(0.2)
    np.testing.assert_allclose(
        network.network_forces(simulator.get_context()),
        solver.solve(G, W, weighted_cost(np.eye(12), [0.3, 1.0, 1.0, 1.0])), atol=1e-4)


@pytest.fixture(scope="module")
def one_cycle():
    # With the push estimated (there is none): the observer must not read
    # the swinging legs as one.
    scenario = named_scenario("crawl", "{motion: !Crawl {cycles: 1, stability_margin: 0.08},"
                                       " push_knowledge: estimated}")
    plan = CrawlPlan(scenario.motion, scenario.belief())
    scenario.duration = plan.end_time + 0.3
    return plan, simulate(scenario)


def test_one_cycle_walks_the_distance_and_ends_standing(one_cycle):
    plan, result = one_cycle
    logs = result.logs
    assert result.status == "completed"
    np.testing.assert_array_equal(logs["contact"][-1], 1.0)
    advanced = logs["p_WB"][-1, 0] - logs["p_WB"][0, 0]
    assert advanced >= 0.8 * plan.distance
    # Positive static margin throughout, once the feet are down.
    assert np.nanmin(logs["stability_margin"][logs["t"] > 0.05]) > 0.0
    assert np.degrees(np.abs(logs["rpy_WB"][:, :2]).max()) < 3.0


def test_three_leg_support_has_a_zero_swing_force_and_balances_the_wrench(one_cycle):
    _, result = one_cycle
    logs = result.logs
    three = (logs["stance"] > 0).sum(axis=1) == 3
    assert three.sum() > 200  # four swings of 0.75 s at 166 Hz
    F = logs["F_des"][three].reshape(-1, 4, 3)
    swing = logs["stance"][three] == 0
    np.testing.assert_array_equal(F[swing], 0.0)
    # The other three feet supply W to the network's tracking error (its
    # RMS is ≈ 0.1 % of the load in the stance scenarios; here W moves
    # faster: 2 N of 294 N).
    for F_i, W_i, p_i, s_i in zip(F, logs["W"][three], logs["p_CF"][three],
                                  logs["stance"][three]):
        G = grasp_matrix(p_i.reshape(4, 3))
        assert np.abs(G @ F_i.ravel() - W_i)[:3].max() < 2.0


def test_the_desired_force_has_no_step_at_lift_off_or_touchdown(one_cycle):
    _, result = one_cycle
    logs = result.logs
    # A foot carries ≈ 75 N in the stance; unloaded in a step, F_d would
    # jump by that much in one sample. With the load ramps the largest
    # change per 6 ms sample stays below 10 N.
    jump = np.abs(np.diff(logs["F_des"][logs["t"] > 0.5], axis=0)).max()
    assert jump < 10.0


def test_a_walk_loses_contact_only_when_its_support_is_lost(one_cycle):
    _, result = one_cycle
    logs = dict(result.logs)
    # Feet leave the ground by plan; the support polygon kept the CoM.
    assert (logs["contact"] < 0.5).any()
    assert not contact_lost(logs)
    logs["stability_margin"] = logs["stability_margin"].copy()
    logs["stability_margin"][len(logs["t"]) // 2] = -0.01
    assert contact_lost(logs)


def test_the_push_observer_does_not_read_a_swinging_leg_as_a_push(one_cycle):
    # Without the legs' own momentum it read 6 N (x, z) and 15 N·m (pitch)
    # RMS of push in three-leg support (docs/results.md); with it, below 1 N
    # and 5 N·m in the three-cycle crawl.
    _, result = one_cycle
    logs = result.logs
    three = (logs["contact_planned"].sum(axis=1) == 3) & (logs["t"] > 1.0)
    rms = np.sqrt(np.mean(logs["w_ext_error"][three] ** 2, axis=0))
    assert np.all(rms[:3] <= 3.0) and np.all(rms[3:] <= 6.0), rms


def _searched_motion(name, recentre_time=None):
    """(plan, CrawlMotion, simulator, context) of ``name``'s crawl, its
    contact input fixed to every foot down."""
    from quad_drake.motion.crawl import CrawlMotion
    scenario = named_scenario(name)
    motion = scenario.motion if recentre_time is None else dataclasses.replace(
        scenario.motion, search_recentre_time=recentre_time)
    plan = CrawlPlan(motion, scenario.belief())
    system = CrawlMotion(plan, 0.005)
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    system.contact_input.FixValue(context, np.ones(NUM_LEGS))
    return plan, system, simulator, context


@pytest.mark.parametrize("name, recentred", [("crawl_steps", True), ("crawl", False)])
def test_a_late_touchdown_is_searched_for_and_the_trunk_keeps_its_height(name, recentred):
    """A foot measured up 0.1 s past its planned touchdown: its target
    moves down at search_speed and stays there once the foot is down. On
    the plane z = 0 the offset is held as is (the flat crawl as it was);
    off it the offsets' weighted mean m is taken out of the feet found down
    over τ = 0.3 s: 0.15 s later the other three targets are raised by a
    part of δ/3 (the trunk lowered back toward its path) and the found foot
    keeps most of its offset relative to them."""
    plan, system, simulator, context = _searched_motion(name)
    step = plan.steps[4]
    down = np.ones(NUM_LEGS)
    simulator.AdvanceTo(step.touchdown)
    down[step.leg] = 0.0
    system.contact_input.FixValue(context, down)
    simulator.AdvanceTo(step.touchdown + 0.1)
    depth = context.get_discrete_state(0).value()[step.leg]
    assert depth == pytest.approx(0.1 * plan.config.search_speed, rel=0.06)
    system.contact_input.FixValue(context, np.ones(NUM_LEGS))
    held = step.touchdown + 0.1 + 0.15
    # The other three stay planned down meanwhile.
    assert all(other.lift_off > held or other.touchdown < step.touchdown
               for other in plan.steps if other is not step)
    simulator.AdvanceTo(held)
    assert context.get_discrete_state(0).value()[step.leg] == depth
    x = system.x_des_output.Eval(context)[:12].reshape(NUM_LEGS, 3)
    offset = x[:, 2] - plan.sample(held).x.reshape(NUM_LEGS, 3)[:, 2]
    others = [leg for leg in range(NUM_LEGS) if leg != step.leg]
    if not recentred:
        assert plan.recentre_time == np.inf
        assert offset[others] == pytest.approx(np.zeros(3), abs=1e-12)
        assert offset[step.leg] == pytest.approx(-depth, abs=1e-12)
        return
    assert plan.recentre_time == pytest.approx(0.3)
    assert np.all((0.05 * depth / 3 < offset[others]) & (offset[others] < depth / 3))
    assert -depth < offset[step.leg] < -0.5 * depth


def test_the_plan_rolls_a_stance_foot_as_its_shank_turns():
    """Off the plane z = 0 a stance foot's planned centre moves by
    r (Δφ × n), Δφ the rotation vector of its foot body (R_x(q1) R_y(q2 +
    q3) on the level trunk) since touchdown, from the joint angles of the
    believed lengths; on it the centre stays on its foothold."""
    from pydrake.math import RotationMatrix
    from pydrake.common.eigen_geometry import AngleAxis
    scenario = named_scenario("crawl_slope")
    plan = CrawlPlan(scenario.motion, scenario.belief())
    r = scenario.belief().foot_radius
    step, after = plan.steps[4], plan.steps[8]
    assert after.leg == step.leg
    n = np.asarray(scenario.believed_ground().normal_at(step.p_to[:2]))

    def foot_rotation(t):
        p_B = plan.trunk_P(t)[0]
        feet = plan.feet_P(t)[0]
        q = plan._leg_joint_angles((feet - p_B - plan._p_BH)[None],
                                   scenario.belief().stance_joint_positions()[None])[0]
        q1, q2, q3 = q[3 * step.leg:3 * step.leg + 3]
        return (RotationMatrix.MakeXRotation(q1) @ RotationMatrix.MakeYRotation(q2 + q3))

    start = foot_rotation(step.touchdown)
    for t in np.linspace(step.touchdown, after.lift_off, 5)[1:]:
        turn = AngleAxis((foot_rotation(t) @ start.inverse()).matrix())
        expected = step.p_to + r * np.cross(turn.angle() * turn.axis(), n)
        rolled = plan.feet_P(t)[0][step.leg]
        assert np.linalg.norm(rolled - step.p_to) > 1e-3  # millimetres of rolling
        # To 5 % of the rolling (measured 3 %): the plan's joint angles
        # are those of the centres not rolled, and the angle is
        # integrated on the grid.
        assert np.linalg.norm(rolled - expected) < 0.05 * np.linalg.norm(rolled - step.p_to)
    flat = CrawlPlan(named_scenario("crawl").motion, named_scenario("crawl").belief())
    first = flat.steps[4]
    for t in np.linspace(first.touchdown, flat.steps[8].lift_off, 5):
        assert np.array_equal(flat.feet_P(t)[0][first.leg], first.p_to)
