"""``quad-drake compare``: every controller on the same scenario, side by side.

Same push, initial state, uncertainty and seed for all; only the
``controller`` field changes. Writes ``comparison.json`` ({"scenario": ...,
"controllers": {NAME: metrics}}), ``comparison.md`` and overlay plots.
"""

import copy
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from quad_drake.simulation import simulate  # noqa: E402

COMPARED = ("fuzzy_adaptive", "pd_gravity", "computed_torque_perturbed",
            "computed_torque_true")
# The metrics, in comparison.json's order, with their meaning.
METRICS = {
    "foot_rms_m": "foot tracking RMS |x − x_d| after 2 s (m)",
    "force_rms_N": "RMS |F − F_d| per foot after 2 s (N)",
    "max_tilt_deg": "largest trunk roll or pitch (deg)",
    "max_slip_m": "largest horizontal foot drift while loaded (m)",
    "peak_torque_Nm": "largest joint torque after 0.1 s (N·m)",
    "real_time_factor": "simulated time / wall time",
}


def settled(logs, t0=2.0):
    """Samples from t0 on (or the second half of a shorter run)."""
    return logs["t"] >= min(t0, logs["t"][-1] / 2)


def metrics(logs, real_time_factor) -> dict:
    """The six comparison numbers of one run's logs."""
    late = settled(logs)
    foot = logs["x_foot"][late] - logs["x_des"][late]
    force = (logs["F_meas"][late] - logs["F_des"][late]).reshape(-1, 4, 3)
    loaded = logs["t"] > 0.01
    p_WF = logs["p_WF"].reshape(-1, 4, 3)[loaded]
    return {
        "foot_rms_m": float(np.sqrt(np.mean(foot ** 2))),
        "force_rms_N": float(np.sqrt(np.mean(np.sum(force ** 2, axis=2)))),
        "max_tilt_deg": float(np.degrees(np.abs(logs["rpy_WB"][:, :2]).max())),
        "max_slip_m": float(np.linalg.norm(p_WF[:, :, :2] - p_WF[0, :, :2], axis=2).max()),
        "peak_torque_Nm": float(np.abs(logs["tau"][logs["t"] >= 0.1]).max()),
        "real_time_factor": float(real_time_factor),
    }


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


def compare(scenario, scenario_name, out_dir, controllers=COMPARED,
            progress=sys.stderr) -> dict:
    """Runs ``controllers`` on ``scenario`` and writes the comparison."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    results, runs, statuses = {}, {}, {}
    for name in controllers:
        variant = copy.deepcopy(scenario)
        variant.controller = name
        progress.write(f"[compare] {name} ...\n")
        result = simulate(variant, scenario_name=f"{scenario_name}/{name}",
                          progress_stream=progress)
        runs[name] = result.logs
        statuses[name] = result.status
        results[name] = metrics(result.logs, result.simulated_time / result.wall_time)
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
                 f"{row['peak_torque_Nm']:.1f}", f"{row['real_time_factor']:.2f}"]
        lines.append(f"| {name}{status} | " + " | ".join(cells) + " |")
    lines += ["", "Columns: " + "; ".join(f"`{k}`: {v}" for k, v in METRICS.items()) + "."]
    return "\n".join(lines)
