"""Fuzzy logic systems of the paper's Sec. IV, eqs. (27)–(28).

Each input has ν Gaussian membership functions; rules combine one membership
per input by product inference; the fuzzy basis ξ is the rule firing
normalized to sum to one. For joint j:

* decomposed (the paper's rule reduction): Ξ̂_j = Θ¹_jᵀ ξ¹(q̈_r,j, q_j)
  + Θ²_jᵀ ξ²(q̇_r,j, q_j), two rule bases of ν² rules, 2ν² in all;
* full, for comparison: Ξ̂_j = Θ_jᵀ ξ(q̈_r,j, q̇_r,j, q_j), ν³ rules.

Everything is vectorized over joints: inputs are (J,) arrays, centres
(J, ν) arrays (each joint may span its own range), bases (J, rules).
"""

from dataclasses import dataclass

import numpy as np

from quad_drake.robot.similarity import scaled


@dataclass
class FuzzyConfig:
    """Membership functions of the fuzzy approximator (the same ν for every
    input; centres span each input's expected range evenly)."""

    # Memberships per input (ν); the decomposed system has 2ν² rules per joint.
    num_memberships: int = 3
    # Half-range of the joint-angle centres about the stance angle (rad).
    q_span: float = 0.5
    # The paper robot's values and units (kg, m, s exponents) of the spans a
    # config may leave unset (quad_drake.robot.similarity).
    SCALED = {"qdot_span": (2.0, (0, 0, -1)), "qddot_span": (20.0, (0, 0, -2))}

    # Half-range of the reference velocity q̇_r centres about 0 (rad/s);
    # unset 2 on the paper robot, scaled by similarity.
    qdot_span: float | None = None
    # Half-range of the reference acceleration q̈_r centres about 0
    # (rad/s²); unset 20, scaled.
    qddot_span: float | None = None
    # Gaussian width as a multiple of the spacing between centres.
    width: float = 1.0

    def validate(self):
        if self.num_memberships < 2:
            raise ValueError("num_memberships: must be at least 2")
        for name in ("q_span", "qdot_span", "qddot_span", "width"):
            if getattr(self, name) is not None and not getattr(self, name) > 0:
                raise ValueError(f"{name}: must be > 0")
        return self


def centres(middle, span, count) -> np.ndarray:
    """(J, count) evenly spaced centres, middle ± span, per joint."""
    return (np.asarray(middle, dtype=float)[:, None]
            + np.linspace(-span, span, count)[None, :])


def memberships(u, c, sigma) -> np.ndarray:
    """Gaussian grades exp(−(u − c)²/(2σ²)): inputs u (..., J), centres
    (..., J, ν) → (..., J, ν)."""
    return np.exp(-0.5 * ((u[..., None] - c) / sigma) ** 2)


def normalized_memberships(u, c, sigma) -> np.ndarray:
    """``memberships`` scaled to sum to one over the last axis.

    Computed with the exponents shifted by their largest, so that an input
    far outside every centre (e.g. |q̈_r| = 1e4 rad/s²) still grades fully
    into its nearest membership instead of underflowing to all zeros (the
    scale cancels in the normalization)."""
    exponent = -0.5 * ((u[..., None] - c) / sigma) ** 2
    grades = np.exp(exponent - exponent.max(axis=-1, keepdims=True))
    return grades / grades.sum(axis=-1, keepdims=True)


def triple_basis(a, b, c) -> np.ndarray:
    """ξ of a three-input rule base (the full system) from each input's
    normalized grades: (J, νa·νb·νc). Product inference normalizes
    separably, so the product of normalized grades is normalized."""
    firing = a[:, :, None, None] * b[:, None, :, None] * c[:, None, None, :]
    return firing.reshape(len(a), -1)


class FuzzyApproximator:
    """The membership functions of all joints for one ``FuzzyConfig``.

    ``q_middle`` (J,) is the centre of each joint's angle range (rad)."""

    def __init__(self, config: FuzzyConfig, q_middle):
        config = scaled(config).validate()
        nu = config.num_memberships
        self.num_joints = len(q_middle)
        self.nu = nu
        self._c_q = centres(q_middle, config.q_span, nu)
        zero = np.zeros(self.num_joints)
        self._c_qd = centres(zero, config.qdot_span, nu)
        self._c_qdd = centres(zero, config.qddot_span, nu)
        spacing = 2.0 / (nu - 1)
        self._s_q = config.width * config.q_span * spacing
        self._s_qd = config.width * config.qdot_span * spacing
        self._s_qdd = config.width * config.qddot_span * spacing
        # The two rate inputs (q̈_r for ξ¹, q̇_r for ξ²) stacked, so that one
        # call grades both: (2, J, ν) centres and (2, 1, 1) widths.
        self._c_rates = np.stack([self._c_qdd, self._c_qd])
        self._s_rates = np.array([self._s_qdd, self._s_qd])[:, None, None]

    @property
    def angle_centres(self) -> np.ndarray:
        """Centres of the joint-angle memberships, (J, ν) (rad)."""
        return self._c_q

    @property
    def angle_width(self) -> float:
        """Gaussian width of the joint-angle memberships (rad)."""
        return self._s_q

    @property
    def rate_centres(self) -> np.ndarray:
        """Centres of the [q̈_r; q̇_r] memberships, (2, J, ν)."""
        return self._c_rates

    @property
    def rate_widths(self) -> np.ndarray:
        """Gaussian widths of the [q̈_r; q̇_r] memberships, (2,)."""
        return self._s_rates.ravel()

    @property
    def rules_decomposed(self) -> int:
        """Rules per joint of (27)–(28): 2ν²."""
        return 2 * self.nu ** 2

    @property
    def rules_full(self) -> int:
        """Rules per joint of the undecomposed system: ν³."""
        return self.nu ** 3

    def angle_grades(self, q) -> np.ndarray:
        """Normalized memberships of the joint angles q (J,), (J, ν)."""
        return normalized_memberships(q, self._c_q, self._s_q)

    def decomposed_bases(self, q, qdot_r, qddot_r):
        """(ξ¹(q̈_r, q), ξ²(q̇_r, q)), each (J, ν²)."""
        xi = self.rate_bases(self.angle_grades(q), np.array([qddot_r, qdot_r]))
        return xi[0], xi[1]

    def rate_bases(self, angle_grades, rates) -> np.ndarray:
        """[ξ¹; ξ²] stacked, (2, J, ν²), from ``angle_grades(q)`` and the
        stacked rates [q̈_r; q̇_r] (2, J), for callers that reuse the angle
        grades while q̇_r and q̈_r change.

        A rule base over every pair of memberships normalizes separably,
        Σ_ij a_i b_j = (Σ_i a_i)(Σ_j b_j), so ξ is the outer product of the
        normalized grades of its two inputs."""
        grades = normalized_memberships(rates, self._c_rates, self._s_rates)
        return (grades[:, :, :, None] * angle_grades[:, None, :]).reshape(
            2, len(angle_grades), -1)

    def full_basis(self, q, qdot_r, qddot_r):
        """ξ(q̈_r, q̇_r, q), (J, ν³)."""
        return triple_basis(normalized_memberships(qddot_r, self._c_qdd, self._s_qdd),
                            normalized_memberships(qdot_r, self._c_qd, self._s_qd),
                            normalized_memberships(q, self._c_q, self._s_q))
