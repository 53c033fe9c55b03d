"""The fuzzy logic systems of eqs. (27)–(28)."""

import numpy as np
import pytest

from quad_drake.control.fuzzy import FuzzyApproximator, FuzzyConfig, memberships


def test_gaussian_memberships_and_product_inference_by_hand():
    c = np.array([[-1.0, 0.0, 1.0]])
    mu = memberships(np.array([0.5]), c, 1.0)
    np.testing.assert_allclose(mu, np.exp(-0.5 * np.array([[1.5, 0.5, 0.5]]) ** 2))
    # One joint, ν = 3: ξ¹ is the normalized product of the grades of q̈_r
    # (centres 0, ±20, width 20) and q (0, ±0.5, width 0.5), q̈_r-major.
    fls = FuzzyApproximator(FuzzyConfig(), np.zeros(1))
    q, qdd = np.array([0.2]), np.array([-7.0])
    grade_q = np.exp(-0.5 * ((0.2 - np.array([-0.5, 0.0, 0.5])) / 0.5) ** 2)
    grade_qdd = np.exp(-0.5 * ((-7.0 - np.array([-20.0, 0.0, 20.0])) / 20.0) ** 2)
    firing = np.outer(grade_qdd, grade_q).ravel()
    xi1, _ = fls.decomposed_bases(q, np.zeros(1), qdd)
    np.testing.assert_allclose(xi1, [firing / firing.sum()], rtol=1e-12)


@pytest.mark.parametrize("nu", [2, 3, 5])
def test_bases_are_normalized_with_2nu2_and_nu3_rules(nu):
    rng = np.random.default_rng(nu)
    q_mid = rng.normal(size=12)
    fls = FuzzyApproximator(FuzzyConfig(num_memberships=nu), q_mid)
    q, qd, qdd = q_mid + rng.normal(0, 0.3, 12), rng.normal(size=12), rng.normal(0, 10, 12)
    xi1, xi2 = fls.decomposed_bases(q, qd, qdd)
    xi = fls.full_basis(q, qd, qdd)
    assert xi1.shape == xi2.shape == (12, nu ** 2)
    assert xi.shape == (12, nu ** 3)
    assert fls.rules_decomposed == 2 * nu ** 2 and fls.rules_full == nu ** 3
    for basis in (xi1, xi2, xi):
        assert np.all(basis >= 0)
        np.testing.assert_allclose(basis.sum(axis=1), 1.0)


def test_decomposed_basis_is_the_full_one_marginalized():
    # Summing the full basis's firing over q̇_r's memberships leaves the
    # (q̈_r, q) rule base: product inference factorizes.
    fls = FuzzyApproximator(FuzzyConfig(), np.zeros(12))
    rng = np.random.default_rng(0)
    q, qd, qdd = rng.normal(0, 0.3, 12), rng.normal(size=12), rng.normal(0, 10, 12)
    xi1, _ = fls.decomposed_bases(q, qd, qdd)
    full = fls.full_basis(q, qd, qdd).reshape(12, 3, 3, 3)
    np.testing.assert_allclose(full.sum(axis=2).reshape(12, 9), xi1, atol=1e-12)


def test_a_fuzzy_system_approximates_a_smooth_function():
    # Least-squares consequents on a grid: the approximator is universal
    # enough to fit a gravity-like torque well with ν = 5.
    fls = FuzzyApproximator(FuzzyConfig(num_memberships=5, q_span=1.0), np.zeros(1))
    q = np.linspace(-1, 1, 200)
    target = 20 * np.sin(q + 0.3) + 2 * q ** 2
    xi = np.vstack([fls.decomposed_bases(np.array([x]), np.zeros(1), np.zeros(1))[0]
                    for x in q])
    theta, *_ = np.linalg.lstsq(xi, target, rcond=None)
    assert np.max(np.abs(xi @ theta - target)) < 0.05 * np.abs(target).max()


def test_bad_configs_are_value_errors():
    with pytest.raises(ValueError, match="num_memberships"):
        FuzzyApproximator(FuzzyConfig(num_memberships=1), np.zeros(12))
    with pytest.raises(ValueError, match="q_span"):
        FuzzyApproximator(FuzzyConfig(q_span=0.0), np.zeros(12))


@pytest.mark.parametrize("far", [1e4, -1e4])
def test_inputs_far_outside_the_centres_grade_into_the_nearest_membership(far):
    # exp(−½ (1e4 / 20)²) underflows to 0.0: without the shifted exponents
    # every grade, and with them ξ and the adaptation, would vanish.
    fls = FuzzyApproximator(FuzzyConfig(), np.zeros(12))
    q = np.full(12, 0.1)
    qdot_r, qddot_r = np.full(12, far / 100.0), np.full(12, far)
    xi1, xi2 = fls.decomposed_bases(q, qdot_r, qddot_r)
    for xi in (xi1, xi2, fls.full_basis(q, qdot_r, qddot_r)):
        assert np.all(np.isfinite(xi))
        np.testing.assert_allclose(xi.sum(axis=1), 1.0, rtol=1e-12)
    # All of q̈_r's weight is on its outermost membership (index 0 or ν − 1),
    # shared among q's memberships as for a moderate input.
    nu = fls.nu
    outer = 0 if far < 0 else nu - 1
    np.testing.assert_allclose(xi1.reshape(12, nu, nu)[:, outer].sum(axis=1), 1.0)
    np.testing.assert_allclose(xi1.reshape(12, nu, nu)[:, outer],
                               fls.angle_grades(q), rtol=1e-12)
