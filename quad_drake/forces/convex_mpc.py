"""The field's convex MPC for dynamic gaits (Di Carlo, Wensing, Katz,
Bledt, Kim, IROS 2018; MIT Cheetah-Software, ``convexMPC/``), as a choice of
the force problem (``force_optimizer: !ConvexMpc {...}``): its first
planned forces are the F_des every controller tracks.

The model is a single rigid body of the belief's mass m and composite
inertia I_B (``balance_qp.composite_inertia``: trunk and legs in the
stance), with the state x = [Θ (roll, pitch, yaw); p_WC; ω_W; v_WC; g]
(13, the CoM C of the belief, g = 9.8 m/s² as a constant state) and the
forces f_i (world frame) of the feet in contact at points r_i from C:

    Θ̇ = R_z(ψ)ᵀ ω,  ṗ = v,  ω̇ = I_W⁻¹ (Σ r_i × f_i + τ_push),
    v̇ = Σ f_i / m + f_push / m − g e_z,

linearised about the current yaw ψ (I_W = R_z I_B R_zᵀ, small roll and
pitch), the feet's points held over the horizon (a foot in swing at its
planned foothold, the motion's ``footholds``). The continuous A is
nilpotent (A³ = 0), so the zero-order-hold discretisation at the step
``dt`` is exact and closed-form: A_d = I + A dt + A² dt²/2,
B_d = (I dt + A dt²/2 + A² dt³/6) B.

Over ``horizon`` steps the condensed QP in the forces U (Cheetah's)

    min Σ_k ‖x_k − x_ref,k‖²_L + α ‖U‖²
    s.t. each foot in contact at step k: its force in the friction pyramid
         of its believed contact frame (μ, ``friction_facets``),
         0 ≤ f_n ≤ f_max, and (at the current q) the actuators' torque rows;
         a foot in swing at step k: f = 0 (its variables left out),

with L = diag(``state_weights``), α = ``force_weight``, is solved by DAQP
(a dual active-set solver for small dense QPs) every ``replan_period``,
cold (the horizon's shift moves every row; the solve times are measured,
docs/results.md). Contact: at step 0 a foot counts where its load weight
(``ContactLoad``) is > 0: by default the plan's (``contact: planned``,
Cheetah's: a late foot is pushed down until it lands), or the plan and the
measured contact (``detected``: a late foot gets no force before it lands);
at later steps the gait's planned schedule. The
reference starts at the planned trunk less a held offset, which grows so
that the start is never more than ``max_position_error`` per axis from the
estimate (Cheetah's clamp of its desired position: a lag beyond it is
forgotten, not chased faster than the command), and follows the plan (the motion's
``gait`` port; without a gait the planned path extrapolated at its
velocity); roll and pitch the designed attitude's.

Everything it reads is belief: the trunk estimate, the believed feet and
model, the believed terrain's contact frames, the push as
``push_knowledge`` gives it.
"""

import time
from dataclasses import dataclass, field

import daqp
import numpy as np
from pydrake.common.value import Value
from pydrake.math import RollPitchYaw

from quad_drake.conventions import NUM_JOINTS, NUM_LEGS, rpy_of_rotation, yaw_rotation
from quad_drake.forces.balance_qp import composite_inertia
from quad_drake.forces.distribution import check_facets, friction_pyramid
from quad_drake.forces.torque_limits import STATICS_PER_LEG, TorqueLimits
from quad_drake.forces.wrench import NominalCom, contact_points_C
from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.robot.similarity import Similarity, scaled
from quad_drake.statics import skew

# Cheetah-Software's weights (roll, pitch, yaw; x, y, z; ω; v), its
# MPC_Controller's defaults.
CHEETAH_STATE_WEIGHTS = [0.25, 0.25, 10.0, 2.0, 2.0, 50.0, 0.0, 0.0, 0.3, 0.2, 0.2, 0.1]
STATE_SIZE = 13
CONTACT_SOURCES = ("planned", "detected")


@dataclass
class ConvexMpc:
    """The convex MPC force problem (module docstring). A field left
    unset is the paper robot's value scaled by dynamic similarity
    (``quad_drake.robot.similarity``; an A1: times × 0.45, lengths × 0.2)."""

    # The paper robot's values and units (kg, m, s exponents).
    SCALED = {"dt": (0.06, (0, 0, 1)), "replan_period": (0.02, (0, 0, 1)),
              "max_position_error": (0.5, (0, 1, 0))}

    # Steps of the horizon.
    horizon: int = 10
    # The horizon's step (s); 0.06 (an A1: 27 ms, Cheetah's 26–33 ms).
    dt: float | None = None
    # Period of the replanning (s), rounded to whole plant steps; 0.02 (an
    # A1: 9 ms). Cheetah replans once per horizon step, its gait's
    # transitions on the MPC's steps; ours fall anywhere, and a force held
    # for a whole step past a touchdown or a lift-off upsets the trot.
    replan_period: float | None = None
    # L: weights of the state error [roll, pitch, yaw, x, y, z, ω_x, ω_y,
    # ω_z, v_x, v_y, v_z] (rad, m, rad/s, m/s; Cheetah-Software's).
    state_weights: list[float] = field(default_factory=lambda: list(CHEETAH_STATE_WEIGHTS))
    # α: the weight of the forces' squares (1/N², Cheetah-Software's).
    force_weight: float = 4e-5
    # Friction coefficient the MPC assumes (belief).
    mu: float = 0.6
    # The friction pyramid's facets (4: |f_o|, |f_t| ≤ μ/√2 f_n).
    friction_facets: int = 4
    # The largest normal force of a foot (N); unset: the belief's weight m g
    # (a two-foot trot loads each foot with about half of it, more at
    # touchdown).
    f_max: float | None = None
    # Keep the joint torques each force needs within the actuators' effort
    # limits less ``torque_reserve`` (``quad_drake.forces.torque_limits``),
    # at the current joint angles over the whole horizon.
    torque_limits: bool = True
    # The fraction of each effort limit left to the swing feedback.
    torque_reserve: float = 0.2
    # The reference's start within this of the estimate, per axis (m); 0.5
    # (an A1: 0.1).
    max_position_error: float | None = None
    # Which feet the MPC (at its first step) and the leg controllers count
    # in stance: "planned" (Cheetah-Software's: the gait's schedule; a late
    # foot is pushed down until it lands, an early one waits) or
    # "detected" (the plan and the measured contact, ``ContactLoad`` with
    # ``touchdown_ramp``: a late foot gets no force before it is measured
    # down).
    contact: str = "planned"
    # With contact "detected": the time (s) over which a foot measured down
    # gains its load weight.
    touchdown_ramp: float = 0.02

    # The network's sample-and-hold period has no meaning here: the
    # problem's holds sample every plant step.
    sample_period = 0.0

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        if isinstance(self.horizon, bool) or not (isinstance(self.horizon, int)
                                                  and 1 <= self.horizon <= 50):
            raise ValueError(f"horizon: must be an integer in [1, 50], got {self.horizon}")
        for name in ("dt", "replan_period", "f_max", "max_position_error"):
            value = getattr(self, name)
            if value is not None and not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name}: must be a finite number > 0, got {value}")
        for name in ("mu", "touchdown_ramp", "force_weight"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name}: must be a finite number > 0, got {value}")
        if len(self.state_weights) != 12 or not all(
                np.isfinite(w) and w >= 0 for w in self.state_weights):
            raise ValueError(f"state_weights: expected 12 finite weights >= 0, "
                             f"got {self.state_weights}")
        if not 0.0 <= self.torque_reserve < 1.0:
            raise ValueError(f"torque_reserve: must be in [0, 1), got {self.torque_reserve}")
        if self.contact not in CONTACT_SOURCES:
            raise ValueError(f"contact: expected one of {', '.join(CONTACT_SOURCES)}, "
                             f"got {self.contact!r}")
        check_facets(self.friction_facets)
        return self

    def load_ramp(self) -> float | None:
        """``ContactLoad``'s ramp time (s), None for the planned contact."""
        return self.touchdown_ramp if self.contact == "detected" else None

    def for_robot(self, description) -> "ConvexMpc":
        """This MPC with its unset fields scaled to ``description``'s robot, checked."""
        return scaled(self, Similarity.of(description)).validate()

    def normal_bound(self, nominal) -> float:
        """f_max (N): as set, or the belief's weight."""
        return self.f_max if self.f_max is not None else nominal.total_mass() * nominal.gravity

    # What every force problem offers its readers (``ForceOptimizerConfig``
    # offers the same): the admissible set of one sample, the cost weight,
    # the torque rows.
    def problem_fields(self, num_feet=4) -> dict:
        """Keyword arguments of ForceDistributionProblem: the MPC's friction
        without per-axis bounds (its f_max bounds the normal force alone)."""
        return dict(mu=self.mu, friction="pyramid", facets=self.friction_facets,
                    f_min=None, f_max=None)

    def cost_weight(self, R_WC=None, num_feet=4):
        """None: the identity, for the static reference problem of the log."""
        return None

    def torque_rows(self, nominal) -> TorqueLimits | None:
        """The torque-limit rows of the belief ``nominal`` that can bind
        for forces within the pyramid and f_max (None: none, or off)."""
        if not self.torque_limits:
            return None
        mu_p = self.mu / np.sqrt(2.0)
        return TorqueLimits.of(nominal, self.torque_reserve,
                               self.normal_bound(nominal) * np.sqrt(1.0 + 2.0 * mu_p**2))


def continuous_dynamics(yaw, r_CF, mass, inertia_B, w_ext=np.zeros(6)):
    """(A (13 × 13), B (13 × 12), c (13)) of the module docstring's model
    at yaw ``yaw`` (rad), the feet's points ``r_CF`` (4 × 3, m, world,
    from the CoM), the mass (kg), I_B (kg·m², trunk frame) and the push
    wrench ``w_ext`` [f (N); τ about C (N·m)], world frame."""
    R_z = yaw_rotation(yaw)
    I_W_inv = np.linalg.inv(R_z @ inertia_B @ R_z.T)
    A = np.zeros((STATE_SIZE, STATE_SIZE))
    A[0:3, 6:9] = R_z.T
    A[3:6, 9:12] = np.eye(3)
    A[11, 12] = -1.0
    B = np.zeros((STATE_SIZE, 3 * NUM_LEGS))
    r_cross = skew(r_CF)
    for leg in range(NUM_LEGS):
        B[6:9, 3 * leg:3 * leg + 3] = I_W_inv @ r_cross[leg]
        B[9:12, 3 * leg:3 * leg + 3] = np.eye(3) / mass
    c = np.zeros(STATE_SIZE)
    c[6:9] = I_W_inv @ w_ext[3:]
    c[9:12] = w_ext[:3] / mass
    return A, B, c


def discretized(A, B, c, dt):
    """The exact zero-order hold of ẋ = A x + B u + c for a nilpotent A
    (A³ = 0): (A_d, B_d, c_d)."""
    A2 = A @ A
    gamma = np.eye(len(A)) * dt + A * dt**2 / 2 + A2 * dt**3 / 6
    return np.eye(len(A)) + A * dt + A2 * dt**2 / 2, gamma @ B, gamma @ c


def condensed(A_d, B_d, c_d, horizon):
    """(A_qp (13N × 13), B_qp (13N × 12N), c_qp (13N)): the states
    x_1 … x_N = A_qp x_0 + B_qp U + c_qp of x_{k+1} = A_d x_k + B_d u_k + c_d
    (block (k, j) of B_qp is A_d^(k−j) B_d, each power's product formed once)."""
    n, m = B_d.shape
    powers = [np.eye(n)]
    for _ in range(horizon):
        powers.append(A_d @ powers[-1])
    A_qp = np.vstack(powers[1:])
    P_B = np.array([powers[i] @ B_d for i in range(horizon)])
    k, j = np.indices((horizon, horizon))
    blocks = np.where((j <= k)[:, :, None, None], P_B[np.maximum(k - j, 0)], 0.0)
    B_qp = blocks.transpose(0, 2, 1, 3).reshape(n * horizon, m * horizon)
    c_qp = np.zeros(n * horizon)
    drift = np.zeros(n)
    for k in range(horizon):
        drift = A_d @ drift + c_d
        c_qp[n * k:n * k + n] = drift
    return A_qp, B_qp, c_qp


def heading_forces(F_W, yaw, R_WC=None) -> np.ndarray:
    """The world-frame forces F_W (4 × 3) as the controllers apply them:
    R_WCᵀ R_z(ψ)ᵀ f. The controllers take F_des in the believed contact
    frames of a trunk at its designed attitude, whose yaw is 0 (the
    belief's attitude has no yaw: ``trunk_attitude``); a turning trunk's
    legs push in its heading frame, so the MPC turns its world forces by
    the estimated yaw ψ. At ψ = 0 these are the contact frames' forces."""
    F_H = np.asarray(F_W) @ yaw_rotation(yaw)
    return F_H if R_WC is None else np.einsum("lji,lj->li", R_WC, F_H)


@dataclass
class MpcProblem:
    """One horizon's data: the current state, the reference, the feet's
    contact per step and their points."""

    # x_0 (13) and the reference x_ref,1 … x_ref,N (N × 13).
    x0: np.ndarray
    x_ref: np.ndarray
    # contact[k, i]: foot i in contact at step k (N × 4 bool).
    contact: np.ndarray
    # The feet's points from the CoM (4 × 3, m, world) and the yaw (rad).
    r_CF: np.ndarray
    yaw: float
    # The push wrench [f; τ about C] (6, world).
    w_ext: np.ndarray


class MpcSolver:
    """Builds and solves the condensed QP of a ``ConvexMpc`` (module
    docstring) for the belief's mass and inertia; ``solve`` returns the
    forces U (N × 4 × 3, world) and the states x_1 … x_N (N × 13) the model
    predicts under them, or None when the solver fails."""

    def __init__(self, config: ConvexMpc, mass, inertia_B, R_WC=None, f_max=np.inf,
                 torque_limits: TorqueLimits | None = None):
        self.config = config
        self._mass = mass
        self._inertia_B = np.asarray(inertia_B, dtype=float)
        L = np.asarray(config.state_weights + [0.0], dtype=float)
        self._L = np.tile(L, config.horizon)
        self._R_WC = np.tile(np.eye(3), (NUM_LEGS, 1, 1)) if R_WC is None else np.asarray(R_WC)
        # Each foot's rows in the world: the pyramid's S R_WCᵀ and the normal n.
        S = friction_pyramid(config.mu, 1, config.friction_facets)
        self._friction = [S @ R.T for R in self._R_WC]
        self._normal = [R[:, 2] for R in self._R_WC]
        self._f_max = f_max
        self._torque_limits = torque_limits
        self.last_solve_time = 0.0

    def qp(self, problem: MpcProblem, leg_statics=None, every_foot=False):
        """The condensed QP min ½ Uᵀ H U + fᵀ U s.t. lower ≤ A U ≤ upper of
        one horizon as (H, f, A, upper, lower, active): ``active`` (N · 4)
        marks the (step, foot) whose forces are U's variables, three each.
        By default the feet in contact only; with ``every_foot`` all of
        them, a swing foot's normal force bounded to 0 (so its friction
        rows hold its force at 0): a pattern the same at every replan, for
        a solver that updates its data (``quad_drake.bench.mpc``)."""
        return self._qp(problem, self._model(problem), leg_statics, every_foot)

    def solve(self, problem: MpcProblem, leg_statics=None):
        N = self.config.horizon
        A_qp, B_qp, c_qp = model = self._model(problem)
        if not np.asarray(problem.contact).any():
            self.last_solve_time = 0.0
            return np.zeros((N, NUM_LEGS, 3)), (A_qp @ problem.x0 + c_qp).reshape(N, STATE_SIZE)
        H, f, A_in, upper, lower, active = self._qp(problem, model, leg_statics)
        start = time.perf_counter()
        x, _, exitflag, _ = daqp.solve(H, f, A_in, upper, lower)
        self.last_solve_time = time.perf_counter() - start
        if exitflag < 1:
            return None
        U = np.zeros((N * NUM_LEGS, 3))
        U[active] = np.asarray(x).reshape(-1, 3)
        return (U.reshape(N, NUM_LEGS, 3),
                (A_qp @ problem.x0 + B_qp @ U.ravel() + c_qp).reshape(N, STATE_SIZE))

    def _model(self, problem):
        """The condensed model (A_qp, B_qp, c_qp) of one horizon."""
        A, B, drift = continuous_dynamics(problem.yaw, problem.r_CF, self._mass,
                                          self._inertia_B, problem.w_ext)
        return condensed(*discretized(A, B, drift, self.config.dt), self.config.horizon)

    def _qp(self, problem, model, leg_statics, every_foot=False):
        A_qp, B_qp, c_qp = model
        in_contact = np.asarray(problem.contact, dtype=bool)
        rows = np.ones_like(in_contact) if every_foot else in_contact
        active = rows.reshape(-1)
        B_a = B_qp[:, np.repeat(active, 3)]
        error = A_qp @ problem.x0 + c_qp - problem.x_ref.ravel()
        LB = self._L[:, None] * B_a
        H = 2.0 * (B_a.T @ LB + self.config.force_weight * np.eye(B_a.shape[1]))
        f = 2.0 * LB.T @ error
        A_in, upper, lower = self._constraints(rows, in_contact, leg_statics, problem.yaw)
        return H, f, A_in, upper, lower, active

    def _constraints(self, rows, contact, leg_statics, yaw):
        """(A, upper, lower) of every (step, foot) with ``rows``: its
        friction rows (≤ 0), its normal force in [0, f_max] (in [0, 0] out
        of ``contact``), its torque rows (of the force as the legs apply
        it, ``heading_forces``). A foot's blocks are the same at every step
        (the torque rows at the current q): formed once per foot."""
        R_H = yaw_rotation(yaw)
        torque = {}
        if self._torque_limits is not None and leg_statics is not None:
            # The rows' forces are the legs': A_C R_WCᵀ R_Hᵀ f (a leg's rows
            # involve its own force alone).
            for foot in np.flatnonzero(rows.any(axis=0)):
                A_C, c_C, _ = self._torque_limits.rows(leg_statics, [foot])
                if len(c_C):
                    torque[foot] = (A_C[:, 0:3] @ self._R_WC[foot].T @ R_H.T, c_C)
        feet_of_steps = [np.flatnonzero(row) for row in rows]
        n = 3 * sum(len(feet) for feet in feet_of_steps)
        per_step = [sum(len(self._friction[f]) + 1 + len(torque.get(f, ((), ()))[1])
                        for f in feet) for feet in feet_of_steps]
        A = np.zeros((sum(per_step), n))
        upper, lower = np.empty(len(A)), np.empty(len(A))
        row = column = 0
        for k, feet in enumerate(feet_of_steps):
            for foot in feet:
                facets = len(self._friction[foot])
                A[row:row + facets, column:column + 3] = self._friction[foot]
                A[row + facets, column:column + 3] = self._normal[foot]
                upper[row:row + facets] = 0.0
                upper[row + facets] = self._f_max if contact[k, foot] else 0.0
                lower[row:row + facets + 1] = -np.inf
                lower[row + facets] = 0.0
                row += facets + 1
                column += 3
            start = column - 3 * len(feet)
            for i, foot in enumerate(feet):
                if foot in torque:
                    block, c_C = torque[foot]
                    A[row:row + len(c_C), start + 3 * i:start + 3 * i + 3] = block
                    upper[row:row + len(c_C)] = c_C
                    lower[row:row + len(c_C)] = -np.inf
                    row += len(c_C)
        return A, upper, lower


class ConvexMpcController(WitnessFreeLeafSystem):
    """The convex MPC as a diagram's force problem (module docstring).

    Input ports:
      q (rad), x_foot (m): the measured joints and the believed feet (12 each).
      load (4): the stance load weights (``ContactLoad``).
      p_WB_est (m), v_WB_est (m/s), rpy_WB_est (rad), omega_B_est (rad/s):
        the estimated trunk state.
      p_WB_des (m), v_WB_des (m/s): the planned trunk path.
      w_ext_C: the push wrench as push_knowledge gives it [N; N·m about C].
      leg_statics (48, with torque rows): ``LegStatics``' sampled output.
      gait, footholds (with a ``Gait`` motion): its plan and its feet's targets.
    Output ports:
      F_des (N, 12): the first step's forces [f_o, f_t, f_n] per foot in its
        believed contact frame (the world's on flat ground) turned by the
        estimated yaw (``heading_forces``), as last solved; 0 for a foot
        whose load weight is 0 now (lifted since the solve).
      mpc_failures (1): the solves that failed so far (the last forces of
        the feet still in contact are kept).
      p_WC_predicted (m, 3N): the CoM the last solve predicts at each step
        of its horizon (for the recording).
    Discrete state: [F_des (12); failures (1); the reference's forgotten lag
    (m, 2); the predicted CoM path (3N)], updated every replan.
    """

    def __init__(self, config: ConvexMpc, nominal, plant_step, theta, with_gait=False):
        super().__init__()
        self.config = config = config.for_robot(nominal.description)
        self._R_WC = nominal.contact_frames()
        torque_limits = config.torque_rows(nominal)
        self._solver = MpcSolver(config, nominal.total_mass(),
                                 composite_inertia(nominal, theta), self._R_WC,
                                 config.normal_bound(nominal), torque_limits)
        self._com = NominalCom(nominal)
        self._p_BH = nominal.p_BH()
        self._foot_bottom = np.array([0.0, 0.0, -nominal.foot_radius])
        self._rpy_d = rpy_of_rotation(nominal.R_WB_design())
        self._gravity = nominal.gravity
        self._with_gait = with_gait
        self._solve_times = []
        self.period = max(1, round(config.replan_period / plant_step)) * plant_step
        for name, size in (("q", NUM_JOINTS), ("x_foot", NUM_JOINTS), ("load", NUM_LEGS),
                           ("p_WB_est", 3), ("v_WB_est", 3), ("rpy_WB_est", 3),
                           ("omega_B_est", 3), ("p_WB_des", 3), ("v_WB_des", 3),
                           ("w_ext_C", 6)):
            self.DeclareVectorInputPort(name, size)
        if torque_limits is not None:
            self.DeclareVectorInputPort("leg_statics", STATICS_PER_LEG * NUM_LEGS)
        if with_gait:
            self.DeclareAbstractInputPort("gait", Value[object]())
            self.DeclareVectorInputPort("footholds", 3 * NUM_LEGS)
        self._path = slice(NUM_JOINTS + 3, NUM_JOINTS + 3 + 3 * config.horizon)
        # Until the first solve (at t = 0, once the estimators have
        # initialized: an initialization event would read them before they
        # do) each foot carries a quarter of the belief's weight.
        initial = np.zeros(self._path.stop)
        initial[:NUM_JOINTS] = heading_forces(np.tile(
            [0.0, 0.0, nominal.total_mass() * nominal.gravity / NUM_LEGS], (NUM_LEGS, 1)),
            0.0, self._R_WC).ravel()
        initial[self._path] = np.tile(nominal.stance_p_WB(), config.horizon)
        self._state = self.DeclareDiscreteState(initial)
        self.DeclarePeriodicDiscreteUpdateEvent(self.period, 0.0, self._update)
        self.F_des_output = self.DeclareVectorOutputPort(
            "F_des", NUM_JOINTS, lambda context, output: output.SetFromVector(
                context.get_discrete_state(self._state).value()[:NUM_JOINTS]
                * np.repeat(self.GetInputPort("load").Eval(context) > 0.0, 3)),
            prerequisites_of_calc={self.xd_ticket(), self.GetInputPort("load").ticket()})
        self.DeclareVectorOutputPort(
            "mpc_failures", 1, lambda context, output: output.SetFromVector(
                context.get_discrete_state(self._state).value()[NUM_JOINTS:NUM_JOINTS + 1]),
            prerequisites_of_calc={self.xd_ticket()})
        self.DeclareVectorOutputPort(
            "p_WC_predicted", 3 * config.horizon, lambda context, output: output.SetFromVector(
                context.get_discrete_state(self._state).value()[self._path]),
            prerequisites_of_calc={self.xd_ticket()})

    def solve_times(self) -> np.ndarray:
        """Wall time of every QP solve so far (s; 0 for a horizon with no
        foot down): a diagnostic of the process, not of the simulated state."""
        return np.array(self._solve_times)

    def problem(self, context, lag=np.zeros(2)) -> tuple[MpcProblem, np.ndarray]:
        """The horizon's data at ``context`` (module docstring) with the
        reference's forgotten lag ``lag`` (m, 2), and the lag updated."""
        c = self.config
        t = context.get_time()
        q = self.GetInputPort("q").Eval(context)
        rpy = self.GetInputPort("rpy_WB_est").Eval(context)
        R = RollPitchYaw(rpy).ToRotationMatrix().matrix()
        p_hat = self.GetInputPort("p_WB_est").Eval(context)
        p_BC = self._com(q)
        p_WC = p_hat + R @ p_BC
        omega_W = R @ self.GetInputPort("omega_B_est").Eval(context)
        v_WC = self.GetInputPort("v_WB_est").Eval(context) + np.cross(omega_W, R @ p_BC)
        x_foot = self.GetInputPort("x_foot").Eval(context).reshape(NUM_LEGS, 3)
        r_CF = contact_points_C(self._p_BH, x_foot, p_BC, self._foot_bottom, R)
        stance_now = self.GetInputPort("load").Eval(context) > 0.0
        times = t + c.dt * np.arange(1, c.horizon + 1)
        p_des = self.GetInputPort("p_WB_des").Eval(context)
        if self._with_gait:
            plan = self.GetInputPort("gait").Eval(context)
            contact = np.vstack([stance_now, plan.timing.contacts(times[:-1]) > 0.5])
            trunk = [plan.trunk(s) for s in times]
            p_ref = np.array([p for p, *_ in trunk])
            yaw_ref = np.array([yaw for _, yaw, *_ in trunk])
            v_ref = np.array([v for _, _, v, *_ in trunk])
            yaw_rate = np.array([w for *_, w, _ in trunk])
            # A foot in swing acts, once down, at its foothold.
            footholds = self.GetInputPort("footholds").Eval(context).reshape(NUM_LEGS, 3)
            swinging = ~stance_now
            r_CF[swinging] = (footholds[swinging] + self._foot_bottom) - p_WC
        else:
            contact = np.tile(stance_now, (c.horizon, 1))
            v_des = self.GetInputPort("v_WB_des").Eval(context)
            p_ref = p_des + np.outer(times - t, v_des)
            yaw_ref = np.zeros(c.horizon)
            v_ref = np.tile(v_des, (c.horizon, 1))
            yaw_rate = np.zeros(c.horizon)
        # The reference starts near the estimate; the CoM's offset from the
        # trunk origin held.
        ahead = p_des[:2] - lag - p_hat[:2]
        lag = lag + ahead - np.clip(ahead, -c.max_position_error, c.max_position_error)
        p_ref = p_ref - np.append(lag, 0.0) + (p_WC - p_hat)
        x_ref = np.zeros((c.horizon, STATE_SIZE))
        x_ref[:, 0:2] = self._rpy_d[:2]
        # The estimate's yaw wraps at ±π, the plan's does not.
        x_ref[:, 2] = rpy[2] + np.angle(np.exp(1j * (yaw_ref - rpy[2])))
        x_ref[:, 3:6] = p_ref
        x_ref[:, 8] = yaw_rate
        x_ref[:, 9:12] = v_ref
        x_ref[:, 12] = self._gravity
        x0 = np.concatenate([rpy, p_WC, omega_W, v_WC, [self._gravity]])
        return MpcProblem(x0=x0, x_ref=x_ref, contact=contact, r_CF=r_CF,
                          yaw=float(rpy[2]), w_ext=self.GetInputPort("w_ext_C").Eval(context)), lag

    def _update(self, context, discrete_state):
        state = context.get_discrete_state(self._state).value()
        problem, lag = self.problem(context, state[NUM_JOINTS + 1:NUM_JOINTS + 3])
        statics = (self.GetInputPort("leg_statics").Eval(context)
                   if self.HasInputPort("leg_statics") else None)
        solution = self._solver.solve(problem, statics)
        path = state[self._path]
        self._solve_times.append(self._solver.last_solve_time)
        if solution is None:
            F_C = state[:NUM_JOINTS].reshape(NUM_LEGS, 3).copy()
            F_C[~problem.contact[0]] = 0.0
            failures = state[NUM_JOINTS] + 1.0
            F = F_C.ravel()
        else:
            U, predicted = solution
            failures = state[NUM_JOINTS]
            path = predicted[:, 3:6].ravel()
            F = heading_forces(U[0], problem.yaw, self._R_WC).ravel()
        discrete_state.get_mutable_vector(self._state).SetFromVector(
            np.concatenate([F, [failures], lag, path]))
