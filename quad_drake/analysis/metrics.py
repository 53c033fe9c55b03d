"""The numbers that summarize a run: ``summary.json``'s ``metrics``, the
columns of ``quad-drake compare``, computed from the log in one place.

Every metric is computed from the truth (the plant's feet, contact and
trunk) unless its name says ``measured``. Each is defined once, in
``METRICS`` and ``GAIT_METRICS`` below; docs/outputs.md repeats them.
"""

import numpy as np

from quad_drake.conventions import GRAVITY

# The metrics, in summary.json's order, with their meaning.
METRICS = {
    "foot_rms_m": "RMS over time and feet of the distance |x − x_d| of each true foot "
                  "(x_foot_true: the true joints and lengths) from its desired position, in "
                  "the hip frames, after 2 s (m)",
    "foot_rms_measured_m": "the same with the belief's measured feet x_foot: what the "
                           "controller believes it tracks (m)",
    "force_rms_N": "RMS |F − F_d| per foot after 2 s (N); in a walk, over the feet in "
                   "planned and measured stance only",
    "max_tilt_deg": "largest trunk roll or pitch from its designed attitude (deg; rpy_DB)",
    "max_height_error_m": "largest |z − z_des| of the true trunk frame origin from the "
                          "motion's planned height after 0.5 s (m)",
    "max_slip_m": "largest slip of a foot's contact point within one stance: Drake's slip "
                  "speed integrated while the foot is truly down, through losses of contact "
                  "shorter than 20 ms (m)",
    "peak_torque_Nm": "largest applied joint torque after 0.1 s (N·m)",
    "torque_over_limit_fraction": "fraction of the samples after 0.1 s at which a commanded "
                                  "joint torque exceeds its actuator's effort limit (the "
                                  "plant applies the limit)",
    "torque_over_limit_longest_s": "longest stretch of consecutive such samples (s)",
    "infeasible_time_s": "time during which no admissible force balanced the desired wrench (s)",
    "max_friction_ratio_measured": "largest |f_tangent| / f_n of a measured foot force about "
                                   "the true ground normal under the foot, over the feet truly "
                                   "down, fully loaded by the plan and carrying a tenth of their "
                                   "mean normal force or more, after 0.1 s: the friction the "
                                   "stance used (the ground gives at most μ)",
    "real_time_factor": "simulated time / wall time",
}
# The trunk state estimator's errors against the truth, over the whole run.
ESTIMATE_METRICS = {
    "tilt_est_error_rms_deg": "RMS over time of the roll and pitch estimate's error, "
                              "|(roll, pitch)_est − (roll, pitch)| (deg)",
    "velocity_est_error_rms_mps": "RMS over time of |v_WB_est − v_WB| (m/s)",
    "position_est_error_max_m": "largest |p_WB_est − p_WB| (m)",
}
# The walk's metrics, in summary.json when the motion plans a swing.
GAIT_METRICS = {
    "distance_m": "the trunk's forward travel, first to last sample (m)",
    "mean_speed_mps": "the trunk's forward travel from the first planned lift-off to the last "
                      "planned touchdown, over that time (m/s)",
    "min_stability_margin_m": "least static stability margin of the feet truly down, after "
                              "0.05 s; a sample where a foot of the plan's support (a foot the "
                              "plan loads fully, outside its load ramps) is up counts as minus its "
                              "margin's size, with no foot down as minus the distance to the "
                              "nearest foot (m)",
    "lost_support_time_s": "time during which a foot of the plan's support was not truly "
                           "down (s)",
    "max_touchdown_force_N": "largest normal force on a foot in the 50 ms after it touches "
                             "down (N)",
    "force_rms_3leg_N": "RMS |F − F_d| of the stance feet in three-leg support (N)",
    "force_rms_4leg_N": "RMS |F − F_d| of the feet in four-leg support, after 2 s (N)",
    "position_drift_per_m": "the trunk estimate's horizontal error at the end over the "
                            "distance walked (m/m)",
    "touchdown_timing_rms_s": "RMS over the planned touchdowns of the true touchdown's time "
                              "less the plan's, each matched to the foot's nearest true "
                              "touchdown within TOUCHDOWN_WINDOW_S (s; NaN with none)",
    "touchdown_late_max_s": "the latest true touchdown after its plan's, so matched (s)",
}
# Velocity tracking, in summary.json when the motion plans a trunk
# velocity (a gait's command), over the samples after 2 s (``settled``),
# in the heading frame (the true trunk's yaw).
VELOCITY_METRICS = {
    "speed_forward_mps": "mean forward speed of the true trunk after 2 s (m/s)",
    "speed_command_mps": "mean forward speed the motion planned over the same samples (m/s)",
    "speed_error_fraction": "|speed_forward_mps − speed_command_mps| / speed_command_mps "
                            "(NaN for a command without forward speed)",
    "velocity_rms_mps": "RMS of the planar velocity error |v_xy − v_xy,des| after 2 s, "
                        "heading frame (m/s)",
    "lateral_drift_fraction": "the true trunk's sideways travel over its forward travel, "
                              "first to last sample, in the start's heading frame",
    "yaw_rate_mean_radps": "mean yaw rate of the true trunk after 2 s (rad/s)",
    "yaw_rate_command_radps": "mean planned yaw rate over the same samples (rad/s)",
    "yaw_rate_rms_radps": "RMS of the yaw rate's error from the plan's after 2 s (rad/s; "
                          "the true yaw's rate by central differences of the samples)",
    "cost_of_transport_measured": "∫ Σ |τ_i q̇_i| dt / (m g d) over the run: the applied "
                                  "torques times the measured joint rates, m the true mass "
                                  "with the payload, d the trunk's horizontal travel (NaN "
                                  "without the mass or with under 1 cm of travel)",
}
# Push recovery, in summary.json when the push is a pulse that ends within
# the run (an !Impulse).
RECOVERY_METRICS = {
    "push_start_s": "first sample of the push (s)",
    "push_support_legs": "feet the plan has on the ground when the push starts",
    "recovery_error_m": "how far the true trunk's offset from its planned path, "
                        "p_WB − p_WB_des, is 2 s (RECOVERY_S) after the push ends from what "
                        "it was when the push started (m; NaN if the run ends before): a "
                        "posture the belief's errors offset counts only if the push moved it",
    "unrecovered_feet": "feet of the plan's support not truly down then",
}
# A planned touchdown counts a true one this close (s) as its own.
TOUCHDOWN_WINDOW_S = 0.1
# Every metric's name, in summary.json's order.
METRIC_NAMES = (tuple(METRICS) + tuple(ESTIMATE_METRICS) + tuple(GAIT_METRICS)
                + tuple(VELOCITY_METRICS) + tuple(RECOVERY_METRICS))
# The time after a push's end at which recovery is judged (s).
RECOVERY_S = 2.0
# A foot off the ground for less than this stays in its stance for the
# slip metric (s): chatter at touchdown does not restart the count.
CHATTER_S = 0.02


def _nanmax(values) -> float:
    """The largest finite entry, NaN if none."""
    finite = values[np.isfinite(values)]
    return float(finite.max()) if finite.size else float("nan")


def is_walk(logs) -> bool:
    """Whether the log's motion plans any swing."""
    return "contact_planned" in logs and bool((logs["contact_planned"] < 0.5).any())


def contact_lost(logs, after=0.05) -> bool:
    """Whether any foot was off the ground after touchdown (``after`` s);
    for a walk, whose feet leave the ground by plan, whether the support was
    lost: the true CoM outside the measured support polygon at a sample."""
    late = logs["t"] > after
    if is_walk(logs):
        return bool(not np.all(support_margins(logs)[late] > 0))
    return bool((logs["contact"][late] < 0.5).any())


def settled(logs, t0=2.0):
    """Samples from t0 on (or the second half of a shorter run)."""
    return logs["t"] >= min(t0, logs["t"][-1] / 2)


def run_metrics(logs, real_time_factor, effort_limits=None, mass=None) -> dict:
    """``METRICS`` of one run's logs (keys of ``quad_drake.signals``) and
    the robot's actuator ``effort_limits`` (N·m, 12, leg-major; the torque
    limit metrics are NaN without them) and true ``mass`` (kg, with the
    payload: ``Scenario.true_mass``; the cost of transport is NaN without
    it); NaN for a log too short to tell."""
    if len(logs["t"]) < 2:
        return {key: float("nan") for key in METRICS} | {
            "real_time_factor": float(real_time_factor)}
    late = settled(logs)
    force = (logs["F_meas"][late] - logs["F_des"][late]).reshape(-1, 4, 3)
    force_counted = np.ones(force.shape[:2], dtype=bool)
    if is_walk(logs):
        force_counted = ((logs["contact_planned"] > 0.5)
                         & (logs["contact_meas"] > 0.5))[late]
    after = logs["t"] >= min(0.1, logs["t"][-1])
    late_torque = logs["tau_applied"][after]
    # Each sample stands for the interval to the next one.
    intervals = np.diff(logs["t"], append=logs["t"][-1])
    metrics = {
        "foot_rms_m": foot_rms(logs["x_foot_true"][late], logs["x_des"][late]),
        "foot_rms_measured_m": foot_rms(logs["x_foot"][late], logs["x_des"][late]),
        "force_rms_N": float(np.sqrt(np.mean(np.sum(force ** 2, axis=2)[force_counted]))),
        "max_tilt_deg": float(np.degrees(np.abs(logs["rpy_DB"][:, :2]).max())),
        "max_height_error_m": float(np.abs(
            logs["p_WB"][:, 2] - logs["p_WB_des"][:, 2])[
                logs["t"] >= min(0.5, logs["t"][-1])].max()),
        "max_slip_m": max_slip(logs),
        "peak_torque_Nm": float(np.abs(late_torque).max()),
        **torque_limit_metrics(logs, after, effort_limits),
        "infeasible_time_s": float(np.sum(intervals[logs["feasible"] < 0.5])),
        "max_friction_ratio_measured": (_nanmax(logs["friction_ratio_measured"][after])
                                        if "friction_ratio_measured" in logs
                                        else float("nan")),
        "real_time_factor": float(real_time_factor),
    }
    metrics |= estimate_metrics(logs)
    if is_walk(logs):
        metrics |= gait_metrics(logs)
    if "v_WB_des" in logs and np.abs(logs["v_WB_des"]).max() > 0:
        metrics |= velocity_metrics(logs, mass)
    pushed = np.flatnonzero(np.linalg.norm(logs["f_ext"], axis=1) > 0)
    if len(pushed) and pushed[-1] < len(logs["t"]) - 1:
        metrics |= recovery_metrics(logs, pushed)
    return metrics


def torque_limit_metrics(logs, after, effort_limits) -> dict:
    """The torque limit metrics of the commanded torques (``tau``) at the
    samples ``after`` (a mask)."""
    t = logs["t"][after]
    if effort_limits is None or len(t) < 2:
        return {"torque_over_limit_fraction": float("nan"),
                "torque_over_limit_longest_s": float("nan")}
    over = np.any(np.abs(logs["tau"][after]) > np.asarray(effort_limits, dtype=float), axis=1)
    period = float(np.median(np.diff(t)))
    longest = run = 0
    for flag in over:
        run = run + 1 if flag else 0
        longest = max(longest, run)
    return {"torque_over_limit_fraction": float(over.mean()),
            "torque_over_limit_longest_s": longest * period}


def recovery_metrics(logs, pushed) -> dict:
    """``RECOVERY_METRICS`` of a run pushed at the samples ``pushed``."""
    t = logs["t"]
    start, end = t[pushed[0]], t[pushed[-1] + 1]
    after = np.flatnonzero(t >= end + RECOVERY_S)
    legs = float(np.sum(logs["contact_planned"][pushed[0]] > 0.5))
    if not len(after):
        return {"push_start_s": float(start), "push_support_legs": legs,
                "recovery_error_m": float("nan"), "unrecovered_feet": float("nan")}
    i, before = after[0], pushed[0]
    offset = logs["p_WB"] - logs["p_WB_des"]
    return {
        "push_start_s": float(start), "push_support_legs": legs,
        "recovery_error_m": float(np.linalg.norm(offset[i] - offset[before])),
        "unrecovered_feet": float(np.sum(planned_support(logs)[i] & (logs["contact"][i] < 0.5))),
    }


def cost_of_transport(logs, mass, gravity=GRAVITY) -> float:
    """``cost_of_transport_measured``: the positive and negative joint work
    alike (a motor spends energy braking too) over the weight times the
    distance (``gravity`` m/s², the plant's)."""
    travel = float(np.linalg.norm(logs["p_WB"][-1, :2] - logs["p_WB"][0, :2]))
    if mass is None or travel < 0.01:
        return float("nan")
    intervals = np.diff(logs["t"], append=logs["t"][-1])
    work = float(np.sum(np.abs(logs["tau_applied"] * logs["v"]).sum(axis=1) * intervals))
    return work / (mass * gravity * travel)


def heading_velocity(v_W, yaw) -> np.ndarray:
    """World velocities v_W (n × 3, m/s) as [forward, lateral] (n × 2) in
    the heading frames of the yaws ``yaw`` (n, rad)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.column_stack([c * v_W[:, 0] + s * v_W[:, 1], -s * v_W[:, 0] + c * v_W[:, 1]])


def velocity_metrics(logs, mass=None) -> dict:
    """``VELOCITY_METRICS`` of a run's logs (the true ``mass``, kg, for the
    cost of transport)."""
    late = settled(logs)
    yaw = logs["rpy_WB"][:, 2]
    v, v_des = heading_velocity(logs["v_WB"], yaw), heading_velocity(logs["v_WB_des"], yaw)
    travel = logs["p_WB"][-1, :2] - logs["p_WB"][0, :2]
    c0, s0 = np.cos(yaw[0]), np.sin(yaw[0])
    forward, sideways = c0 * travel[0] + s0 * travel[1], -s0 * travel[0] + c0 * travel[1]
    yaw_rate = np.gradient(np.unwrap(yaw), logs["t"])
    yaw_rate_des = logs["yaw_WB_des"][:, 1] if "yaw_WB_des" in logs else np.zeros_like(yaw)
    return {
        "yaw_rate_mean_radps": float(yaw_rate[late].mean()),
        "yaw_rate_command_radps": float(yaw_rate_des[late].mean()),
        "yaw_rate_rms_radps": float(np.sqrt(np.mean((yaw_rate - yaw_rate_des)[late] ** 2))),
        "speed_forward_mps": float(v[late, 0].mean()),
        "speed_command_mps": float(v_des[late, 0].mean()),
        "speed_error_fraction": (float(abs(v[late, 0].mean() / v_des[late, 0].mean() - 1.0))
                                 if abs(v_des[late, 0].mean()) > 1e-9 else float("nan")),
        "velocity_rms_mps": float(np.sqrt(np.mean(np.sum((v - v_des)[late] ** 2, axis=1)))),
        "lateral_drift_fraction": (float(abs(sideways) / abs(forward)) if abs(forward) > 0
                                   else float("nan")),
        "cost_of_transport_measured": cost_of_transport(logs, mass),
    }


def estimate_metrics(logs) -> dict:
    """``ESTIMATE_METRICS`` of a run's logs."""
    tilt = logs["rpy_WB_est"][:, :2] - logs["rpy_WB"][:, :2]
    return {
        "tilt_est_error_rms_deg": float(np.degrees(np.sqrt(np.mean(np.sum(tilt ** 2, axis=1))))),
        "velocity_est_error_rms_mps": float(np.sqrt(np.mean(np.sum(
            (logs["v_WB_est"] - logs["v_WB"]) ** 2, axis=1)))),
        "position_est_error_max_m": float(np.linalg.norm(
            logs["p_WB_est"] - logs["p_WB"], axis=1).max()),
    }


def foot_rms(x, x_des) -> float:
    """RMS over samples and feet of the per-foot distance |x − x_d| (m),
    from (n, 12) leg-major positions."""
    return float(np.sqrt(np.mean(np.sum((x - x_des).reshape(-1, 4, 3) ** 2, axis=2))))


def max_slip(logs, after=0.01) -> float:
    """The largest slip of a foot within one stance (samples truly on the
    ground after ``after`` s, joined across losses of contact shorter than
    ``CHATTER_S``): the slip speed at its contact summed over the samples,
    each standing for the interval to the next (m). The foot centre's drift
    would count the sphere's rolling as slip."""
    t = logs["t"]
    intervals = np.diff(t, append=t[-1])
    loaded = t > after
    down = logs["contact"] > 0.5
    slip = 0.0
    for leg in range(4):
        path, left = 0.0, None
        for i in np.flatnonzero(loaded):
            if down[i, leg]:
                if left is not None and t[i] - left >= CHATTER_S:
                    path = 0.0
                left = None
                path += logs["v_slip"][i, leg] * intervals[i]
                slip = max(slip, path)
            elif left is None:
                left = t[i]
    return float(slip)


def planned_support(logs) -> np.ndarray:
    """(n, 4): the plan's support, the feet it loads fully at each sample:
    a foot in its load ramp, unloading before its lift-off or loading after
    its touchdown, carries little by plan and may leave or find the ground
    a little early or late."""
    return logs["load_planned"] >= 1.0


def support_lost(logs) -> np.ndarray:
    """(n,): whether a foot of ``planned_support`` is not truly down."""
    return (planned_support(logs) & (logs["contact"] < 0.5)).any(axis=1)


def support_margins(logs) -> np.ndarray:
    """The walk's margin of every sample (n, m): ``stability_margin`` (of
    the feet truly down), made negative (minus its size) where a foot of
    ``planned_support`` is up (``support_lost``), and with no foot down minus the
    distance of the CoM's projection to the nearest foot."""
    margin = np.array(logs["stability_margin"], dtype=float)
    lost = support_lost(logs)
    none = ~np.isfinite(margin)
    feet = logs["p_WF"].reshape(-1, 4, 3)[:, :, :2]
    nearest = np.linalg.norm(feet - logs["p_WCoM"][:, None, :2], axis=2).min(axis=1)
    margin[none] = -nearest[none]
    margin[lost] = -np.abs(margin[lost])
    return margin


def touchdown_timing(logs) -> tuple[float, float]:
    """(``touchdown_timing_rms_s``, ``touchdown_late_max_s``) of a walk's
    logs: each planned touchdown (contact_planned rising) after the start
    against the same foot's nearest true one (contact rising)."""
    t = logs["t"]
    errors = []
    for leg in range(4):
        planned, true = (np.flatnonzero((x[1:, leg] > 0.5) & (x[:-1, leg] <= 0.5)) + 1
                         for x in (logs["contact_planned"], logs["contact"]))
        for i in planned:
            if not len(true):
                break
            j = true[np.argmin(np.abs(t[true] - t[i]))]
            if abs(t[j] - t[i]) <= TOUCHDOWN_WINDOW_S:
                errors.append(t[j] - t[i])
    if not errors:
        return float("nan"), float("nan")
    errors = np.array(errors)
    return float(np.sqrt(np.mean(errors ** 2))), float(errors.max())


def gait_metrics(logs) -> dict:
    """``GAIT_METRICS`` of a walk's logs."""
    t = logs["t"]
    swinging = np.flatnonzero((logs["contact_planned"] < 0.5).any(axis=1))
    walk_time = t[swinging[-1]] - t[swinging[0]]
    distance = float(logs["p_WB"][-1, 0] - logs["p_WB"][0, 0])
    walked = float(logs["p_WB"][swinging[-1], 0] - logs["p_WB"][swinging[0], 0])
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
    late = t > 0.05
    margin = support_margins(logs)[late]
    lost = support_lost(logs)
    intervals = np.diff(t, append=t[-1])
    return {
        "distance_m": distance,
        "mean_speed_mps": float(walked / walk_time) if walk_time > 0 else float("nan"),
        "min_stability_margin_m": float(margin.min()) if len(margin) else float("nan"),
        "lost_support_time_s": float(np.sum(intervals[late & lost])),
        "max_touchdown_force_N": touchdown_force,
        **dict(zip(("touchdown_timing_rms_s", "touchdown_late_max_s"), touchdown_timing(logs))),
        "force_rms_3leg_N": float(np.sqrt(np.mean(error[three][planned[three]])))
        if three.any() else float("nan"),
        "force_rms_4leg_N": float(np.sqrt(np.mean(error[four]))) if four.any()
        else float("nan"),
        "position_drift_per_m": float(np.linalg.norm(
            logs["p_WB_est"][-1, :2] - logs["p_WB"][-1, :2]) / abs(distance))
        if distance else float("nan"),
    }


def markdown_table() -> str:
    """The table of summary.json's metrics, as docs/outputs.md shows it."""
    lines = ["| metric | meaning |", "|---|---|"]
    lines += [f"| `{key}` | {meaning} |" for key, meaning in METRICS.items()]
    lines += [f"| `{key}` | {meaning} |" for key, meaning in ESTIMATE_METRICS.items()]
    lines += [f"| `{key}` (walks) | {meaning} |" for key, meaning in GAIT_METRICS.items()]
    lines += [f"| `{key}` (a planned velocity) | {meaning} |"
              for key, meaning in VELOCITY_METRICS.items()]
    lines += [f"| `{key}` (a pulse) | {meaning} |" for key, meaning in RECOVERY_METRICS.items()]
    return "\n".join(lines)
