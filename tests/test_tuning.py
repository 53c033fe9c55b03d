"""The one tuning of every compared controller: its search, its criterion, its
scenarios, and the stored result against its record."""

import dataclasses
import json
from pathlib import Path

import pytest

from conftest import SCENARIO_FILE, named_scenario
from quad_drake.comparison import compared_controllers
from quad_drake.control.pd_gravity import PdGravity
from quad_drake.motion.crawl import Crawl
from quad_drake.motion.gait import Gait
from quad_drake.motion.stance import Sway
from quad_drake.tuning import (
    BUDGET, FAMILIES, FORCE_SEARCHES, GAIT_FAMILIES, GAIT_SEARCHES, SEARCHES, choose,
    coordinate_search, family_of, gain_value, gains_of, load_baselines, search_base,
    searches_of, with_gains)

DIAGRAMS = Path(SCENARIO_FILE).parent
BASELINES_FILE = DIAGRAMS / "baselines.yaml"
RECORD_FILE = DIAGRAMS / "tuning_record.json"
EVALUATION = ("paper", "paper_sway", "paper_hybrid", "paper_realistic",
              "paper_realistic_hybrid", "crawl", "crawl_push", "crawl_realistic",
              "a1_stand_push", "a1_crawl", "a1_payload", "go1_stand_push", "go1_crawl",
              "a1_trot", "a1_trot_fast", "a1_trot_paper_law", "go1_trot", "a1_pace",
              "a1_bound")


def row(foot, force, admissible=True, slip=1e-3, **gains):
    return {"foot_rms_m": foot, "force_rms_N": force, "admissible": admissible,
            "max_slip_m": slip, "status": "completed", "gains": gains}


def test_the_criterion_is_least_foot_rms_among_admissible_runs_ties_to_force():
    rows = [row(0.5e-3, 9.0, kp=1), row(0.1e-3, 50.0, admissible=False, kp=2),
            row(0.503e-3, 1.0, kp=3), row(0.7e-3, 0.1, kp=4)]
    # kp=2 slides (inadmissible); kp=3 is within 1 % of kp=1 with less force.
    assert choose(rows)["gains"] == {"kp": 3}
    # No admissible run: the one that slides least.
    assert choose([row(1e-3, 1.0, False, 0.2, kp=5), row(1e-3, 1.0, False, 0.1, kp=6)]
                  )["gains"] == {"kp": 6}


def run_search(objective, groups=2, budget=BUDGET):
    """Drives ``coordinate_search`` with foot RMS = objective(exponents)."""
    search = coordinate_search(None, tuple((f"g{i}",) for i in range(groups)), budget)
    evaluated, points = [], search.send(None)
    try:
        while True:
            rows = [dict(row(objective(p), 1.0), exponents=list(p)) for p in points]
            evaluated += rows
            points = search.send(rows)
    except StopIteration:
        return evaluated


def test_the_search_walks_past_any_edge_to_the_optimum_within_its_budget():
    # The optimum 2^5 = 32 times the start in the first gain, 1/2^1.5 in the
    # second: outside any 4-point grid about the start.
    evaluated = run_search(lambda p: (p[0] - 5.0) ** 2 + (p[1] + 1.5) ** 2 + 1.0)
    assert len(evaluated) <= BUDGET
    assert len({tuple(r["exponents"]) for r in evaluated}) == len(evaluated)
    assert choose(evaluated)["exponents"] == [5.0, -1.5]


def test_an_inadmissible_region_is_avoided_and_the_budget_counts_runs():
    evaluated = run_search(lambda p: 1.0 + abs(p[0] - 3.0) if p[0] < 2.5 else 1e3,
                           groups=1, budget=6)
    assert len(evaluated) == 6
    assert choose(evaluated)["exponents"][0] <= 2.5


def test_gains_scale_each_group_together():
    base, groups = SEARCHES["fuzzy_adaptive"]
    gains = gains_of(base, groups, (1.0, 0.0, -1.0, 2.0))
    assert gains == {"K_x": 2 * base.K_x, "K_f": base.K_f, "omega": base.omega / 2,
                     "gamma1": 4 * base.gamma1, "gamma2": 4 * base.gamma2}


def test_a_gain_may_be_an_entry_of_a_list_field_and_the_start_is_not_changed():
    groups = GAIT_SEARCHES["convex_mpc"][1]
    base = search_base("convex_mpc", named_scenario("tune_a1_trot"), "a1_trot")
    # The robot's unset fields filled in: the A1's lag bound.
    assert base.max_position_error == pytest.approx(0.1)
    gains = gains_of(base, groups, (1.0, 0.0, -1.0, 0.0, 1.0))
    assert gains["max_position_error"] == pytest.approx(0.2)
    assert gains["state_weights[1]"] == 2 * base.state_weights[1]
    assert gains["state_weights[5]"] == base.state_weights[5] / 2
    tuned = with_gains(base, gains)
    assert tuned.state_weights[:6] == [2 * w for w in base.state_weights[:2]] + [
        base.state_weights[2]] + [w / 2 for w in base.state_weights[3:6]]
    assert gain_value(tuned, "state_weights[8]") == base.state_weights[8]
    assert base.state_weights == GAIT_SEARCHES["convex_mpc"][0].state_weights


def test_a_gait_family_s_criterion_is_velocity_rms_among_admissible_runs_ties_to_cost():
    def gait_row(velocity, cost, admissible=True, **gains):
        return {"velocity_rms_mps": velocity, "cost_of_transport_measured": cost,
                "admissible": admissible, "status": "completed", "gains": gains}

    rows = [gait_row(0.05, 2.0, kp=1), gait_row(0.01, 1.0, False, kp=2),
            gait_row(0.0502, 1.5, kp=3)]
    assert choose(rows, "a1_trot")["gains"] == {"kp": 3}
    assert choose([gait_row(0.2, 1.0, False, kp=4), gait_row(0.1, 9.0, False, kp=5)],
                  "a1_trot")["gains"] == {"kp": 5}


def test_every_evaluation_scenario_has_a_family_whose_tuning_scenario_differs():
    assert {family_of(named_scenario(name)) for name in EVALUATION} == set(FAMILIES)
    for name in EVALUATION:
        evaluated = named_scenario(name)
        family = family_of(evaluated)
        tuning = named_scenario(FAMILIES[family])
        # A gait's family: the same belief, another speed.
        assert (tuning.kinematic_error != evaluated.kinematic_error
                or family in GAIT_FAMILIES)
        assert (tuning.disturbance != evaluated.disturbance
                or tuning.motion != evaluated.motion)
        if family in GAIT_FAMILIES:
            assert tuning.motion.pattern == evaluated.motion.pattern
            assert ((tuning.motion.velocity, tuning.motion.velocity_schedule)
                    != (evaluated.motion.velocity, evaluated.motion.velocity_schedule))
    assert family_of(named_scenario("paper_realistic")) == "realistic"
    assert named_scenario("tune_realistic").foot_sensing == "encoders"


@pytest.mark.parametrize("family", FAMILIES)
def test_each_tuning_run_scores_three_periods_of_its_slowest_input(family):
    scenario = named_scenario(FAMILIES[family])
    periods = [1.0 / scenario.disturbance.frequency]
    if isinstance(scenario.motion, Sway):
        periods.append(1.0 / scenario.motion.frequency)
    if isinstance(scenario.motion, Gait):
        periods = [scenario.motion.for_robot(scenario.description()).period]
    if isinstance(scenario.motion, Crawl):
        crawl = scenario.motion.for_robot(scenario.description())
        assert crawl.cycles >= 3
        periods = [crawl.step_length / crawl.forward_speed]
        # The whole walk and its return to the stance are inside the run.
        assert scenario.duration >= crawl.start_time + crawl.cycles * periods[0] + 2.0
    else:
        assert scenario.duration - 2.0 >= 3 * max(periods)


def test_the_stored_gains_are_the_record_s_choices_within_the_budget():
    baselines = load_baselines(BASELINES_FILE)
    record = json.loads(RECORD_FILE.read_text())
    assert record["budget"] == BUDGET
    assert {s.family for s in baselines.sets} == set(FAMILIES)
    for tuned in baselines.sets:
        assert tuned.scenario == FAMILIES[tuned.family]
        assert tuned.time_step == named_scenario(tuned.scenario).plant_config.time_step
        searches = searches_of(tuned.family)
        assert set(tuned.controllers) == set(searches) - set(FORCE_SEARCHES)
        assert (tuned.force_optimizer is not None) == (tuned.family in GAIT_FAMILIES)
        for name, (_, groups) in searches.items():
            base = search_base(name, named_scenario(tuned.scenario), tuned.family)
            rows = [r for r in record["runs"]
                    if r["family"] == tuned.family and r["controller"] == name]
            assert sum(r["status"] != "invalid" for r in rows) <= BUDGET
            chosen = choose(rows, tuned.family)
            assert chosen.get("chosen"), (tuned.family, name)
            config = (tuned.force_optimizer if name in FORCE_SEARCHES
                      else tuned.controllers[name])
            assert type(config) is type(base)
            gains = [g for group in groups for g in group]
            assert {g: gain_value(config, g) for g in gains} == pytest.approx(chosen["gains"])
            # Nothing but the searched gains differs from the starting config.
            assert with_gains(config, {g: gain_value(base, g) for g in gains}) == base
            if name not in FORCE_SEARCHES and tuned.force_optimizer is not None:
                # Every tracker ran on the chosen MPC.
                mpc = tuned.force_optimizer
                assert all(r["force_problem_gains"] == pytest.approx(
                    {g: gain_value(mpc, g) for g in r["force_problem_gains"]})
                    for r in rows if r["status"] != "invalid")


def test_compare_runs_the_family_s_set_the_printed_law_and_the_oracle():
    controllers, tuned = compared_controllers(named_scenario("paper"), BASELINES_FILE)
    assert tuned.family == "stance"
    # paper's own hand-picked gains are not the tuned ones: their own row.
    assert set(controllers) == {"paper_law", "computed_torque_true", "balance_qp_truth",
                                "scenario", *SEARCHES}
    assert controllers["scenario"] == named_scenario("paper").controller
    assert controllers["computed_torque_true"] == controllers["computed_torque"]
    assert controllers["balance_qp_truth"] == controllers["balance_qp"]
    odd = named_scenario("paper", "{controller: !PdGravity {kp: 1.0}}")
    controllers, _ = compared_controllers(odd, BASELINES_FILE)
    assert controllers["scenario"] == PdGravity(kp=1.0)
    _, tuned = compared_controllers(named_scenario("crawl_realistic"), BASELINES_FILE)
    assert tuned.family == "crawl"


@pytest.mark.parametrize("name, family", [
    ("a1_crawl", "a1_crawl"), ("go1_crawl", "go1_crawl"), ("go1_stand_push", "go1_stance")])
def test_a_robot_with_a_family_of_its_own_is_compared_with_its_own_set(name, family):
    controllers, tuned = compared_controllers(named_scenario(name), BASELINES_FILE)
    assert tuned.family == family
    assert controllers["pd_gravity"] == tuned.controllers["pd_gravity"]
    # The scenario states its family's tuned hybrid law: no row of its own.
    assert "scenario" not in controllers


def test_a_robot_without_a_family_is_compared_with_the_paper_robots_sets_carried(tmp_path):
    from robot_models import unseen_robot_field, unseen_urdf

    from quad_drake.robot.similarity import Similarity, transferred

    field = unseen_robot_field(unseen_urdf(tmp_path / "unseen.urdf"))
    unseen = named_scenario("a1_crawl", "{robot: %s}" % json.dumps(field))
    controllers, tuned = compared_controllers(unseen, BASELINES_FILE)
    assert tuned.family == "crawl"
    carried = transferred(tuned.controllers["pd_gravity"],
                          Similarity.of(unseen.description(), 1e-3))
    assert controllers["pd_gravity"] == carried
    assert carried.kp < tuned.controllers["pd_gravity"].kp / 10


def test_a_gait_is_compared_on_its_family_s_frozen_mpc_with_its_trackers():
    controllers, tuned = compared_controllers(named_scenario("a1_trot_fast"), BASELINES_FILE)
    assert tuned.family == "a1_trot"
    assert {"task_space_pd", "fuzzy_adaptive_hybrid"} <= set(controllers)
    from quad_drake.comparison import row_scenario

    row = row_scenario(named_scenario("a1_trot_fast"), "task_space_pd",
                       controllers["task_space_pd"], tuned.force_optimizer)
    assert row.force_optimizer == tuned.force_optimizer
    assert row.motion == named_scenario("a1_trot_fast").motion


@pytest.mark.parametrize("name", ["a1_trot", "go1_trot", "a1_pace", "a1_bound",
                                  "a1_trot_paper_law"])
def test_a_gait_scenario_states_its_family_s_tuned_mpc_and_tracker(name):
    scenario = named_scenario(name)
    _, tuned = compared_controllers(scenario, BASELINES_FILE)
    assert scenario.force_problem() == tuned.force_optimizer.for_robot(scenario.description())
    assert scenario.controller in tuned.controllers.values()
