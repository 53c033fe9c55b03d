"""The QP balance controller: the field's standard rival (Focchi et al.
2017; the balance controller of MIT's Cheetah software).

Trunk position and orientation feedback on the estimated trunk state give
a desired wrench about the believed whole-robot CoM C,

    W = [m (p̈_d + K_p e_p + K_d e_v) + m g e_z − f_push;
         I_W (K_R log(R_d R̂ᵀ) + K_ω (ω_d − ω̂)) − τ_push],

with the nominal mass m, the composite believed inertia I_W = R̂ I_B R̂ᵀ
(trunk box, links and their offsets in the stance), e_p = p_d − p̂ and
e_v = v_d − v̂ about the motion's planned trunk path, R_d the designed
attitude at yaw 0 (level, or parallel to the terrain: ``trunk_attitude``),
and the push as ``push_knowledge`` gives it (none when unknown). A QP
distributes it over the stance feet,

    min ‖G F − W‖²_S + α Σ_i f_iᵀ Q_i f_i / ℓ_i + β ‖F − F_prev‖²
    s.t. the force optimizer's admissible set (believed μ, friction model,
         bounds), f_i = 0 for a foot out of the load (ℓ_i = 0), and
         f_n,i ≥ ℓ_i ``min_normal_N``,

Q_i the force optimizer's cost weight (the identity on level ground,
``ForceOptimizerConfig.horizontal_weight`` elsewhere), ℓ_i the stance load weights (the plan and the measured contact, as the
force optimizer's ``ContactLoad`` gives them), solved by Clarabel through
Drake's ``MathematicalProgram`` at ``rate`` (rounded to whole plant steps).
A failed solve keeps the last forces and counts in ``qp_failures``. Stance
legs: τ = −Ĵᵀ R̂ᵀ f + τ̂_g(q, R̂); swing legs: foot-space PD with the gravity
feed-forward, τ = Ĵᵀ (K_sw (x_t − x) + D_sw (ẋ_t − ẋ)) + τ̂_g, toward the
plan's foot in the world rather than in the trunk: x_des is relative to a
trunk on its planned path at R_d, so x_t = R̂ᵀ (p_WB_des − p̂ + R_d (p_BH + x_des)) − p_BH
and ẋ_t = R̂ᵀ (v_WB_des − v̂) + ẋ_des (a trunk that sits a few millimetres
high would otherwise set its swing feet down late).
It reads only measured signals and estimates; it needs no joint-torque
sensor.
"""

import time
from dataclasses import dataclass

import numpy as np
from pydrake.math import RollPitchYaw
from pydrake.multibody.tree import RotationalInertia, SpatialInertia
from pydrake.solvers import ClarabelSolver, MathematicalProgram

from quad_drake.control.computed_torque import believed_legs
from quad_drake.control.kinematics import joint_statics
from quad_drake.control.nominal_model import NominalModel
from quad_drake.conventions import NUM_JOINTS, NUM_LEGS
from quad_drake.forces.distribution import InequalityConstraints, add_admissible_set
from quad_drake.forces.wrench import NominalCom, contact_points_C
from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.robot.similarity import Similarity, scaled
from quad_drake.statics import flat_grasp_matrix, grasp_matrix
from quad_drake.wiring import declare_constant_output


@dataclass
class BalanceQp:
    """The QP balance controller (``controller: !BalanceQp {...}``; module
    docstring). An unset gain or weight is the paper robot's scaled by
    dynamic similarity (``quad_drake.robot.similarity``)."""

    # The paper robot's values and units (kg, m, s exponents).
    SCALED = {"kp_linear": (100.0, (0, 0, -2)), "kd_linear": (20.0, (0, 0, -1)),
              "kp_angular": (100.0, (0, 0, -2)), "kd_angular": (20.0, (0, 0, -1)),
              "kp_swing": (5000.0, (1, 0, -2)), "kd_swing": (100.0, (1, 0, -1)),
              "min_normal_N": (10.0, (1, 1, -2)), "force_weight": (1.0, (-2, -2, 4)),
              "moment_weight": (10.0, (-2, -4, 4)), "alpha": (1.0e-4, (-2, -2, 4)),
              "beta": (1.0e-4, (-2, -2, 4))}

    # Trunk position stiffness K_p (1/s²) and damping K_d (1/s), as
    # accelerations (× the believed mass); unset 100 and 20 on the paper robot.
    kp_linear: float | None = None
    kd_linear: float | None = None
    # Orientation stiffness K_R (1/s²) and damping K_ω (1/s), as angular
    # accelerations (× the believed inertia); unset 100 and 20.
    kp_angular: float | None = None
    kd_angular: float | None = None
    # Swing feet's PD in the hip frames: stiffness (N/m) and damping
    # (N·s/m); unset 5000 and 100.
    kp_swing: float | None = None
    kd_swing: float | None = None
    # Least normal force of a foot in full stance (N), scaled by its load
    # weight: a barely loaded stance foot lifts under the model's errors;
    # unset 10.
    min_normal_N: float | None = None
    # Weights of the wrench error's force rows (1/N²) and moment rows
    # (1/(N·m)²) in S; unset 1 and 10.
    force_weight: float | None = None
    moment_weight: float | None = None
    # α: the forces' size (1/N², per unit of load weight); β: their change
    # from the last solve (1/N²); unset 1e-4 each.
    alpha: float | None = None
    beta: float | None = None
    # Rate of the QP (Hz), rounded to whole plant steps (500 Hz: every 2 ms
    # of a 1 ms plant, every 1.5 ms step of a 1.5 ms plant).
    rate: float = 500.0

    # make_controller also takes the diagram's force problem, its cost
    # weight and the plant step.
    DIAGRAM_ARGUMENTS = ("force_problem", "force_cost", "plant_step")
    # The leg damping gain the rule caps at the control step, with its stiffness.
    DAMPING = {"kd_swing": ("task", ("kp_swing",))}

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("kp_linear", "kd_linear", "kp_angular", "kd_angular", "kp_swing",
                     "kd_swing", "min_normal_N", "alpha", "beta"):
            value = getattr(self, name)
            if value is not None and not 0 <= value < np.inf:
                raise ValueError(f"{name}: must be a finite number >= 0, got {value}")
        for name in ("force_weight", "moment_weight", "rate"):
            value = getattr(self, name)
            if value is not None and not 0 < value < np.inf:
                raise ValueError(f"{name}: must be a finite number > 0, got {value}")
        return self

    def period(self, plant_step) -> float:
        """1/rate rounded to a whole number of plant steps (s)."""
        return max(1, round(1.0 / (self.rate * plant_step))) * plant_step

    def make_controller(self, nominal: NominalModel, kinematic_error, torque_sensing="contact",
                        force_problem=None, plant_step=1e-3, force_cost=None):
        return BalanceQpController(nominal, nominal.believed_lengths(kinematic_error), self,
                                   force_problem or {"mu": 0.6}, plant_step, force_cost)


def composite_inertia(nominal: NominalModel, theta) -> np.ndarray:
    """I_B (kg·m², 3 × 3): the believed robot's rotational inertia about its
    CoM in the stance, in the trunk frame, with the link lengths ``theta``
    (4, 3): the trunk's believed inertia (a uniform box of ``trunk_size``
    if set) at ``trunk_com_B``,
    the legs ``believed_legs``' links."""
    legs = believed_legs(nominal, theta)
    context = legs.CreateDefaultContext()
    legs.SetPositions(context, nominal.stance_joint_positions())
    bodies = [legs.get_body(index).index() for index in legs.GetBodyIndices(
        legs.GetModelInstanceByName("DefaultModelInstance"))]
    M = legs.CalcSpatialInertia(context, legs.world_frame(), bodies)
    if nominal.trunk_size is not None:
        trunk = SpatialInertia.SolidBoxWithMass(nominal.trunk_mass, *nominal.trunk_size)
    else:
        # Ixx, Iyy, Izz, Ixy, Ixz, Iyz: RotationalInertia's argument order.
        trunk = SpatialInertia.MakeFromCentralInertia(
            nominal.trunk_mass, np.zeros(3), RotationalInertia(*nominal.trunk_inertia))
    M += trunk.Shift(-np.asarray(nominal.trunk_com_B, dtype=float))
    return M.Shift(M.get_com()).CalcRotationalInertia().CopyToFullMatrix3()


def rotation_log(R) -> np.ndarray:
    """The rotation vector of R (rad): R = exp([ω]×)."""
    cos = np.clip(0.5 * (np.trace(R) - 1.0), -1.0, 1.0)
    angle = np.arccos(cos)
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-9:
        return 0.5 * axis
    return angle / (2.0 * np.sin(angle)) * axis


class BalanceQpController(WitnessFreeLeafSystem):
    """The QP balance controller (module docstring).

    Input ports:
      q (rad): measured joint positions (12).
      x_foot (m), xdot_foot (m/s): the believed feet in the hip frames (12).
      x_des: [x_d; ẋ_d; ẍ_d] (36), the swing feet's targets.
      load (4): the stance load weights ℓ (the force optimizer's).
      p_WB_des (m), v_WB_des (m/s), a_WB_des (m/s²): the planned trunk path.
      w_legs_des: the legs' planned momentum rate beyond the trunk's
        acceleration [N; N·m] (the motion's), added to W.
      p_WB_est (m), v_WB_est (m/s), rpy_WB_est (rad), omega_B_est (rad/s):
        the estimated trunk state.
      w_ext_C: the push wrench as push_knowledge gives it [N; N·m about C].
    Output ports:
      tau (N·m): joint torques (12).
      F_des (N): the forces of the last solve, [f_o, f_t, f_n] per foot in
        its believed contact frame (``NominalModel.contact_frames``; the
        world frame on flat ground) (12).
      theta_hat (m): the believed link lengths (12); constant.
      qp_failures: the number of solves that failed so far (1).
    """

    def __init__(self, nominal: NominalModel, theta, gains: BalanceQp, force_problem: dict,
                 plant_step, force_cost=None):
        super().__init__()
        gains = scaled(gains, Similarity.of(nominal.description, plant_step)).validate()
        self._gains = gains
        self._theta = np.asarray(theta, dtype=float).reshape(NUM_LEGS, -1)
        self._weights, self._off_axis = nominal.gravity_weights()
        self._p_BH = nominal.p_BH()
        self._mass = nominal.total_mass()
        self._gravity = nominal.gravity
        self._foot_bottom = np.array([0.0, 0.0, -nominal.foot_radius])
        # The feet's believed contact frames, None on flat ground.
        self._R_WC = nominal.contact_frames()
        # The attitude it holds the trunk at, None for the level trunk.
        self._R_d = nominal.designed_tilt()
        self._com = NominalCom(nominal)
        self._inertia_B = composite_inertia(nominal, self._theta)
        self._S = np.diag([gains.force_weight] * 3 + [gains.moment_weight] * 3)
        # The force regularizer's weight: the force optimizer's Q
        # (``ForceOptimizerConfig.cost_weight``), the identity if None.
        self._force_cost = np.eye(NUM_JOINTS) if force_cost is None else np.asarray(force_cost)
        self._period = gains.period(plant_step)
        self._solve_times = []
        self._build_program(force_problem)
        for name, size in (("q", NUM_JOINTS), ("x_foot", NUM_JOINTS),
                           ("xdot_foot", NUM_JOINTS), ("x_des", 3 * NUM_JOINTS),
                           ("load", NUM_LEGS), ("p_WB_des", 3), ("v_WB_des", 3),
                           ("a_WB_des", 3), ("p_WB_est", 3), ("v_WB_est", 3),
                           ("rpy_WB_est", 3), ("omega_B_est", 3), ("w_ext_C", 6),
                           ("w_legs_des", 6)):
            self.DeclareVectorInputPort(name, size)
        # [F (12); the failures so far (1)], updated at the QP's rate.
        self._state = self.DeclareDiscreteState(NUM_JOINTS + 1)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._solve)
        self.DeclareInitializationDiscreteUpdateEvent(self._solve)
        self.DeclareVectorOutputPort(
            "tau", NUM_JOINTS, self._calc_tau,
            prerequisites_of_calc={self.xd_ticket()} | {
                self.GetInputPort(name).ticket() for name in (
                    "q", "x_foot", "xdot_foot", "x_des", "load", "rpy_WB_est", "p_WB_des",
                    "v_WB_des", "p_WB_est", "v_WB_est")})
        self.DeclareVectorOutputPort(
            "F_des", NUM_JOINTS, lambda context, output: output.SetFromVector(
                context.get_discrete_state(self._state).value()[:NUM_JOINTS]),
            prerequisites_of_calc={self.xd_ticket()})
        self.DeclareVectorOutputPort(
            "qp_failures", 1, lambda context, output: output.SetFromVector(
                context.get_discrete_state(self._state).value()[NUM_JOINTS:]),
            prerequisites_of_calc={self.xd_ticket()})
        declare_constant_output(self, "theta_hat", self._theta.ravel())

    def _build_program(self, force_problem):
        n = NUM_JOINTS
        constraints = InequalityConstraints(NUM_LEGS, force_problem["mu"],
                                            force_problem.get("f_min"),
                                            force_problem.get("f_max"),
                                            force_problem.get("friction", "pyramid"),
                                            facets=force_problem.get("facets", 4))
        prog = MathematicalProgram()
        self._F = prog.NewContinuousVariables(n, "F")
        self._cost = prog.AddQuadraticCost(np.eye(n), np.zeros(n), self._F, is_convex=True)
        add_admissible_set(prog, self._F, constraints)
        self._swing_bounds = prog.AddBoundingBoxConstraint(
            np.full(n, -np.inf), np.full(n, np.inf), self._F)
        self._prog = prog
        self._solver = ClarabelSolver()

    def solve_times(self) -> np.ndarray:
        """Wall time of every QP solve so far (s): a diagnostic of the
        process, not of the simulated state."""
        return np.array(self._solve_times)

    def _rotation(self, context):
        return RollPitchYaw(self.GetInputPort("rpy_WB_est").Eval(context)).ToRotationMatrix() \
            .matrix()

    def _trunk_errors(self, context):
        """(e_p (m), e_v (m/s)): the planned trunk path less the estimate."""
        return tuple(self.GetInputPort(f"{x}_WB_des").Eval(context)
                     - self.GetInputPort(f"{x}_WB_est").Eval(context) for x in ("p", "v"))

    def desired_wrench(self, context) -> tuple[np.ndarray, np.ndarray]:
        """(W (6), G (6 × 12)) about the believed CoM, world frame; G of
        the feet's forces in their contact frames."""
        g = self._gains
        R = self._rotation(context)
        q = self.GetInputPort("q").Eval(context)
        p_BC = self._com(q)
        e_p, e_v = self._trunk_errors(context)
        omega_W = R @ self.GetInputPort("omega_B_est").Eval(context)
        push = self.GetInputPort("w_ext_C").Eval(context)
        force = self._mass * (self.GetInputPort("a_WB_des").Eval(context) + g.kp_linear * e_p
                              + g.kd_linear * e_v)
        force[2] += self._mass * self._gravity
        # R_d: the designed attitude (level, or parallel to the terrain), yaw 0.
        R_error = R.T if self._R_d is None else self._R_d @ R.T
        angular = g.kp_angular * rotation_log(R_error) - g.kd_angular * omega_W
        moment = R @ self._inertia_B @ R.T @ angular
        W = (np.concatenate([force - push[:3], moment - push[3:]])
             + self.GetInputPort("w_legs_des").Eval(context))
        x_foot = self.GetInputPort("x_foot").Eval(context).reshape(NUM_LEGS, 3)
        p_CF = contact_points_C(self._p_BH, x_foot, p_BC, self._foot_bottom, R)
        return W, (flat_grasp_matrix(p_CF) if self._R_WC is None
                   else grasp_matrix(p_CF, self._R_WC))

    def _solve(self, context, discrete_state):
        g = self._gains
        state = context.get_discrete_state(self._state).value()
        F_prev = state[:NUM_JOINTS]
        W, G = self.desired_wrench(context)
        load = self.GetInputPort("load").Eval(context)
        # α Σ f_iᵀ Q_i f_i / ℓ_i (Q block diagonal).
        weights = np.repeat(g.alpha / np.maximum(load, 1e-3), 3)
        Q = 2.0 * (G.T @ self._S @ G + weights[:, None] * self._force_cost
                   + g.beta * np.eye(NUM_JOINTS))
        b = -2.0 * (G.T @ self._S @ W + g.beta * F_prev)
        self._cost.evaluator().UpdateCoefficients(Q, b)
        out = np.repeat(load <= 0.0, 3)
        lower = np.where(out, 0.0, -np.inf)
        lower[2::3] = np.maximum(lower[2::3], np.clip(load, 0.0, 1.0) * g.min_normal_N)
        self._swing_bounds.evaluator().UpdateLowerBound(lower)
        self._swing_bounds.evaluator().UpdateUpperBound(np.where(out, 0.0, np.inf))
        start = time.perf_counter()
        result = self._solver.Solve(self._prog)
        self._solve_times.append(time.perf_counter() - start)
        if result.is_success():
            # The interior-point solver leaves ~1e-14 N on a foot fixed at 0.
            F = np.where(out, 0.0, result.GetSolution(self._F))
            discrete_state.set_value(np.append(F, state[-1]))
        else:
            discrete_state.set_value(np.append(F_prev, state[-1] + 1.0))

    def _calc_tau(self, context, output):
        g = self._gains
        R = self._rotation(context)
        q = self.GetInputPort("q").Eval(context).reshape(NUM_LEGS, 3)
        x_d, xdot_d, _ = self.GetInputPort("x_des").Eval(context).reshape(3, NUM_LEGS, 3)
        x = self.GetInputPort("x_foot").Eval(context).reshape(NUM_LEGS, 3)
        xdot = self.GetInputPort("xdot_foot").Eval(context).reshape(NUM_LEGS, 3)
        stance = self.GetInputPort("load").Eval(context) > 0.0
        # The plan's feet where the plan puts them in the world.
        e_p, e_v = self._trunk_errors(context)
        p_BF_d = self._p_BH + x_d
        if self._R_d is not None:
            # x_des is relative to the trunk at its designed attitude.
            p_BF_d = p_BF_d @ self._R_d.T
        x_d = (p_BF_d + e_p) @ R - self._p_BH
        xdot_d = xdot_d + e_v @ R
        F_W = context.get_discrete_state(self._state).value()[:NUM_JOINTS].reshape(NUM_LEGS, 3)
        if self._R_WC is not None:
            F_W = np.einsum("lij,lj->li", self._R_WC, F_W)
        # Forces on the feet in the (trunk-aligned) hip frames: the leg
        # pushes −f for the ground to return f.
        foot_force = np.where(stance[:, None], -F_W @ R,
                              g.kp_swing * (x_d - x) + g.kd_swing * (xdot_d - xdot))
        g_H = R.T @ np.array([0.0, 0.0, -self._gravity])
        output.SetFromVector(joint_statics(q, self._theta, self._weights, g_H,
                                           foot_force, off_axis=self._off_axis).ravel())
