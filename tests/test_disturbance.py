"""DisturbanceSource through its ports."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.tree import BodyIndex

from quad_drake.plant.disturbance import DisturbanceSource


def make(**kwargs):
    system = DisturbanceSource(BodyIndex(1), **kwargs)
    context = system.CreateDefaultContext()
    return system, context


@pytest.mark.parametrize("t", [0.0, 0.1, 0.25, 0.6, 1.37])
def test_force_equals_its_formula(t):
    A, f, phi = 15.0, 1.0, 0.3
    direction = np.array([1.0, 2.0, 0.0])
    p_BQ = np.array([-0.75, 0.0, 0.0])
    system, context = make(amplitude=A, frequency=f, phase=phi,
                           direction_W=direction, p_BQ=p_BQ)
    X_WB = RigidTransform(RollPitchYaw(0.1, -0.2, 0.3), [0.5, 0.2, 1.0])
    system.body_poses_input.FixValue(context, [RigidTransform(), X_WB])
    context.SetTime(t)
    expected = A * np.sin(2 * np.pi * f * t + phi) * direction / np.linalg.norm(direction)

    (force,) = system.spatial_forces_output.Eval(context)
    assert int(force.body_index) == 1
    np.testing.assert_allclose(force.p_BoBq_B, p_BQ)
    np.testing.assert_allclose(force.F_Bq_W.translational(), expected, atol=1e-12)
    np.testing.assert_allclose(force.F_Bq_W.rotational(), np.zeros(3))

    np.testing.assert_allclose(system.f_ext_output.Eval(context), expected, atol=1e-12)
    np.testing.assert_allclose(system.p_WQ_output.Eval(context), X_WB @ p_BQ, atol=1e-12)


def test_paper_default_is_15N_forward_at_the_rear_middle():
    system, context = make()
    context.SetTime(0.25)
    (force,) = system.spatial_forces_output.Eval(context)
    np.testing.assert_allclose(force.F_Bq_W.translational(), [15.0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(force.p_BoBq_B, [-0.75, 0, 0])


def test_spatial_forces_do_not_depend_on_the_pose_input():
    system, context = make()
    # No pose is fixed: the push itself must not need one (no false loop).
    system.spatial_forces_output.Eval(context)
    assert not system.HasDirectFeedthrough(
        system.body_poses_input.get_index(),
        system.spatial_forces_output.get_index())


@pytest.mark.parametrize("kwargs", [
    {"direction_W": [0.0, 0.0, 0.0]},
    {"direction_W": [1.0, 0.0]},
    {"amplitude": float("nan")},
])
def test_bad_parameters_are_clear_errors(kwargs):
    with pytest.raises(ValueError):
        make(**kwargs)
