"""The recurrent neural network of eq. (22) as a Drake LeafSystem.

State x = [F (3k); μ (one per row of Φ); λ (r)], integrated with the plant:

    Ḟ = Λ (−2 (Q F + b) − ∇Φ(F) μ + Gᵀ λ)
    μ̇ = Λ (max(0, μ + Φ(F)) − μ)
    λ̇ = Λ (W − G F)

Departures from the printed (22), and why:

1. Preconditioned equality (``precondition=True``, the default): the
   multiplier integrates λ̇ = Λ P (W − G F) with P = (G Gᵀ)⁻¹ on the range
   of G (identity on its complement). The fixed point is unchanged; but the
   printed network's slowest mode decays at ≈ Λ σ_min(G)²/2, and for
   irregular foot layouts σ_min(G) ≈ 0.3–0.7 (short moment arms), a 4–20×
   slowdown. With P the equality's modes decay at Λ (the dynamics are those
   of the equality D G F = D W, D = P^½, in the multiplier D⁻¹λ). λ stays
   the multiplier of G F = W itself, so that it, and Gᵀλ in Ḟ, do not jump
   when P does, as when a foot joins or leaves the problem.
   ``precondition=False`` runs the printed form (compared in
   ``quad-drake bench force``).
2. With ``metric_rates`` (a scenario's ``horizontal_weight`` > 1) the
   force rates are taken in the metric Q⁻¹ of a block-diagonal Q:
   Ḟ = Λ Q⁻¹ (−2 (Q F + b) − ∇Φ(F) μ + Gᵀ λ) and P = (G Q⁻¹ Gᵀ)⁻¹, each
   row a of Φ scaled by |a| / (a Q⁻¹ aᵀ)^½. The fixed point is the same;
   the force entries keep the stiffness 2Λ of Q = I, the equality's modes
   their rate Λ and each row its loop gain, so that the integrators that
   step the paper's network step this one (the unscaled gradient of an
   anisotropic Q makes explicit Euler at 1.5 ms diverge). Even so a foot
   of small load weight beside feet at their bounds can make Euler at
   1.5 ms diverge at the closed-loop Λ; the metric network runs at
   METRIC_GAIN_SCALE Λ. Pyramid friction only. Without it, any Q runs (22)
   as printed.
3. The paper writes −2QF − b, the
gradient of its Lagrangian (19), whose cost is FᵀQF + bᵀF rather than (15)'s
½FᵀQF + bᵀF. We use −2(QF + b), twice the gradient of (15), so that the fixed
point is (15)'s optimum for every b (with multipliers μ/2, λ/2); for the
paper's b = 0 it is the printed equation. The parenthesis of the μ̇ line is
also placed where the projection needs it (the paper's max(0, (μ + Φ) − μ)
is a typo).

Λ (``gain``, 1/s) is the network's own gain, not the sliding gain of Sec. IV.
The ODE is stiff (eigenvalues up to ≈ 3 Λ, with large imaginary parts), so
explicit integrators need h Λ well below 1; see the README for the
integrator measurements behind the defaults.
"""

import dataclasses
from dataclasses import dataclass

import numba
import numpy as np
from pydrake.common.value import Value
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import ValueProducer

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.forces.distribution import (
    FRICTION_MODELS, PAPER_F_MAX, PAPER_F_MIN, ForceDistributionProblem, NotResistibleError,
    ReferenceSolver, check_facets, friction_pyramid)
from quad_drake.forces.torque_limits import STATICS_PER_LEG, TorqueLimits
from quad_drake.numerics import cholesky, cholesky_inverse
from quad_drake.robot.config import SHIPPED
from quad_drake.statics import grasp_matrix

# Λ_rnn (1/s) of the network as a solver (solve_rnn). (22)'s slowest modes
# decay at Λ (1 − c)/2, where c → 1 as an active friction or bound row nears
# the span of G's rows; on the tests'
# random problems 1e-4 needs up to 0.31 s · 1e3/Λ, so 5e3 gives 62 ms; the
# L-stable Radau integrator of solve_rnn makes the stiffness free.
DEFAULT_GAIN = 5000.0
CLOSED_LOOP_GAIN = 500.0
# The metric network's gain as a fraction of the one asked for: at the full
# gain a foot of load weight 0.04 beside three loaded ones at their bounds
# (joint PD falling on a 24° slope) makes explicit Euler at 1.5 ms diverge,
# at half it converges (a test). The price is slower force tracking
# (docs/design.md); at three quarters `crawl_slope` loses a foot at 16.5 s.
METRIC_GAIN_SCALE = 0.5
# ForceOptimizerConfig.horizontal_weight off level ground: on
# `crawl_slope_down` 1 slides from 10.5 s, 16 walks it (slip 1.4 mm; 4 and
# 16 both walked it at the metric network's full gain); 16 also halves
# `crawl_slope`'s slip (docs/results.md).
TERRAIN_HORIZONTAL_WEIGHT = 16.0


@dataclass
class ForceOptimizerConfig:
    """The closed-loop force distribution problem and its network."""

    # Network gain Λ_rnn (1/s). In closed loop the network tracks a slowly
    # moving optimum from a warm state: 500 keeps RMS |F_des − F_qp| near
    # 0.1 % and lets fixed-step RK3 at 0.5 ms integrate it (README).
    gain: float = CLOSED_LOOP_GAIN
    # Friction coefficient the optimizer assumes (belief; the ground's is 0.6).
    mu: float = 0.6
    # Friction model: "pyramid" (eq. (10)) or "cone" (the paper's Φ).
    friction: str = "pyramid"
    # The pyramid's facets: 4 is the paper's (|f_o|, |f_t| ≤ μ/√2 f_n); an
    # even N > 4 is the finer polyhedron inscribed in the same cone
    # (``friction_pyramid``). The cone is friction: cone.
    friction_facets: int = 4
    # Period (s) at which the network's problem (W, G and the stance feet)
    # is sampled and held; the network integrates continuously in between.
    # 0 samples it at every plant step.
    sample_period: float = 0.0
    # Apply the paper's per-foot bounds [-30, -30, -100] ≤ f ≤ [30, 30, 100] N.
    # Unset: on for the shipped robots (paper, a1, go1: every gain of theirs
    # was tuned with them), off for any other, whose actuators' torque rows
    # bound its forces (the paper's 100 N cannot hold a 56 kg B1;
    # ``for_robot``).
    paper_bounds: bool | None = None
    # Precondition the equality G F = W (see NeuralForceOptimizer); false
    # runs the printed eq. (22).
    precondition: bool = True
    # Time (s) over which a foot measured down after a late (or unplanned)
    # touchdown gains its load (``ContactLoad``).
    touchdown_ramp: float = 0.15
    # Keep the joint torques each foot's force needs within the actuators'
    # effort limits less ``torque_reserve`` (``quad_drake.forces.torque_limits``;
    # rows that cannot bind are left out, so none on the paper robot).
    torque_limits: bool = True
    # The fraction of each effort limit left to the motion feedback.
    torque_reserve: float = 0.2
    # The cost's weight on each foot force's horizontal (world) part
    # relative to its vertical part (``horizontal_cost``). 1 is the paper's
    # Q = I, whose optimum shares a slope's downhill pull about equally
    # among the feet, however lightly loaded (a light foot of the crawl
    # walking down 10° then sits on its pyramid); w > 1 draws every force
    # toward the vertical, so that each foot resists the pull in proportion
    # to its normal force. Unset: 1 where the believed ground is level
    # (the paper's problem, unchanged) or with friction: cone,
    # TERRAIN_HORIZONTAL_WEIGHT elsewhere. Above 1 with the pyramid only.
    horizontal_weight: float | None = None

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        w = self.horizontal_weight
        if w is not None and not (np.isfinite(w) and w >= 1.0):
            raise ValueError(f"horizontal_weight: must be a finite number >= 1, got {w}")
        if w is not None and w > 1.0 and self.friction != "pyramid":
            raise ValueError("horizontal_weight: above 1 only with friction: pyramid")
        for name in ("gain", "mu", "touchdown_ramp"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name}: must be a finite number > 0, got {value}")
        if not 0.0 <= self.torque_reserve < 1.0:
            raise ValueError(f"torque_reserve: must be in [0, 1), got {self.torque_reserve}")
        if not (np.isfinite(self.sample_period) and self.sample_period >= 0):
            raise ValueError(f"sample_period: must be >= 0, got {self.sample_period}")
        if self.friction not in FRICTION_MODELS:
            raise ValueError(f"friction: expected one of {', '.join(FRICTION_MODELS)}, "
                             f"got {self.friction!r}")
        check_facets(self.friction_facets)
        if self.friction == "cone" and self.friction_facets != 4:
            raise ValueError("friction_facets: the cone has none; set it only with "
                             "friction: pyramid")
        return self

    def load_ramp(self) -> float:
        """``ContactLoad``'s ramp time (s): ``touchdown_ramp``."""
        return self.touchdown_ramp

    def for_robot(self, description) -> "ForceOptimizerConfig":
        """This config with ``paper_bounds`` filled in for ``description``'s
        robot (on for a shipped robot, off for any other), checked."""
        if self.paper_bounds is not None:
            return self.validate()
        shipped = description.robot.model in {robot.model for robot in SHIPPED.values()}
        return dataclasses.replace(self, paper_bounds=shipped).validate()

    def problem_fields(self, num_feet=4) -> dict:
        """Keyword arguments of ForceDistributionProblem for this config
        (``for_robot``'s: unset bounds are the paper robot's)."""
        bounds = self.paper_bounds is not False
        return dict(
            mu=self.mu, friction=self.friction, facets=self.friction_facets,
            f_min=np.tile(PAPER_F_MIN, num_feet) if bounds else None,
            f_max=np.tile(PAPER_F_MAX, num_feet) if bounds else None)

    def cost_weight(self, R_WC=None, num_feet=4) -> np.ndarray | None:
        """The network's Q for feet in the believed contact frames ``R_WC``
        (k × 3 × 3; None: level ground, the world's), None for the paper's
        identity."""
        w = self.horizontal_weight
        if w is None:
            w = 1.0 if R_WC is None or self.friction != "pyramid" else TERRAIN_HORIZONTAL_WEIGHT
        if w == 1.0:
            return None
        return horizontal_cost(w, np.tile(np.eye(3), (num_feet, 1, 1))
                               if R_WC is None else R_WC)

    def torque_rows(self, nominal) -> TorqueLimits | None:
        """The torque-limit rows of the belief ``nominal`` that can bind
        under this config's bounds (None: none, or ``torque_limits`` off)."""
        if not self.torque_limits:
            return None
        f_max_norm = (np.linalg.norm(np.maximum(np.abs(PAPER_F_MIN), np.abs(PAPER_F_MAX)))
                      if self.paper_bounds is not False else np.inf)
        return TorqueLimits.of(nominal, self.torque_reserve, f_max_norm)


@dataclass
class ActiveProblem:
    """The network's problem for the current feet in stance."""

    # The multiplier's rate metric P = (G Gᵀ)⁻¹ (r × r), identity when
    # preconditioning is disabled.
    P: np.ndarray
    # 1 for the force entries (3k) and constraint rows (m) of stance feet.
    columns: np.ndarray
    rows: np.ndarray
    # The rate of each force entry (3k): its foot's load weight ℓ, 0 for a
    # foot out of the problem.
    rate: np.ndarray
    # The linear part of (22): [Ḟ; μ + Φ(F); λ̇] = M x + offset, with the
    # wrench rows of offset filled per W (state size square, state size).
    M: np.ndarray
    offset: np.ndarray
    # Every linear row of Φ for the current sample: A F ≤ c (the torque
    # rows filled in).
    A: np.ndarray
    c: np.ndarray


def equality_preconditioner(G, rtol=1e-9) -> np.ndarray:
    """D = (G Gᵀ)^(-1/2) on the range of G, identity on its complement, so
    that D G has unit singular values and rank-deficient G keeps W's
    unreachable part (which then keeps the network from converging)."""
    U, sigma, _ = np.linalg.svd(G, full_matrices=True)
    # σ is sorted in decreasing order: the range is spanned by the first k.
    k = np.count_nonzero(sigma > rtol * sigma[0]) if len(sigma) else 0
    scale = np.ones(len(U))
    scale[:k] = 1.0 / sigma[:k]
    return (U * scale) @ U.T


def equality_metric_reference(G, rtol=1e-9) -> np.ndarray:
    """P = D D of ``equality_preconditioner``: (G Gᵀ)⁻¹ on the range of G,
    identity on its complement."""
    D = equality_preconditioner(G, rtol)
    return D @ D


def horizontal_cost(horizontal_weight, R_WC) -> np.ndarray:
    """Q (3k × 3k, k = len(R_WC)): block diagonal, each foot's block
    R_iᵀ diag(1, 1, 1/w) R_i, so that ½ Fᵀ Q F = ½ Σ (|φ_i,h|² + φ_i,z²/w)
    with φ_i = R_i f_i the foot's force in the world and w the
    ``horizontal_weight``: w > 1 draws each force toward the vertical."""
    R_WC = np.asarray(R_WC, dtype=float)
    D = np.diag([1.0, 1.0, 1.0 / float(horizontal_weight)])
    Q = np.zeros((3 * len(R_WC), 3 * len(R_WC)))
    for i, R in enumerate(R_WC):
        Q[3 * i:3 * i + 3, 3 * i:3 * i + 3] = R.T @ D @ R
    return Q


def equality_metric(G, rtol=1e-9) -> np.ndarray:
    """``equality_metric_reference``, by a compiled Cholesky inverse of
    G Gᵀ when that is certainly of full rank by the reference's test (the
    usual case: three or more feet), else by the reference's SVD."""
    P = _inverse_if_well_conditioned(G @ G.T, rtol)
    return equality_metric_reference(G, rtol) if P is None else P


@numba.njit(cache=True)
def _inverse_if_well_conditioned(S, rtol):
    """S⁻¹ of a symmetric S = G Gᵀ by Cholesky, or None unless
    λ_min/λ_max > (1e3 rtol)² for certain, i.e. every singular value of G
    above 1e3 rtol σ_max: λ_max ≤ trace S and λ_min ≥ 1/‖S⁻¹‖_F."""
    L = cholesky(S)
    if L is None:
        return None
    P = cholesky_inverse(L)
    if not 1.0 / (np.sqrt(np.sum(P * P)) * np.trace(S)) > (1e3 * rtol) ** 2:
        return None
    return P


class NeuralForceOptimizer(WitnessFreeLeafSystem):
    """Tracks the optimum of (15)–(18) as W and G change, eq. (22).

    The problem structure (number of feet k, μ, Q, b, bounds, friction
    model) is fixed at construction; W, G and which feet are in stance are
    inputs. A foot out of stance leaves the problem: its force decays to zero
    at rate 2Λ, its rows' multipliers decay at rate Λ, and at touchdown the
    network's own dynamics bring it back.

    Input ports:
      W: (r) wrench the feet must supply (N, N·m).
      G: (r·3k) balance matrix, row-major (``grasp_matrix``).
      load: (k) each foot's load weight ℓ in [0, 1]: 0 for a swing foot,
        1 in stance. A foot with ℓ > 0 is in the problem, its cost weighted
        by 1/ℓ (with Q = I the optimum minimizes Σ |f_i|²/ℓ_i), so that a
        ramp of ℓ moves the load on or off a foot without a step; the rate
        of its F is scaled by ℓ, which keeps the stiffness that of Q.
    Output ports:
      F_des: (3k) the network's foot forces, [f_o, f_t, f_n] per foot (N),
        clipped into the admissible set (0 ≤ f_n, the friction model, the
        bounds) so that no transient of the network commands an
        inadmissible force; at the fixed point the clip is inactive.
        Zero for a foot out of the problem (its state F decays at 2Λ).
        Depends on the state and the load.

    With ``torque_limits`` (``TorqueLimits``) the problem also keeps each
    stance foot's joint torques within the limits, rows rebuilt from the
    input port ``leg_statics`` (48, ``LegStatics``, held with W and G); the
    clip of F_des then also scales each foot's force back into its rows
    (the rows hold at f = 0 whenever the leg's own weight is within its
    limits), and F_des also depends on G and leg_statics.
    """

    def __init__(self, num_feet=4, mu=0.6, Q=None, b=None, f_min=None,
                 f_max=None, friction="pyramid", gain=DEFAULT_GAIN,
                 num_wrench_rows=6, precondition=True, torque_limits=None, facets=4,
                 metric_rates=False):
        super().__init__()
        n, r = 3 * num_feet, num_wrench_rows
        self._torque_limits = torque_limits
        feet = np.arange(num_feet)
        # The torque rows' places, filled per sample (_calc_active_problem).
        extra_rows = None if torque_limits is None else torque_limits.rows(
            np.zeros(STATICS_PER_LEG * num_feet), feet)
        # Validates every field the same way as the reference problem does.
        template = ForceDistributionProblem(
            G=np.zeros((r, n)), W=np.zeros(r), mu=mu, Q=Q, b=b,
            f_min=f_min, f_max=f_max, friction=friction, extra_rows=extra_rows,
            facets=facets)
        if not (np.isfinite(gain) and gain > 0):
            raise ValueError(f"gain: must be a finite number > 0, got {gain}")
        self._Q, self._b = template.Q, template.b
        self._constraints = template.constraints()
        # Q⁻¹ and its Cholesky factor, the rates' metric (module docstring,
        # 2.); None for the printed rates.
        self._H = self._H_root = None
        # Φ's linear rows as the network integrates them: in the metric,
        # each scaled to keep its printed stiffness (``_metric_rows``).
        self._A, self._c = self._constraints.A, self._constraints.c
        if metric_rates:
            blocks = np.kron(np.eye(num_feet), np.ones((3, 3)))
            if np.any(self._Q[blocks == 0] != 0):
                raise ValueError("metric_rates: Q must be block diagonal, one 3 × 3 block "
                                 "per foot")
            if friction != "pyramid":
                raise ValueError("metric_rates: only with friction: pyramid")
            self._H = np.linalg.inv(self._Q)
            self._H = 0.5 * (self._H + self._H.T)
            self._H_root = np.linalg.cholesky(self._H)
            self._HQ = self._H @ self._Q
            self._A, self._c = self._metric_rows(self._A, self._c)
        self._gain = float(gain) * (METRIC_GAIN_SCALE if metric_rates else 1.0)
        self._precondition = bool(precondition)
        self._n, self._m, self._r = n, self._constraints.num_rows, r
        # The torque rows are the last m_τ of Φ.
        self._num_torque_rows = 0 if extra_rows is None else len(extra_rows[1])
        # Per-foot limits of the clip of F_des: [f_o, f_t, f_n] bounds.
        self._mu_p = self._constraints.mu_p
        self._facet_rows = friction_pyramid(mu, 1, facets)
        # The tangents' box clip: the pyramid's μ_p, or for a finer
        # polyhedron the cone's μ, which bounds it (the clip is then the
        # bounds' alone; the polyhedron's own scaling comes first).
        self._box_mu = self._mu_p if facets == 4 else float(mu)
        self._f_lo = (np.full((num_feet, 3), -np.inf) if template.f_min is None
                      else template.f_min.reshape(num_feet, 3))
        self._f_hi = (np.full((num_feet, 3), np.inf) if template.f_max is None
                      else template.f_max.reshape(num_feet, 3))
        # Contact pattern -> _contact_structure's result.
        self._structures = {}

        self.DeclareContinuousState(n + self._m + r)
        self.W_input = self.DeclareVectorInputPort("W", r)
        self.G_input = self.DeclareVectorInputPort("G", r * n)
        self.load_input = self.DeclareVectorInputPort("load", num_feet)
        self.leg_statics_input = None
        problem_inputs = {self.G_input.ticket(), self.load_input.ticket()}
        if torque_limits is not None:
            self.leg_statics_input = self.DeclareVectorInputPort(
                "leg_statics", STATICS_PER_LEG * num_feet)
            problem_inputs.add(self.leg_statics_input.ticket())
        # What changes with the inputs only, not with the state the
        # integrator varies: see ActiveProblem.
        self._active_problem = self.DeclareCacheEntry(
            "active_problem",
            ValueProducer(
                allocate=Value(ActiveProblem(
                    P=np.eye(r), columns=np.zeros(n),
                    rows=np.zeros(self._m), rate=np.zeros(n),
                    M=np.zeros((n + self._m + r, n + self._m + r)),
                    offset=np.zeros(n + self._m + r), A=self._constraints.A,
                    c=self._constraints.c)).Clone,
                calc=self._calc_active_problem),
            problem_inputs)
        # ActiveProblem.offset with P W in its λ rows.
        self._offset = self.DeclareCacheEntry(
            "offset",
            ValueProducer(allocate=Value(np.zeros(n + self._m + r)).Clone,
                          calc=self._calc_offset),
            problem_inputs | {self.W_input.ticket()})
        # F_des reads the load only to zero the feet out of the problem (in a
        # diagram a held sample, ContactLoad's, so no algebraic loop), and
        # with torque rows the rows.
        self.F_des_output = self.DeclareVectorOutputPort(
            "F_des", n, self._calc_F_des,
            prerequisites_of_calc={self.xc_ticket(), self.load_input.ticket()}
            | (problem_inputs if torque_limits is not None else set()))

    @classmethod
    def from_config(cls, config: ForceOptimizerConfig, num_feet=4, torque_limits=None,
                    R_WC=None):
        """The closed-loop network of a scenario (``torque_limits``:
        ``config.torque_rows`` of its belief; ``R_WC``: the feet's believed
        contact frames, None for the world's)."""
        Q = config.cost_weight(R_WC, num_feet)
        return cls(num_feet=num_feet, gain=config.gain, Q=Q, metric_rates=Q is not None,
                   precondition=config.precondition, torque_limits=torque_limits,
                   **config.problem_fields(num_feet))

    @classmethod
    def for_problem(cls, problem: ForceDistributionProblem, gain=DEFAULT_GAIN,
                    precondition=True):
        """A network with the structure of ``problem``."""
        return cls(num_feet=problem.num_feet, mu=problem.mu, Q=problem.Q,
                   b=problem.b, f_min=problem.f_min, f_max=problem.f_max,
                   friction=problem.friction, gain=gain, facets=problem.facets,
                   num_wrench_rows=problem.G.shape[0], precondition=precondition)

    def network_forces(self, context) -> np.ndarray:
        """The network's state F (3k, N), before F_des's clip: what the
        network alone converges to (``solve_rnn``)."""
        return context.get_continuous_state_vector().CopyToVector()[:self._n]

    def _calc_F_des(self, context, output):
        x = context.get_continuous_state_vector().CopyToVector()
        load = self.load_input.Eval(context)
        constraints = self._constraints
        A, c = constraints.A, constraints.c
        if self._torque_limits is not None:
            p = self._active_problem.Eval(context)
            A, c = p.A, p.c
        F_des = np.empty(self._n)
        # The common case, already admissible, is one compiled call.
        if not (constraints.friction == "pyramid" and masked_if_admissible(
                x, self._n, A, c, load, F_des)):
            F_des = self._admissible(x[:self._n], A, c) * np.repeat(load > 0, 3)
        output.SetFromVector(F_des)

    def _admissible(self, F, A, c) -> np.ndarray:
        """F clipped per foot: f_n into [max(0, f_min), f_max], then each
        tangent into the bounds and the friction limit μ_p f_n (the pyramid;
        the cone scales the tangential force to its radius first), then
        with torque rows (the last of A F ≤ c) each foot's force scaled
        toward zero until its rows hold."""
        f = F.reshape(-1, 3).copy()
        f[:, 2] = np.clip(f[:, 2], np.maximum(self._f_lo[:, 2], 0.0), self._f_hi[:, 2])
        limit = self._box_mu * f[:, 2]
        if self._constraints.friction == "cone":
            shear = np.hypot(f[:, 0], f[:, 1])
            f[:, :2] *= (np.minimum(1.0, limit / np.maximum(shear, 1e-300)))[:, None]
        elif self._constraints.facets != 4:
            # Scaled toward the normal into the finer polyhedron (symmetric
            # about both tangents, so the bounds' clip below keeps it in).
            S = self._facet_rows
            reach = np.max(f[:, :2] @ S[:, :2].T, axis=1)
            most = -S[0, 2] * f[:, 2]
            f[:, :2] *= (np.minimum(1.0, most / np.maximum(reach, 1e-300)))[:, None]
        f[:, :2] = np.clip(f[:, :2], np.maximum(self._f_lo[:, :2], -limit[:, None]),
                           np.minimum(self._f_hi[:, :2], limit[:, None]))
        m_tau = self._num_torque_rows
        if m_tau:
            # Along the segment from 0 (inside every row whose offset is
            # ≥ 0) the rows hold up to s = c / (a·f) for each row a·f > c.
            rows = slice(len(c) - m_tau, len(c))
            feet = self._constraints.row_foot[self._constraints.num_cone_rows:][rows]
            a_f = np.einsum("ij,ij->i", A[rows].reshape(m_tau, -1, 3)[np.arange(m_tau), feet],
                            f[feet])
            over = (a_f > c[rows]) & (c[rows] >= 0.0)
            scale = np.ones(len(f))
            np.minimum.at(scale, feet[over], c[rows][over] / a_f[over])
            f *= scale[:, None]
        return f.ravel()

    def _metric_rows(self, A, c):
        """The rows A F ≤ c, each scaled by |a| / |a|_H: the same set, and in
        the metric H = Q⁻¹ each row's multiplier sees the loop gain
        Λ a H aᵀ = Λ |a|² of the printed network (unscaled, a row along
        the normal would be up to w times stiffer, and explicit Euler at
        1.5 ms oscillates on an active friction row)."""
        norm = np.einsum("ij,ij->i", A, A)
        metric = np.einsum("ij,ij->i", A @ self._H, A)
        scale = np.sqrt(np.divide(norm, metric, out=np.ones_like(norm), where=metric > 0))
        return A * scale[:, None], c * scale

    def _contact_structure(self, active):
        """The parts of ActiveProblem fixed by which feet are in stance: the
        stance masks, M without its G blocks, and the offset without W.
        Memoized per contact pattern (at most 2^k), as they depend on
        nothing else."""
        key = active.tobytes()
        if key not in self._structures:
            n, m, r = self._n, self._m, self._r
            constraints = self._constraints
            k = constraints.num_cone_rows
            columns = np.repeat(active, 3)
            rows = active[constraints.row_foot]
            # Every linear part of (22) as one matrix: stance entries of Ḟ
            # are −2QF − Aᵀ(rows∘μ) + Gᵀλ, swing entries −2F; the μ rows
            # hold the linear part of μ + Φ(F); the λ rows −P G F (the G
            # blocks are filled per G in _calc_active_problem).
            M = np.zeros((n + m + r, n + m + r))
            A_T, b = self._A.T, self._b
            if self._H is None:
                M[:n, :n] = -2.0 * (columns[:, None] * self._Q + np.diag(1.0 - columns))
            else:
                M[:n, :n] = -2.0 * (columns[:, None] * self._HQ + np.diag(1.0 - columns))
                A_T, b = self._H @ A_T, self._H @ b
            M[:n, n + k:n + m] = -columns[:, None] * A_T * rows[k:]
            M[n + k:n + m, :n] = self._A
            M[n:n + m, n:n + m] = np.eye(m)
            offset = np.concatenate([-2.0 * columns * b, np.zeros(k), -self._c, np.zeros(r)])
            self._structures[key] = (columns, rows, M, offset)
        return self._structures[key]

    def _calc_active_problem(self, context, abstract_value):
        n, m, r = self._n, self._m, self._r
        # (ndarray methods: numpy's function wrappers cost µs per call here.)
        load = self.load_input.Eval(context).clip(0.0, 1.0)
        columns, rows, M, offset = self._contact_structure((load > 0).astype(float))
        G = self.G_input.Eval(context).reshape(r, n) * columns
        H = self._H
        P = (np.eye(r) if not self._precondition else equality_metric(G) if H is None
             else equality_metric(G @ self._H_root))
        M = M.copy()
        rate = columns
        A, c = self._A, self._c
        m_tau = self._num_torque_rows
        if m_tau:
            # The torque rows of this sample in their places (see _contact_structure).
            A_tau, c_tau, _ = self._torque_limits.rows(
                self.leg_statics_input.Eval(context), np.arange(n // 3))
            if H is not None:
                A_tau, c_tau = self._metric_rows(A_tau, c_tau)
            A, c = A.copy(), c.copy()
            A[-m_tau:], c[-m_tau:] = A_tau, c_tau
            A_tau_T = A_tau.T if H is None else H @ A_tau.T
            M[:n, n + m - m_tau:n + m] = -columns[:, None] * A_tau_T * rows[m - m_tau:]
            M[n + m - m_tau:n + m, :n] = A_tau
            offset = offset.copy()
            offset[n + m - m_tau:n + m] = -c_tau
        if ((load > 0) & (load < 1)).any():
            # Weighted cost ½ Fᵀ S^-½ Q S^-½ F (Σ |f_i|²/ℓ_i for Q = I), its
            # gradient flow's rate scaled by S = diag(ℓ): the stiffness stays
            # that of Q (S^½ Q S^-½ is similar to Q).
            # (In the metric Q⁻¹ the first block stays −2 I: Q is block
            # diagonal, so S commutes with it.)
            rate = columns * np.repeat(load, 3)
            root = np.sqrt(np.where(rate > 0, rate, 1.0))
            if H is None:
                M[:n, :n] = -2.0 * (columns[:, None] * (root[:, None] * self._Q / root[None, :])
                                    + np.diag(1.0 - columns))
            M[:n, n:n + m] *= rate[:, None] / np.where(columns > 0, columns, 1.0)[:, None]
            offset = offset.copy()
            offset[:n] = -2.0 * rate * (self._b if H is None else H @ self._b)
        M[:n, n + m:] = rate[:, None] * (G.T if H is None else H @ G.T)
        M[n + m:, :n] = -P @ G
        abstract_value.set_value(ActiveProblem(
            P=P, columns=columns, rows=rows, rate=rate, M=M, offset=offset, A=A, c=c))

    def _calc_offset(self, context, abstract_value):
        p = self._active_problem.Eval(context)
        offset = p.offset.copy()
        offset[self._n + self._m:] = p.P @ self.W_input.Eval(context)
        abstract_value.set_value(offset)

    def DoCalcTimeDerivatives(self, context, derivatives):
        x = context.get_continuous_state_vector().CopyToVector()
        n = self._n
        p = self._active_problem.Eval(context)
        k = self._constraints.num_cone_rows
        if not k:
            derivatives.get_mutable_vector().SetFromVector(network_rates(
                p.M, x, self._offset.Eval(context), p.rows, n, self._gain))
            return
        y = p.M @ x + self._offset.Eval(context)
        F, mu_cone = x[:n], x[n:n + k]
        y[n:n + k] += self._constraints.cone_phi(F)
        y[:n] -= p.rate * self._constraints.cone_gradient_times(F, p.rows[:k] * mu_cone)
        derivatives.get_mutable_vector().SetFromVector(
            _rates_from_linear_part(y, x, p.rows, n, self._gain))


def _rates_from_linear_part(y, x, rows, n, gain):
    """(22)'s rates from y = [Ḟ/Λ; μ + Φ(F); λ̇/Λ]: μ̇ = max(0, μ + Φ(F)) − μ
    for stance rows, −μ for swing rows (``rows`` 0)."""
    m = len(rows)
    y[n:n + m] = rows * np.maximum(0.0, y[n:n + m]) - x[n:n + m]
    return gain * y


def network_rates_reference(M, x, offset, rows, n, gain):
    """The numpy statement of ``network_rates``."""
    return _rates_from_linear_part(M @ x + offset, x, rows, n, gain)


@numba.njit(cache=True)
def network_rates(M, x, offset, rows, n, gain):
    """The state derivatives of (22) with pyramid friction (linear Φ):
    Λ (M x + offset) with the μ rows projected; compiled."""
    y = np.empty(len(x))
    for i in range(len(x)):
        acc = offset[i]
        for j in range(len(x)):
            acc += M[i, j] * x[j]
        y[i] = acc
    for i in range(len(rows)):
        y[n + i] = rows[i] * max(0.0, y[n + i]) - x[n + i]
    for i in range(len(x)):
        y[i] *= gain
    return y


def masked_if_admissible_reference(x, n, A, c, load, out):
    """The numpy statement of ``masked_if_admissible``."""
    F = x[:n]
    if not (np.all(A @ F <= c) and np.all(F[2::3] >= 0)):
        return False
    out[:] = F * np.repeat(load > 0, 3)
    return True


@numba.njit(cache=True)
def masked_if_admissible(x, n, A, c, load, out):
    """If the network's F = x[:n] is admissible (A F ≤ c, every f_n ≥ 0),
    writes F with the feet of zero load zeroed into ``out`` and returns
    True; else returns False and leaves ``out``; compiled."""
    for i in range(len(c)):
        acc = 0.0
        for j in range(n):
            acc += A[i, j] * x[j]
        if not acc <= c[i]:
            return False
    for foot in range(n // 3):
        if not x[3 * foot + 2] >= 0.0:
            return False
    for foot in range(n // 3):
        for i in range(3):
            out[3 * foot + i] = x[3 * foot + i] if load[foot] > 0.0 else 0.0
    return True


def default_simulator_config(max_step_size=1e-3) -> SimulatorConfig:
    """The integrator for the network alone: 3rd-order, L-stable Radau IIA
    at fixed steps, so the stiffness of a large Λ costs nothing and the
    fixed point is exact."""
    return SimulatorConfig(integration_scheme="radau3",
                           max_step_size=max_step_size,
                           use_error_control=False)


def network_simulator(problem: ForceDistributionProblem, gain=DEFAULT_GAIN,
                      precondition=True, simulator_config=None):
    """(Simulator, network): the network of ``problem`` alone from a cold
    start (F, μ, λ = 0), its inputs fixed to the problem's W and G with every
    foot in stance (re-fix them on ``simulator.get_mutable_context()``)."""
    network = NeuralForceOptimizer.for_problem(problem, gain, precondition)
    simulator = Simulator(network)
    context = simulator.get_mutable_context()
    network.W_input.FixValue(context, problem.W)
    network.G_input.FixValue(context, problem.G.ravel())
    network.load_input.FixValue(context, np.ones(problem.num_feet))
    ApplySimulatorConfig(simulator_config or default_simulator_config(), simulator)
    return simulator, network


def solve_rnn(problem: ForceDistributionProblem, gain=DEFAULT_GAIN,
              duration=0.1, tolerance=1e-6, simulator_config=None,
              precondition=True) -> np.ndarray:
    """Runs the network (22) for ``problem`` from a cold start (F, μ, λ = 0)
    for ``duration`` s of network time and returns F (N, 3k).

    Raises NotResistibleError when the network has not converged, i.e. when
    the equality residual ‖G F − W‖ or the worst constraint violation max Φ
    is above ``tolerance`` · max(1, ‖W‖): the infeasible case, where λ grows
    without bound and no F is an answer.
    """
    simulator, network = network_simulator(problem, gain, precondition,
                                           simulator_config)
    simulator.AdvanceTo(duration)
    F = network.network_forces(simulator.get_context())
    equality, violation = problem.residuals(F)
    scale = max(1.0, float(np.linalg.norm(problem.W)))
    if equality > tolerance * scale or violation > tolerance * scale:
        raise NotResistibleError(
            f"not resistible: the network did not converge in {duration} s "
            f"(‖G F − W‖ = {equality:.3g}, max Φ(F) = {violation:.3g})")
    return F


def weighted_cost(Q, load) -> np.ndarray:
    """S^-½ Q S^-½, S = diag(ℓ) per force entry: the cost weight of the feet
    in the problem (``load`` (k) > 0) that the network's optimum minimizes."""
    root = np.sqrt(np.repeat(np.asarray(load, dtype=float), 3))
    return Q / root[:, None] / root[None, :]


def reference_forces(config: ForceOptimizerConfig, W, p_CF, load, torque_limits=None,
                     leg_statics=None, R_WC=None) -> np.ndarray:
    """``solve_reference`` for each sample of a log (n × 12, N): the QP of
    the network's problem for the same W (n × 6), foot points p_CF (n × 12)
    and load weights (n × 4; the feet with weight > 0, their cost weighted
    as the network's), with ``torque_limits``' rows from the sampled
    ``leg_statics`` (n × 48) when given, in the feet's contact frames
    ``R_WC`` (4 × 3 × 3; None: the world's). Rows with no foot in stance, or a
    wrench the stance feet cannot resist, are NaN."""
    F_qp = np.full((len(W), 12), np.nan)
    solvers = {}
    for i, (W_i, p_i, l_i) in enumerate(zip(W, p_CF, load)):
        feet = np.flatnonzero(l_i > 0)
        if not len(feet):
            continue
        G = grasp_matrix(p_i.reshape(4, 3)[feet], None if R_WC is None else R_WC[feet])
        k = len(feet)
        extra_rows = (None if torque_limits is None
                      else torque_limits.rows(leg_statics[i], feet))
        # The torque rows' count depends on which feet, not only how many.
        key = k if torque_limits is None else tuple(feet)
        Q = config.cost_weight(None if R_WC is None else R_WC[feet], k)
        if key not in solvers:
            solvers[key] = ReferenceSolver(ForceDistributionProblem(
                G=G, W=W_i, extra_rows=extra_rows, Q=Q, **config.problem_fields(k)))
        try:
            F = solvers[key].solve(G, W_i, weighted_cost(np.eye(3 * k) if Q is None else Q,
                                                         l_i[feet]), extra_rows)
        except NotResistibleError:
            continue
        F_qp[i].reshape(4, 3)[feet] = F.reshape(-1, 3)
    return F_qp
