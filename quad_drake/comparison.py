"""``quad-drake compare``: every controller on the same scenario, side by side.

Same push, initial state, uncertainty, noise, sensing and seed for all;
only the ``controller`` field changes, except in the oracle row. The rows
are the controllers ``quad-drake tune`` tuned for the scenario's family
(``quad_drake.tuning.family_of``), as ``diagrams/baselines.yaml`` stores
them, and three more: ``paper_law``, the adaptive law with every gain as the
paper prints it; ``computed_torque_true``, an oracle: the tuned
computed-torque controller run with a belief equal to the truth (the
nominal model's defaults, which are the robot description's values, and no
length error); ``balance_qp_truth``, the tuned balance QP fed the true
trunk state instead of its estimate (the estimator's share of its error). Where the family's gains were tuned at another plant step
the report says so. The scenario's own controller is added when it is none
of the rows. A dynamic gait's family also stores its tuned convex MPC: every
row but the scenario's own runs on it (the MPC tuned once with the leg
controller, frozen for every tracker). Writes ``comparison.json`` ({"scenario": ..., "family": ...,
"tuned_time_step": ..., "controllers": {NAME: metrics}, "statuses": ...}),
``comparison.md`` and overlay plots.
"""

import copy
import dataclasses
import json
import sys
from importlib.resources import files
from pathlib import Path

import numpy as np

from quad_drake.analysis.metrics import (
    ESTIMATE_METRICS, GAIT_METRICS, METRICS, VELOCITY_METRICS, run_metrics)
from quad_drake.analysis.plotting import plt, save_figure
from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive
from quad_drake.control.nominal_model import NominalModel
from quad_drake.files import write_atomically
from quad_drake.scenario import ScenarioError
from quad_drake.simulation import (
    STATUS_INTERRUPTED, STATUS_TERMINATED, simulate)
from quad_drake.robot.similarity import Similarity, transferred
from quad_drake.tuning import PAPER_FAMILIES, family_of, load_baselines

DEFAULT_BASELINES_FILE = str(files("quad_drake.diagrams").joinpath("baselines.yaml"))
# The adaptive law with the paper's printed gains (Sec. V; the defaults but
# for K_f and Ω).
PAPER_LAW = FuzzyAdaptive(K_f=10.0, omega=10.0)
# The oracle rows: name -> the tuned row whose controller they run.
ORACLES = {"computed_torque_true": "computed_torque", "balance_qp_truth": "balance_qp"}


def compared_controllers(scenario, baselines_file=DEFAULT_BASELINES_FILE):
    """(row name -> config, the tuned set) for ``scenario``'s family, with
    the scenario's own controller as the row "scenario" if it is none of
    them; ScenarioError if the file has no set for the family."""
    family = family_of(scenario)
    tuned = load_baselines(baselines_file).for_family(family)
    if tuned is None:
        raise ScenarioError(f"{baselines_file}: no tuned controllers for the family "
                            f"'{family}' (run quad-drake tune)")
    controllers = {"paper_law": PAPER_LAW, **tuned.controllers}
    if family in PAPER_FAMILIES:
        # Tuned on the paper robot; on another robot without a family of its
        # own, carried to it by the defaults' rule
        # (quad_drake/robot/similarity.py), every row alike.
        similarity = Similarity.of(scenario.description(), scenario.plant_step())
        controllers.update({name: transferred(config, similarity)
                            for name, config in tuned.controllers.items()})
    for oracle, row in ORACLES.items():
        if row in controllers:
            controllers[oracle] = controllers[row]
    if scenario.controller not in controllers.values():
        controllers["scenario"] = scenario.controller
    return controllers, tuned


def belief_overrides(name) -> dict:
    """The scenario fields a row changes besides its controller, as YAML
    reads them: for the model oracle, a belief equal to the truth; for the
    state oracle, the true trunk state."""
    if name == "computed_torque_true":
        return {"nominal_model": dataclasses.asdict(NominalModel()),
                "kinematic_error": [0.0, 0.0, 0.0]}
    if name == "balance_qp_truth":
        return {"trunk_state_source": "truth"}
    return {}


def row_scenario(scenario, name, config, force_optimizer=None):
    """The scenario of one comparison row: ``scenario`` with ``config`` as its
    controller (and ``force_optimizer`` as its force problem, if given) and
    ``belief_overrides``."""
    variant = copy.deepcopy(scenario)
    variant.controller = copy.deepcopy(config)
    if force_optimizer is not None:
        variant.force_optimizer = copy.deepcopy(force_optimizer)
    for field, value in belief_overrides(name).items():
        setattr(variant, field, NominalModel(**value) if field == "nominal_model" else value)
    return variant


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
        variant = row_scenario(scenario, name, config,
                               None if name == "scenario" else tuned.force_optimizer)
        progress.write(f"[compare] {name} ...\n")
        result = simulate(variant, scenario_name=f"{scenario_name}/{name}",
                          progress_stream=progress)
        runs[name] = result.logs
        statuses[name] = result.status
        results[name] = run_metrics(result.logs,
                                    result.simulated_time / result.wall_time,
                                    variant.description().effort_limits,
                                    variant.true_mass())
        if result.status in (STATUS_INTERRUPTED, STATUS_TERMINATED):
            # Stopped by a signal: the rows so far are written, no more run.
            break
    report = {"scenario": scenario_name, "family": tuned.family,
              "tuning_scenario": tuned.scenario, "tuned_time_step": tuned.time_step,
              "time_step": scenario.plant_config.time_step, "controllers": results,
              "statuses": statuses}
    write_atomically(out_dir / "comparison.json", json.dumps(report, indent=2) + "\n")
    write_atomically(out_dir / "comparison.md", format_comparison(report, statuses) + "\n")
    _overlay(runs, lambda logs: np.linalg.norm(
        (logs["x_foot_true"] - logs["x_des"]).reshape(-1, 4, 3), axis=2).max(axis=1),
        "worst true foot |x − x_d| (m)", f"{scenario_name}: foot tracking",
        out_dir / "comparison_tracking.png")
    _overlay(runs, lambda logs: np.linalg.norm(
        (logs["F_meas"] - logs["F_des"]).reshape(-1, 4, 3), axis=2).max(axis=1),
        "worst foot |F − F_d| (N)", f"{scenario_name}: force tracking",
        out_dir / "comparison_forces.png")
    return report


def _metric_cell(key, value) -> str:
    """One cell of the metrics table: lengths in mm, angles to 0.001°,
    torques to 0.1 N·m, the rest to two decimals."""
    if key.endswith("_m"):
        return f"{value * 1e3:.3f} mm"
    if key.endswith("_deg"):
        return f"{value:.3f}"
    if key.endswith("_Nm"):
        return f"{value:.1f}"
    return f"{value:.2f}"


def format_comparison(report, statuses=None) -> str:
    """A markdown table of a comparison report."""
    header = "| controller | " + " | ".join(METRICS) + " |"
    tuned = (f"family `{report['family']}`, gains tuned by `quad-drake tune` on "
             f"`{report['tuning_scenario']}`")
    if abs(report["tuned_time_step"] - report["time_step"]) > 1e-12:
        tuned += (f" at a {1e3 * report['tuned_time_step']:g} ms plant step "
                  f"(this scenario: {1e3 * report['time_step']:g} ms)")
    lines = [f"Scenario `{report['scenario']}` ({tuned})", "", header,
             "|" + "---|" * (len(METRICS) + 1)]
    for name, row in report["controllers"].items():
        status = "" if not statuses or statuses[name] == "completed" else f" ({statuses[name]})"
        cells = [_metric_cell(key, row[key]) for key in METRICS]
        lines.append(f"| {name}{status} | " + " | ".join(cells) + " |")
    lines += ["", "Columns: " + "; ".join(f"`{k}`: {v}" for k, v in METRICS.items()) + "."]
    lines += ["", "| controller | " + " | ".join(ESTIMATE_METRICS) + " |",
              "|" + "---|" * (len(ESTIMATE_METRICS) + 1)]
    for name, row in report["controllers"].items():
        cells = [f"{row['tilt_est_error_rms_deg']:.3f}", f"{row['velocity_est_error_rms_mps']:.4f}",
                 f"{row['position_est_error_max_m'] * 1e3:.1f} mm"]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += ["", "The trunk estimator's errors (every controller's diagram runs it; "
              "balance_qp reads its whole state, and with attitude_source imu every "
              "belief-side rotation its roll and pitch): " + "; ".join(
                  f"`{k}`: {v}" for k, v in ESTIMATE_METRICS.items()) + "."]
    walks = {name: row for name, row in report["controllers"].items()
             if all(key in row for key in GAIT_METRICS)}
    if walks:
        lines += ["", "| controller | " + " | ".join(GAIT_METRICS) + " |",
                  "|" + "---|" * (len(GAIT_METRICS) + 1)]
        for name, row in walks.items():
            cells = [f"{row['distance_m']:.3f}", f"{row['mean_speed_mps']:.4f}",
                     f"{row['min_stability_margin_m'] * 100:.1f} cm",
                     f"{row['lost_support_time_s']:.2f}",
                     f"{row['max_touchdown_force_N']:.0f}", f"{row['force_rms_3leg_N']:.2f}",
                     f"{row['force_rms_4leg_N']:.2f}", f"{row['position_drift_per_m']:.3f}"]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        lines += ["", "Columns: " + "; ".join(f"`{k}`: {v}" for k, v in GAIT_METRICS.items())
                  + "."]
    trots = {name: row for name, row in report["controllers"].items()
             if np.isfinite(row.get("speed_command_mps", np.nan))}
    if trots:
        lines += ["", "| controller | " + " | ".join(VELOCITY_METRICS) + " |",
                  "|" + "---|" * (len(VELOCITY_METRICS) + 1)]
        for name, row in trots.items():
            lines.append(f"| {name} | " + " | ".join(
                f"{row[key]:.3g}" for key in VELOCITY_METRICS) + " |")
        lines += ["", "Columns: " + "; ".join(
            f"`{k}`: {v}" for k, v in VELOCITY_METRICS.items()) + "."]
    return "\n".join(lines)
