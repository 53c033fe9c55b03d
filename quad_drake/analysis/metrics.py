"""The numbers that summarize a run: ``summary.json``'s ``metrics``, the
columns of ``quad-drake compare``, computed from the log in one place."""

import numpy as np

# The metrics, in summary.json's order, with their meaning.
METRICS = {
    "foot_rms_m": "foot tracking RMS |x − x_d| after 2 s (m)",
    "force_rms_N": "RMS |F − F_d| per foot after 2 s (N)",
    "max_tilt_deg": "largest trunk roll or pitch (deg)",
    "max_slip_m": "largest slip of a foot's contact point within one stance (m)",
    "peak_torque_Nm": "largest applied joint torque after 0.1 s (N·m)",
    "infeasible_time_s": "time during which no admissible force balanced the desired wrench (s)",
    "real_time_factor": "simulated time / wall time",
}
# The walk's metrics, in summary.json when the motion plans a swing.
GAIT_METRICS = {
    "distance_m": "the trunk's forward travel, first to last sample (m)",
    "mean_speed_mps": "distance_m over the time from the first planned lift-off to the last "
                      "planned touchdown (m/s)",
    "min_stability_margin_m": "least static stability margin, after the first touchdown (m)",
    "max_touchdown_force_N": "largest normal force on a foot in the 50 ms after it touches "
                             "down (N)",
    "force_rms_3leg_N": "RMS |F − F_d| of the stance feet in three-leg support (N)",
    "force_rms_4leg_N": "RMS |F − F_d| of the feet in four-leg support, after 2 s (N)",
}


def is_walk(logs) -> bool:
    """Whether the log's motion plans any swing."""
    return "contact_planned" in logs and bool((logs["contact_planned"] < 0.5).any())


def contact_lost(logs, after=0.05) -> bool:
    """Whether any foot was off the ground after touchdown (``after`` s);
    for a walk, whose feet leave the ground by plan, whether the support was
    lost: the true CoM outside the measured support polygon at a sample."""
    late = logs["t"] > after
    if is_walk(logs):
        margin = logs["stability_margin"][late]
        return bool(not np.all(margin > 0))
    return bool((logs["contact"][late] < 0.5).any())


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
    late_torque = logs["tau_applied"][logs["t"] >= min(0.1, logs["t"][-1])]
    # Each sample stands for the interval to the next one.
    intervals = np.diff(logs["t"], append=logs["t"][-1])
    metrics = {
        "foot_rms_m": float(np.sqrt(np.mean(foot ** 2))),
        "force_rms_N": float(np.sqrt(np.mean(np.sum(force ** 2, axis=2)))),
        "max_tilt_deg": float(np.degrees(np.abs(logs["rpy_WB"][:, :2]).max())),
        "max_slip_m": max_slip(logs),
        "peak_torque_Nm": float(np.abs(late_torque).max()),
        "infeasible_time_s": float(np.sum(intervals[logs["feasible"] < 0.5])),
        "real_time_factor": float(real_time_factor),
    }
    if is_walk(logs):
        metrics |= gait_metrics(logs)
    return metrics


def max_slip(logs, after=0.01) -> float:
    """The largest slip of a foot within one stance (contiguous samples on
    the ground after ``after`` s): the slip speed at its contact summed over
    the samples, each standing for the interval to the next (m). The foot
    centre's drift would count the sphere's rolling as slip."""
    t = logs["t"]
    intervals = np.diff(t, append=t[-1])
    loaded = t > after
    down = logs["contact"] > 0.5
    slip = 0.0
    for leg in range(4):
        path = 0.0
        for i in np.flatnonzero(loaded):
            path = path + logs["v_slip"][i, leg] * intervals[i] if down[i, leg] else 0.0
            slip = max(slip, path)
    return float(slip)


def gait_metrics(logs) -> dict:
    """``GAIT_METRICS`` of a walk's logs."""
    t = logs["t"]
    swinging = np.flatnonzero((logs["contact_planned"] < 0.5).any(axis=1))
    walk_time = t[swinging[-1]] - t[swinging[0]]
    distance = float(logs["p_WB"][-1, 0] - logs["p_WB"][0, 0])
    # Touchdowns: a foot down after being off the ground, past the start.
    down = logs["contact"] > 0.5
    touchdown_force = 0.0
    F_n = logs["F_meas"][:, 2::3]
    for i, leg in zip(*np.nonzero(down[1:] & ~down[:-1])):
        if t[i + 1] > 0.05:
            window = (t >= t[i + 1]) & (t <= t[i + 1] + 0.05)
            touchdown_force = max(touchdown_force, float(F_n[window, leg].max()))
    error = np.sum((logs["F_meas"] - logs["F_des"]).reshape(-1, 4, 3) ** 2, axis=2)
    planned = logs["contact_planned"] > 0.5
    three = planned.sum(axis=1) == 3
    four = (planned.sum(axis=1) == 4) & settled(logs)
    margin = logs["stability_margin"][t > 0.05]
    return {
        "distance_m": distance,
        "mean_speed_mps": float(distance / walk_time) if walk_time > 0 else float("nan"),
        "min_stability_margin_m": float(np.nanmin(margin)) if np.isfinite(margin).any()
        else float("nan"),
        "max_touchdown_force_N": touchdown_force,
        "force_rms_3leg_N": float(np.sqrt(np.mean(error[three][planned[three]])))
        if three.any() else float("nan"),
        "force_rms_4leg_N": float(np.sqrt(np.mean(error[four]))) if four.any()
        else float("nan"),
    }
