"""DesiredFeet: the stance, the sway, and their derivatives, through the port."""

import dataclasses

import numpy as np
import pytest

from quad_drake.control.nominal_model import NominalModel
from quad_drake.conventions import stance_feet_H
from quad_drake.motion.stance import DesiredFeet, Stance, Sway

NOMINAL = NominalModel().resolve()


def x_des_at(system, context, t):
    context.SetTime(t)
    return system.x_des_output.Eval(context).reshape(3, 12)


def test_holding_the_stance_is_constant_with_zero_rates():
    system = Stance().make_motion(NOMINAL)
    context = system.CreateDefaultContext()
    for t in (0.0, 0.37, 5.0):
        x_d, xdot_d, xddot_d = x_des_at(system, context, t)
        np.testing.assert_array_equal(x_d, stance_feet_H(0.4).ravel())
        np.testing.assert_array_equal(xdot_d, 0.0)
        np.testing.assert_array_equal(xddot_d, 0.0)


def test_the_stance_comes_from_the_nominal_model():
    # A belief with a 0.5 m hip link puts the feet 0.5 m out, not 0.4 m.
    wide = dataclasses.replace(NOMINAL, link_lengths=[0.5, 1.0, 1.0],
                               foot_radius=0.05).resolve()
    system = Stance(lift=0.1).make_motion(wide)
    x_d = x_des_at(system, system.CreateDefaultContext(), 0.0)[0].reshape(4, 3)
    np.testing.assert_allclose(np.abs(x_d[:, 1]), 0.5)
    np.testing.assert_allclose(x_d[:, 2], -(1.0 - 0.05) + 0.1)


def test_sway_moves_only_heights_and_its_rates_are_derivatives():
    system = Sway(amplitude=0.05, frequency=0.5).make_motion(NOMINAL)
    context = system.CreateDefaultContext()
    t, dt = 0.3, 1e-6
    x_d, xdot_d, xddot_d = x_des_at(system, context, t)
    later = x_des_at(system, context, t + dt)
    earlier = x_des_at(system, context, t - dt)
    # Central differences: truncation error ~ dt² · |x⁽³⁾| ≈ 1e-12 · 0.05 π³.
    np.testing.assert_allclose(xdot_d, (later[0] - earlier[0]) / (2 * dt), atol=1e-7)
    np.testing.assert_allclose(xddot_d, (later[1] - earlier[1]) / (2 * dt), atol=1e-6)
    stance = stance_feet_H(0.4).ravel()
    np.testing.assert_array_equal(x_d[0::3], stance[0::3])
    np.testing.assert_array_equal(x_d[1::3], stance[1::3])
    # The trunk is up by A sin(2π f t), so the feet are that much lower.
    np.testing.assert_allclose(x_d[2::3] - stance[2::3],
                               -0.05 * np.sin(2 * np.pi * 0.5 * t), atol=1e-15)


def test_bad_config_is_rejected():
    with pytest.raises(ValueError, match="amplitude"):
        Sway(amplitude=-0.01).validate()
    with pytest.raises(ValueError, match="frequency"):
        Sway(frequency=0.0).validate()
    with pytest.raises(ValueError, match="sway"):
        DesiredFeet(NOMINAL, sway_amplitude=-0.01)
