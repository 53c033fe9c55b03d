"""The adaptive law's per-evaluation arithmetic, compiled.

Each evaluation of the fuzzy adaptive controller (its torque, then its state
derivatives, every plant step) does the same few dozen operations on 3 × 3
blocks; as numpy calls they cost their per-call overhead, a few µs each.
``sliding_terms`` is that arithmetic compiled with numba (cached on disk, so
only the first run on a machine compiles it); ``sliding_terms_reference`` is
the numpy statement of the same math, which the tests hold it to (1e-12).

Shapes: B (2, 4, 3, 3, 3) = [B; dB/dt] with J = Σ_k θ_k B[..., k];
θ̂ (4, 3); x_des (36) = [x_d; ẋ_d; ẍ_d]; Λx (2, 4, 3) = Λ [x; ẋ] measured;
q̇ (4, 3); F_B (4, 3, 3) with Z(q, s)ᵀ F = sᵀ F_B; the rate memberships'
centres (2, 12, ν) and widths (2,) for [q̈_r; q̇_r]; the normalized grades
of q (12, ν). Returns Ĵ (4, 3, 3), s (12), θ̂̇ (4, 3), [q̈_r; q̇_r] (2, 12),
ξ (2, 12, ν²); see ``FuzzyAdaptiveController`` for the equations.
"""

import numba
import numpy as np

from quad_drake.control.fuzzy import normalized_memberships


def sliding_terms_reference(B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda,
                            rate_centres, rate_widths, q_grades):
    """The numpy statement of ``sliding_terms``."""
    x_des = x_des.reshape(3, 4, 3)
    targets = x_des[1:] + Lambda * x_des[:2] - Lambda_x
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
def _inverse3(J):
    """The inverse of a 3 × 3 matrix by its adjugate (numba's np.linalg
    needs SciPy's LAPACK)."""
    inv = np.empty((3, 3))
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
    return inv / det


@numba.njit(cache=True)
def _mv3(A, x):
    """A x for 3 × 3 A."""
    y = np.zeros(3)
    for i in range(3):
        for j in range(3):
            y[i] += A[i, j] * x[j]
    return y


@numba.njit(cache=True)
def sliding_terms(B, theta_hat, x_des, Lambda_x, qdot, F_B, theta_rate, Lambda,
                  rate_centres, rate_widths, q_grades):
    """Ĵ, s, θ̂̇, [q̈_r; q̇_r] and ξ; compiled (module docstring)."""
    nu = q_grades.shape[1]
    J_hat = np.zeros((4, 3, 3))
    s = np.empty(12)
    theta_dot = np.empty((4, 3))
    rates = np.empty((2, 12))
    for leg in range(4):
        J = np.zeros((3, 3))
        J_dot = np.zeros((3, 3))
        for i in range(3):
            for j in range(3):
                for k in range(3):
                    J[i, j] += B[0, leg, i, j, k] * theta_hat[leg, k]
                    J_dot[i, j] += B[1, leg, i, j, k] * theta_hat[leg, k]
        J_hat[leg] = J
        J_inv = _inverse3(J)
        t0 = np.empty(3)
        t1 = np.empty(3)
        for i in range(3):
            t0[i] = x_des[12 + 3 * leg + i] + Lambda * x_des[3 * leg + i] - Lambda_x[0, leg, i]
            t1[i] = (x_des[24 + 3 * leg + i] + Lambda * x_des[12 + 3 * leg + i]
                     - Lambda_x[1, leg, i])
        qdot_r = _mv3(J_inv, t0)
        for i in range(3):
            s[3 * leg + i] = qdot[leg, i] - qdot_r[i]
        for k in range(3):
            acc = 0.0
            for j in range(3):
                acc += s[3 * leg + j] * F_B[leg, j, k]
            theta_dot[leg, k] = theta_rate * acc
        for i in range(3):
            for j in range(3):
                for k in range(3):
                    J_dot[i, j] += B[0, leg, i, j, k] * theta_dot[leg, k]
        qddot_r = _mv3(J_inv, t1 - _mv3(J_dot, qdot_r))
        for i in range(3):
            rates[0, 3 * leg + i] = qddot_r[i]
            rates[1, 3 * leg + i] = qdot_r[i]
    xi = np.empty((2, 12, nu * nu))
    grades = np.empty(nu)
    for r in range(2):
        for joint in range(12):
            # Normalized Gaussian grades with the exponents shifted by the
            # largest (no underflow far from every centre).
            largest = -np.inf
            for a in range(nu):
                d = (rates[r, joint] - rate_centres[r, joint, a]) / rate_widths[r]
                grades[a] = -0.5 * d * d
                largest = max(largest, grades[a])
            total = 0.0
            for a in range(nu):
                grades[a] = np.exp(grades[a] - largest)
                total += grades[a]
            for a in range(nu):
                for b in range(nu):
                    xi[r, joint, a * nu + b] = grades[a] / total * q_grades[joint, b]
    return J_hat, s, theta_dot, rates, xi
