"""The actuators' effort limits as rows of the force problem.

A stance foot's force f (on the foot, N) costs its leg the joint torques
u = −τ_g − Ĵᵀ f (the joint statics of ``quad_drake.control.kinematics``:
τ_g the leg's generalized gravity force, Ĵ its foot Jacobian with the
controller's lengths θ̂). Keeping |u| ≤ τ_lim = (1 − reserve) τ_max, the
effort limits less a reserve left to the motion feedback, is linear in f:

    −Ĵ_jᵀ f ≤ τ_lim,j + τ_g,j,     Ĵ_jᵀ f ≤ τ_lim,j − τ_g,j     (per joint j)

Ĵ and τ_g move with q and θ̂, so the rows are rebuilt every sample of the
force problem (``LegStatics`` supplies them). Rows that cannot bind are left
out once, at construction: a joint whose torque stays below τ_lim for every
admissible force (the per-foot bounds) at any q, with θ̂ up to
``THETA_MARGIN`` times the belief's lengths. On the paper robot (500 N·m
against forces of at most ‖(30, 30, 100)‖ N) no row remains, so it solves
exactly the problem it solved before.
"""

from dataclasses import dataclass

import numpy as np

from quad_drake.conventions import NUM_LEGS
from quad_drake.control.kinematics import foot_jacobian, leg_gravity_torque, link_vectors
from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.trunk_attitude import BeliefAttitude

# How far the adapted lengths θ̂ may grow past the belief's (a factor) before
# the screening of rows that cannot bind no longer holds.
THETA_MARGIN = 1.25
# Below this lever arm (m) a row is not scaled further (a singular leg).
_LEAST_ARM = 1e-3
# Entries per leg of LegStatics' output: Ĵ (3 × 3, row-major), then τ_g (3).
STATICS_PER_LEG = 12


@dataclass(frozen=True)
class TorqueLimits:
    """Which joints' torque rows the force problem carries, and their bounds."""

    # τ_lim (4, 3) (N·m): each joint's effort limit less the reserve.
    limits: np.ndarray
    # (4, 3) bool: the joints whose rows can bind; the others are left out.
    joints: np.ndarray
    # The feet's contact frames R_WC (4, 3, 3) the force problem's forces
    # are in (``NominalModel.contact_frames``); None: the world frame.
    R_WC: np.ndarray | None = None

    @classmethod
    def of(cls, nominal, reserve, f_max_norm) -> "TorqueLimits | None":
        """The rows for the belief ``nominal`` with ``reserve`` (a fraction
        of each limit) kept for the motion feedback, per-foot forces of
        norm at most ``f_max_norm`` (N; inf without bounds); None when no
        row can bind."""
        limits = (1.0 - reserve) * nominal.leg_effort_limits()
        joints = limits < worst_torques(nominal, f_max_norm)
        if not joints.any():
            return None
        return cls(limits=limits, joints=joints, R_WC=nominal.contact_frames())

    def num_rows(self, leg) -> int:
        """Rows of leg ``leg`` (two per joint that can bind)."""
        return 2 * int(self.joints[leg].sum())

    def rows(self, statics, feet):
        """``extra_rows`` (A (m × 3k), c (m), foot (m)) of
        ``ForceDistributionProblem`` for the stance legs ``feet`` (k
        indices) from ``LegStatics``' output ``statics`` (48): A F ≤ c with
        F the feet's forces in the order of ``feet``, each row's foot its
        position in ``feet``; rows in N (divided by the joint's lever arm)."""
        statics = np.asarray(statics, dtype=float).reshape(NUM_LEGS, STATICS_PER_LEG)
        feet = np.asarray(feet, dtype=int).reshape(-1)
        J = statics[feet, :9].reshape(-1, 3, 3)
        if self.R_WC is not None:
            # Ĵᵀ f_W = (R_WCᵀ Ĵ)ᵀ f_C: the rows act on the contact-frame force.
            J = self.R_WC[feet].transpose(0, 2, 1) @ J
        # Each row divided by |Ĵ_j| (the joint's lever arm): the same set,
        # its Φ in N like the friction and bound rows', so that the
        # network's multipliers converge at their rate.
        arms = np.maximum(np.linalg.norm(J, axis=1), _LEAST_ARM)
        # (position in feet, joint) of every row pair, in leg then joint order.
        i, j = np.nonzero(self.joints[feet])
        columns = J[i, :, j] / arms[i, j, None]
        tau_g, limits = statics[feet[i], 9 + j], self.limits[feet[i], j]
        m = 2 * len(i)
        A = np.zeros((m, 3 * len(feet)))
        rows = np.arange(0, m, 2)
        block = 3 * i[:, None] + np.arange(3)
        A[rows[:, None], block] = -columns
        A[rows[:, None] + 1, block] = columns
        # Where the leg's own weight alone is past a limit (c < 0: θ̂ far
        # off), the row asks only that the force not add to it, so that
        # f = 0 stays admissible and the set is never empty.
        c = np.empty(m)
        c[0::2] = np.maximum(limits + tau_g, 0.0) / arms[i, j]
        c[1::2] = np.maximum(limits - tau_g, 0.0) / arms[i, j]
        foot = np.repeat(i, 2)
        return A, c, foot


def worst_torques(nominal, f_max_norm) -> np.ndarray:
    """An upper bound (4, 3) (N·m) on |τ_g + Ĵᵀ f| over every q, |f| ≤
    ``f_max_norm`` and θ̂ ≤ THETA_MARGIN θ: each joint's largest distance
    to the foot (the ab/ad axis: √(w² + (|p1z| + |p2| + |p3|)²); the pitch:
    |p2| + |p3|; the knee: |p3|; |p2| = L2 and |p3| = L3 for the paper's
    θ) times the force plus the weight of the links beyond it."""
    vectors = link_vectors(THETA_MARGIN * nominal.theta())
    w, p1z = np.abs(vectors[:, 0, 1]), np.abs(vectors[:, 0, 2])
    thigh, shank = np.linalg.norm(vectors[:, 1], axis=1), np.linalg.norm(vectors[:, 2], axis=1)
    reach = np.stack([np.hypot(w, p1z + thigh + shank), thigh + shank, shank], axis=1)
    masses = nominal.leg_masses()
    beyond = np.cumsum(masses[:, ::-1], axis=1)[:, ::-1]
    return reach * (f_max_norm + nominal.gravity * beyond)


class LegStatics(WitnessFreeLeafSystem):
    """Each leg's believed foot Jacobian and gravity torque, the data of the
    torque-limit rows (belief: the nominal masses, the controller's θ̂, the
    belief's trunk attitude R_WB, ``quad_drake.trunk_attitude``).

    Input ports:
      q (rad): measured joint positions (12), leg-major.
      theta_hat (m): the controller's link lengths θ̂ (4 K).
      rpy_WB_est (rad, ``attitude_source`` imu only): the trunk estimate.
    Output ports:
      statics: (48) per leg R_WB Ĵ(q; θ̂), the foot's world-frame Jacobian
        (3 × 3, row-major, m/rad), and τ_g(q; θ̂) with gravity R_WBᵀ g in
        the hip frame (3, N·m).
    """

    def __init__(self, nominal):
        super().__init__()
        self._weights, self._off_axis = nominal.gravity_weights()
        self._sides = nominal.description.sides
        self._g_H = np.array([0.0, 0.0, -nominal.gravity])
        self.q_input = self.DeclareVectorInputPort("q", 3 * NUM_LEGS)
        self.theta_hat_input = self.DeclareVectorInputPort("theta_hat", nominal.theta().size)
        self._attitude = BeliefAttitude(self, nominal)
        self.statics_output = self.DeclareVectorOutputPort(
            "statics", STATICS_PER_LEG * NUM_LEGS, self._calc_statics,
            prerequisites_of_calc={self.q_input.ticket(), self.theta_hat_input.ticket()}
            | self._attitude.tickets)

    def statics(self, q, theta_hat, R_WB=None) -> np.ndarray:
        """The output for joint positions ``q`` (12), lengths ``theta_hat``
        (4 K) and the trunk's attitude ``R_WB`` (None: level)."""
        q = np.asarray(q, dtype=float).reshape(NUM_LEGS, 3)
        theta = np.asarray(theta_hat, dtype=float).reshape(NUM_LEGS, -1)
        J = foot_jacobian(q, theta, self._sides)
        g_H = self._g_H
        if R_WB is not None:
            J = np.einsum("ij,ljk->lik", R_WB, J)
            g_H = R_WB.T @ g_H
        tau_g = leg_gravity_torque(q, theta, self._weights, g_H, self._sides,
                                   self._off_axis)
        return np.concatenate([J.reshape(NUM_LEGS, 9), tau_g], axis=1).ravel()

    def _calc_statics(self, context, output):
        output.SetFromVector(self.statics(
            self.q_input.Eval(context), self.theta_hat_input.Eval(context),
            None if self._attitude.level else self._attitude.R_WB(context)))
