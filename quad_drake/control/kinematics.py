"""Leg kinematics with the link lengths as parameters (belief-side math).

For leg i with side sign s (+1 left, -1 right) and θ_i = (L1, L2, L3) (m),
the foot centre in the hip frame H (trunk-aligned, origin at the hip joint) is

    x_i = R_x(q1) [ (0, s L1, 0) + R_y(q2) (0, 0, -L2) + R_y(q2 + q3) (0, 0, -L3) ]
        = A(q_i) θ_i,

linear in θ_i (the paper's Property IV.1), so ẋ_i = J_i(q_i; θ_i) q̇_i =
Z_i(q_i, q̇_i) θ_i with the regressor Z_i = dA/dt.

Every function is vectorized over legs: ``q`` and ``qdot`` have shape (n, 3),
a row per leg (joints hip ab/ad, hip pitch, knee; rad and rad/s), ``theta``
has shape (n, 3) (m), ``sides`` has shape (n,); the defaults are the robot's
four legs, leg-major. No function reads the plant: the
controller evaluates them with its estimate θ̂, tests with the true lengths.
"""

import numpy as np

from quad_drake.conventions import GRAVITY, KNEE_DIRECTIONS, LEG_SIDES
from quad_drake.leg_chain import leg_kinematics


# A(q) and the Jacobian basis B(q) below are linear maps of 15 trigonometric
# products f1 f2, f1 ∈ (1, sin q1, cos q1), f2 ∈ (1, sin q2, cos q2,
# sin q23, cos q23) with q23 = q2 + q3; L1's entries also carry the side
# sign. The seven factors are sin(q @ _TRIG_ANGLES + _TRIG_PHASES) =
# (1, s1, s2, s23, c1, c2, c23), cos x being sin(x + π/2).
_TRIG_ANGLES = np.array([[0, 1, 0, 0, 1, 0, 0],
                         [0, 0, 1, 1, 0, 1, 1],
                         [0, 0, 0, 1, 0, 0, 1]], dtype=float)
_TRIG_PHASES = np.array([np.pi / 2, 0, 0, 0, np.pi / 2, np.pi / 2, np.pi / 2])
_F1 = np.array([0, 1, 4])        # 1, s1, c1
_F2 = np.array([0, 2, 5, 3, 6])  # 1, s2, c2, s23, c23
_ONE, _S1, _C1 = 0, 1, 2
# f2 index of (1, sin, cos) of the angle of L_k: q2 for L2, q23 for L3.
_SIN = {1: 1, 2: 3}
_COS = {1: 2, 2: 4}


def _table(shape, entries) -> np.ndarray:
    """(15, prod(shape)): entries (index, f1, f2, coefficient) of a left
    leg's (side +1) array as multiples of the products f1 f2."""
    table = np.zeros((3, 5) + shape)
    for index, f1, f2, coefficient in entries:
        table[(f1, f2) + index] = coefficient
    return table.reshape(15, -1)


# A[row, length]: L1 lateral, L2 and L3 along the leg through q2 and q23.
POSITION_TABLE = _table((3, 3), [((1, 0), _C1, _ONE, 1.0), ((2, 0), _S1, _ONE, 1.0)] + [
    entry for k in (1, 2) for entry in (
        ((0, k), _ONE, _SIN[k], -1.0), ((1, k), _S1, _COS[k], 1.0),
        ((2, k), _C1, _COS[k], -1.0))])
# B[row, joint, length] = ∂A[row, length]/∂q_joint: L1 moves with q1 only,
# L2 and L3 with q1 and q2, L3 also with the knee (the same column as q2's).
JACOBIAN_TABLE = _table((3, 3, 3), [
    ((1, 0, 0), _S1, _ONE, -1.0), ((2, 0, 0), _C1, _ONE, 1.0)] + [
    entry for k in (1, 2) for entry in (
        ((1, 0, k), _C1, _COS[k], 1.0), ((2, 0, k), _S1, _COS[k], 1.0))] + [
    entry for k in (1, 2) for joint in range(1, k + 1) for entry in (
        ((0, joint, k), _ONE, _COS[k], -1.0), ((1, joint, k), _S1, _SIN[k], -1.0),
        ((2, joint, k), _C1, _SIN[k], 1.0))])


def _trig_products(q) -> np.ndarray:
    """The 15 products f1 f2 of each row of ``q`` (n, 3): (n, 15)."""
    trig = np.sin(np.asarray(q, dtype=float) @ _TRIG_ANGLES + _TRIG_PHASES)
    return (trig.take(_F1, axis=1)[:, :, None]
            * trig.take(_F2, axis=1)[:, None, :]).reshape(len(trig), 15)


def kinematic_basis(q, sides=LEG_SIDES):
    """A(q) with x = A θ: shape (n, 3, 3), column j multiplies L_j."""
    A = (_trig_products(q) @ POSITION_TABLE).reshape(-1, 3, 3)
    A[:, :, 0] *= np.asarray(sides, dtype=float)[:, None]
    return A


def foot_position(q, theta, sides=LEG_SIDES):
    """x_i = p_HF expressed in H (m), shape (n, 3)."""
    return np.einsum("lij,lj->li", kinematic_basis(q, sides), theta)


def jacobian_basis(q, sides=LEG_SIDES):
    """B (n, 3, 3, 3) with J(q; θ) = Σ_k θ_k B[..., k]: J is linear in θ.

    It also gives the regressor of Property IV.1 without trigonometry:
    Z(q, q̇)[:, :, k] = B[..., k] q̇. ``q`` is (n, 3), ``sides`` (n,)."""
    B = (_trig_products(q) @ JACOBIAN_TABLE).reshape(-1, 3, 3, 3)
    B[:, :, 0, 0] *= np.asarray(sides, dtype=float)[:, None]
    return B


def foot_jacobian(q, theta, sides=LEG_SIDES):
    """J_i = ∂x_i/∂q_i (m/rad), shape (4, 3, 3), eq. (23)."""
    return np.einsum("lijk,lk->lij", jacobian_basis(q, sides),
                     np.asarray(theta, dtype=float))


def kinematic_regressor(q, qdot, sides=LEG_SIDES):
    """Z_i(q_i, q̇_i) = dA/dt with ẋ_i = Z_i θ_i (Property IV.1), (n, 3, 3)."""
    return np.einsum("lijk,lj->lik", jacobian_basis(q, sides), qdot)


# The paper robot's links have their CoMs at their midpoints: link k's CoM
# is the foot position with these multiples of (L1, L2, L3), the lengths
# beyond k zero and L_k halved (``NominalModel.com_scales`` in general).
LINK_COM_SCALES = np.array([[0.5, 0.0, 0.0], [1.0, 0.5, 0.0], [1.0, 1.0, 0.5]])


def leg_gravity_torque(q, theta, weights, g_H=(0.0, 0.0, -GRAVITY), sides=LEG_SIDES,
                       off_axis=None):
    """Generalized gravity force τ_g(q) of each leg's own links (N·m), (4, 3).

    ``weights`` ω (4, 3) or (3,) (kg) and ``off_axis`` (4, 4, 3) (kg·m) or
    None are ``NominalModel.gravity_weights()``: the links' first moment is
    Σ_k m_k p_Ck = A(q) (θ ∘ ω) + the off-axis offsets' chain, both linear
    in the masses, so one Jacobian of the mass-weighted lengths (and one of
    the off-axis chain, ``quad_drake.leg_chain``) gives the whole leg's
    gravity torque. ``g_H`` is the gravity vector in the hip frame (its
    default the level trunk's; ``trunk_attitude.BeliefAttitude.gravity_B``
    turns it by the belief's attitude). Joint statics read u = -τ_g - Jᵀ F for a foot
    force F (on the foot, N).
    """
    weighted = np.asarray(theta, dtype=float) * np.asarray(weights, dtype=float)
    g_H = np.asarray(g_H, dtype=float)
    tau = np.einsum("lij,i->lj", foot_jacobian(q, weighted, sides), g_H)
    if off_axis is not None:
        _, J = leg_kinematics(np.ascontiguousarray(np.asarray(q, dtype=float).ravel()),
                              off_axis)
        tau = tau + np.einsum("lij,i->lj", J, g_H)
    return tau


def joint_statics(q, theta, weights, g_H, foot_force, sides=LEG_SIDES, off_axis=None):
    """u = Jᵀ f − τ_g (N·m, (4, 3)): the joint torques that hold each leg's
    own weight and make its foot exert ``foot_force`` f (4, 3) (N, on
    whatever it touches; −F_des for the ground to return F_des), with the
    believed lengths ``theta`` and the legs' ``weights`` and ``off_axis``
    (``leg_gravity_torque``'s conventions)."""
    J = foot_jacobian(q, theta, sides)
    return (np.einsum("lij,li->lj", J, foot_force)
            - leg_gravity_torque(q, theta, weights, g_H, sides, off_axis))


def inverse_kinematics(x, theta, sides=LEG_SIDES, knees=KNEE_DIRECTIONS):
    """Joint angles q (n, 3) (rad) with ``foot_position(q, theta) = x`` for
    feet ``x`` (n, 3) (m) in the hip frames, each knee bent the way
    ``knees`` says (the stance's bend, ``quad_drake.conventions.KNEE_DIRECTIONS``). A foot out of reach gets
    the nearest reachable posture (the knee straight, or the foot at the
    hip link's end)."""
    x = np.asarray(x, dtype=float)
    theta = np.asarray(theta, dtype=float)
    L1, L2, L3 = theta[:, 0], theta[:, 1], theta[:, 2]
    lateral = np.asarray(sides, dtype=float) * L1
    # R_x(q1) maps (s L1, c) onto the foot's (y, z), c < 0 below the hip.
    c = -np.sqrt(np.maximum(x[:, 1] ** 2 + x[:, 2] ** 2 - L1 ** 2, 0.0))
    q1 = np.arctan2(x[:, 2], x[:, 1]) - np.arctan2(c, lateral)
    q1 = np.arctan2(np.sin(q1), np.cos(q1))
    a = x[:, 0]
    cos_knee = (a ** 2 + c ** 2 - L2 ** 2 - L3 ** 2) / (2.0 * L2 * L3)
    q3 = -np.arccos(np.clip(cos_knee, -1.0, 1.0)) * np.asarray(knees, dtype=float)
    q2 = np.arctan2(-a, -c) - np.arctan2(L3 * np.sin(q3), L2 + L3 * np.cos(q3))
    return np.stack([q1, q2, q3], axis=1)
