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

from quad_drake.conventions import GRAVITY, KNEE_DIRECTIONS, LEG_SIDES, REDUCED_COLUMNS
from quad_drake.leg_chain import inverse_kinematics as chain_inverse_kinematics
from quad_drake.leg_chain import leg_kinematics


# A(q) and the Jacobian basis B(q) below are linear maps of 15 trigonometric
# products f1 f2, f1 ∈ (1, sin q1, cos q1), f2 ∈ (1, sin q2, cos q2,
# sin q23, cos q23) with q23 = q2 + q3; w's entries also carry the side
# sign. The seven factors are sin(q @ _TRIG_ANGLES + _TRIG_PHASES) =
# (1, s1, s2, s23, c1, c2, c23), cos x being sin(x + π/2).
_TRIG_ANGLES = np.array([[0, 1, 0, 0, 1, 0, 0],
                         [0, 0, 1, 1, 0, 1, 1],
                         [0, 0, 0, 1, 0, 0, 1]], dtype=float)
_TRIG_PHASES = np.array([np.pi / 2, 0, 0, 0, np.pi / 2, np.pi / 2, np.pi / 2])
_F1 = np.array([0, 1, 4])        # 1, s1, c1
_F2 = np.array([0, 2, 5, 3, 6])  # 1, s2, c2, s23, c23
_ONE, _S1, _C1 = 0, 1, 2
_S2, _C2, _S23, _C23 = 1, 2, 3, 4
# Each factor's derivative (factor, sign) by (q1, q2, q3); None: zero.
_D_F1 = {_ONE: (None, None, None), _S1: ((_C1, 1.0), None, None),
         _C1: ((_S1, -1.0), None, None)}
_D_F2 = {_ONE: (None, None, None), _S2: (None, (_C2, 1.0), None),
         _C2: (None, (_S2, -1.0), None), _S23: (None, (_C23, 1.0), (_C23, 1.0)),
         _C23: (None, (_S23, -1.0), (_S23, -1.0))}

# A[row, column] of a left leg as (f1, f2, coefficient): R_x(q1) (0, 1, 0),
# R_x(q1) (0, 0, 1), R_x(q1) R_y(q2) (1, 0, 0), R_x(q1) R_y(q2) (0, 0, −1), and
# R_y(q23) in place of R_y(q2) for the last two.
_POSITION_ENTRIES = [
    ((1, 0), _C1, _ONE, 1.0), ((2, 0), _S1, _ONE, 1.0),
    ((1, 1), _S1, _ONE, -1.0), ((2, 1), _C1, _ONE, 1.0)] + [
    entry for column, sin, cos in ((2, _S2, _C2), (4, _S23, _C23)) for entry in (
        ((0, column), _ONE, cos, 1.0), ((1, column), _S1, sin, 1.0),
        ((2, column), _C1, sin, -1.0))] + [
    entry for column, sin, cos in ((3, _S2, _C2), (5, _S23, _C23)) for entry in (
        ((0, column), _ONE, sin, -1.0), ((1, column), _S1, cos, 1.0),
        ((2, column), _C1, cos, -1.0))]


def _table(shape, entries) -> np.ndarray:
    """(15, prod(shape)): entries (index, f1, f2, coefficient) of a left
    leg's (side +1) array as multiples of the products f1 f2."""
    table = np.zeros((3, 5) + shape)
    for index, f1, f2, coefficient in entries:
        table[(f1, f2) + index] = coefficient
    return table.reshape(15, -1)


def _jacobian_entries(entries):
    """B[row, joint, column] = ∂A[row, column]/∂q_joint of A's entries: each
    is one product f1 f2, so each derivative is one product too."""
    out = []
    for (row, column), f1, f2, coefficient in entries:
        for joint in range(3):
            d1, d2 = _D_F1[f1][joint], _D_F2[f2][joint]
            if d1 is not None:
                out.append(((row, joint, column), d1[0], f2, coefficient * d1[1]))
            if d2 is not None:
                out.append(((row, joint, column), f1, d2[0], coefficient * d2[1]))
    return out


def _columns(entries, columns):
    """The entries of ``columns`` (of the six), renumbered."""
    index = {column: k for k, column in enumerate(columns)}
    return [(key[:-1] + (index[key[-1]],), f1, f2, c) for key, f1, f2, c in entries
            if key[-1] in index]


# Per θ width (3: reduced, 6: widened): A = products @ POSITION_TABLES[K]
# (3, K) and B = products @ JACOBIAN_TABLES[K] (3, 3, K).
_COLUMN_SETS = {3: REDUCED_COLUMNS, 6: tuple(range(6))}
POSITION_TABLES = {width: _table((3, width), _columns(_POSITION_ENTRIES, columns))
                   for width, columns in _COLUMN_SETS.items()}
JACOBIAN_TABLES = {width: _table((3, 3, width),
                                 _columns(_jacobian_entries(_POSITION_ENTRIES), columns))
                   for width, columns in _COLUMN_SETS.items()}
POSITION_TABLE, JACOBIAN_TABLE = POSITION_TABLES[3], JACOBIAN_TABLES[3]


def _trig_products(q) -> np.ndarray:
    """The 15 products f1 f2 of each row of ``q`` (n, 3): (n, 15)."""
    trig = np.sin(np.asarray(q, dtype=float) @ _TRIG_ANGLES + _TRIG_PHASES)
    return (trig.take(_F1, axis=1)[:, :, None]
            * trig.take(_F2, axis=1)[:, None, :]).reshape(len(trig), 15)


def kinematic_basis(q, sides=LEG_SIDES, width=3):
    """A(q) with x = A θ: shape (n, 3, width), column j multiplies θ_j
    (``width`` 3: (w, L2, L3); 6: ``THETA_COLUMNS``)."""
    A = (_trig_products(q) @ POSITION_TABLES[width]).reshape(-1, 3, width)
    A[:, :, 0] *= np.asarray(sides, dtype=float)[:, None]
    return A


def foot_position(q, theta, sides=LEG_SIDES):
    """x_i = p_HF expressed in H (m), shape (n, 3), for θ (n, 3 or 6)."""
    theta = np.asarray(theta, dtype=float)
    return np.einsum("lij,lj->li", kinematic_basis(q, sides, theta.shape[-1]), theta)


def jacobian_basis(q, sides=LEG_SIDES, width=3):
    """B (n, 3, 3, width) with J(q; θ) = Σ_k θ_k B[..., k]: J is linear in θ.

    It also gives the regressor of Property IV.1 without trigonometry:
    Z(q, q̇)[:, :, k] = B[..., k] q̇. ``q`` is (n, 3), ``sides`` (n,)."""
    B = (_trig_products(q) @ JACOBIAN_TABLES[width]).reshape(-1, 3, 3, width)
    B[:, :, 0, 0] *= np.asarray(sides, dtype=float)[:, None]
    return B


def foot_jacobian(q, theta, sides=LEG_SIDES):
    """J_i = ∂x_i/∂q_i (m/rad), shape (n, 3, 3), eq. (23)."""
    theta = np.asarray(theta, dtype=float)
    return np.einsum("lijk,lk->lij", jacobian_basis(q, sides, theta.shape[-1]), theta)


def kinematic_regressor(q, qdot, sides=LEG_SIDES, width=3):
    """Z_i(q_i, q̇_i) = dA/dt with ẋ_i = Z_i θ_i (Property IV.1), (n, 3, width)."""
    return np.einsum("lijk,lj->lik", jacobian_basis(q, sides, width), qdot)


def link_vectors(theta, sides=LEG_SIDES) -> np.ndarray:
    """p1, p2, p3 (n, 3, 3) (m, at q = 0): the offsets from the ab/ad joint
    to the pitch joint, to the knee, to the foot centre that θ (n, 3 or 6)
    stands for, the lateral sum w on p1."""
    theta = np.asarray(theta, dtype=float)
    full = np.zeros((len(theta), 6))
    full[:, list(_COLUMN_SETS[theta.shape[-1]])] = theta
    w, p1z, p2x, L2, p3x, L3 = full.T
    zero = np.zeros_like(w)
    return np.stack([np.stack([zero, np.asarray(sides, dtype=float) * w, p1z], axis=-1),
                     np.stack([p2x, zero, -L2], axis=-1),
                     np.stack([p3x, zero, -L3], axis=-1)], axis=1)


def leg_lengths(theta) -> np.ndarray:
    """The thigh's and the shank's lengths |p2|, |p3| (n, 2) (m) of θ (n, 3
    or 6): (L2, L3) exactly for a reduced θ."""
    p = link_vectors(theta, np.ones(len(theta)))
    return np.hypot(p[:, 1:, 0], p[:, 1:, 2])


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
    if theta.shape[1] != 3:
        return chain_inverse_kinematics(x, link_vectors(theta, sides), knees)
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
