"""Closed loop with the pd_gravity baseline: standing, with and without the push."""

import numpy as np
import pytest

TOTAL_MASS = 29.96  # kg, docs/design.md ("The robot")
GRAVITY = 9.8


def test_stand_holds_the_trunk_within_1cm(stand_logs):
    drift = np.linalg.norm(stand_logs["p_WB"] - [0.0, 0.0, 1.0], axis=1)
    assert stand_logs["t"][-1] == pytest.approx(2.0)
    assert drift.max() < 0.01


def test_stand_ground_forces_carry_the_weight_within_1_percent(stand_logs):
    settled = stand_logs["t"] > 0.5
    F_n = stand_logs["F_meas"].reshape(-1, 4, 3)[settled, :, 2].sum(axis=1)
    np.testing.assert_allclose(F_n, TOTAL_MASS * GRAVITY, rtol=0.01)
    assert np.all(stand_logs["contact"][settled] == 1.0)


def test_stand_push_stays_up_without_slipping(stand_push_logs):
    logs = stand_push_logs
    # The push really acted: 15 N peaks forward and backward.
    assert logs["f_ext"][:, 0].max() == pytest.approx(15.0, abs=0.05)
    assert logs["f_ext"][:, 0].min() == pytest.approx(-15.0, abs=0.05)
    assert logs["p_WB"][:, 2].min() > 0.98
    assert np.degrees(np.abs(logs["rpy_WB"][:, :2])).max() < 2.0
    loaded = logs["t"] > 0.01
    assert np.all(logs["contact"][loaded] == 1.0)
    p_WF = logs["p_WF"].reshape(-1, 4, 3)[loaded]
    slip = np.linalg.norm(p_WF[:, :, :2] - p_WF[0, :, :2], axis=2)
    assert slip.max() < 0.005
