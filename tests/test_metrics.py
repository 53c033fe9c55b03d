"""The metrics' definitions on hand-made logs: the truth, the walk's edges."""

import numpy as np
import pytest

from quad_drake.analysis.metrics import (
    CHATTER_S, max_slip, run_metrics, support_lost, support_margins)


def walk_log(n=1001, dt=0.01):
    """A hand-made 10 s walk: four feet down at the corners of a 1 m × 1 m
    square, the CoM in the middle (margin 0.5 m), RL planned in the air
    from 3 s to 4 s, the trunk moving 0.1 m/s from 2 s to 8 s."""
    t = np.arange(n) * dt
    feet = np.array([[0.5, 0.5, 0.0], [0.5, -0.5, 0.0], [-0.5, 0.5, 0.0], [-0.5, -0.5, 0.0]])
    swing = (t >= 3.0) & (t < 4.0)
    planned = np.ones((n, 4))
    planned[swing, 2] = 0.0
    load = planned.copy()
    x = 0.1 * np.clip(t - 2.0, 0.0, 6.0)
    logs = {
        "t": t, "x_foot": np.zeros((n, 12)), "x_foot_true": np.zeros((n, 12)),
        "x_des": np.zeros((n, 12)), "F_meas": np.tile([0.0, 0.0, 70.0], (n, 4)),
        "F_des": np.tile([0.0, 0.0, 70.0], (n, 4)), "rpy_WB": np.zeros((n, 3)),
        "rpy_DB": np.zeros((n, 3)),
        "tau_applied": np.zeros((n, 12)), "feasible": np.ones(n),
        "contact": planned.copy(), "contact_meas": planned.copy(),
        "contact_planned": planned, "load_planned": load, "v_slip": np.zeros((n, 4)),
        "p_WF": np.tile(feet.ravel(), (n, 1)), "p_WCoM": np.zeros((n, 3)),
        "p_WB": np.column_stack([x, np.zeros(n), np.ones(n)]),
        "stability_margin": np.full(n, 0.5), "v_WB": np.zeros((n, 3)),
        "v_WB_est": np.zeros((n, 3)), "rpy_WB_est": np.zeros((n, 3)),
        "f_ext": np.zeros((n, 3))}
    logs["p_WB_des"] = logs["p_WB"].copy()
    logs["p_WB_est"] = logs["p_WB"].copy()
    logs["F_meas"][swing, 8] = 0.0
    logs["F_des"][swing, 8] = 0.0
    return logs


def test_a_walk_that_keeps_its_plan_has_its_geometric_margin_and_no_lost_support():
    logs = walk_log()
    metrics = run_metrics(logs, 1.0)
    assert metrics["min_stability_margin_m"] == pytest.approx(0.5)
    assert metrics["lost_support_time_s"] == 0.0
    # The speed's distance is over the same window as its time: 3 s → 4 s.
    assert metrics["mean_speed_mps"] == pytest.approx(0.1)
    assert metrics["distance_m"] == pytest.approx(0.6)


def test_a_support_foot_up_counts_negative_and_no_foot_down_is_never_skipped():
    logs = walk_log()
    # FR up for 0.2 s at 6 s though the plan loads it fully.
    up = (logs["t"] >= 6.0) & (logs["t"] < 6.2)
    logs["contact"][up, 1] = 0.0
    assert support_lost(logs)[up].all() and not support_lost(logs)[~up].any()
    margins = support_margins(logs)
    assert np.all(margins[up] < 0)
    # No foot down at one sample: minus the distance to the nearest foot.
    logs["contact"][700] = 0.0
    logs["stability_margin"][700] = np.nan
    margins = support_margins(logs)
    assert margins[700] == pytest.approx(-np.sqrt(0.5))
    metrics = run_metrics(logs, 1.0)
    assert metrics["min_stability_margin_m"] == pytest.approx(-np.sqrt(0.5))
    assert metrics["lost_support_time_s"] == pytest.approx(0.21)


def test_a_foot_in_its_load_ramp_may_leave_early_without_losing_support():
    logs = walk_log()
    ramp = (logs["t"] >= 2.9) & (logs["t"] < 3.0)
    logs["load_planned"][ramp, 2] = 0.5
    logs["contact"][ramp, 2] = 0.0
    assert not support_lost(logs).any()


def test_slip_is_integrated_through_chatter_shorter_than_its_limit():
    logs = walk_log()
    # FL slips at 1 cm/s for 1 s, then again after a short loss of contact.
    logs["v_slip"][500:600, 0] = 0.01
    logs["v_slip"][603:703, 0] = 0.01
    gap = int(round(0.5 * CHATTER_S / 0.01))
    logs["contact"][600:600 + gap, 0] = 0.0
    assert max_slip(logs) == pytest.approx(0.02)
    # A longer loss of contact starts a new stance.
    logs["contact"][600:603, 0] = 0.0
    assert max_slip(logs) == pytest.approx(0.01)


def test_walk_force_rms_counts_only_feet_in_planned_and_measured_stance():
    logs = walk_log()
    # A swing foot's own force error (it brushes the ground) is not counted.
    swing = logs["contact_planned"][:, 2] < 0.5
    logs["F_meas"][swing, 8] = 30.0
    assert run_metrics(logs, 1.0)["force_rms_N"] == pytest.approx(0.0)
    logs["F_meas"][:, 2] = 72.0  # FL 2 N off: one of the counted feet
    late = logs["t"] >= 2.0
    counted = logs["contact_planned"][late].sum()
    assert run_metrics(logs, 1.0)["force_rms_N"] == pytest.approx(
        np.sqrt(4.0 * late.sum() / counted))


def test_the_estimate_metrics_measure_the_estimate_against_the_truth():
    logs = walk_log()
    # Roll off by 0.3°, pitch by 0.4° (0.5° of tilt), the velocity by 3-4-0 cm/s, the
    # end 6 cm aside after 0.6 m of walking.
    logs["rpy_WB_est"][:, :2] = np.radians([0.3, 0.4])
    logs["v_WB_est"][:, :2] = [0.03, 0.04]
    logs["p_WB_est"][-1, 1] = 0.06
    metrics = run_metrics(logs, 1.0)
    assert metrics["tilt_est_error_rms_deg"] == pytest.approx(0.5)
    assert metrics["velocity_est_error_rms_mps"] == pytest.approx(0.05)
    assert metrics["position_est_error_max_m"] == pytest.approx(0.06)
    assert metrics["position_drift_per_m"] == pytest.approx(0.1)


def test_recovery_is_judged_two_seconds_after_a_pulse_ends():
    logs = walk_log()
    assert "recovery_error_m" not in run_metrics(logs, 1.0)
    # A 0.1 s pulse from 3.5 s (RL in the air: three feet planned down), the
    # trunk 3 cm off its path from 4 s on, FL up from 5.5 s.
    logs["f_ext"][350:360] = [50.0, 0.0, 0.0]
    logs["p_WB"][400:, 1] += 0.03
    logs["contact"][550:, 0] = 0.0
    metrics = run_metrics(logs, 1.0)
    assert metrics["push_start_s"] == pytest.approx(3.5)
    assert metrics["push_support_legs"] == 3
    assert metrics["recovery_error_m"] == pytest.approx(0.03)
    assert metrics["unrecovered_feet"] == 1
