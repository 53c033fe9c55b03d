"""quad-drake compare: same scenario for every controller, the documented keys."""

import json

import numpy as np
import pytest

from quad_drake.cli import main
from quad_drake.analysis.metrics import ESTIMATE_METRICS, METRICS, run_metrics


def test_compare_writes_every_controller_with_exactly_the_metric_keys(tmp_path, capsys):
    code = main(["compare", "--scenario_name", "paper",
                 "--scenario_text", "{duration: 0.6}", "--out", str(tmp_path)])
    assert code == 0
    out_dir = tmp_path / "paper"
    report = json.loads((out_dir / "comparison.json").read_text())
    assert report["scenario"] == "paper"
    # The stance family's tuned rows, the printed law and the oracle.
    assert report["family"] == "stance"
    assert set(report["controllers"]) == {
        "paper_law", "fuzzy_adaptive", "fuzzy_adaptive_hybrid", "pd_gravity",
        "task_space_pd", "computed_torque", "computed_torque_true", "balance_qp",
        "balance_qp_truth", "scenario"}
    rows = report["controllers"]
    for name, row in rows.items():
        assert list(row) == list(METRICS) + list(ESTIMATE_METRICS)
        if report["statuses"][name] == "completed":
            assert all(np.isfinite(value) and value >= 0 for value in row.values())
    # The printed gains fall within 0.25 s (the paper_literal_gains finding).
    assert report["statuses"]["paper_law"].startswith("stopped: trunk fell")
    # The same law with the true model tracks the feet better than with the
    # believed one: the oracle row changes the belief, nothing else.
    assert rows["computed_torque_true"]["foot_rms_m"] < rows["computed_torque"]["foot_rms_m"]
    for name in ("comparison.md", "comparison_tracking.png", "comparison_forces.png"):
        assert (out_dir / name).stat().st_size > 0
    # Every table row has a cell under each header, the metrics' in their order.
    table = [line for line in (out_dir / "comparison.md").read_text().splitlines()
             if line.startswith("|")]
    assert table[0] == "| controller | " + " | ".join(METRICS) + " |"
    assert all(line.count("|") == table[0].count("|") for line in table[2:len(rows) + 2])
    assert "computed_torque_true" in capsys.readouterr().out


def test_metrics_on_a_hand_made_log():
    t = np.linspace(0.0, 4.0, 401)
    n = len(t)
    logs = {"t": t, "x_foot": np.full((n, 12), 0.001), "x_des": np.zeros((n, 12)),
            "x_foot_true": np.tile([0.003, 0.0, 0.004], (n, 4)),
            "F_meas": np.tile([3.0, 4.0, 70.0], (n, 4)), "F_des": np.tile([0.0, 0.0, 70.0], (n, 4)),
            "rpy_WB": np.column_stack([np.full(n, np.radians(1.0)), np.zeros((n, 2))]),
            "p_WF": np.zeros((n, 12)), "tau": np.full((n, 12), -900.0),
            "tau_applied": np.full((n, 12), -7.0), "feasible": np.ones(n),
            "contact": np.ones((n, 4)), "v_slip": np.zeros((n, 4)),
            "p_WB": np.zeros((n, 3)), "v_WB": np.zeros((n, 3)), "f_ext": np.zeros((n, 3))}
    logs |= {"p_WB_est": logs["p_WB"], "v_WB_est": logs["v_WB"], "rpy_WB_est": logs["rpy_WB"],
             "rpy_DB": logs["rpy_WB"]}
    # The trunk 3 cm below its plan for one sample after 0.5 s, 5 cm before.
    logs["p_WB_des"] = np.zeros((n, 3))
    logs["p_WB"] = logs["p_WB"].copy()
    logs["p_WB"][20, 2], logs["p_WB"][60, 2] = -0.05, -0.03
    logs["p_WB_est"] = logs["p_WB"]
    # A foot slipping at 2 cm/s for 10 samples of 10 ms: 2 mm, counted from
    # the slip speed, not from its centre's drift (which also rolls).
    logs["v_slip"][200:210, 1] = 0.02
    logs["p_WF"][-1, 0] = 0.05
    logs["feasible"][100:150] = 0.0  # 50 samples of 10 ms
    # The friction the stance used: 5 N of shear on 70 N, one foot's
    # 7 N for one sample before 0.1 s, which does not count.
    logs["friction_ratio_measured"] = np.full((n, 4), 5.0 / 70.0)
    logs["friction_ratio_measured"][5, 2] = 0.1
    # Commanded torques within a 1000 N·m limit but for 3 samples of one joint
    # in a row and 2 more apart (of the 391 samples after 0.1 s).
    logs["tau"][50:53, 4] = -1001.0
    logs["tau"][300, 0] = logs["tau"][320, 11] = 1000.5
    row = run_metrics(logs, 0.5, np.full(12, 1000.0))
    assert row == pytest.approx({
        "foot_rms_m": 0.005, "foot_rms_measured_m": 0.001 * np.sqrt(3), "force_rms_N": 5.0, "max_tilt_deg": 1.0,
        "max_height_error_m": 0.03, "max_slip_m": 0.002, "peak_torque_Nm": 7.0,
        "torque_over_limit_fraction": 5 / 391, "torque_over_limit_longest_s": 0.03,
        "infeasible_time_s": 0.5, "max_friction_ratio_measured": 5.0 / 70.0,
        "real_time_factor": 0.5, "tilt_est_error_rms_deg": 0.0,
        "velocity_est_error_rms_mps": 0.0, "position_est_error_max_m": 0.0}, rel=1e-12)
