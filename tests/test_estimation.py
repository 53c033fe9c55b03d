"""The belief's estimators: the feet from the encoders, contact from the forces."""

import numpy as np
import pytest

from conftest import named_scenario
from quad_drake.control.kinematics import foot_jacobian, foot_position
from quad_drake.conventions import stance_joint_positions
from quad_drake.estimation.contact import (
    ContactDetection, ContactEstimator, next_contact, next_contact_reference)
from quad_drake.estimation.feet import make_foot_estimator
from quad_drake.scenario import ScenarioError
from quad_drake.simulation import simulate

THETA = np.array([[0.44, 1.1, 0.95], [0.38, 1.05, 1.0],
                  [0.42, 0.93, 1.08], [0.4, 1.0, 1.02]])


def feet_of(system, q, v, theta_hat=None):
    context = system.CreateDefaultContext()
    system.GetInputPort("q").FixValue(context, q)
    system.GetInputPort("v").FixValue(context, v)
    if theta_hat is not None:
        system.GetInputPort("theta_hat").FixValue(context, theta_hat)
    return (system.GetOutputPort("x_foot").Eval(context),
            system.GetOutputPort("xdot_foot").Eval(context))


def test_encoder_feet_are_the_belief_s_kinematics_with_its_fixed_lengths():
    rng = np.random.default_rng(4)
    system = make_foot_estimator("encoders", THETA)
    for _ in range(20):
        q = stance_joint_positions() + rng.normal(0, 0.4, 12)
        v = rng.normal(size=12)
        x, xdot = feet_of(system, q, v)
        np.testing.assert_allclose(x.reshape(4, 3), foot_position(q.reshape(4, 3), THETA),
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(xdot.reshape(4, 3), np.einsum(
            "lij,lj->li", foot_jacobian(q.reshape(4, 3), THETA), v.reshape(4, 3)),
            rtol=0, atol=1e-12)


def test_adapted_feet_follow_the_theta_hat_input_not_the_calibration():
    rng = np.random.default_rng(5)
    system = make_foot_estimator("adapted", np.ones((4, 3)))
    q, v = stance_joint_positions() + rng.normal(0, 0.2, 12), rng.normal(size=12)
    x, _ = feet_of(system, q, v, THETA.ravel())
    np.testing.assert_allclose(x.reshape(4, 3), foot_position(q.reshape(4, 3), THETA),
                               rtol=0, atol=1e-12)


def test_exact_feet_pass_the_foot_sensor_through():
    system = make_foot_estimator("exact", THETA)
    context = system.CreateDefaultContext()
    x, xdot = np.arange(12.0), -np.arange(12.0)
    system.GetInputPort("x_foot_sensor").FixValue(context, x)
    system.GetInputPort("xdot_foot_sensor").FixValue(context, xdot)
    np.testing.assert_array_equal(system.GetOutputPort("x_foot").Eval(context), x)
    np.testing.assert_array_equal(system.GetOutputPort("xdot_foot").Eval(context), xdot)


def test_contact_flags_switch_with_hysteresis_and_the_kernel_is_its_reference():
    on, off = 10.0, 4.0
    flags = np.ones(4)
    # Loaded, between the thresholds, below off, between again, above on.
    sequence = [80.0, 6.0, 3.0, 6.0, 11.0]
    expected = [1.0, 1.0, 0.0, 0.0, 1.0]
    for f_n, flag in zip(sequence, expected):
        F = np.tile([2.0, -1.0, f_n], 4)
        new = next_contact(flags, F, on, off)
        np.testing.assert_array_equal(new, next_contact_reference(flags, F, on, off))
        np.testing.assert_array_equal(new, flag)
        flags = new
    rng = np.random.default_rng(0)
    for _ in range(200):
        flags, F = (rng.random(4) > 0.5).astype(float), rng.normal(6.0, 5.0, 12)
        np.testing.assert_array_equal(next_contact(flags, F, on, off),
                                      next_contact_reference(flags, F, on, off))


def test_the_thresholds_are_set_against_the_force_noise_unless_given():
    assert ContactDetection().thresholds(0.0) == (1.0, 0.5)
    assert ContactDetection().thresholds(1.0) == (6.0, 3.0)
    assert ContactDetection(on_N=10.0, off_N=4.0).thresholds(1.0) == (10.0, 4.0)


def test_the_contact_estimator_updates_its_state_from_its_force_input():
    system = ContactEstimator(1e-3, ContactDetection(on_N=10.0, off_N=4.0))
    context = system.CreateDefaultContext()
    np.testing.assert_array_equal(system.contact_output.Eval(context), 1.0)
    system.F_meas_input.FixValue(context, np.tile([0.0, 0.0, 2.0], 4))
    state = system.EvalUniquePeriodicDiscreteUpdate(context)
    np.testing.assert_array_equal(state.get_vector().value(), 0.0)


@pytest.mark.parametrize("text", ["{contact_detection: {on_N: 3.0, off_N: 4.0}}",
                                  "{contact_detection: {off_N: -1.0}}"])
def test_bad_thresholds_are_one_line_errors(text):
    with pytest.raises(ScenarioError, match="contact_detection"):
        named_scenario("paper", text)


def test_with_encoders_the_logged_feet_are_off_the_true_ones_by_the_length_error():
    # paper's +10 % lengths: a robot computing its feet through them believes
    # each foot centimetres from where it is; the exact sensor only by noise.
    text = "{duration: 0.3}"
    encoders = simulate(named_scenario("paper", text[:-1] + ", foot_sensing: encoders}")).logs
    exact = simulate(named_scenario("paper", text)).logs
    for logs, low, high in ((encoders, 0.02, 0.2), (exact, 0.0, 1e-12)):
        gap = np.linalg.norm((logs["x_foot"] - logs["x_foot_true"]).reshape(-1, 4, 3), axis=2)
        assert low <= gap[1:].min() and gap[1:].max() <= high
    # Contact from the measured forces agrees with the truth while standing.
    np.testing.assert_array_equal(exact["contact_meas"][1:], exact["contact"][1:])
