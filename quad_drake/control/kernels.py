"""The adaptive law's per-evaluation arithmetic, compiled.

Each evaluation of the fuzzy adaptive controller (its measured terms once
per plant step, then its torque and its state derivatives) does the same
few dozen operations on 3 × 3 blocks; as numpy calls they cost their
per-call overhead, a few µs each. The kernels here are that arithmetic
compiled with numba (cached on disk, so only the first run on a machine
compiles them), one call per callback: ``measured_terms``, ``torque`` (or
``torque_terms`` with every term) and ``state_derivatives``, built on
``sliding_terms``. Each
has a ``*_reference``, the numpy statement of the same math, which the
tests hold it to (1e-12).

Shapes (K = 3 or 6, θ's width: ``conventions.THETA_COLUMNS``): B (2, 4,
3, 3, K) = [B; dB/dt] with J = Σ_k θ_k B[..., k]; θ̂ (4, K); x_des (36)
= [x_d; ẋ_d; ẍ_d]; Λ and K_x per leg (4,: a
foot in stance may take its own, ``FuzzyAdaptive.K_x_stance``);
Λx (2, 4, 3) = Λ [x; ẋ] measured;
q̇ (4, 3); F_B (4, 3, K) with Z(q, s)ᵀ F = sᵀ F_B; the rate memberships'
centres (2, 12, ν) and widths (2,) for [q̈_r; q̇_r]; the normalized grades
of q (12, ν). Returns Ĵ (4, 3, 3), s (12), θ̂̇ (4, K), [q̈_r; q̇_r] (2, 12),
ξ (2, 12, ν²); see ``FuzzyAdaptiveController`` for the equations.
"""

import numba
import numpy as np

from quad_drake.control.fuzzy import normalized_memberships
from quad_drake.control.kinematics import foot_position, jacobian_basis
from quad_drake.statics import null_space_projector


def measured_terms_reference(q, qdot, x_foot, xdot_foot, F, sides, Lambda, q_centres,
                             q_width, step, table):
    """The numpy statement of ``measured_terms`` (``jacobian_basis`` holds
    its own ``table``)."""
    width = table.shape[1] // 9
    B = jacobian_basis(np.concatenate([q, q + step * qdot]).reshape(8, 3),
                       np.tile(sides, 2), width).reshape(2, 4, 3, 3, width)
    B[1] = (B[1] - B[0]) / step
    F_B = (F.reshape(4, 1, 3) @ B[0].reshape(4, 3, 3 * width)).reshape(4, 3, width)
    Lambda_x = np.asarray(Lambda)[None, :, None] * np.concatenate(
        [x_foot, xdot_foot]).reshape(2, 4, 3)
    return B, normalized_memberships(q, q_centres, q_width), F_B, Lambda_x


def torque_terms_reference(B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda,
                           rate_centres, rate_widths, q_grades, Theta, eta, F_d,
                           tau_contact, K_x, K_f):
    """The numpy statement of ``torque_terms``."""
    J_hat, s, theta_dot, rates, xi = sliding_terms_reference(
        B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda, rate_centres,
        rate_widths, q_grades)
    S_hat = np.einsum("lij,lj->li", J_hat, s.reshape(4, 3))
    Xi_hat = (Theta * xi).sum(axis=(0, 2))
    e_J = np.einsum("ljk,lk->lj", F_B, theta_hat) - tau_contact
    task = np.einsum("lji,lj->li", J_hat, np.asarray(K_x)[:, None] * S_hat + F_d + eta)
    tau = Xi_hat - (task + K_f * e_J).ravel()
    return J_hat, s, theta_dot, rates, xi, S_hat, Xi_hat, e_J, tau


def torque_reference(*args):
    """The numpy statement of ``torque``."""
    return torque_terms_reference(*args)[8]


def state_derivatives_reference(B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate,
                                Lambda, rate_centres, rate_widths, q_grades, gammas,
                                eta_dot):
    """The numpy statement of ``state_derivatives``."""
    _, s, theta_dot, _, xi = sliding_terms_reference(
        B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda, rate_centres,
        rate_widths, q_grades)
    return np.concatenate([(-gammas[:, None, None] * xi * s[:, None]).ravel(),
                           eta_dot, theta_dot.ravel()])


def sliding_terms_reference(B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda,
                            rate_centres, rate_widths, q_grades):
    """The numpy statement of ``sliding_terms``."""
    x_des = x_des.reshape(3, 4, 3)
    targets = x_des[1:] + np.asarray(Lambda)[None, :, None] * x_des[:2] - Lambda_x
    J_hat, J_hat_dot = np.einsum("rlijk,lk->rlij", B, theta_hat)
    J_hat_inv = np.linalg.inv(J_hat)
    qdot_r = np.einsum("lij,lj->li", J_hat_inv, targets[0])
    s = qdot - qdot_r
    theta_dot = theta_rate * np.einsum("lj,ljk->lk", s, F_B)
    J_hat_dot = J_hat_dot + np.einsum("lijk,lk->lij", B[0], theta_dot)
    qddot_r = np.einsum("lij,lj->li", J_hat_inv,
                        targets[1] - np.einsum("lij,lj->li", J_hat_dot, qdot_r))
    rates = np.stack([qddot_r.ravel(), qdot_r.ravel()])
    grades = normalized_memberships(rates, rate_centres, rate_widths[:, None, None])
    xi = (grades[:, :, :, None] * q_grades[None, :, None, :]).reshape(2, 12, -1)
    return J_hat, s.ravel(), theta_dot, rates, xi


@numba.njit(cache=True)
def _inverse3(J, inv):
    """``inv`` = J⁻¹ for a 3 × 3 J, by its adjugate (numba's np.linalg
    needs SciPy's LAPACK)."""
    inv[0, 0] = J[1, 1] * J[2, 2] - J[1, 2] * J[2, 1]
    inv[0, 1] = J[0, 2] * J[2, 1] - J[0, 1] * J[2, 2]
    inv[0, 2] = J[0, 1] * J[1, 2] - J[0, 2] * J[1, 1]
    inv[1, 0] = J[1, 2] * J[2, 0] - J[1, 0] * J[2, 2]
    inv[1, 1] = J[0, 0] * J[2, 2] - J[0, 2] * J[2, 0]
    inv[1, 2] = J[0, 2] * J[1, 0] - J[0, 0] * J[1, 2]
    inv[2, 0] = J[1, 0] * J[2, 1] - J[1, 1] * J[2, 0]
    inv[2, 1] = J[0, 1] * J[2, 0] - J[0, 0] * J[2, 1]
    inv[2, 2] = J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0]
    det = J[0, 0] * inv[0, 0] + J[0, 1] * inv[1, 0] + J[0, 2] * inv[2, 0]
    for i in range(3):
        for j in range(3):
            inv[i, j] /= det


@numba.njit(cache=True)
def _mv3(A, x, y):
    """``y`` = A x for 3 × 3 A."""
    for i in range(3):
        acc = 0.0
        for j in range(3):
            acc += A[i, j] * x[j]
        y[i] = acc


@numba.njit(cache=True)
def sliding_terms(B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda,
                  rate_centres, rate_widths, q_grades):
    """Ĵ, s, θ̂̇, [q̈_r; q̇_r] and ξ; compiled (module docstring). Its
    scratch arrays are allocated once per call, not per leg."""
    nu = q_grades.shape[1]
    width = theta_hat.shape[1]
    J_hat = np.zeros((4, 3, 3))
    s = np.empty(12)
    theta_dot = np.empty((4, width))
    rates = np.empty((2, 12))
    J_dot = np.empty((3, 3))
    J_inv = np.empty((3, 3))
    t0 = np.empty(3)
    t1 = np.empty(3)
    qdot_r = np.empty(3)
    product = np.empty(3)
    qddot_r = np.empty(3)
    for leg in range(4):
        J = J_hat[leg]
        for i in range(3):
            for j in range(3):
                J_dot[i, j] = 0.0
                for k in range(width):
                    J[i, j] += B[0, leg, i, j, k] * theta_hat[leg, k]
                    J_dot[i, j] += B[1, leg, i, j, k] * theta_hat[leg, k]
        _inverse3(J, J_inv)
        for i in range(3):
            t0[i] = (x_des[12 + 3 * leg + i] + Lambda[leg] * x_des[3 * leg + i]
                     - Lambda_x[0, leg, i])
            t1[i] = (x_des[24 + 3 * leg + i] + Lambda[leg] * x_des[12 + 3 * leg + i]
                     - Lambda_x[1, leg, i])
        _mv3(J_inv, t0, qdot_r)
        for i in range(3):
            s[3 * leg + i] = qdot[leg, i] - qdot_r[i]
        for k in range(width):
            acc = 0.0
            for j in range(3):
                acc += s[3 * leg + j] * F_B[leg, j, k]
            theta_dot[leg, k] = theta_rate * acc
        for i in range(3):
            for j in range(3):
                for k in range(width):
                    J_dot[i, j] += B[0, leg, i, j, k] * theta_dot[leg, k]
        _mv3(J_dot, qdot_r, product)
        for i in range(3):
            product[i] = t1[i] - product[i]
        _mv3(J_inv, product, qddot_r)
        for i in range(3):
            rates[0, 3 * leg + i] = qddot_r[i]
            rates[1, 3 * leg + i] = qdot_r[i]
    xi = np.empty((2, 12, nu * nu))
    grades = np.empty(nu)
    for r in range(2):
        for joint in range(12):
            _grades(rates[r, joint], rate_centres[r, joint], rate_widths[r], grades)
            for a in range(nu):
                for b in range(nu):
                    xi[r, joint, a * nu + b] = grades[a] * q_grades[joint, b]
    return J_hat, s, theta_dot, rates, xi


@numba.njit(cache=True)
def _grades(u, centres, width, out):
    """Normalized Gaussian grades of u over ``centres`` (ν) into ``out``,
    the exponents shifted by the largest (no underflow far from every
    centre), as ``normalized_memberships``."""
    largest = -np.inf
    for a in range(len(centres)):
        d = (u - centres[a]) / width
        out[a] = -0.5 * d * d
        largest = max(largest, out[a])
    total = 0.0
    for a in range(len(centres)):
        out[a] = np.exp(out[a] - largest)
        total += out[a]
    for a in range(len(centres)):
        out[a] /= total


@numba.njit(cache=True)
def _tabulated(q1, q2, q3, table, out):
    """``out`` (flat, table's width) = the 15 products f1 f2 of (1, sin q1,
    cos q1) and (1, sin q2, cos q2, sin q23, cos q23) times a table of
    ``quad_drake.control.kinematics`` (POSITION_TABLE: A, JACOBIAN_TABLE:
    B), for a left leg (side +1)."""
    # cos x as sin(x + π/2), as ``kinematics._trig_products`` computes it:
    # dB/dt is a forward difference, which would magnify a last-bit
    # difference from the reference 1e6 times.
    half_pi = np.pi / 2
    f1 = (1.0, np.sin(q1), np.sin(q1 + half_pi))
    f2 = (1.0, np.sin(q2), np.sin(q2 + half_pi), np.sin(q2 + q3), np.sin(q2 + q3 + half_pi))
    width = table.shape[1]
    for e in range(width):
        out.flat[e] = 0.0
    for a in range(3):
        for b in range(5):
            product = f1[a] * f2[b]
            row = table[5 * a + b]
            for e in range(width):
                out.flat[e] += product * row[e]


@numba.njit(cache=True)
def _leg_basis(q1, q2, q3, side, table, B):
    """B (3, 3, K) of one leg from a ``kinematics.JACOBIAN_TABLES`` entry,
    w's column times the side."""
    _tabulated(q1, q2, q3, table, B)
    for i in range(3):
        B[i, 0, 0] *= side


def foot_positions_reference(q, theta, sides, table):
    """The numpy statement of ``foot_positions`` (``kinematics`` holds its
    own ``table``)."""
    return foot_position(q.reshape(4, 3), theta, sides)


@numba.njit(cache=True)
def foot_positions(q, theta, sides, table):
    """x_i = A(q_i) θ_i (4, 3) (m) for the joints ``q`` (12), θ (4, K),
    ``sides`` (4,) and ``kinematics.POSITION_TABLES[K]``; compiled."""
    width = theta.shape[1]
    x = np.zeros((4, 3))
    A = np.empty((3, width))
    for leg in range(4):
        _tabulated(q[3 * leg], q[3 * leg + 1], q[3 * leg + 2], table, A)
        for i in range(3):
            A[i, 0] *= sides[leg]
            for k in range(width):
                x[leg, i] += A[i, k] * theta[leg, k]
    return x


@numba.njit(cache=True)
def measured_terms(q, qdot, x_foot, xdot_foot, F, sides, Lambda, q_centres, q_width, step,
                   table):
    """What the control law needs from the measurements alone: B and dB/dt
    by a forward difference along q̇ (2, 4, 3, 3, K), the normalized grades
    of q (12, ν), F_B (4, 3, K) and Λ [x; ẋ] (2, 4, 3). ``sides`` (4,),
    ``q_centres`` (12, ν), ``q_width`` the Gaussian width (rad), ``step``
    that of the difference, ``table`` ``kinematics.JACOBIAN_TABLES[K]`` (an
    argument, not a global, so that numba's cache cannot keep an old one);
    compiled."""
    width = table.shape[1] // 9
    B = np.empty((2, 4, 3, 3, width))
    shifted = np.empty((3, 3, width))
    for leg in range(4):
        j = 3 * leg
        _leg_basis(q[j], q[j + 1], q[j + 2], sides[leg], table, B[0, leg])
        _leg_basis(q[j] + step * qdot[j], q[j + 1] + step * qdot[j + 1],
                   q[j + 2] + step * qdot[j + 2], sides[leg], table, shifted)
        for e in range(9 * width):
            B[1, leg].flat[e] = (shifted.flat[e] - B[0, leg].flat[e]) / step
    F_B = np.zeros((4, 3, width))
    for leg in range(4):
        for i in range(3):
            for j in range(3):
                for k in range(width):
                    F_B[leg, j, k] += F[3 * leg + i] * B[0, leg, i, j, k]
    q_grades = np.empty((12, q_centres.shape[1]))
    for joint in range(12):
        _grades(q[joint], q_centres[joint], q_width, q_grades[joint])
    Lambda_x = np.empty((2, 4, 3))
    for e in range(12):
        Lambda_x[0].flat[e] = Lambda[e // 3] * x_foot[e]
        Lambda_x[1].flat[e] = Lambda[e // 3] * xdot_foot[e]
    return B, q_grades, F_B, Lambda_x


@numba.njit(cache=True)
def torque_terms(B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda,
                 rate_centres, rate_widths, q_grades, Theta, eta, F_d, tau_contact, K_x,
                 K_f):
    """``sliding_terms`` and the torque of (32) with the terms it is made
    of: Ŝ = Ĵ s (4, 3), Ξ̂ (12), e_J = F_B θ̂ − Jᵀ F (4, 3) and
    τ = Ξ̂ − Ĵᵀ (K_x Ŝ + F_d + η) − K_f e_J (12); Θ (2, 12, ν²) = [Θ¹; Θ²],
    η, F_d and ``tau_contact`` (4, 3); compiled."""
    J_hat, s, theta_dot, rates, xi = sliding_terms(
        B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda, rate_centres,
        rate_widths, q_grades)
    S_hat = np.zeros((4, 3))
    e_J = np.empty((4, 3))
    tau = np.empty(12)
    Xi_hat = np.zeros(12)
    for joint in range(12):
        for r in range(2):
            for a in range(xi.shape[2]):
                Xi_hat[joint] += Theta[r, joint, a] * xi[r, joint, a]
    for leg in range(4):
        for i in range(3):
            for j in range(3):
                S_hat[leg, i] += J_hat[leg, i, j] * s[3 * leg + j]
        force = np.empty(3)
        for i in range(3):
            force[i] = K_x[leg] * S_hat[leg, i] + F_d[leg, i] + eta[leg, i]
            projected = 0.0
            for k in range(theta_hat.shape[1]):
                projected += F_B[leg, i, k] * theta_hat[leg, k]
            e_J[leg, i] = projected - tau_contact[leg, i]
        for j in range(3):
            task = 0.0
            for i in range(3):
                task += J_hat[leg, i, j] * force[i]
            tau[3 * leg + j] = Xi_hat[3 * leg + j] - (task + K_f * e_J[leg, j])
    return J_hat, s, theta_dot, rates, xi, S_hat, Xi_hat, e_J, tau


@numba.njit(cache=True)
def torque(B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda, rate_centres,
           rate_widths, q_grades, Theta, eta, F_d, tau_contact, K_x, K_f):
    """τ of ``torque_terms`` alone (12) (the plant's input, every step:
    the other terms are not handed to Python); compiled."""
    return torque_terms(B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda,
                        rate_centres, rate_widths, q_grades, Theta, eta, F_d, tau_contact,
                        K_x, K_f)[8]


@numba.njit(cache=True)
def state_derivatives(B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda,
                      rate_centres, rate_widths, q_grades, gammas, eta_dot):
    """The controller's state derivatives [Θ̇¹; Θ̇²; η̇; θ̂̇] with
    Θ̇ʳ_j = −Γʳ ξʳ_j s_j (29)–(30) (``gammas`` (2,) = [Γ¹, Γ²]), the given
    η̇ (12) and θ̂̇ of (41); compiled."""
    _, s, theta_dot, _, xi = sliding_terms(
        B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda, rate_centres,
        rate_widths, q_grades)
    rules = xi.shape[2]
    n = 2 * 12 * rules
    out = np.empty(n + 12 + theta_dot.size)
    for r in range(2):
        for joint in range(12):
            for a in range(rules):
                out[(r * 12 + joint) * rules + a] = -gammas[r] * xi[r, joint, a] * s[joint]
    for e in range(12):
        out[n + e] = eta_dot[e]
    for e in range(theta_dot.size):
        out[n + 12 + e] = theta_dot.flat[e]
    return out


# The hybrid law's extensions (``FuzzyAdaptive``: the stance gains, the
# force integral, θ̂'s box): the same few numpy statements per evaluation,
# compiled, each beside its numpy statement.


def stance_values_reference(load, free, stance):
    """The numpy statement of ``stance_values``."""
    return np.where(np.asarray(load) > 0, stance, free)


@numba.njit(cache=True)
def stance_values(load, free, stance):
    """Per leg (4) ``stance`` where its foot carries load (> 0) in the
    force problem, else ``free``; compiled."""
    out = np.empty(4)
    for leg in range(4):
        out[leg] = stance if load[leg] > 0 else free
    return out


def force_integral_terms_reference(x_foot, p_BH, load):
    """The numpy statement of ``force_integral_terms``."""
    feet = np.asarray(load) > 0
    return (np.repeat(feet, 3),
            null_space_projector((p_BH + np.reshape(x_foot, (4, 3)))[feet]))


@numba.njit(cache=True)
def force_integral_terms(x_foot, p_BH, load):
    """The force integral's stance columns (12, bool: the feet with load >
    0) and their N = I − G⁺G (3k × 3k, ``statics.null_space_projector``)
    for the feet p_BH + x_foot (4, 3, m, trunk frame); compiled."""
    feet = load > 0
    return np.repeat(feet, 3), null_space_projector((p_BH + x_foot.reshape(4, 3))[feet])


def force_integral_rate_reference(eta, N, F_des, F, stance, K):
    """The numpy statement of ``force_integral_rate``."""
    rate = -K * np.asarray(eta)
    rate[stance] = K * (N @ (F_des - F)[stance])
    return rate


@numba.njit(cache=True)
def force_integral_rate(eta, N, F_des, F, stance, K):
    """η̇ (12, N/s) = k_I N (F_d − F) on the stance columns, −k_I η on the
    others (the integral of a lifted foot decays), for k_I = ``K`` (1/s);
    compiled."""
    rate = -K * eta
    rate[stance] = K * (N @ (F_des - F)[stance])
    return rate


def held_at_box_reference(theta_hat, theta_rate, low, high):
    """The numpy statement of ``held_at_box``."""
    rate = np.array(theta_rate, dtype=float)
    rate[((theta_hat >= high) & (rate > 0)) | ((theta_hat <= low) & (rate < 0))] = 0.0
    return rate


@numba.njit(cache=True)
def held_at_box(theta_hat, theta_rate, low, high):
    """θ̂̇ with the entries that would leave the box [low, high] at its
    faces set to zero (the projection of θ̂'s law onto the box); a copy,
    compiled."""
    rate = theta_rate.copy()
    for e in range(rate.size):
        if ((theta_hat[e] >= high[e] and rate[e] > 0.0)
                or (theta_hat[e] <= low[e] and rate[e] < 0.0)):
            rate[e] = 0.0
    return rate
