"""Closed-loop metrics of the paper's scenarios held within about 3× of what
they measured (2.5 s runs, metrics after 1.25 s; measured values beside
each bound, 2026-12-17), so that a 10× regression of any of them fails."""

import numpy as np
import pytest

from quad_drake.analysis.metrics import run_metrics

# scenario fixture -> {metric: (measured, bound)}; a bound is an upper one
# unless the metric's name is in LOWER. The realistic runs here sense the
# feet as the paper assumes; the shipped ones, through the encoders, are
# held to what they show below.
BOUNDS = {
    "paper_logs": {
        "foot_rms_m": (8.42e-4, 2.5e-3), "force_rms_N": (16.0, 48.0),
        "max_tilt_deg": (3.67e-3, 0.011), "max_slip_m": (3.24e-5, 1.0e-4),
        "peak_torque_Nm": (61.1, 120.0)},
    "paper_hybrid_logs": {
        "foot_rms_m": (8.40e-4, 2.5e-3), "force_rms_N": (0.214, 0.65),
        "max_tilt_deg": (3.64e-3, 0.011), "max_slip_m": (5.22e-6, 1.6e-5),
        "peak_torque_Nm": (67.6, 130.0)},
    "paper_realistic_exact_logs": {
        "foot_rms_m": (7.49e-4, 2.2e-3), "foot_rms_measured_m": (1.16e-3, 3.5e-3),
        "force_rms_N": (22.0, 66.0), "max_tilt_deg": (0.0378, 0.11),
        "max_slip_m": (2.67e-4, 8.0e-4), "peak_torque_Nm": (87.9, 180.0)},
    "paper_realistic_hybrid_exact_logs": {
        "foot_rms_m": (7.39e-4, 2.2e-3), "foot_rms_measured_m": (1.15e-3, 3.5e-3),
        "force_rms_N": (18.9, 57.0), "max_tilt_deg": (0.0386, 0.11),
        "max_slip_m": (8.45e-5, 2.5e-4), "peak_torque_Nm": (95.2, 190.0)},
}
# The paper's law leaves the feet squeezing the ground (docs/results.md):
# its force error stays above 5 % of a foot's load however it regresses.
LOWER = {"paper_logs": {"force_rms_N": 0.05 * 29.96 * 9.8 / 4}}


@pytest.mark.parametrize("name", BOUNDS)
def test_metrics_stay_within_3x_of_their_measured_values(name, request):
    logs = request.getfixturevalue(name)
    metrics = run_metrics(logs, real_time_factor=1.0)
    for key, (measured, bound) in BOUNDS[name].items():
        assert metrics[key] <= bound, (key, metrics[key], measured)
    for key, bound in LOWER.get(name, {}).items():
        assert metrics[key] >= bound, (key, metrics[key])
    # Every foot on the ground after touchdown, every wrench resistible.
    assert np.all(logs["contact"][logs["t"] > 0.01] == 1.0)
    assert metrics["infeasible_time_s"] == 0.0


@pytest.mark.parametrize("name", ["paper_realistic_exact_logs",
                                  "paper_realistic_hybrid_exact_logs"])
def test_the_push_estimate_follows_the_push(name, request):
    # The momentum observer at 12 1/s: lag ≈ 0.46 of the 1 Hz push (10.6 N
    # RMS) plus the joint-velocity noise; measured (4 s run, after 1 s)
    # 6.5 N RMS error and a correlation of 0.81 with the push. Here a 3×
    # bound would exceed the push itself: the bound is instead that the
    # estimate beats assuming no push (an error of the push's RMS) clearly.
    logs = request.getfixturevalue(name)
    late = logs["t"] >= 1.25
    error = np.sqrt(np.mean(logs["w_ext_error"][late, 0] ** 2))
    push = np.sqrt(np.mean(logs["f_ext"][late, 0] ** 2))
    assert error < 0.8 * push
    assert np.corrcoef(logs["w_ext"][late, 0], logs["f_ext"][late, 0])[0, 1] > 0.7


def test_with_the_feet_from_the_encoders_the_law_believes_it_tracks(
        paper_realistic_hybrid_logs):
    # The finding of docs/findings.md: through the believed lengths (errors
    # of −9 … +12 % on 1 m links) the controller sees its feet within
    # 16 mm of x_d while the true feet are 117 mm away (measured), the
    # force error is 125 N RMS and the actuators saturate (500 N·m). A
    # regression that let the belief see the true feet would shrink the gap.
    metrics = run_metrics(paper_realistic_hybrid_logs, real_time_factor=1.0)
    assert metrics["foot_rms_m"] >= 0.05
    assert metrics["foot_rms_measured_m"] <= 0.3 * metrics["foot_rms_m"]
    assert metrics["force_rms_N"] >= 50.0
