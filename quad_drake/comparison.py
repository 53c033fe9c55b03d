"""``quad-drake compare``: every controller on the same scenario, side by side.

Same push, initial state, uncertainty, noise and seed for all; only the
``controller`` field changes. The rows are those that
``diagrams/baselines.yaml`` stores for the scenario's plant step: the
adaptive controller as the paper prints it and with the integral force
feedback (the ``paper`` gains), and the baselines with the gains
``quad-drake tune`` chose at that step; at a step with no tuned set, the
configs' defaults (``UNTUNED``), said so in the report. The scenario's own
controller is added when it is none of the rows. Writes ``comparison.json``
({"scenario": ..., "tuned": bool, "controllers": {NAME: metrics}}),
``comparison.md`` and overlay plots.
"""

import copy
import json
import sys
from importlib.resources import files
from pathlib import Path

import numpy as np

from quad_drake.analysis.metrics import GAIT_METRICS, METRICS, run_metrics
from quad_drake.analysis.plotting import plt, save_figure
from quad_drake.control.computed_torque import ComputedTorque
from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive
from quad_drake.control.pd_gravity import PdGravity
from quad_drake.control.task_space_pd import TaskSpacePd
from quad_drake.files import write_atomically
from quad_drake.simulation import (
    STATUS_INTERRUPTED, STATUS_TERMINATED, simulate)
from quad_drake.tuning import load_baselines

DEFAULT_BASELINES_FILE = str(files("quad_drake.diagrams").joinpath("baselines.yaml"))
# Row name -> controller config, where no tuned set exists for the step.
UNTUNED = {
    "fuzzy_adaptive": FuzzyAdaptive(K_f=1.0, omega=0.003),
    "fuzzy_adaptive_hybrid": FuzzyAdaptive(K_f=1.0, omega=0.003, K_force_integral=20.0),
    "pd_gravity": PdGravity(),
    "task_space_pd": TaskSpacePd(),
    "computed_torque_perturbed": ComputedTorque(),
    "computed_torque_true": ComputedTorque(mass_scale=1.0,
                                           kinematic_error=[0.0, 0.0, 0.0]),
}


def compared_controllers(scenario, baselines_file=DEFAULT_BASELINES_FILE):
    """(row name -> config, tuned?) for ``scenario``'s plant step, with the
    scenario's own controller as the row "scenario" if it is none of them."""
    controllers = load_baselines(baselines_file).for_step(
        scenario.plant_config.time_step)
    tuned = bool(controllers)
    controllers = controllers or dict(UNTUNED)
    if scenario.controller not in controllers.values():
        controllers["scenario"] = scenario.controller
    return controllers, tuned


def _overlay(runs, key_fn, ylabel, title, path):
    fig, ax = plt.subplots(figsize=(10, 4))
    for name, logs in runs.items():
        ax.semilogy(logs["t"], np.maximum(key_fn(logs), 1e-9), label=name)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend()
    save_figure(fig, path)


def compare(scenario, scenario_name, out_dir, baselines_file=DEFAULT_BASELINES_FILE,
            progress=sys.stderr) -> dict:
    """Runs the rows of ``compared_controllers`` on ``scenario`` and writes
    the comparison."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    results, runs, statuses = {}, {}, {}
    controllers, tuned = compared_controllers(scenario, baselines_file)
    for name, config in controllers.items():
        variant = copy.deepcopy(scenario)
        variant.controller = copy.deepcopy(config)
        progress.write(f"[compare] {name} ...\n")
        result = simulate(variant, scenario_name=f"{scenario_name}/{name}",
                          progress_stream=progress)
        runs[name] = result.logs
        statuses[name] = result.status
        results[name] = run_metrics(result.logs,
                                    result.simulated_time / result.wall_time)
        if result.status in (STATUS_INTERRUPTED, STATUS_TERMINATED):
            # Stopped by a signal: the rows so far are written, no more run.
            break
    report = {"scenario": scenario_name, "tuned": tuned, "controllers": results,
              "statuses": statuses}
    write_atomically(out_dir / "comparison.json", json.dumps(report, indent=2) + "\n")
    write_atomically(out_dir / "comparison.md", format_comparison(report, statuses) + "\n")
    _overlay(runs, lambda logs: np.linalg.norm(
        (logs["x_foot"] - logs["x_des"]).reshape(-1, 4, 3), axis=2).max(axis=1),
        "worst foot |x − x_d| (m)", f"{scenario_name}: foot tracking",
        out_dir / "comparison_tracking.png")
    _overlay(runs, lambda logs: np.linalg.norm(
        (logs["F_meas"] - logs["F_des"]).reshape(-1, 4, 3), axis=2).max(axis=1),
        "worst foot |F − F_d| (N)", f"{scenario_name}: force tracking",
        out_dir / "comparison_forces.png")
    return report


def format_comparison(report, statuses=None) -> str:
    """A markdown table of a comparison report."""
    header = "| controller | " + " | ".join(METRICS) + " |"
    tuned = ("baselines tuned at this plant step by `quad-drake tune`" if report["tuned"]
             else "**no tuned baselines for this plant step: default gains**")
    lines = [f"Scenario `{report['scenario']}` ({tuned})", "", header,
             "|" + "---|" * (len(METRICS) + 1)]
    for name, row in report["controllers"].items():
        status = "" if not statuses or statuses[name] == "completed" else f" ({statuses[name]})"
        cells = [f"{row['foot_rms_m'] * 1e3:.3f} mm", f"{row['force_rms_N']:.2f}",
                 f"{row['max_tilt_deg']:.3f}", f"{row['max_slip_m'] * 1e3:.3f} mm",
                 f"{row['peak_torque_Nm']:.1f}", f"{row['infeasible_time_s']:.2f}",
                 f"{row['real_time_factor']:.2f}"]
        lines.append(f"| {name}{status} | " + " | ".join(cells) + " |")
    lines += ["", "Columns: " + "; ".join(f"`{k}`: {v}" for k, v in METRICS.items()) + "."]
    walks = {name: row for name, row in report["controllers"].items()
             if all(key in row for key in GAIT_METRICS)}
    if walks:
        lines += ["", "| controller | " + " | ".join(GAIT_METRICS) + " |",
                  "|" + "---|" * (len(GAIT_METRICS) + 1)]
        for name, row in walks.items():
            cells = [f"{row['distance_m']:.3f}", f"{row['mean_speed_mps']:.4f}",
                     f"{row['min_stability_margin_m'] * 100:.1f} cm",
                     f"{row['max_touchdown_force_N']:.0f}", f"{row['force_rms_3leg_N']:.2f}",
                     f"{row['force_rms_4leg_N']:.2f}"]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        lines += ["", "Columns: " + "; ".join(f"`{k}`: {v}" for k, v in GAIT_METRICS.items())
                  + "."]
    return "\n".join(lines)
