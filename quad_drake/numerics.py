"""Small dense linear algebra, compiled.

numba's ``np.linalg`` calls LAPACK through SciPy, which the project does
not depend on; the force optimizer's per-sample 6 × 6 systems need only a
Cholesky factorization, written out here once for its kernels.
"""

import numba
import numpy as np


@numba.njit(cache=True)
def cholesky(S):
    """The lower-triangular L with L Lᵀ = S for a symmetric S (r × r), or
    None if a pivot is not positive (S not numerically positive definite)."""
    r = S.shape[0]
    L = np.zeros((r, r))
    for j in range(r):
        pivot = S[j, j]
        for k in range(j):
            pivot -= L[j, k] * L[j, k]
        if not pivot > 0.0:
            return None
        L[j, j] = np.sqrt(pivot)
        for i in range(j + 1, r):
            acc = S[i, j]
            for k in range(j):
                acc -= L[i, k] * L[j, k]
            L[i, j] = acc / L[j, j]
    return L


@numba.njit(cache=True)
def cholesky_solve(L, b):
    """x with L Lᵀ x = b."""
    r = L.shape[0]
    y = np.empty(r)
    for i in range(r):
        acc = b[i]
        for k in range(i):
            acc -= L[i, k] * y[k]
        y[i] = acc / L[i, i]
    for i in range(r - 1, -1, -1):
        acc = y[i]
        for k in range(i + 1, r):
            acc -= L[k, i] * y[k]
        y[i] = acc / L[i, i]
    return y


@numba.njit(cache=True)
def cholesky_inverse(L):
    """(L Lᵀ)⁻¹ = L⁻ᵀ L⁻¹."""
    r = L.shape[0]
    inverse_L = np.zeros((r, r))
    for j in range(r):
        inverse_L[j, j] = 1.0 / L[j, j]
        for i in range(j + 1, r):
            acc = 0.0
            for k in range(j, i):
                acc -= L[i, k] * inverse_L[k, j]
            inverse_L[i, j] = acc / L[i, i]
    P = np.zeros((r, r))
    for i in range(r):
        for j in range(r):
            acc = 0.0
            for k in range(max(i, j), r):
                acc += inverse_L[k, i] * inverse_L[k, j]
            P[i, j] = acc
    return P
