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


def _trig(q):
    """(sin, cos) of the angles q1, q2 and q2 + q3, each of shape (4, 3)."""
    angles = np.array(q, dtype=float)
    angles[:, 2] += angles[:, 1]
    return np.sin(angles), np.cos(angles)


def kinematic_basis(q, sides=LEG_SIDES):
    """A(q) with x = A θ: shape (4, 3, 3), column j multiplies L_j."""
    sin, cos = _trig(q)
    A = np.zeros((len(sin), 3, 3))
    A[:, 1, 0], A[:, 2, 0] = sides * cos[:, 0], sides * sin[:, 0]
    # L2 and L3 enter alike, through the angles q2 and q2 + q3.
    A[:, 0, 1:] = -sin[:, 1:]
    A[:, 1, 1:], A[:, 2, 1:] = sin[:, :1] * cos[:, 1:], -cos[:, :1] * cos[:, 1:]
    return A


def foot_position(q, theta, sides=LEG_SIDES):
    """x_i = p_HF expressed in H (m), shape (4, 3)."""
    return np.einsum("lij,lj->li", kinematic_basis(q, sides), theta)


# jacobian_basis as a linear map of trigonometric products. Every entry of
# B is ± f1 f2 with f1 ∈ (1, sin q1, cos q1) and f2 ∈ (1, sin q2, cos q2,
# sin q23, cos q23), q23 = q2 + q3; L1's column also carries the side sign.
# _TRIG_ANGLES, _TRIG_PHASES: the seven factors as sin(q @ _TRIG_ANGLES +
# _TRIG_PHASES) = (1, s1, s2, s23, c1, c2, c23), cos x being sin(x + π/2).
_TRIG_ANGLES = np.array([[0, 1, 0, 0, 1, 0, 0],
                         [0, 0, 1, 1, 0, 1, 1],
                         [0, 0, 0, 1, 0, 0, 1]], dtype=float)
_TRIG_PHASES = np.array([np.pi / 2, 0, 0, 0, np.pi / 2, np.pi / 2, np.pi / 2])
_F1 = np.array([0, 1, 4])        # 1, s1, c1
_F2 = np.array([0, 2, 5, 3, 6])  # 1, s2, c2, s23, c23


def _jacobian_table() -> np.ndarray:
    """(15, 27): B (flattened [row, joint, length]) = (f1 ⊗ f2) @ table,
    for a left leg (side +1)."""
    one, s1, c1 = 0, 1, 2
    sin = {1: 1, 2: 3}  # f2 index of sin q2 (L2) and sin q23 (L3)
    cos = {1: 2, 2: 4}
    table = np.zeros((3, 5, 3, 3, 3))
    # L1 moves the foot only through the ab/adduction q1.
    table[s1, one, 1, 0, 0], table[c1, one, 2, 0, 0] = -1.0, 1.0
    # L2 and L3 enter alike, through q2 and q2 + q3; only L3 moves with the
    # knee, whose column is then q2's.
    for k in (1, 2):
        table[c1, cos[k], 1, 0, k] = table[s1, cos[k], 2, 0, k] = 1.0
        for joint in range(1, k + 1):
            table[one, cos[k], 0, joint, k] = -1.0
            table[s1, sin[k], 1, joint, k] = -1.0
            table[c1, sin[k], 2, joint, k] = 1.0
    return table.reshape(15, 27)


_JACOBIAN_TABLE = _jacobian_table()


def jacobian_basis(q, sides=LEG_SIDES):
    """B (n, 3, 3, 3) with J(q; θ) = Σ_k θ_k B[..., k]: J is linear in θ.

    It also gives the regressor of Property IV.1 without trigonometry:
    Z(q, q̇)[:, :, k] = B[..., k] q̇. ``q`` is (n, 3), ``sides`` (n,)."""
    trig = np.sin(q @ _TRIG_ANGLES + _TRIG_PHASES)
    products = trig.take(_F1, axis=1)[:, :, None] * trig.take(_F2, axis=1)[:, None, :]
    B = (products.reshape(len(trig), 15) @ _JACOBIAN_TABLE).reshape(-1, 3, 3, 3)
    B[:, :, 0, 0] *= np.asarray(sides, dtype=float)[:, None]
    return B


def foot_jacobian(q, theta, sides=LEG_SIDES):
    """J_i = ∂x_i/∂q_i (m/rad), shape (4, 3, 3), eq. (23)."""
    return np.einsum("lijk,lk->lij", jacobian_basis(q, sides),
                     np.asarray(theta, dtype=float))


def kinematic_regressor(q, qdot, sides=LEG_SIDES):
    """Z_i(q_i, q̇_i) = dA/dt with ẋ_i = Z_i θ_i (Property IV.1), (4, 3, 3)."""
    (s1, s2, s23), (c1, c2, c23) = (a.T for a in _trig(q))
    w1, w2, w23 = qdot[:, 0], qdot[:, 1], qdot[:, 1] + qdot[:, 2]
    Z = np.zeros((len(q), 3, 3))
    Z[:, 1, 0], Z[:, 2, 0] = -sides * s1 * w1, sides * c1 * w1
    Z[:, 0, 1] = -c2 * w2
    Z[:, 1, 1] = c1 * c2 * w1 - s1 * s2 * w2
    Z[:, 2, 1] = s1 * c2 * w1 + c1 * s2 * w2
    Z[:, 0, 2] = -c23 * w23
    Z[:, 1, 2] = c1 * c23 * w1 - s1 * s23 * w23
    Z[:, 2, 2] = s1 * c23 * w1 + c1 * s23 * w23
    return Z


# Link k's CoM (belief: the link midpoint) is the foot position with these
# multiples of (L1, L2, L3): the lengths beyond k are zero and L_k is halved.
LINK_COM_SCALES = np.array([[0.5, 0.0, 0.0], [1.0, 0.5, 0.0], [1.0, 1.0, 0.5]])


def link_com_positions(q, theta, sides=LEG_SIDES):
    """CoM of links 1..3 of each leg in its hip frame (m), shape (4, 3, 3):
    [leg, link, xyz]."""
    theta = np.asarray(theta, dtype=float)
    # x = A θ for the three scaled θ at once: [leg, link, xyz].
    return np.einsum("lij,kj,lj->lki", kinematic_basis(q, sides),
                     LINK_COM_SCALES, theta)


def leg_gravity_torque(q, theta, link_masses, g_H=(0.0, 0.0, -GRAVITY),
                       sides=LEG_SIDES):
    """Generalized gravity force τ_g(q) of each leg's own links (N·m), (4, 3).

    Uses the belief that each link's CoM is at its midpoint. J is linear in
    θ, so Σ_k m_k J(q; s_k θ) = J(q; Σ_k m_k s_k θ): one Jacobian with
    mass-weighted lengths gives the whole leg's gravity torque.
    ``link_masses`` is (m1, m2, m3) in kg; ``g_H`` the gravity vector in the
    hip frame (the trunk is assumed level). Joint statics read
    u = -τ_g - Jᵀ F for a foot force F (on the foot, N).
    """
    weighted = np.asarray(theta, dtype=float) * (
        np.asarray(link_masses, dtype=float) @ LINK_COM_SCALES)
    return np.einsum("lij,i->lj", foot_jacobian(q, weighted, sides),
                     np.asarray(g_H, dtype=float))
