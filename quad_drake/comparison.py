"""``quad-drake compare``: every controller on the same scenario, side by side.

Same push, initial state, uncertainty and seed for all; only the
``controller`` field changes. The baselines run with their configs'
default gains, the scenario's own controller with its scenario gains.
Writes ``comparison.json`` ({"scenario": ..., "controllers": {NAME:
metrics}}), ``comparison.md`` and overlay plots.
"""

import copy
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from quad_drake.analysis.metrics import METRICS, run_metrics  # noqa: E402
from quad_drake.control.computed_torque import ComputedTorque  # noqa: E402
from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive  # noqa: E402
from quad_drake.control.pd_gravity import PdGravity  # noqa: E402
from quad_drake.simulation import simulate  # noqa: E402

# Row name -> the controller config it runs.
COMPARED = {
    "fuzzy_adaptive": FuzzyAdaptive(),
    "pd_gravity": PdGravity(),
    "computed_torque_perturbed": ComputedTorque(),
    "computed_torque_true": ComputedTorque(mass_scale=1.0,
                                           kinematic_error=[0.0, 0.0, 0.0]),
}


def compared_controllers(scenario, compared=COMPARED) -> dict:
    """``compared`` with the scenario's own controller in place of the
    default of its type (the first row of that type)."""
    controllers = dict(compared)
    own = next((name for name, config in compared.items()
                if type(config) is type(scenario.controller)), None)
    if own is not None:
        controllers[own] = scenario.controller
    return controllers


def _overlay(runs, key_fn, ylabel, title, path):
    fig, ax = plt.subplots(figsize=(10, 4))
    for name, logs in runs.items():
        ax.semilogy(logs["t"], np.maximum(key_fn(logs), 1e-9), label=name)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def compare(scenario, scenario_name, out_dir, compared=COMPARED,
            progress=sys.stderr) -> dict:
    """Runs the ``compared`` controllers (``compared_controllers``) on
    ``scenario`` and writes the comparison."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    results, runs, statuses = {}, {}, {}
    for name, config in compared_controllers(scenario, compared).items():
        variant = copy.deepcopy(scenario)
        variant.controller = copy.deepcopy(config)
        progress.write(f"[compare] {name} ...\n")
        result = simulate(variant, scenario_name=f"{scenario_name}/{name}",
                          progress_stream=progress)
        runs[name] = result.logs
        statuses[name] = result.status
        results[name] = run_metrics(result.logs,
                                    result.simulated_time / result.wall_time)
    report = {"scenario": scenario_name, "controllers": results}
    (out_dir / "comparison.json").write_text(json.dumps(report, indent=2) + "\n")
    (out_dir / "comparison.md").write_text(format_comparison(report, statuses) + "\n")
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
    lines = [f"Scenario `{report['scenario']}`", "", header,
             "|" + "---|" * (len(METRICS) + 1)]
    for name, row in report["controllers"].items():
        status = "" if not statuses or statuses[name] == "completed" else f" ({statuses[name]})"
        cells = [f"{row['foot_rms_m'] * 1e3:.3f} mm", f"{row['force_rms_N']:.2f}",
                 f"{row['max_tilt_deg']:.3f}", f"{row['max_slip_m'] * 1e3:.3f} mm",
                 f"{row['peak_torque_Nm']:.1f}", f"{row['infeasible_time_s']:.2f}",
                 f"{row['real_time_factor']:.2f}"]
        lines.append(f"| {name}{status} | " + " | ".join(cells) + " |")
    lines += ["", "Columns: " + "; ".join(f"`{k}`: {v}" for k, v in METRICS.items()) + "."]
    return "\n".join(lines)
