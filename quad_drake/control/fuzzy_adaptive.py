"""The paper's fuzzy-approximation adaptive hybrid motion/force controller (Sec. IV).

Conventions: F is the ground reaction force *on* each foot (N, in the hip
frames: the world's for a trunk level by design, else turned by the
belief's attitude, ``forces.frames.FeetForcesToTrunk``); the paper's F_g is the force on the ground,
−F. The leg dynamics read M ṡ + C s = u − Ξ + Jᵀ F with s = q̇ − q̇_r and
Ξ = M q̈_r + C q̇_r − τ_g (+ the trunk's coupling), the paper's (26).

Per leg i, with Ĵ = J(q; θ̂) and e = x − x_d:

    q̇_r = Ĵ⁻¹ (ẋ_d − Λ e)                        (24)
    q̈_r = Ĵ⁻¹ (ẍ_d − Λ ė − dĴ/dt q̇_r)             (its derivative)
    dĴ/dt = Σ_k (θ̂_k dB_k/dt + θ̂̇_k B_k)           (J = Σ_k θ_k B_k(q))
    s = q̇ − q̇_r,  Ŝ = Ĵ s                         (25), (39)
    Ξ̂_j = Θ¹_jᵀ ξ¹(q̈_r,j, q_j) + Θ²_jᵀ ξ²(q̇_r,j, q_j)   (27)–(28)
    e_J = Ĵᵀ F − Jᵀ F  (Jᵀ F from the joint-torque sensor)   (31)
    u = −Ĵᵀ K_x Ŝ + Ξ̂ − Ĵᵀ F_d − K_f e_J            (32), see below
    Θ̇¹_j = −Γ¹ ξ¹_j s_j,  Θ̇²_j = −Γ² ξ²_j s_j       (29)–(30)
    θ̂̇_i = Ω (1 + K_f) Z_i(q_i, s_i)ᵀ F_i            (41)

With V = ½ sᵀ M s + ½ Σ Θ̃ᵀ Γ⁻¹ Θ̃ + ½ θ̃ᵀ Ω⁻¹ θ̃ (35) and Ξ = Θ*ᵀ ξ + ε, this
gives, using J̃ s = Z(q, s) θ̃ (Property IV.1 with s for q̇),

    V̇ = −Ŝᵀ K_x Ŝ − sᵀ ε − sᵀ Ĵᵀ (F_d − F).

Departures from the printed equations, and why:

1. "−sgn(s) Ξ̂" is replaced by "+Ξ̂": the term must cancel −Ξ in (26) for
   any sign of s; sgn(s)Ξ̂ = (s/|s|)Ξ̂ has no such property, and the paper's
   own step from (37) to (38) only works for +Ξ̂.
2. Signs of (29)–(30): Θ̇ = −Γ ξ s (the printed +Γ ξ s makes sᵀ Θ̃ᵀ ξ grow);
   (41) keeps the printed sign once F_g = −F is substituted.
3. The printed "+Ĵᵀ F_g^d − Ĵᵀ e_f" equals Ĵᵀ F_g (e_f = F_g^d − F_g): F_g^d
   cancels and would not enter the control at all. We keep the
   feed-forward Ĵᵀ F_g^d (−Ĵᵀ F_d in our sign) and drop −Ĵᵀ e_f. The price
   is the last term of V̇ above, which vanishes as F → F_d and is zero on a
   leg in free space (F = F_d = 0), where the theorem's argument holds.
4. K_f multiplies e_J in u, and (1 + K_f) appears in (41), as printed.

Extension (off by default): with ``omega_J`` = Ω_J > 0, θ̂ also descends
the force projection error, θ̂̇_i ⊃ −Ω_J (F_iᵀ B_i)ᵀ e_J,i / (1 + ‖F_iᵀ B_i‖²),
normalized so that its rate does not grow with the load (an unnormalized
gain is stiff at a touchdown's peak forces). As printed, (41)
moves θ̂ by Z(q, s)ᵀ F, the sliding variable times the force, and e_J
enters only the torque: nothing pulls θ̂ toward the lengths the torque
readings imply, and a θ̂ that makes s small is enough. With a torque sensor
reading Jᵀ F, e_J = (Ĵ − J)ᵀ F = (Fᵀ B) θ̃ exactly (J is linear in θ), so
the term adds −(Ω_J/Ω) |(Fᵀ B) θ̃|² / (1 + ‖Fᵀ B‖²) ≤ 0 per leg to V̇
of (35): the paper's
argument still gives V̇ ≤ 0, and where the 3 × 3 Fᵀ B of a loaded leg is
invertible e_J = 0 means θ̂ = θ. Without the torque sensor it is off.

Extension (off by default): with ``K_force_integral`` = k_I > 0 the
controller also integrates the force error the feet can change,
η̇ = k_I N (F_d − F), and adds −Ĵᵀ η to u, so that constant force errors,
such as the feet squeezing the ground (internal forces that the position
loop cannot see), are driven out. N = I − G⁺G projects onto the foot forces
that exert no net wrench (``quad_drake.statics``; G from the stance feet of
the force optimizer's problem): the net wrench is set by the robot's weight and the push, not by the
legs, so where F_d's net wrench is wrong (a wrong nominal mass, a push
estimate's error) integrating that part would only wind up. A foot out of
the problem (a swing foot, or one down before its planned touchdown) has
F_d = 0 and its η decays at rate k_I: integrating its F_d − F would push
an early foot back off the ground.

What adapts when: Θ¹, Θ² (29)–(30) on every leg, in stance and in swing
(they follow s); θ̂ (41) only in stance, since Z(q, s)ᵀ F vanishes with
F = 0 in swing; η only on the feet in the force problem.

Inputs never include the plant's parameters: only measured signals, the
optimizer's F_d, the desired trajectory, and the controller's own state.
"""

import dataclasses
from dataclasses import dataclass, field

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import BasicVector, ValueProducer

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.control.fuzzy import FuzzyApproximator, FuzzyConfig
from quad_drake.control.kernels import (
    force_integral_rate, force_integral_terms, held_at_box, measured_terms, stance_values,
    state_derivatives, torque, torque_terms)
from quad_drake.control.kinematics import JACOBIAN_TABLES
from quad_drake.control.nominal_model import NominalModel
from quad_drake.conventions import LEG_SIDES, LENGTH_COLUMNS, NUM_JOINTS, NUM_LEGS, P_BH
from quad_drake.robot.similarity import Similarity, scaled

# A widened θ's box about θ̂(0) where ``theta_bound`` is unset: twice the
# largest kinematic error the scenarios give (10 %), so that the truth lies
# inside.
WIDENED_THETA_BOUND = 0.2
# Step of the forward difference for dĴ/dt q̇_r along q̇ (s).
_JDOT_STEP = 1e-6


@dataclass
class FuzzyAdaptive:
    """The paper's controller (``controller: !FuzzyAdaptive {...}``), with
    the gains of Sec. V by default except K_f and Ω: the printed K_f = 10
    and Ω = 10 make the paper robot fall within 0.25 s
    (``paper_literal_gains``), so the defaults are the project's `paper`
    values, K_f = 1 and Ω = 0.003. A gain left unset is the paper robot's
    value scaled to the robot by dynamic similarity
    (``quad_drake.robot.similarity``)."""

    # The paper robot's values and units (kg, m, s exponents) of the scaled gains.
    SCALED = {"gamma1": (100.0, (1, 2, -2)), "gamma2": (100.0, (1, 2, -2)),
              "omega": (0.003, (-1, 0, 2)), "K_x": (150.0, (1, 0, -1)),
              "Lambda": (100.0, (0, 0, -1)), "K_force_integral": (0.0, (0, 0, -1)),
              "omega_J": (0.0, (0, 0, -1))}
    # The leg damping gain the rule caps at the control step (similarity).
    DAMPING = {"K_x": ("task", ())}
    DIAGRAM_ARGUMENTS = ("plant_step",)

    # Γ¹, adaptation gain of Θ¹ (29) (N·m: Θ̇ = −Γ ξ s); unset 100 on the paper robot.
    gamma1: float | None = None
    # Γ², adaptation gain of Θ² (30) (N·m); unset 100.
    gamma2: float | None = None
    # Ω, adaptation gain of the link lengths θ̂ (41) (m/N = s²/kg: θ̂̇ in m/s
    # from Z(q, s)ᵀ F in N/s); 0 turns (41) off; unset 0.003 on the paper
    # robot (printed: 10), 0 on legs of the widened class (``for_robot``).
    omega: float | None = None
    # K_f, gain of the force projection error e_J (32) (dimensionless;
    # printed: 10).
    K_f: float = 1.0
    # K_x, task-space feedback gain (N·s/m), must exceed 1/2; unset 150.
    K_x: float | None = None
    # Λ, sliding-surface gain (1/s); unset 100.
    Lambda: float | None = None
    # Not in the paper: integral force feedback k_I (1/s), η̇ = k_I (F_d − F),
    # u ⊃ −Ĵᵀ η; 0 (unset) is the paper's law.
    K_force_integral: float | None = None
    # Not in the paper: Ω_J (1/s), a length-identification term driven by
    # the force projection error, the normalized gradient θ̂̇_i ⊃ −Ω_J
    # (F_iᵀ B_i)ᵀ e_J,i / (1 N² + ‖F_iᵀ B_i‖²) (module docstring); 0 (unset)
    # is the paper's law (41).
    omega_J: float | None = None
    # Not in the paper: θ̂ kept within ±theta_bound (a fraction) of θ̂(0),
    # each length's rate zeroed where it would leave that box (parameter
    # projection, the standard guard of an adaptive law against drift).
    # The truth must lie inside: θ̂(0) = (1 + kinematic_error) θ. Unset:
    # unbounded, as printed. On a slope (41) drifts under the steady
    # tangential load: in `a1_slope_stand` a shank's estimate moves 4 cm in
    # 9.5 s and the loop goes unstable at 11 s (docs/results.md). A widened
    # θ (six columns a leg, ``conventions.THETA_COLUMNS``) is bounded by
    # ``WIDENED_THETA_BOUND`` when unset: three torque readings per leg do
    # not pin six parameters, and unbounded the estimates drift off (HyQ's
    # thigh 0.385 → 1.1 m in 10 s of standing; docs/results.md); an entry
    # believed zero stays zero.
    theta_bound: float | None = None
    # Not in the paper: K_x (N·s/m, > 1/2) and Λ (1/s) of a foot in the
    # force problem (load weight > 0), as given (not scaled); unset: K_x and
    # Λ on every foot. A stance foot whose force the force problem sets is
    # force-controlled: under the convex MPC, whose forces carry a trunk
    # feedback of their own, the stance's task-space loop at the swing's
    # gains (K_x Λ of thousands of N/m) acts on the estimate's millimetres
    # and fights it (docs/results.md, "Trotting on the convex MPC").
    K_x_stance: float | None = None
    Lambda_stance: float | None = None
    # The fuzzy approximator's membership functions.
    fuzzy: FuzzyConfig = field(default_factory=FuzzyConfig)

    def validate(self):
        """Raises ValueError naming the first unusable field (of the gains
        as the paper robot would use them: scaling keeps every sign)."""
        if any(getattr(self, name) is None for name in self.SCALED) or any(
                getattr(self.fuzzy, name) is None for name in self.fuzzy.SCALED):
            scaled(self).validate()
            return self
        for name in ("gamma1", "gamma2", "Lambda"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name}: must be > 0")
        # Ω = 0 turns (41) off (θ̂ then moves by omega_J alone, if at all).
        if not 0 <= self.omega < np.inf:
            raise ValueError("omega: must be a finite number >= 0")
        if not self.K_x > 0.5:
            raise ValueError("K_x: must exceed 1/2 (Sec. IV)")
        if not self.K_f >= 0:
            raise ValueError("K_f: must be >= 0")
        if not self.K_force_integral >= 0:
            raise ValueError("K_force_integral: must be >= 0")
        if not 0 <= self.omega_J < np.inf:
            raise ValueError("omega_J: must be a finite number >= 0")
        if self.K_x_stance is not None and not self.K_x_stance > 0.5:
            raise ValueError("K_x_stance: must exceed 1/2 (Sec. IV)")
        if self.Lambda_stance is not None and not self.Lambda_stance > 0:
            raise ValueError("Lambda_stance: must be > 0")
        if self.theta_bound is not None and not 0 < self.theta_bound < 1:
            raise ValueError(f"theta_bound: must lie in (0, 1), got {self.theta_bound}")
        try:
            self.fuzzy.validate()
        except ValueError as e:
            raise ValueError(f"fuzzy.{e}") from e
        return self

    def make_controller(self, nominal: NominalModel, kinematic_error, torque_sensing="contact",
                        plant_step=None):
        """The controller of a scenario: fuzzy centres about the nominal
        stance, θ̂(0) the believed (wrong) link lengths; with
        ``torque_sensing`` "none", the law without e_J (the controller's
        ``torque_sensor`` argument); unset gains scaled to the robot, K_x
        capped at the control step ``plant_step`` (s)."""
        return FuzzyAdaptiveController(
            nominal.stance_joint_positions(), nominal.believed_lengths(kinematic_error),
            self.for_robot(nominal.description, plant_step),
            torque_sensor=torque_sensing == "contact", p_BH=nominal.p_BH())

    def for_robot(self, description, plant_step=None) -> "FuzzyAdaptive":
        """The gains a run uses on ``description``'s robot: those unset
        scaled by the similarity rule (K_x capped at the control step
        ``plant_step``, s), and Ω, unset, 0 on legs of the widened class
        (six θ columns a leg): three torque readings a leg do not pin six
        parameters, and under (41) the estimates run to the edges of their
        box (ANYmal C's shanks −20 % over its crawl), which costs the
        crawl its support (docs/results.md, "Robots as published")."""
        gains = scaled(self, Similarity.of(description, plant_step))
        if self.omega is None and description.theta.shape[1] != 3:
            gains = dataclasses.replace(gains, omega=0.0)
        return gains


@dataclass
class Measured:
    """What the control law needs from the measured signals alone, shaped
    for it: it stays valid while the integrator varies the controller's
    state within a plant step. Vectors are (4, 3, 1) columns per leg."""

    B: np.ndarray         # (2, 4, 3, 3, 3) [B; dB/dt], Ĵ = Σ_k θ̂_k B[0, ..., k]
    q_grades: np.ndarray  # (12, ν) normalized fuzzy memberships of q
    qdot: np.ndarray      # (4, 3) q̇ (rad/s)
    Lambda_x: np.ndarray  # Λ [x; ẋ] (2, 4, 3) (m/s, m/s²)
    F: np.ndarray         # (12,) measured foot force (N)
    F_B: np.ndarray       # (4, 3, 3) Fᵀ B: Ĵᵀ F = F_B θ̂ and Z(q, s)ᵀ F = sᵀ F_B
    tau_contact: np.ndarray  # (4, 3) Jᵀ F from the torque sensors (N·m)
    # Λ (1/s) and K_x (N·s/m) of each leg (4): the stance gains on a foot
    # in the force problem where they are set.
    Lambda: np.ndarray = None
    K_x: np.ndarray = None
    # With the force integral: the stance columns (12,) and N of the stance
    # feet (3k × 3k) of η̇ = k_I N (F_d − F).
    stance: np.ndarray = None
    N: np.ndarray = None


@dataclass
class ControllerTerms:
    """Everything eq. (32) and the adaptive laws need at one instant."""

    J_hat: np.ndarray     # (4, 3, 3)
    s: np.ndarray         # (12,) joint sliding variable (rad/s)
    theta_dot: np.ndarray  # (4, K) θ̂̇ of (41) (m/s)
    xi: np.ndarray        # (2, 12, ν²) the bases [ξ¹; ξ²] of (27)–(28)
    rates: np.ndarray     # (2, 12) [q̈_r (rad/s²); q̇_r (rad/s)], (24) and its derivative
    S_hat: np.ndarray     # (4, 3) task sliding variable (m/s)
    Xi_hat: np.ndarray    # (12,) fuzzy dynamics estimate (N·m)
    e_J: np.ndarray       # (4, 3) force projection error (N·m)
    tau: np.ndarray       # (12,) joint torques (N·m)

    @property
    def qdot_r(self) -> np.ndarray:
        """q̇_r of (24), (12,) (rad/s)."""
        return self.rates[1]

    @property
    def qddot_r(self) -> np.ndarray:
        """q̈_r, (12,) (rad/s²)."""
        return self.rates[0]

    @property
    def xi1(self) -> np.ndarray:
        """ξ¹(q̈_r, q), (12, ν²)."""
        return self.xi[0]

    @property
    def xi2(self) -> np.ndarray:
        """ξ²(q̇_r, q), (12, ν²)."""
        return self.xi[1]


class FuzzyAdaptiveController(WitnessFreeLeafSystem):
    """Eq. (32) with adaptive laws (29), (30), (41); see the module docstring.

    Continuous state: [Θ¹ (12·ν²); Θ² (12·ν²); η (12, N); θ̂ (12, m)], Θ
    row-major by joint, η the force integral of the extension (zero unless
    enabled), θ̂ leg-major (L1, L2, L3).

    Input ports (12-vectors leg-major):
      q (rad), v (rad/s): measured joints.
      x_foot (m), xdot_foot (m/s): measured feet in the hip frames.
      F_meas (N): measured ground force on each foot.
      tau_contact (N·m): joint-torque-sensor reading Jᵀ F (only with
        ``torque_sensor``).
      F_des (N): the force optimizer's F_d.
      x_des: [x_d; ẋ_d; ẍ_d] (36), e.g. from ``DesiredFeet``.
      load: (4) each foot's load weight in the force optimizer's problem
        (``ContactLoad``; read by the force integral only: it acts on the
        feet with load > 0).
    Output ports:
      tau (N·m): joint torques (12).
      theta_hat (m): the link-length estimate (12), a state output.
      e_J (N·m): the force projection error (12).

    Without a joint-torque sensor (``torque_sensor`` False; robots such as
    the A1 and Go1 have none) e_J cannot be formed: the law is the one with
    K_f = 0, u without −K_f e_J and (41) with Ω alone, since the (1 + K_f)
    of (41) is there to cancel the K_f e_J term in V̇ (e_J = J̃ᵀF and
    sᵀ J̃ᵀ F = θ̃ᵀ Z(q, s)ᵀ F).
    """

    def __init__(self, q_middle, theta_hat0, gains: FuzzyAdaptive = None,
                 torque_sensor=True, p_BH=P_BH):
        super().__init__()
        # The believed hips in the trunk frame (m, (4, 3); default the paper robot's).
        self._p_BH = np.asarray(p_BH, dtype=float).reshape(NUM_LEGS, 3)
        gains = scaled(gains or FuzzyAdaptive()).validate()
        if not torque_sensor:
            # Without e_J: no K_f e_J term and no descent of e_J.
            gains = dataclasses.replace(gains, K_f=0.0, omega_J=0.0)
        self._gains = gains
        # Γ¹, Γ² of (29)–(30).
        self._gammas = np.array([gains.gamma1, gains.gamma2])
        # Ω (1 + K_f) of (41).
        self._theta_rate = gains.omega * (1.0 + gains.K_f)
        self._no_torque_reading = np.zeros((NUM_LEGS, 3))
        # η̇ without the extension.
        self._zero_eta = np.zeros(NUM_JOINTS)
        self._fuzzy = FuzzyApproximator(gains.fuzzy, np.asarray(q_middle, float))
        theta_hat0 = np.asarray(theta_hat0, dtype=float).reshape(NUM_LEGS, -1)
        # θ's width K (``conventions.THETA_COLUMNS``): its lengths must be > 0.
        self._width = theta_hat0.shape[1]
        self._table = JACOBIAN_TABLES[self._width]
        if not np.all(theta_hat0[:, list(LENGTH_COLUMNS[self._width])] > 0):
            raise ValueError("theta_hat0: link lengths must be > 0")
        rules = self._fuzzy.nu ** 2
        self._num_theta = NUM_JOINTS * rules
        # Θ(0) = 0 (no knowledge of the dynamics), η(0) = 0, θ̂(0) given.
        state0 = np.concatenate([np.zeros(2 * self._num_theta + NUM_JOINTS),
                                 theta_hat0.ravel()])
        self._theta_start = 2 * self._num_theta + NUM_JOINTS
        # The projection's box of θ̂ (m, 4 K each), None if unbounded.
        bound = gains.theta_bound
        if bound is None and self._width != 3:
            bound = WIDENED_THETA_BOUND
        ends = (theta_hat0.ravel() * (1.0 - bound),
                theta_hat0.ravel() * (1.0 + bound)) if bound else None
        self._theta_box = None if ends is None else (np.minimum(*ends), np.maximum(*ends))
        self.DeclareContinuousState(BasicVector(state0))
        # Every leg's Λ and K_x, where no stance gains are set.
        self._Lambda = np.full(NUM_LEGS, float(gains.Lambda))
        self._K_x = np.full(NUM_LEGS, float(gains.K_x))
        # (Λ, K_x) of a foot in the force problem, where either is set.
        self._stance_gains = None
        if gains.K_x_stance is not None or gains.Lambda_stance is not None:
            self._stance_gains = (
                float(gains.Lambda if gains.Lambda_stance is None else gains.Lambda_stance),
                float(gains.K_x if gains.K_x_stance is None else gains.K_x_stance))
        self._reads_load = self._stance_gains is not None or gains.K_force_integral > 0

        self.q_input = self.DeclareVectorInputPort("q", NUM_JOINTS)
        self.v_input = self.DeclareVectorInputPort("v", NUM_JOINTS)
        self.x_foot_input = self.DeclareVectorInputPort("x_foot", NUM_JOINTS)
        self.xdot_foot_input = self.DeclareVectorInputPort("xdot_foot", NUM_JOINTS)
        self.F_meas_input = self.DeclareVectorInputPort("F_meas", NUM_JOINTS)
        self.tau_contact_input = (self.DeclareVectorInputPort("tau_contact", NUM_JOINTS)
                                  if torque_sensor else None)
        self.F_des_input = self.DeclareVectorInputPort("F_des", NUM_JOINTS)
        self.x_des_input = self.DeclareVectorInputPort("x_des", 3 * NUM_JOINTS)
        self.load_input = self.DeclareVectorInputPort("load", NUM_LEGS)

        measured_ports = [port for port in (
            self.q_input, self.v_input, self.x_foot_input, self.xdot_foot_input,
            self.F_meas_input, self.tau_contact_input, self.load_input) if port is not None]
        self._measured = self.DeclareCacheEntry(
            "measured",
            ValueProducer(allocate=Value(object()).Clone, calc=self._calc_measured),
            {port.ticket() for port in measured_ports})
        self.tau_output = self.DeclareVectorOutputPort(
            "tau", NUM_JOINTS, self._calc_tau,
            prerequisites_of_calc={self.all_input_ports_ticket(), self.xc_ticket()})
        self.theta_hat_output = self.DeclareVectorOutputPort(
            "theta_hat", theta_hat0.size, self._calc_theta_hat,
            prerequisites_of_calc={self.xc_ticket()})
        # e_J = Ĵᵀ F − Jᵀ F = F_B θ̂ − Jᵀ F needs the measurements and θ̂ only.
        self.e_J_output = self.DeclareVectorOutputPort(
            "e_J", NUM_JOINTS, self._calc_e_J,
            prerequisites_of_calc={self._measured.ticket(), self.xc_ticket()})

    @property
    def fuzzy(self) -> FuzzyApproximator:
        return self._fuzzy

    def split_state(self, x):
        """(Θ¹ (12, ν²), Θ² (12, ν²), η (4, 3), θ̂ (4, K)) views of a state."""
        n = self._num_theta
        return (x[:n].reshape(NUM_JOINTS, -1), x[n:2 * n].reshape(NUM_JOINTS, -1),
                x[2 * n:2 * n + NUM_JOINTS].reshape(NUM_LEGS, 3),
                x[2 * n + NUM_JOINTS:].reshape(NUM_LEGS, -1))

    def compute_terms(self, context) -> ControllerTerms:
        """The control law's intermediate quantities at ``context``.

        Not cached: in simulation the plant samples τ and the integrator
        asks for derivatives at different controller states (and, with the
        plant's update in between, different measurements), so a cache
        would never be hit."""
        m = self._measured.Eval(context)
        x = context.get_continuous_state_vector().CopyToVector()
        (J_hat, s, theta_dot, rates, xi, S_hat, Xi_hat, e_J, tau) = torque_terms(
            *self._torque_arguments(context, m, x))
        return ControllerTerms(J_hat=J_hat, s=s, theta_dot=theta_dot, xi=xi, rates=rates,
                               S_hat=S_hat, Xi_hat=Xi_hat, e_J=e_J, tau=tau)

    def _torque_arguments(self, context, m: Measured, x):
        """The arguments of ``kernels.torque_terms`` and ``kernels.torque``."""
        n = self._num_theta
        return self._sliding_arguments(context, m, x) + (
            x[:2 * n].reshape(2, NUM_JOINTS, -1),
            x[2 * n:self._theta_start].reshape(NUM_LEGS, 3),
            self.F_des_input.Eval(context).reshape(NUM_LEGS, 3), m.tau_contact,
            m.K_x, self._gains.K_f)

    def _sliding_arguments(self, context, m: Measured, x):
        """The arguments of ``kernels.sliding_terms`` (Ĵ, s and ξ, what both
        τ and the adaptive laws need) from the measurements ``m`` and the
        state x: q̇_r = Ĵ⁻¹ (ẋ_d − Λ e) and q̈_r = Ĵ⁻¹ (ẍ_d − Λ ė − dĴ/dt
        q̇_r), where dĴ/dt also moves with θ̂ (θ̂̇ of (41) depends on s, so on
        q̇_r but not on q̈_r)."""
        return (m.B, x[self._theta_start:].reshape(NUM_LEGS, -1), self.x_des_input.Eval(context),
                m.Lambda_x, m.qdot, m.F_B, self._theta_rate, m.Lambda,
                self._fuzzy.rate_centres, self._fuzzy.rate_widths, m.q_grades)

    def _calc_measured(self, context, abstract_value):
        q = self.q_input.Eval(context)
        qdot = self.v_input.Eval(context)
        F = self.F_meas_input.Eval(context)
        x_foot = self.x_foot_input.Eval(context)
        fuzzy = self._fuzzy
        Lambda, K_x = self._Lambda, self._K_x
        stance = N = None
        if self._reads_load:
            load = self.load_input.Eval(context)
            if self._stance_gains is not None:
                Lambda = stance_values(load, Lambda[0], self._stance_gains[0])
                K_x = stance_values(load, K_x[0], self._stance_gains[1])
            if self._gains.K_force_integral > 0:
                stance, N = force_integral_terms(x_foot, self._p_BH, load)
        B, q_grades, F_B, Lambda_x = measured_terms(
            q, qdot, x_foot, self.xdot_foot_input.Eval(context), F, LEG_SIDES,
            Lambda, fuzzy.angle_centres, fuzzy.angle_width, _JDOT_STEP, self._table)
        abstract_value.set_value(Measured(
            stance=stance, N=N, B=B, q_grades=q_grades, qdot=qdot.reshape(NUM_LEGS, 3),
            Lambda_x=Lambda_x, F=F, F_B=F_B, Lambda=Lambda, K_x=K_x,
            tau_contact=self._no_torque_reading if self.tau_contact_input is None
            else self.tau_contact_input.Eval(context).reshape(NUM_LEGS, 3)))

    def _calc_tau(self, context, output):
        m = self._measured.Eval(context)
        x = context.get_continuous_state_vector().CopyToVector()
        output.SetFromVector(torque(*self._torque_arguments(context, m, x)))

    def _calc_theta_hat(self, context, output):
        x = context.get_continuous_state_vector().CopyToVector()
        output.SetFromVector(x[self._theta_start:])

    def _calc_e_J(self, context, output):
        if self.tau_contact_input is None:
            output.SetFromVector(np.zeros(NUM_JOINTS))
            return
        m = self._measured.Eval(context)
        theta_hat = context.get_continuous_state_vector().CopyToVector()[self._theta_start:]
        output.SetFromVector((np.einsum("ljk,lk->lj", m.F_B, theta_hat.reshape(NUM_LEGS, -1))
                              - m.tau_contact).ravel())

    def DoCalcTimeDerivatives(self, context, derivatives):
        g = self._gains
        m = self._measured.Eval(context)
        x = context.get_continuous_state_vector().CopyToVector()
        eta_dot = self._zero_eta
        if g.K_force_integral > 0:
            eta_dot = force_integral_rate(x[2 * self._num_theta:self._theta_start], m.N,
                                          self.F_des_input.Eval(context), m.F, m.stance,
                                          g.K_force_integral)
        rates = state_derivatives(*self._sliding_arguments(context, m, x), self._gammas,
                                  eta_dot)
        if g.omega_J > 0:
            theta_hat = x[self._theta_start:].reshape(NUM_LEGS, -1)
            e_J = np.einsum("ljk,lk->lj", m.F_B, theta_hat) - m.tau_contact
            scale = g.omega_J / (1.0 + np.einsum("ljk,ljk->l", m.F_B, m.F_B))
            rates[self._theta_start:] -= (scale[:, None] * np.einsum(
                "ljk,lj->lk", m.F_B, e_J)).ravel()
        if self._theta_box is not None:
            rates[self._theta_start:] = held_at_box(x[self._theta_start:],
                                                    rates[self._theta_start:],
                                                    *self._theta_box)
        derivatives.get_mutable_vector().SetFromVector(rates)
