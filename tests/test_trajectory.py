"""DesiredFeet: the stance, the sway, and their derivatives, through the port."""

import numpy as np
import pytest

from quad_drake.motion.stance import DesiredFeet, DesiredFeetConfig, stance_feet_H


def x_des_at(system, context, t):
    context.SetTime(t)
    return system.x_des_output.Eval(context).reshape(3, 12)


def test_holding_the_stance_is_constant_with_zero_rates():
    system = DesiredFeet(DesiredFeetConfig())
    context = system.CreateDefaultContext()
    for t in (0.0, 0.37, 5.0):
        x_d, xdot_d, xddot_d = x_des_at(system, context, t)
        np.testing.assert_array_equal(x_d, stance_feet_H().ravel())
        np.testing.assert_array_equal(xdot_d, 0.0)
        np.testing.assert_array_equal(xddot_d, 0.0)


def test_sway_moves_only_heights_and_its_rates_are_derivatives():
    config = DesiredFeetConfig(sway_amplitude=0.05, sway_frequency=0.5)
    system = DesiredFeet(config)
    context = system.CreateDefaultContext()
    t, dt = 0.3, 1e-6
    x_d, xdot_d, xddot_d = x_des_at(system, context, t)
    later = x_des_at(system, context, t + dt)
    earlier = x_des_at(system, context, t - dt)
    # Central differences: truncation error ~ dt² · |x⁽³⁾| ≈ 1e-12 · 0.05 π³.
    np.testing.assert_allclose(xdot_d, (later[0] - earlier[0]) / (2 * dt), atol=1e-7)
    np.testing.assert_allclose(xddot_d, (later[1] - earlier[1]) / (2 * dt), atol=1e-6)
    stance = stance_feet_H().ravel()
    np.testing.assert_array_equal(x_d[0::3], stance[0::3])
    np.testing.assert_array_equal(x_d[1::3], stance[1::3])
    # The trunk is up by A sin(2π f t), so the feet are that much lower.
    np.testing.assert_allclose(x_d[2::3] - stance[2::3],
                               -0.05 * np.sin(2 * np.pi * 0.5 * t), atol=1e-15)


def test_bad_config_is_rejected():
    with pytest.raises(ValueError, match="sway"):
        DesiredFeet(DesiredFeetConfig(sway_amplitude=-0.01))
    with pytest.raises(ValueError, match="sway"):
        DesiredFeet(DesiredFeetConfig(sway_frequency=0.0))
