"""Estimating the push from measured signals: a momentum observer.

When the push is not measured (``push_knowledge: estimated``), the external
wrench on the robot, about its nominal CoM C, follows from the robot's
momentum p = [M v_C; I ω] and the measured foot forces:

    ṗ = Σ_i F_i + M g + w_ext            (force rows)
        Σ_i p_CF,i × F_i + τ_ext         (moment rows, about C, ω × Iω ≈ 0)

The observer integrates the known part, z(0) = p(0) = 0 (the robot starts at
rest), and reads the rest off the momentum it measures:

    ż = [Σ F_i + M g; Σ p_CF,i × F_i] + ŵ,     ŵ = K (p̂ − z),

so that dŵ/dt = K (w_ext − ŵ): ŵ is the true external wrench through a
first-order low-pass filter of bandwidth K (1/s), without differentiating
any measurement. Everything it uses is measured or believed:

* the trunk's velocity v_B from leg odometry: a stance foot stands still,
  so v_B = −(ẋ_i + ω × r_BF,i) for each foot in contact, averaged over
  them; the momentum, computed in the trunk frame, is turned into the world
  by the belief's attitude R_WB (``quad_drake.trunk_attitude``; none for a
  trunk level by design), as are the feet's lever arms;
* the legs' own momentum relative to the trunk, Σ_k m_k J_k(q; θ_b) q̇
  for every link k (its believed CoM on the link's axis, at its fraction
  of the believed length θ_b: the off-axis parts of the CoMs, a few
  millimetres on the A1, are left out),
  and its moment about C, Σ_k m_k r_Ck × J_k q̇: without it a swinging leg
  reads as a push (in the crawl, 6 N and 15 N·m RMS of push that is not
  there in three-leg support; docs/results.md);
* ω from the gyro (``omega_B``);
* M, I, C from the nominal model (I: the trunk's believed inertia plus the
  links as point masses at their believed on-axis CoMs in the stance);
* F_i, contact and the foot positions from the foot sensors and encoders.

A wrong nominal mass shows up in ŵ as a constant vertical force
(M_true − M) g: the observer corrects the weight too. The bandwidth trades
lag against noise: K passes the paper's 1 Hz push with a relative error
|jω/K| / |1 + jω/K|, while K times the odometry's noise (the joint-velocity
noise through the feet) reaches ŵ. In ``paper_realistic`` (v_std 0.02
rad/s) the push's RMS estimation error is 7.2, 6.5, 7.8 and 14.4 N for
K = 8, 12, 20 and 40 1/s (push RMS 10.6 N; docs/results.md): K = 12 1/s
by default (at 1 Hz: 11 % gain loss, 28° lag).
"""

from dataclasses import dataclass

import numba
import numpy as np
from pydrake.systems.framework import BasicVector

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.control.kinematics import (foot_position, jacobian_basis, kinematic_basis,
                                           link_vectors)
from quad_drake.conventions import LEG_SIDES, NUM_JOINTS, NUM_LEGS
from quad_drake.leg_chain import leg_kinematics
from quad_drake.forces.wrench import NominalCom, contact_points_C
from quad_drake.trunk_attitude import BeliefAttitude


@dataclass
class PushObserverConfig:
    """The momentum observer of ``push_knowledge: estimated``."""

    # Bandwidth K of the estimate (1/s): dŵ/dt = K (w_ext − ŵ).
    bandwidth: float = 12.0

    def validate(self):
        if not 0 < self.bandwidth < np.inf:
            raise ValueError(f"bandwidth: must be a finite number > 0, got {self.bandwidth}")
        return self


def nominal_inertia(nominal) -> np.ndarray:
    """The whole robot's rotational inertia about its CoM in the stance
    (kg·m², 3 × 3), from the nominal model: the trunk's believed inertia,
    each link a point mass at its believed on-axis CoM."""
    I = nominal.trunk_inertia_matrix()
    q = nominal.stance_joint_positions().reshape(NUM_LEGS, 3)
    theta = nominal.theta()
    p_BH = nominal.p_BH()
    scales, _ = nominal.com_scales()
    leg_masses = nominal.leg_masses()
    points, masses = [np.asarray(nominal.trunk_com_B, float)], [nominal.trunk_mass]
    for k in range(3):
        points.append(p_BH + foot_position(q, theta * scales[:, k]))
        masses.append(leg_masses[:, k])
    points = np.vstack([np.atleast_2d(p) for p in points])
    masses = np.concatenate([np.atleast_1d(m) for m in masses])
    r = points - masses @ points / masses.sum()
    return I + np.einsum("n,nij->ij", masses,
                         np.einsum("ni,ni->n", r, r)[:, None, None] * np.eye(3)
                         - r[:, :, None] * r[:, None, :])


def momentum_reference(omega, x, xdot, stance, q, qdot, p_BH, link_lengths, link_masses,
                       inertia, mass, p_BC):
    """The numpy statement of ``momentum_kernel`` (``PushObserver.momentum``
    in the trunk frame): link k's θ columns (3, 4, K), its mass per leg (3, 4)."""
    v_B = np.zeros(3)
    if stance.any():
        v_B = -(xdot + np.cross(omega, p_BH + x))[stance].mean(axis=0)
    legs, rates = q.reshape(NUM_LEGS, 3), qdot.reshape(NUM_LEGS, 3)
    width = np.shape(link_lengths)[-1]
    A, B = kinematic_basis(legs, width=width), jacobian_basis(legs, width=width)
    linear, angular = mass * v_B, inertia @ omega
    for masses, lengths in zip(link_masses, link_lengths):
        v_k = np.einsum("lijk,lk,lj->li", B, lengths, rates)
        r_Ck = p_BH + np.einsum("lij,lj->li", A, lengths) - p_BC
        linear = linear + (masses[:, None] * v_k).sum(axis=0)
        angular = angular + (masses[:, None] * np.cross(r_Ck, v_k)).sum(axis=0)
    return np.concatenate([linear, angular])


def link_offsets(link_lengths, sides=LEG_SIDES) -> np.ndarray:
    """(3, 4, 4, 3): each link CoM's chain ``leg_chain.leg_kinematics``
    takes, from its θ columns per leg (3, 4, K): p0 = 0 and the vectors
    ``kinematics.link_vectors`` makes of them."""
    link_lengths = np.asarray(link_lengths, dtype=float)
    offsets = np.zeros((3, NUM_LEGS, 4, 3))
    offsets[:, :, 1:] = link_vectors(
        link_lengths.reshape(-1, link_lengths.shape[-1]),
        np.tile(np.asarray(sides, dtype=float), 3)).reshape(3, NUM_LEGS, 3, 3)
    return offsets


@numba.njit(cache=True)
def momentum_kernel(omega, x, xdot, stance, q, qdot, p_BH, offsets, link_masses, inertia,
                    mass, p_BC):
    """p̂ = [M v_B + Σ m_k v_k; I ω + Σ m_k r_Ck × v_k] (6) in the trunk frame
    (``PushObserver.momentum``) from the gyro ω (3), the feet x, ẋ in the
    hip frames (4, 3), the stance (4 bool), q, q̇ (12), the hips (4, 3),
    each link's chain (``link_offsets``), its masses (3, 4), the inertia
    (3, 3), the mass and the CoM (3); compiled."""
    v_B = np.zeros(3)
    count = 0
    for leg in range(NUM_LEGS):
        if stance[leg]:
            r = p_BH[leg] + x[leg]
            v_B -= xdot[leg] + np.cross(omega, r)
            count += 1
    if count > 0:
        v_B /= count
    out = np.zeros(6)
    out[:3] = mass * v_B
    out[3:] = inertia @ omega
    for k in range(3):
        points, J = leg_kinematics(q, offsets[k])
        for leg in range(NUM_LEGS):
            v = J[leg] @ qdot[3 * leg:3 * leg + 3]
            r = p_BH[leg] + points[leg] - p_BC
            out[:3] += link_masses[k, leg] * v
            out[3:] += link_masses[k, leg] * np.cross(r, v)
    return out


class PushObserver(WitnessFreeLeafSystem):
    """ŵ, the external wrench about the nominal CoM; see the module docstring.

    Continuous state: z (6), the integral of the known rate of momentum.

    Input ports:
      q (rad), v (rad/s), x_foot (m), xdot_foot (m/s), F_meas (N): 12 each,
        measured.
      contact: (4) 1 for a foot in contact.
      omega_B (rad/s): the gyro (3).
      rpy_WB_est (rad, ``attitude_source`` imu only): the trunk estimate.
    Output port:
      w_ext_C: ŵ = [force (N); moment about C (N·m)] (6).
    """

    def __init__(self, nominal, config: PushObserverConfig = PushObserverConfig(),
                 theta_belief=None):
        super().__init__()
        theta = nominal.theta() if theta_belief is None else np.asarray(
            theta_belief, dtype=float).reshape(NUM_LEGS, -1)
        # Link k's CoM is A(q) (θ ∘ s_k): (3 links, 4 legs, K columns).
        scales, _ = nominal.com_scales()
        self._link_lengths = theta[None, :, :] * scales.transpose(1, 0, 2)
        self._link_offsets = link_offsets(self._link_lengths)
        masses = np.asarray(nominal.link_masses, dtype=float)
        # Each link's mass per leg (3, 4).
        self._link_masses = (np.repeat(masses[:, None], NUM_LEGS, axis=1) if masses.size == 3
                             else nominal.leg_masses().T.copy())
        self._p_BH = nominal.p_BH()
        self._K = config.validate().bandwidth
        self._com = NominalCom(nominal)
        self._mass = nominal.total_mass()
        self._inertia = nominal_inertia(nominal)
        self._weight = np.array([0.0, 0.0, -self._mass * nominal.gravity])
        self._foot_bottom = np.array([0.0, 0.0, -nominal.foot_radius])
        self.DeclareContinuousState(BasicVector(np.zeros(6)))
        self.q_input = self.DeclareVectorInputPort("q", NUM_JOINTS)
        self.v_input = self.DeclareVectorInputPort("v", NUM_JOINTS)
        self.x_foot_input = self.DeclareVectorInputPort("x_foot", NUM_JOINTS)
        self.xdot_foot_input = self.DeclareVectorInputPort("xdot_foot", NUM_JOINTS)
        self.F_meas_input = self.DeclareVectorInputPort("F_meas", NUM_JOINTS)
        self.contact_input = self.DeclareVectorInputPort("contact", NUM_LEGS)
        self.omega_B_input = self.DeclareVectorInputPort("omega_B", 3)
        self._attitude = BeliefAttitude(self, nominal)
        self.w_ext_output = self.DeclareVectorOutputPort(
            "w_ext_C", 6, self._calc_w_ext,
            prerequisites_of_calc={self.xc_ticket(), self.q_input.ticket(),
                                   self.v_input.ticket(), self.x_foot_input.ticket(),
                                   self.xdot_foot_input.ticket(),
                                   self.contact_input.ticket(), self.omega_B_input.ticket()}
            | self._attitude.tickets)

    def momentum(self, context) -> np.ndarray:
        """p̂ = [M v_B + Σ m_k v_k; I ω + Σ m_k r_Ck × v_k] from leg
        odometry, the gyro and the legs' motion relative to the trunk
        (``momentum_kernel``), in the world where the trunk is not level."""
        q = self.q_input.Eval(context)
        p = momentum_kernel(
            self.omega_B_input.Eval(context), self.x_foot_input.Eval(context).reshape(NUM_LEGS, 3),
            self.xdot_foot_input.Eval(context).reshape(NUM_LEGS, 3),
            self.contact_input.Eval(context) > 0.5, q, self.v_input.Eval(context),
            self._p_BH, self._link_offsets, self._link_masses, self._inertia, self._mass,
            self._com(q))
        if not self._attitude.level:
            R_WB = self._attitude.R_WB(context)
            p = np.concatenate([R_WB @ p[:3], R_WB @ p[3:]])
        return p

    def _calc_w_ext(self, context, output):
        z = context.get_continuous_state_vector().CopyToVector()
        output.SetFromVector(self._K * (self.momentum(context) - z))

    def DoCalcTimeDerivatives(self, context, derivatives):
        F = self.F_meas_input.Eval(context).reshape(NUM_LEGS, 3)
        p_CF = contact_points_C(
            self._p_BH, self.x_foot_input.Eval(context).reshape(NUM_LEGS, 3),
            self._com(self.q_input.Eval(context)), self._foot_bottom,
            None if self._attitude.level else self._attitude.R_WB(context))
        known = np.concatenate([F.sum(axis=0) + self._weight,
                                np.cross(p_CF, F).sum(axis=0)])
        w_ext = self.w_ext_output.Eval(context)
        derivatives.get_mutable_vector().SetFromVector(known + w_ext)
