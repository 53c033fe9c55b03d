"""The trunk state estimator: its filters on synthetic signals, through its
ports, and on the realistic scenario with a biased gyro."""

import numpy as np
import pytest
from pydrake.math import RollPitchYaw

from conftest import named_scenario
from quad_drake.control.nominal_model import NominalModel
from quad_drake.conventions import P_BH, stance_feet_H
from quad_drake.estimation.trunk import (
    TrunkEstimator, TrunkStateEstimator, _BIAS, _X, estimate_step, initial_state,
    rpy_of_quaternion)

G = 9.8
H = 1e-3
FEET_H = stance_feet_H(0.4, 0.03)
# Each foot centre a foot radius above flat ground (m).
GROUND = np.full(4, 0.03)
NO_ROLLING = np.zeros((4, 3))


def run_kernel(steps, gyro, accel, r_B, rdot_B=np.zeros((4, 3)), stance=np.ones(4),
               config=TrunkEstimator(), state=None):
    params = config.parameters()
    state = initial_state(r_B, GROUND, params, G) if state is None else state
    for _ in range(steps):
        state = estimate_step(state, H, gyro, accel, r_B, rdot_B, stance, GROUND, G, params,
                              NO_ROLLING)
    return state


def test_a_level_trunk_at_rest_stays_where_its_feet_put_it():
    r_B = P_BH + FEET_H
    state = run_kernel(2000, np.zeros(3), np.array([0.0, 0.0, G]), r_B)
    np.testing.assert_allclose(state[_X:_X + 3], [0.0, 0.0, 1.0], atol=1e-9)
    np.testing.assert_allclose(state[_X + 3:_X + 6], 0.0, atol=1e-9)
    np.testing.assert_allclose(rpy_of_quaternion(state[:4]), 0.0, atol=1e-12)


@pytest.mark.parametrize("roll, pitch", [(0.05, 0.0), (0.0, -0.08), (0.04, 0.06)])
def test_the_attitude_converges_to_the_gravity_direction_and_the_gyro_bias_is_learned(
        roll, pitch):
    R_WB = RollPitchYaw(roll, pitch, 0.0).ToRotationMatrix().matrix()
    bias = np.array([0.01, -0.01, 0.0])
    # A still trunk, tilted: the accelerometer reads R_BW (0, 0, g), the gyro its
    # bias (the attitude filter does not use the feet).
    state = run_kernel(60000, bias, R_WB.T @ [0.0, 0.0, G], P_BH + FEET_H)
    np.testing.assert_allclose(rpy_of_quaternion(state[:4])[:2], [roll, pitch], atol=2e-4)
    np.testing.assert_allclose(state[_BIAS:_BIAS + 2], bias[:2], atol=2e-4)


def test_gyro_integration_alone_drifts_by_its_bias():
    no_accel = TrunkEstimator(attitude_kp=0.0, attitude_ki=0.0)
    state = run_kernel(5000, np.array([0.01, 0.0, 0.0]), np.array([0.0, 0.0, G]),
                       P_BH + FEET_H, config=no_accel)
    assert rpy_of_quaternion(state[:4])[0] == pytest.approx(0.05, rel=1e-6)


def test_the_velocity_follows_the_legs_of_a_trunk_moving_over_still_feet():
    # The trunk speeds up to 0.2 m/s forward over 0.2 s (the accelerometer
    # reads it), then coasts: the feet move back in B as it passes over them.
    r_B0 = P_BH + FEET_H
    params = TrunkEstimator().parameters()
    state = initial_state(r_B0, GROUND, params, G)
    x, v = 0.0, 0.0
    for k in range(1000):
        a = 1.0 if k < 200 else 0.0
        state = estimate_step(state, H, np.zeros(3), np.array([a, 0.0, G]),
                              r_B0 - [x, 0.0, 0.0], np.tile([-v, 0.0, 0.0], (4, 1)),
                              np.ones(4), GROUND, G, params, NO_ROLLING)
        x, v = x + v * H + 0.5 * a * H * H, v + a * H
    np.testing.assert_allclose(state[_X + 3:_X + 6], [v, 0.0, 0.0], atol=2e-3)
    np.testing.assert_allclose(state[_X:_X + 3], [x, 0.0, 1.0], atol=2e-3)


def test_through_its_ports_it_starts_at_the_feet_height_and_publishes_its_state():
    system = TrunkStateEstimator(TrunkEstimator(), H, NominalModel().resolve())
    context = system.CreateDefaultContext()
    x_foot = FEET_H + [0.0, 0.0, 0.05]
    for name, value in (("omega_B", np.zeros(3)), ("accel_B", [0.0, 0.0, G]),
                        ("x_foot", x_foot.ravel()), ("xdot_foot", np.zeros(12)),
                        ("contact", np.ones(4))):
        system.GetInputPort(name).FixValue(context, value)
    system.ExecuteInitializationEvents(context)
    np.testing.assert_allclose(system.GetOutputPort("p_WB_est").Eval(context),
                               [0.0, 0.0, 0.95], atol=1e-12)
    assert system.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == H
    update = system.EvalUniquePeriodicDiscreteUpdate(context)
    context.SetDiscreteState(update.value())
    np.testing.assert_allclose(system.GetOutputPort("rpy_WB_est").Eval(context), 0.0,
                               atol=1e-12)
    assert not system.HasDirectFeedthrough(0, system.GetOutputPort("p_WB_est").get_index())


def test_with_a_biased_gyro_the_realistic_tilt_estimate_stays_within_half_a_degree():
    """The bound of the estimator's requirement (0.5° RMS over 20 s with a
    0.01 rad/s bias on each axis, where the gyro's integral alone drifts
    11.5°), set before measuring; measured 0.28° (docs/results.md)."""
    from quad_drake.analysis.metrics import estimate_metrics
    from quad_drake.simulation import simulate

    result = simulate(named_scenario(
        "paper_realistic", "{duration: 20.0, sensor_noise: {gyro_bias: [0.01, 0.01, 0.01], "
        "accel_std: 0.05}}"))
    assert result.status == "completed"
    metrics = estimate_metrics(result.logs)
    assert metrics["tilt_est_error_rms_deg"] < 0.5
    # Yaw is the gyro's integral: 0.2 rad of drift from the z bias.
    yaw_error = result.logs["rpy_WB_est"][-1, 2] - result.logs["rpy_WB"][-1, 2]
    assert yaw_error == pytest.approx(0.2, abs=0.02)


def test_a_vibrating_trunk_s_attitude_is_not_biased_toward_level():
    # Tilted 2° in roll and shaken sideways at 40 Hz by ±6 m/s²: the samples
    # whose magnitude is near g point nearly up; the low-passed ones do not.
    roll = np.radians(2.0)
    R_WB = RollPitchYaw(roll, 0.0, 0.0).ToRotationMatrix().matrix()
    params = TrunkEstimator().parameters()
    state = initial_state(P_BH + FEET_H, GROUND, params, G)
    for k in range(60000):
        shake = 6.0 * np.sin(2 * np.pi * 40.0 * k * H) * np.array([0.0, 1.0, 0.0])
        state = estimate_step(state, H, np.zeros(3), R_WB.T @ [0.0, 0.0, G] + shake,
                              P_BH + FEET_H, np.zeros((4, 3)), np.ones(4), GROUND, G, params,
                              NO_ROLLING)
    assert rpy_of_quaternion(state[:4])[0] == pytest.approx(roll, abs=np.radians(0.1))


def test_a_rolling_foot_moves_its_centre_not_the_trunk():
    """A trunk at rest over feet whose centres roll forward at 0.02 m/s
    (their sphere turning under a shank): told the rolling velocity, the
    estimate stays at rest; held still, the feet read as the trunk moving
    back at their speed."""
    params = TrunkEstimator().parameters()
    r_B0 = P_BH + FEET_H
    roll = np.tile([0.02, 0.0, 0.0], (4, 1))
    held, rolled = (initial_state(r_B0, GROUND, params, G) for _ in range(2))
    for k in range(2000):
        r_B = r_B0 + roll * k * H
        rolled = estimate_step(rolled, H, np.zeros(3), np.array([0.0, 0.0, G]), r_B, roll,
                               np.ones(4), GROUND, G, params, roll)
        held = estimate_step(held, H, np.zeros(3), np.array([0.0, 0.0, G]), r_B, roll,
                             np.ones(4), GROUND, G, params, NO_ROLLING)
    # Over 2 s: within 0.1 mm and 1 µm/s of rest, against 4 cm and 0.02 m/s.
    assert np.abs(rolled[13:15]).max() < 1e-4 and np.abs(rolled[16:19]).max() < 1e-6
    assert held[13] == pytest.approx(-0.04, rel=0.1)
    assert held[16] == pytest.approx(-0.02, rel=0.05)
