"""The baselines' tuning: its criterion, its scenario, and the stored result."""

import dataclasses
from pathlib import Path


from conftest import SCENARIO_FILE, named_scenario
from quad_drake.comparison import UNTUNED, compared_controllers
from quad_drake.control.pd_gravity import PdGravity
from quad_drake.tuning import GRIDS, STEPS, choose, load_baselines

BASELINES_FILE = Path(SCENARIO_FILE).parent / "baselines.yaml"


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


def test_the_tuning_scenario_is_not_an_evaluation_scenario():
    tuning = named_scenario("tuning")
    for name in ("paper", "paper_sway", "paper_realistic"):
        other = named_scenario(name)
        assert tuning.kinematic_error != other.kinematic_error
        assert tuning.disturbance != other.disturbance


def test_the_stored_baselines_come_from_the_search_at_both_steps():
    baselines = load_baselines(BASELINES_FILE)
    steps = {named_scenario("tuning", text).plant_config.time_step for text in STEPS.values()}
    assert {s.time_step for s in baselines.sets} == steps
    for step in steps:
        controllers = baselines.for_step(step)
        assert set(controllers) == set(UNTUNED)
        for name, (base, grid) in GRIDS.items():
            config = controllers[name]
            assert type(config) is type(base)
            for field, values in grid.items():
                assert getattr(config, field) in values, (step, name, field)
            # Nothing but the searched gains differs from the base config.
            assert dataclasses.replace(config, **{f: getattr(base, f) for f in grid}) == base


def test_compare_runs_the_set_of_the_scenarios_step_and_adds_its_own_controller():
    paper = named_scenario("paper")
    controllers, tuned = compared_controllers(paper, BASELINES_FILE)
    assert tuned and set(controllers) == set(UNTUNED)  # paper's law is a row
    odd = named_scenario("paper", "{controller: !PdGravity {kp: 1.0}}")
    controllers, _ = compared_controllers(odd, BASELINES_FILE)
    assert controllers["scenario"] == PdGravity(kp=1.0)
    untuned = named_scenario("paper", "{plant_config: {time_step: 2.0e-3}}")
    assert compared_controllers(untuned, BASELINES_FILE) == (dict(UNTUNED), False)
