"""The numbers that summarize a run: ``summary.json``'s ``metrics``, the
columns of ``quad-drake compare``, computed from the log in one place."""

import numpy as np

# The metrics, in summary.json's order, with their meaning.
METRICS = {
    "foot_rms_m": "foot tracking RMS |x − x_d| after 2 s (m)",
    "force_rms_N": "RMS |F − F_d| per foot after 2 s (N)",
    "max_tilt_deg": "largest trunk roll or pitch (deg)",
    "max_slip_m": "largest horizontal foot drift while loaded (m)",
    "peak_torque_Nm": "largest applied joint torque after 0.1 s (N·m)",
    "infeasible_time_s": "time during which no admissible force balanced the desired wrench (s)",
    "real_time_factor": "simulated time / wall time",
}


def contact_lost(logs, after=0.05) -> bool:
    """Whether any foot was off the ground after touchdown (``after`` s)."""
    return bool((logs["contact"][logs["t"] > after] < 0.5).any())


def settled(logs, t0=2.0):
    """Samples from t0 on (or the second half of a shorter run)."""
    return logs["t"] >= min(t0, logs["t"][-1] / 2)


def run_metrics(logs, real_time_factor) -> dict:
    """``METRICS`` of one run's logs (keys of ``quad_drake.signals``); NaN
    for a log too short to tell."""
    if len(logs["t"]) < 2:
        return {key: float("nan") for key in METRICS} | {
            "real_time_factor": float(real_time_factor)}
    late = settled(logs)
    foot = logs["x_foot"][late] - logs["x_des"][late]
    force = (logs["F_meas"][late] - logs["F_des"][late]).reshape(-1, 4, 3)
    loaded = logs["t"] > 0.01
    p_WF = logs["p_WF"].reshape(-1, 4, 3)[loaded]
    late_torque = logs["tau_applied"][logs["t"] >= min(0.1, logs["t"][-1])]
    # Each sample stands for the interval to the next one.
    intervals = np.diff(logs["t"], append=logs["t"][-1])
    return {
        "foot_rms_m": float(np.sqrt(np.mean(foot ** 2))),
        "force_rms_N": float(np.sqrt(np.mean(np.sum(force ** 2, axis=2)))),
        "max_tilt_deg": float(np.degrees(np.abs(logs["rpy_WB"][:, :2]).max())),
        "max_slip_m": float(np.linalg.norm(p_WF[:, :, :2] - p_WF[0, :, :2], axis=2).max())
        if len(p_WF) else 0.0,
        "peak_torque_Nm": float(np.abs(late_torque).max()),
        "infeasible_time_s": float(np.sum(intervals[logs["feasible"] < 0.5])),
        "real_time_factor": float(real_time_factor),
    }
