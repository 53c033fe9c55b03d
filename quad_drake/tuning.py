"""``quad-drake tune``: the baselines' gains, chosen by a documented search.

A fair comparison tunes every baseline by the same rule, at every plant step
it is compared at, on a scenario that is not an evaluation scenario:

* scenario: ``tuning`` of ``diagrams/scenarios.yaml`` (a diagonal 20 N push
  at 0.7 Hz, per-leg link-length errors unlike the evaluation scenarios',
  the trunk swaying 3 cm at 0.8 Hz), 3 s;
* plant steps: 1 ms and 1.5 ms (``STEPS``), the steps the scenarios use;
* search: the full 4 × 4 grid of ``GRIDS`` for each baseline (gains spaced
  by 2–3×; a grid whose best run lay on its edge was extended past it);
* criterion: among the runs that complete with every foot in contact after
  touchdown and no foot sliding more than 5 mm, the least foot tracking RMS;
  ties (within 1 %) go to the smaller force tracking RMS. If no run meets
  the conditions, the one whose feet slide least (reported as such).

The chosen gains, per step, are what ``diagrams/baselines.yaml`` stores and
``quad-drake compare`` runs. One simulation per process, two at a time.
"""

import concurrent.futures
import copy
import dataclasses
import itertools
import json
import multiprocessing
import sys
import typing
from dataclasses import dataclass, field
from pathlib import Path

from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from quad_drake.analysis.metrics import contact_lost, run_metrics
from quad_drake.control.computed_torque import ComputedTorque
from quad_drake.control.pd_gravity import PdGravity
from quad_drake.control.registry import ControllerConfig
from quad_drake.control.task_space_pd import TaskSpacePd
from quad_drake.files import write_atomically
from quad_drake.scenario import ScenarioError, load_scenario
from quad_drake.simulation import simulate

TUNING_SCENARIO = "tuning"
# Plant step label -> the scenario fields that set it (the log and the
# network's problem every 4th or 5th step, as in the scenarios).
STEPS = {
    "1ms": "{plant_config: {time_step: 1.0e-3}, simulator_config: {max_step_size: 1.0e-3},"
           " force_optimizer: {sample_period: 5.0e-3}, log_rate: 200.0}",
    "1.5ms": "{plant_config: {time_step: 1.5e-3}, simulator_config: {max_step_size: 1.5e-3},"
             " force_optimizer: {sample_period: 6.0e-3}, log_rate: 166.66666666666666}",
}
# Row name -> (config, {field: values}); the grid is the product.
GRIDS = {
    "pd_gravity": (PdGravity(), {"kp": [300.0, 1000.0, 3000.0, 10000.0],
                                 "kd": [10.0, 30.0, 100.0, 300.0]}),
    "task_space_pd": (TaskSpacePd(), {"kp": [5000.0, 10000.0, 20000.0, 50000.0],
                                      "kd": [10.0, 30.0, 100.0, 300.0]}),
    "computed_torque_perturbed": (ComputedTorque(), {"kp": [1000.0, 2500.0, 6000.0, 15000.0],
                                                     "kd": [20.0, 50.0, 100.0, 200.0]}),
}
MAX_SLIP_M = 0.005


@dataclass
class BaselineSet:
    """The baselines compared at one plant step."""

    # Plant time step (s) these gains were tuned at.
    time_step: float = 1.0e-3
    # Row name -> controller config, as ``quad-drake compare`` reports them.
    controllers: typing.Dict[str, ControllerConfig] = field(default_factory=dict)


@dataclass
class Baselines:
    """``diagrams/baselines.yaml``: the tuned baselines, one set per step."""

    sets: typing.List[BaselineSet] = field(default_factory=list)

    def for_step(self, time_step) -> dict:
        """The set tuned at ``time_step`` (s); {} if none was."""
        for baseline_set in self.sets:
            if abs(baseline_set.time_step - time_step) <= 1e-9:
                return dict(baseline_set.controllers)
        return {}


def load_baselines(filename) -> Baselines:
    try:
        return yaml_load_typed(schema=Baselines, filename=str(filename))
    except (RuntimeError, OSError) as e:
        raise ScenarioError(f"{filename}: {e}") from e


def _run(scenario_file, step, config):
    """Metrics of one tuning run (in a worker process)."""
    scenario = load_scenario(scenario_file, TUNING_SCENARIO, STEPS[step])
    scenario.controller = config
    result = simulate(scenario)
    logs = result.logs
    metrics = run_metrics(logs, result.simulated_time / max(result.wall_time, 1e-9))
    in_contact = not contact_lost(logs)
    admissible = (result.status == "completed" and in_contact
                  and metrics["max_slip_m"] <= MAX_SLIP_M)
    return {"status": result.status, "in_contact": in_contact,
            "admissible": admissible, **metrics}


def choose(rows):
    """The criterion of the module docstring: the admissible row with the
    least foot RMS, ties within 1 % to the least force RMS; else the
    completed row with the least slip; None if no run completed."""
    admissible = [row for row in rows if row["admissible"]]
    if not admissible:
        completed = [row for row in rows if row["status"] == "completed"]
        return min(completed, key=lambda row: row["max_slip_m"]) if completed else None
    best = min(row["foot_rms_m"] for row in admissible)
    return min((row for row in admissible if row["foot_rms_m"] <= 1.01 * best),
               key=lambda row: row["force_rms_N"])


def tune(scenario_file, out_dir, workers=2, progress=sys.stderr):
    """Runs every grid at every step; writes ``tuning.json`` (every run) and
    ``baselines.yaml`` (the choice) to ``out_dir``; returns (the chosen
    ``Baselines``, the rows of every run)."""
    jobs = []
    for step, (name, (base, grid)) in itertools.product(STEPS, GRIDS.items()):
        for values in itertools.product(*grid.values()):
            gains = dict(zip(grid, values))
            jobs.append((step, name, gains, dataclasses.replace(copy.deepcopy(base), **gains)))
    rows = []
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=context) as pool:
        futures = {pool.submit(_run, str(scenario_file), step, config): (step, name, gains)
                   for step, name, gains, config in jobs}
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            step, name, gains = futures[future]
            rows.append({"step": step, "controller": name, "gains": gains,
                         **future.result()})
            progress.write(f"\r[tune] {done}/{len(jobs)} runs")
    progress.write("\n")
    chosen = Baselines()
    for step in STEPS:
        time_step = float(load_scenario(scenario_file, TUNING_SCENARIO, STEPS[step])
                          .plant_config.time_step)
        controllers = {}
        for name, (base, _) in GRIDS.items():
            best = choose([r for r in rows if r["step"] == step and r["controller"] == name])
            if best is not None:
                controllers[name] = dataclasses.replace(copy.deepcopy(base), **best["gains"])
                best["chosen"] = True
        chosen.sets.append(BaselineSet(time_step=time_step, controllers=controllers))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    write_atomically(out_dir / "tuning.json", json.dumps(
        {"criterion": __doc__, "runs": rows}, indent=2) + "\n")
    write_atomically(out_dir / "baselines.yaml", yaml_dump_typed(chosen))
    return chosen, rows


def format_tuning(rows) -> str:
    """A markdown table of every run, the chosen ones marked."""
    lines = ["| step | controller | gains | foot RMS (mm) | force RMS (N) | max slip (mm) "
             "| admissible | chosen |", "|---|---|---|---|---|---|---|---|"]
    for row in sorted(rows, key=lambda r: (r["step"], r["controller"], str(r["gains"]))):
        gains = ", ".join(f"{k} {v:g}" for k, v in row["gains"].items())
        lines.append(
            f"| {row['step']} | {row['controller']} | {gains} | "
            f"{1e3 * row['foot_rms_m']:.3f} | {row['force_rms_N']:.2f} | "
            f"{1e3 * row['max_slip_m']:.2f} | {'yes' if row['admissible'] else 'no'} | "
            f"{'**yes**' if row.get('chosen') else ''} |")
    return "\n".join(lines)
