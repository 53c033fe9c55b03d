"""Leg kinematics with the link lengths as parameters (belief-side math).

For leg i with side sign s (+1 left, -1 right) and θ_i = (L1, L2, L3) (m),
the foot centre in the hip frame H (trunk-aligned, origin at the hip joint) is

    x_i = R_x(q1) [ (0, s L1, 0) + R_y(q2) (0, 0, -L2) + R_y(q2 + q3) (0, 0, -L3) ]
        = A(q_i) θ_i,

linear in θ_i (the paper's Property IV.1), so ẋ_i = J_i(q_i; θ_i) q̇_i =
Z_i(q_i, q̇_i) θ_i with the regressor Z_i = dA/dt.

Every function is vectorized over legs: ``q`` and ``qdot`` have shape (4, 3)
(leg-major, joints hip ab/ad, hip pitch, knee; rad and rad/s), ``theta`` has
shape (4, 3) (m), ``sides`` has shape (4,). No function reads the plant: the
controller evaluates them with its estimate θ̂, tests with the true lengths.
"""

import numpy as np

from quad_drake.model import GRAVITY, LEG_SIDES


def _rot_x(q1):
    c, s = np.cos(q1), np.sin(q1)
    zero, one = np.zeros_like(q1), np.ones_like(q1)
    return np.stack([np.stack([one, zero, zero], -1),
                     np.stack([zero, c, -s], -1),
                     np.stack([zero, s, c], -1)], -2)


def _d_rot_x(q1):
    c, s = np.cos(q1), np.sin(q1)
    zero = np.zeros_like(q1)
    return np.stack([np.stack([zero, zero, zero], -1),
                     np.stack([zero, -s, -c], -1),
                     np.stack([zero, c, -s], -1)], -2)


def _sagittal_columns(q, sides):
    """Columns of A before R_x(q1): b1 = (0, s, 0), b2 = R_y(q2)(0,0,-1),
    b3 = R_y(q2+q3)(0,0,-1), and their derivatives with respect to their
    own angle; each of shape (4, 3)."""
    q2, q23 = q[:, 1], q[:, 1] + q[:, 2]
    zero = np.zeros_like(q2)
    b1 = np.stack([zero, sides, zero], -1)
    b2 = np.stack([-np.sin(q2), zero, -np.cos(q2)], -1)
    b3 = np.stack([-np.sin(q23), zero, -np.cos(q23)], -1)
    db2 = np.stack([-np.cos(q2), zero, np.sin(q2)], -1)
    db3 = np.stack([-np.cos(q23), zero, np.sin(q23)], -1)
    return b1, b2, b3, db2, db3


def kinematic_basis(q, sides=LEG_SIDES):
    """A(q) with x = A θ: shape (4, 3, 3), column j multiplies L_j."""
    b1, b2, b3, _, _ = _sagittal_columns(q, sides)
    return np.einsum("lij,lkj->lik", _rot_x(q[:, 0]), np.stack([b1, b2, b3], 1))


def foot_position(q, theta, sides=LEG_SIDES):
    """x_i = p_HF expressed in H (m), shape (4, 3)."""
    return np.einsum("lij,lj->li", kinematic_basis(q, sides), theta)


def foot_jacobian(q, theta, sides=LEG_SIDES):
    """J_i = ∂x_i/∂q_i (m/rad), shape (4, 3, 3), eq. (23)."""
    b1, b2, b3, db2, db3 = _sagittal_columns(q, sides)
    L1, L2, L3 = theta[:, 0:1], theta[:, 1:2], theta[:, 2:3]
    u = L1 * b1 + L2 * b2 + L3 * b3
    R, dR = _rot_x(q[:, 0]), _d_rot_x(q[:, 0])
    col1 = np.einsum("lij,lj->li", dR, u)
    col3 = np.einsum("lij,lj->li", R, L3 * db3)
    col2 = np.einsum("lij,lj->li", R, L2 * db2) + col3
    return np.stack([col1, col2, col3], -1)


def kinematic_regressor(q, qdot, sides=LEG_SIDES):
    """Z_i(q_i, q̇_i) with ẋ_i = Z_i θ_i (Property IV.1), shape (4, 3, 3)."""
    b1, b2, b3, db2, db3 = _sagittal_columns(q, sides)
    R, dR = _rot_x(q[:, 0]), _d_rot_x(q[:, 0])
    w1 = qdot[:, 0:1, None]
    B = np.stack([b1, b2, b3], -1)
    dB = np.stack([np.zeros_like(b1), db2 * qdot[:, 1:2],
                   db3 * (qdot[:, 1:2] + qdot[:, 2:3])], -1)
    return w1 * (dR @ B) + R @ dB


def leg_gravity_torque(q, theta, link_masses, g_H=(0.0, 0.0, -GRAVITY),
                       sides=LEG_SIDES):
    """Generalized gravity force τ_g(q) of each leg's own links (N·m), (4, 3).

    Uses the belief that each link's CoM is at its midpoint: the CoM of link
    k is the foot position with the lengths beyond k set to zero and L_k
    halved, so its Jacobian is ``foot_jacobian`` with those lengths.
    ``link_masses`` is (m1, m2, m3) in kg; ``g_H`` the gravity vector in the
    hip frame (the trunk is assumed level). Joint statics read
    u = -τ_g - Jᵀ F for a foot force F (on the foot, N).
    """
    theta = np.asarray(theta, dtype=float)
    halves = np.array([[0.5, 0.0, 0.0], [1.0, 0.5, 0.0], [1.0, 1.0, 0.5]])
    g_H = np.asarray(g_H, dtype=float)
    tau = np.zeros_like(theta)
    for mass, scale in zip(link_masses, halves):
        J_c = foot_jacobian(q, theta * scale, sides)
        tau += mass * np.einsum("lij,i->lj", J_c, g_H)
    return tau
