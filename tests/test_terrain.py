"""The terrain: its geometry and contact frames, the plant's boxes and the
stance on them, and the force problem in each foot's contact frame."""

import math

import numpy as np
import pytest

from conftest import named_scenario
from quad_drake.forces.distribution import (
    ForceDistributionProblem, friction_pyramid, infeasibility_reason)
from quad_drake.forces.optimizer import contact_frame_rotation, stance_wrench_context
from quad_drake.forces.torque_limits import LegStatics, TorqueLimits
from quad_drake.forces.wrench import DesiredWrench
from quad_drake.robot.similarity import Similarity
from quad_drake.scenario import ScenarioError
from quad_drake.simulation import simulate
from quad_drake.statics import grasp_matrix
from quad_drake.station import build_diagram, build_station
from quad_drake.terrain import (
    Flat, Slope, Steps, contact_frame, contact_frames, foot_centre_heights)

TERRAINS = [Slope(15.0, 0.0), Slope(20.0, 90.0), Slope(10.0, 210.0)]


@pytest.mark.parametrize("terrain", TERRAINS)
def test_a_slope_rises_along_its_heading_and_its_frame_is_the_papers(terrain):
    a, h = math.radians(terrain.angle_deg), math.radians(terrain.heading_deg)
    uphill = np.array([math.cos(h), math.sin(h)])
    assert terrain.height_at(2.0 * uphill) == pytest.approx(2.0 * math.tan(a))
    # Across the fall line the height does not change.
    assert terrain.height_at([-uphill[1], uphill[0]]) == pytest.approx(0.0, abs=1e-15)
    R = contact_frame(terrain, [0.3, -0.2])
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-15)
    assert np.linalg.det(R) == pytest.approx(1.0)
    o, t, n = R.T
    # n is normal to the surface: along the plane's two tangents z changes
    # by the height's change.
    for d in (uphill, np.array([-uphill[1], uphill[0]])):
        step = np.append(d, terrain.height_at(d) - terrain.height_at([0, 0]))
        assert np.dot(step, n) == pytest.approx(0.0, abs=1e-12)
    assert n[2] == pytest.approx(math.cos(a))
    # o is the world x on the tangent plane: no y part in it beyond what
    # the projection adds, and t = n × o.
    x = np.array([1.0, 0.0, 0.0])
    np.testing.assert_allclose(o, (x - x @ n * n) / np.linalg.norm(x - x @ n * n))
    np.testing.assert_allclose(t, np.cross(n, o))


def test_flat_ground_and_steps_have_world_contact_frames():
    assert contact_frames(Flat(), np.zeros((4, 2))) is None
    assert contact_frames(Steps(), np.zeros((4, 2))) is None
    assert contact_frames(Slope(0.0), np.zeros((4, 2))) is None
    np.testing.assert_array_equal(contact_frame(Flat(), [1.0, 2.0]), np.eye(3))


def test_steps_rise_tread_by_tread_and_stay_at_the_top():
    steps = Steps(rise=0.1, run=0.6, count=3, start_x=0.5)
    heights = [steps.height_at([x, 0.0]) for x in (0.0, 0.49, 0.51, 1.2, 1.8, 5.0)]
    np.testing.assert_allclose(heights, [0.0, 0.0, 0.1, 0.2, 0.3, 0.3])


@pytest.mark.parametrize("terrain, message", [
    (Slope(angle_deg=75.0), "angle_deg"), (Steps(rise=-0.1), "rise"),
    (Steps(count=0), "count"), (Steps(start_x=9.5), "start_x")])
def test_an_unusable_terrain_is_named(terrain, message):
    with pytest.raises(ValueError, match=message):
        terrain.validate()


@pytest.mark.parametrize("text, message", [
    ("{terrain: !Steps {start_x: 0.3}}", "terrain.start_x: the robot starts on the flat"),
    ("{terrain: !Slope {angle_deg: 61.0}}", "terrain.angle_deg"),
    ("{believed_terrain: !Steps {run: 0.0}}", "believed_terrain.run"),
    ("{terrain: !Hill {}}", "unknown type !Hill")])
def test_a_scenario_names_its_unusable_terrain(text, message):
    with pytest.raises(ScenarioError, match=message):
        named_scenario("paper", text)


@pytest.mark.parametrize("robot, terrain", [
    ("paper", "!Slope {angle_deg: 15.0}"), ("paper", "!Slope {angle_deg: 12.0, heading_deg: 60.0}"),
    ("a1", "!Slope {angle_deg: 15.0, heading_deg: 90.0}"), ("paper", "!Steps {start_x: 0.9}")])
def test_every_run_starts_standing_on_the_true_terrain(robot, terrain):
    scenario = named_scenario("paper", "{robot: {model: %s}, terrain: %s}" % (robot, terrain))
    station = build_station(scenario)
    context = station.CreateDefaultContext()
    p_WF = station.GetOutputPort("p_WF").Eval(context).reshape(4, 3)
    r = scenario.description().foot_radii
    truth = scenario.terrain
    for foot, radius in zip(p_WF, r):
        # The foot sphere touches the surface: its centre is r along the
        # normal from it.
        n = truth.normal_at(foot[:2])
        depth = (foot[2] - truth.height_at(foot[:2])) * n[2]
        assert depth == pytest.approx(radius, abs=1e-9)
    # The trunk level at the stance height above the ground at the origin.
    np.testing.assert_allclose(station.GetOutputPort("rpy_WB").Eval(context), 0.0, atol=1e-12)
    assert station.GetOutputPort("p_WB").Eval(context)[2] == pytest.approx(
        scenario.description().stance_height)


def test_the_plants_boxes_carry_the_robot_where_the_terrain_says():
    # Half a second standing with joint PD: the feet rest on the slope.
    scenario = named_scenario("stand", "{duration: 0.5, terrain: !Slope {angle_deg: 10.0}}")
    result = simulate(scenario)
    assert result.status == "completed"
    p_WF = result.logs["p_WF"][-1].reshape(4, 3)
    heights = np.array([scenario.terrain.height_at(p[:2]) for p in p_WF])
    # Resting within the contact's compliance (1e6 N/m: < 1 mm).
    np.testing.assert_allclose(p_WF[:, 2] - heights, 0.03 / math.cos(math.radians(10.0)),
                               atol=1e-3)
    assert np.all(result.logs["contact"][-1] == 1.0)


def test_the_grasp_matrix_takes_the_believed_contact_frames():
    scenario = named_scenario("slope_stand")
    nominal = scenario.belief()
    R_WC = nominal.contact_frames()
    np.testing.assert_allclose(R_WC[0], contact_frame(Slope(15.0), [0.0, 0.0]))
    wrench = DesiredWrench(nominal, scenario.push().p_BQ)
    context = stance_wrench_context(wrench, nominal)
    G = wrench.G_output.Eval(context).reshape(6, 12)
    p_CF = wrench.p_CF_output.Eval(context).reshape(4, 3)
    np.testing.assert_allclose(G, grasp_matrix(p_CF) @ contact_frame_rotation(R_WC),
                               atol=1e-12)
    # The believed stance puts every foot centre on the believed slope.
    p_BF = nominal.p_BH() + nominal.stance_feet_H()
    z_W = p_BF[:, 2] + nominal.stance_height
    slope = scenario.terrain
    np.testing.assert_allclose(
        z_W, [slope.height_at(p[:2]) + 0.03 / math.cos(math.radians(15.0)) for p in p_BF],
        atol=1e-12)


def test_the_torque_rows_act_on_the_contact_frame_forces():
    # The A1's rows on a slope: the same joint torque of a force whichever
    # frame the force is written in.
    scenario = named_scenario("a1_stand_push", "{terrain: !Slope {angle_deg: 12.0}}")
    nominal = scenario.belief()
    limits = TorqueLimits.of(nominal, 0.2, np.inf)
    flat = TorqueLimits(limits.limits, limits.joints)
    statics_system = LegStatics(nominal)
    context = statics_system.CreateDefaultContext()
    statics_system.q_input.FixValue(context, nominal.stance_joint_positions())
    statics_system.GetInputPort("theta_hat").FixValue(context, nominal.theta().ravel())
    statics = statics_system.statics_output.Eval(context)
    feet = np.arange(4)
    A_C, c_C, _ = limits.rows(statics, feet)
    A_W, c_W, _ = flat.rows(statics, feet)
    F_C = np.random.default_rng(0).normal(0.0, 40.0, 12)
    F_W = contact_frame_rotation(limits.R_WC) @ F_C
    np.testing.assert_allclose(A_C @ F_C, A_W @ F_W, atol=1e-9)
    np.testing.assert_allclose(c_C, c_W, rtol=1e-12)


@pytest.mark.parametrize("facets", [4, 8, 16])
def test_the_polyhedron_is_inscribed_in_the_cone(facets):
    mu = 0.6
    S = friction_pyramid(mu, 1, facets)
    assert S.shape == (facets, 3)
    # Every vertex of the polygon f_n = 1 lies on the cone's circle: the
    # polyhedron's edges are on the cone.
    phi = 2 * np.pi * (np.arange(facets) + 0.5) / facets
    vertices = np.column_stack([mu * np.cos(phi), mu * np.sin(phi), np.ones(facets)])
    assert np.max(S @ vertices.T) == pytest.approx(0.0, abs=1e-12)
    # Its inradius, the shear it admits in its worst direction.
    assert -S[0, 2] == pytest.approx(mu * np.cos(np.pi / facets))


def test_the_shear_reason_is_stated_in_the_common_contact_frame():
    # Four feet on a 35° slope with μ = 0.6: the weight's share along the
    # fall line is tan 35° = 0.70 of the normal, past the pyramid's 0.42.
    R = contact_frame(Slope(35.0), [0.0, 0.0])
    feet = np.array([[0.7, 0.6, -1.0], [0.7, -0.6, -1.0], [-0.7, 0.6, -1.0], [-0.7, -0.6, -1.0]])
    G = grasp_matrix(feet, np.stack([R] * 4))
    problem = ForceDistributionProblem(G=G, W=[0.0, 0.0, 300.0, 0.0, 0.0, 0.0], mu=0.6)
    assert "too much shear" in infeasibility_reason(problem)


def simulated(name):
    """(the named scenario, its run)."""
    scenario = named_scenario(name)
    return scenario, simulate(scenario)


@pytest.fixture(scope="module", params=["slope_stand", "a1_slope_stand", "slope_stand_parallel",
                                        "a1_slope_stand_parallel"])
def slope_stand(request):
    """The paper robot's and the A1's stance on the 15° slope (the A1's θ̂
    bounded: unbounded, it goes unstable at 11 s), the trunk level and
    parallel to the slope."""
    return simulated(request.param)


def test_slope_stand_stands_ten_seconds_on_its_feet(slope_stand):
    scenario, result = slope_stand
    logs = result.logs
    assert result.status == "completed" and result.simulated_time == pytest.approx(10.0)
    down = logs["t"] > 0.05
    assert np.all(logs["contact"][down] == 1.0)
    # Slip per stance (Drake's slip speed integrated): well under 1 cm.
    slip = np.sum(logs["v_slip"][down] * np.diff(logs["t"], append=logs["t"][-1])[down, None],
                  axis=0)
    assert np.all(slip < 0.01)
    # The trunk held as designed (±3°: level, or parallel to the slope),
    # the CoM inside the support polygon along gravity.
    pitch = -15.0 if scenario.trunk_attitude == "terrain" else 0.0
    assert np.degrees(np.abs(logs["rpy_WB"][:, :2] - np.radians([0.0, pitch]))).max() < 3.0
    assert np.degrees(np.abs(logs["rpy_DB"][:, :2]).max()) < 3.0
    assert np.nanmin(logs["stability_margin"][down]) > 0.0


def test_on_a_slope_the_forces_stay_in_the_pyramid_about_the_believed_normal(slope_stand):
    scenario, result = slope_stand
    F = result.logs["F_des"].reshape(-1, 4, 3)
    mu_p = scenario.force_optimizer.mu / math.sqrt(2)
    assert np.all(np.abs(F[..., :2]) <= 1.01 * mu_p * F[..., 2:])


def test_on_a_slope_the_mean_force_is_the_weight_in_the_contact_frames(slope_stand):
    scenario, result = slope_stand
    logs = result.logs
    # Nine whole periods of the 1 Hz push, which averages out.
    window = (logs["t"] >= 1.0) & (logs["t"] < 10.0)
    R = scenario.belief().contact_frames()[0]
    weight = scenario.description().total_mass * 9.81
    expected = R.T @ np.array([0.0, 0.0, weight])
    for key in ("F_meas", "F_des"):
        total = logs[key][window].reshape(-1, 4, 3).sum(axis=1).mean(axis=0)
        assert np.linalg.norm(total - expected) < 0.02 * weight, key
    # The friction used is the slope's tangent plus the push's share.
    used = result.logs["friction_ratio_measured"][logs["t"] > 0.1]
    assert math.tan(math.radians(15.0)) < np.nanmax(used) < scenario.force_optimizer.mu


def test_a_slope_believed_flat_ends_with_a_status_that_names_why():
    result = simulate(named_scenario("slope_stand_believed_flat", "{duration: 4.0}"))
    assert result.status.startswith(("stopped: trunk fell", "infeasible: ")), result.status
    for key in ("F_des", "F_meas", "tau", "p_WB"):
        assert np.all(np.isfinite(result.logs[key])), key


def test_flat_ground_builds_no_contact_frame_rotation():
    built = build_diagram(named_scenario("paper"))
    names = {system.get_name() for system in built.diagram.GetSystems()}
    assert not names & {"F_des_to_world", "F_meas_to_contact"}
    built = build_diagram(named_scenario("slope_stand"))
    names = {system.get_name() for system in built.diagram.GetSystems()}
    assert {"F_des_to_world", "F_meas_to_contact"} <= names


def _plan(name, text="{}"):
    from quad_drake.motion.crawl import CrawlPlan
    scenario = named_scenario(name, text)
    return scenario, CrawlPlan(scenario.motion, scenario.belief())


@pytest.mark.parametrize("name", ["crawl_slope", "crawl_slope_down", "crawl_steps", "a1_crawl_slope",
                                  "a1_crawl_steps"])
def test_the_crawls_footholds_lie_on_the_believed_surface_off_the_edges(name):
    scenario, plan = _plan(name)
    terrain, r = scenario.believed_ground(), scenario.belief().foot_radius
    margin = r + plan.config.edge_margin
    for step in plan.steps:
        n = terrain.normal_at(step.p_to[:2])
        assert step.p_to[2] == pytest.approx(terrain.height_at(step.p_to[:2]) + r / n[2])
        for edge in getattr(terrain, "edges", lambda: [])():
            assert abs(step.p_to[0] - edge) >= margin - 1e-12
    # Every foot ends on the top tread of the stairs.
    if isinstance(terrain, Steps):
        last = {step.leg: step.p_to for step in plan.steps}
        assert all(terrain.tread_at(p[0]) == terrain.count for p in last.values())


@pytest.mark.parametrize("name", ["crawl_slope", "crawl_steps", "a1_crawl_steps"])
def test_a_swing_stays_above_the_ground_as_a_swing_over_flat_ground_does(name):
    """From where its foot rolled to (its rise planned from there), every
    swing clears the ground by b(τ) step_height all along."""
    from quad_drake.motion.crawl import _bump
    scenario, plan = _plan(name)
    terrain, r = scenario.believed_ground(), scenario.belief().foot_radius
    h = plan.config.step_height
    for step in plan.steps:
        for tau in np.linspace(0.05, 0.95, 37):
            feet, _, _, _ = plan.feet_P(step.lift_off + tau * (step.touchdown - step.lift_off))
            p = feet[step.leg]
            # The foot centre over where it would rest (on stairs, anywhere
            # within its radius: over an edge).
            reach = (-r, 0.0, r) if isinstance(terrain, Steps) else (0.0,)
            rest = max(foot_centre_heights(terrain, [p[:2] + [dx, 0.0]], r)[0] for dx in reach)
            assert p[2] - rest >= _bump(tau)[0] * h - 1e-9


@pytest.mark.parametrize("name", ["crawl_steps", "a1_crawl_steps"])
def test_a_foot_rolls_toward_no_edge_past_its_clearance(name):
    """A foothold behind a riser is placed back by the roll of its stance:
    where the foot lifts (rolled), it is still the foot radius plus the
    edge margin from every edge, to 0.2 mm (the roll of the second plan
    against the first's)."""
    scenario, plan = _plan(name)
    clearance = scenario.belief().foot_radius + plan.config.edge_margin
    edges = scenario.believed_ground().edges()
    # Every swing but the first of each leg starts rolled by millimetres.
    rolls = [np.linalg.norm(step.p_from - plan.footholds_at(step.lift_off - 1e-6)[0][step.leg])
             for step in plan.steps]
    assert sum(roll > 1e-3 for roll in rolls) >= len(rolls) - 4
    for step in plan.steps:
        assert min(abs(step.p_from[0] - e) for e in edges) >= clearance - 2e-4


def test_the_trunk_height_follows_the_footholds_and_the_flat_plan_is_level():
    scenario, plan = _plan("crawl_slope")
    start = plan._stance_P[:, 2]
    for t in (0.0, 5.0, 10.0, plan.end_time + 1.0):
        feet, _ = plan.footholds_at(t)
        rise = np.mean(feet[:, 2] - start)
        # Smoothed: within the rise of one foothold's step (0.5 m × tan 10° / 4).
        assert plan.trunk_P(t)[0][2] == pytest.approx(
            scenario.description().stance_height + rise, abs=0.025)
    _, flat = _plan("crawl")
    assert {step.rise for step in flat.steps} == {flat.config.step_height}
    assert all(flat.trunk_P(t)[0][2] == 1.0 for t in (0.0, 3.3, 11.0))


@pytest.mark.parametrize("name", ["crawl_slope", "crawl_slope_down", "crawl_slope_parallel",
                                  "crawl_slope_down_parallel"])
def test_crawl_slope_walks_up_and_down_its_three_cycles(name):
    """Down the slope this holds only with the force cost drawn toward the
    vertical (``horizontal_weight``, unset off level ground): with the
    paper's Q = I the robot slides from 10.5 s (docs/design.md). The
    parallel trunk's walk is planned in the slope's frame."""
    from quad_drake.analysis.metrics import gait_metrics, max_slip
    scenario, result = simulated(name)
    assert result.status == "completed"
    walk = gait_metrics(result.logs)
    # At least 90 % of the commanded 1.5 m, each foot slipping less than
    # 1 cm per stance, the trunk level within 3°.
    assert walk["distance_m"] >= 0.9 * 1.5
    assert max_slip(result.logs) < 0.01
    # The CoM inside the feet down along gravity, every foot of the plan's
    # support down (measured: 77 mm up, 92 mm down; at an 8 cm stability
    # margin a light foot left the ground for 2–4 samples).
    assert walk["min_stability_margin_m"] > 0
    assert np.degrees(np.abs(result.logs["rpy_DB"][:, :2]).max()) < 3.0
    # The trunk as designed: level, or pitched with the slope.
    pitch = -math.radians(10.0) * math.cos(math.radians(scenario.terrain.heading_deg))
    expected = pitch if scenario.trunk_attitude == "terrain" else 0.0
    assert np.abs(result.logs["rpy_WB"][:, 1] - expected).max() < math.radians(3.0)


@pytest.mark.parametrize("name", ["crawl_steps", "a1_crawl_steps"])
def test_crawl_steps_climbs_every_tread_and_keeps_to_its_path(name):
    """Up three steps, every foot ends on the top tread (the true feet),
    without a fall or a slip of 1 cm, the trunk within 1 % of the distance
    of its planned path. It holds only with the plan's two corrections off the plane z = 0
    (``Crawl.foot_rolling``, ``search_recentre_time``; the trunk estimator
    rolls its feet too): with the feet's
    centres held still the trunk runs 6 cm (2 %) ahead of its path, a foot lands
    on a riser's edge and the paper robot stops at 25 s; with the search's
    offsets held, the trunk rises 1.4 cm above it (docs/results.md)."""
    from quad_drake.analysis.metrics import max_slip
    scenario, result = simulated(name)
    assert result.status == "completed"
    terrain, logs = scenario.terrain, result.logs
    feet = logs["p_WF"][-1].reshape(4, 3)
    assert [terrain.tread_at(p[0]) for p in feet] == [terrain.count] * 4
    assert np.all(feet[:, 2] == pytest.approx(terrain.count * terrain.rise
                                              + scenario.belief().foot_radius, abs=1e-3))
    assert max_slip(logs) < 0.01
    # Measured: 0.7 % (2.0 cm) behind on the paper robot, 0.9 % on the A1;
    # in height 2.4 mm and 0.5 mm (1.4 cm with the search's offsets held).
    distance = _plan(name)[1].distance
    assert np.abs(logs["p_WB"] - logs["p_WB_des"]).max() < 0.01 * distance
    ell = Similarity.of(scenario.description()).length
    assert np.abs(logs["p_WB"][:, 2] - logs["p_WB_des"][:, 2]).max() < 0.005 * ell
    # The trunk estimate with the rolling feet: 1.1 mm off over 3 m (9.6 cm
    # with their centres held still).
    assert np.abs(logs["p_WB_est"] - logs["p_WB"]).max() < 0.002 * distance


@pytest.mark.parametrize("fields, heading, expected", [
    # The pyramid along a tangent: tan α = μ/√2; the cone as the project
    # writes it (radius μ/√2) at any heading; 8 facets: tan α = μ cos 22.5°.
    ({"friction": "pyramid"}, 0.0, math.atan(0.6 / math.sqrt(2))),
    ({"friction": "pyramid"}, 90.0, math.atan(0.6 / math.sqrt(2))),
    ({"friction": "cone"}, 45.0, math.atan(0.6 / math.sqrt(2))),
    ({"friction": "pyramid", "friction_facets": 8}, 0.0, math.atan(0.6 * math.cos(math.pi / 8))),
])
def test_the_static_slope_limit_is_the_polyhedrons_own(fields, heading, expected):
    from quad_drake.forces.network import ForceOptimizerConfig
    from quad_drake.forces.static_limit import RESOLUTION_DEG, static_slope_limit

    nominal = named_scenario("slope_stand").belief()
    config = ForceOptimizerConfig(paper_bounds=False, **fields)
    assert static_slope_limit(config, nominal, heading) == pytest.approx(
        math.degrees(expected), abs=2 * RESOLUTION_DEG)


def test_the_pushs_peaks_and_the_bounds_lower_the_limit():
    from quad_drake.forces.static_limit import peak_push_forces, slope_limit_table

    scenario = named_scenario("slope_stand")
    np.testing.assert_allclose(np.sort(peak_push_forces(scenario.disturbance, 10.0)[:, 0]),
                               [-15.0, 15.0], atol=0.01)
    rows = {(r["heading_deg"], r["polyhedron"]): r for r in slope_limit_table(scenario, [0.0])}
    pyramid = rows[(0.0, "pyramid (4 facets)")]
    assert pyramid["push_deg"] < pyramid["no_push_deg"]
    # With the paper's 30 N tangential bounds the finer polyhedron stops
    # where four feet's 120 N hold the weight's share: sin α = 120 / (m g).
    weight = scenario.description().total_mass * 9.81
    assert rows[(0.0, "8 facets")]["no_push_deg"] == pytest.approx(
        math.degrees(math.asin(120.0 / weight)), abs=0.05)
    # slope_stand's 15° is within the limit with its push.
    assert 15.0 < pyramid["push_deg"]


def test_the_slope_limit_command_prints_each_polyhedrons_limit(capsys):
    from quad_drake.cli import main

    assert main(["slope-limit", "--scenario_name", "slope_stand", "--heading", "90"]) == 0
    table = capsys.readouterr().out
    assert "| 90 | pyramid (4 facets) | 22.99 | 22.75 |" in table
    assert table.count("\n| 90 |") == 3


def test_a_fall_is_measured_over_the_ground_under_the_trunk():
    """Down a 10° slope the trunk is 0.5 m lower after 2.8 m: still standing
    there, fallen only when low over the ground beneath it."""
    from quad_drake.simulation import trunk_fell
    slope = Slope(10.0, 180.0)
    ground = slope.height_at([2.8, 0.0])
    assert ground == pytest.approx(-2.8 * math.tan(math.radians(10.0)))
    assert not trunk_fell(np.array([2.8, 0.0, ground + 0.9]), slope, 0.5)
    assert trunk_fell(np.array([2.8, 0.0, ground + 0.4]), slope, 0.5)
    assert trunk_fell(np.array([2.8, 0.0, 0.4]), None, 0.5)
