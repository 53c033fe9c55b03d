"""Optimal foot-force distribution (paper Sec. III), with the fixes of docs/design.md.

    minimize    ½ Fᵀ Q F + bᵀ F                  (15)
    subject to  G F = W                           (16)
                Φ(F) ≤ 0                          (17): friction + bounds
                F = [f_1; ...; f_k]               (18), f_i = [f_o, f_t, f_n]

F are the ground reaction forces on the k stance feet (N), W the wrench the
feet must supply (N, N·m; rows force then moment about the reference point).

Two solvers share one problem statement:

* ``solve_reference``: Drake ``MathematicalProgram`` solved by Clarabel, the
  oracle for tests and the baseline for benchmarks;
* ``quad_drake.forces.network.solve_rnn``: the paper's recurrent neural
  network (22), the ``NeuralForceOptimizer`` system simulated alone to
  convergence.

Both raise ``NotResistibleError`` for a wrench no admissible F can balance
(the paper's "contact force feasibility"); neither returns a plausible-looking
F for it.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.solvers import ClarabelSolver, MathematicalProgram

# The paper's per-foot bounds (Sec. V), [f_o, f_t, f_n] in N. The −100 on f_n
# is implied away by the friction pyramid (f_n ≥ 0).
PAPER_F_MIN = np.array([-30.0, -30.0, -100.0])
PAPER_F_MAX = np.array([30.0, 30.0, 100.0])

FRICTION_MODELS = ("pyramid", "cone")
# The paper's pyramid has four facets; a finer polyhedron inscribed in the
# same cone has any even number from 4 up to this.
MAX_FACETS = 64


class NotResistibleError(ValueError):
    """No admissible foot forces balance the wrench."""


def pyramid_coefficient(mu) -> float:
    """μ_p = μ/√2: the pyramid inscribed in the friction cone (Sec. III)."""
    return float(mu) / np.sqrt(2.0)


def friction_pyramid(mu, num_feet, facets=4) -> np.ndarray:
    """S (Nk × 3k), block diagonal S_i: S_i f_i ≤ 0 keeps each foot's force
    in the N-facet polyhedron inscribed in the cone of μ (its edges on the
    cone): facet j, outward along φ_j = 2πj/N in the (f_o, f_t) plane, is
    cos φ_j f_o + sin φ_j f_t ≤ μ cos(π/N) f_n. N = 4 is the paper's
    pyramid, eq. (10): |f_o|, |f_t| ≤ μ/√2 f_n (eq. (11)), rows in its order."""
    if facets == 4:
        mu_p = pyramid_coefficient(mu)
        S_i = np.array([[1.0, 0.0, -mu_p], [-1.0, 0.0, -mu_p],
                        [0.0, 1.0, -mu_p], [0.0, -1.0, -mu_p]])
    else:
        phi = 2.0 * np.pi * np.arange(facets) / facets
        S_i = np.column_stack([np.cos(phi), np.sin(phi),
                               np.full(facets, -mu * np.cos(np.pi / facets))])
    return np.kron(np.eye(num_feet), S_i)


def check_facets(facets):
    """Raises ValueError unless ``facets`` is an even integer in [4, MAX_FACETS]."""
    if isinstance(facets, bool) or not isinstance(facets, (int, np.integer)) or not (
            4 <= facets <= MAX_FACETS and facets % 2 == 0):
        raise ValueError(f"friction_facets: must be an even integer in [4, {MAX_FACETS}], "
                         f"got {facets!r}")


class InequalityConstraints:
    """Φ(F) ≤ 0 of eq. (17): friction rows, then bound rows.

    Friction: the pyramid S F ≤ 0 (``facets`` rows per foot, 4 the paper's,
    eq. (11)), or the paper's cone Φ_i = √(f_o² + f_t²) − μ_p f_n (one row
    per foot, eq. (19)).
    Bounds (when given): F − f_max ≤ 0, then f_min − F ≤ 0 (3k rows each).
    f_n ≥ 0 is implied by either friction model and needs no row.
    """

    def __init__(self, num_feet, mu, f_min=None, f_max=None, friction="pyramid",
                 extra_rows=None, facets=4):
        self.num_feet = num_feet
        self.mu_p = pyramid_coefficient(mu)
        self.friction = friction
        self.facets = facets
        n = 3 * num_feet
        rows, offsets, feet = [], [], []
        if friction == "pyramid":
            rows.append(friction_pyramid(mu, num_feet, facets))
            offsets.append(np.zeros(facets * num_feet))
            feet.append(np.repeat(np.arange(num_feet), facets))
        self.num_cone_rows = num_feet if friction == "cone" else 0
        if f_max is not None:
            rows.append(np.eye(n))
            offsets.append(np.asarray(f_max, dtype=float))
            feet.append(np.repeat(np.arange(num_feet), 3))
        if f_min is not None:
            rows.append(-np.eye(n))
            offsets.append(-np.asarray(f_min, dtype=float))
            feet.append(np.repeat(np.arange(num_feet), 3))
        if extra_rows is not None:
            # More linear rows A_x F ≤ c_x, each of one foot (torque limits).
            A_x, c_x, foot_x = extra_rows
            rows.append(np.asarray(A_x, dtype=float))
            offsets.append(np.asarray(c_x, dtype=float))
            feet.append(np.asarray(foot_x, dtype=int))
        # Linear rows: A F - c ≤ 0.
        self.A = np.vstack(rows) if rows else np.zeros((0, n))
        self.c = np.concatenate(offsets) if offsets else np.zeros(0)
        cone_feet = np.arange(self.num_cone_rows)
        self.row_foot = np.concatenate([cone_feet] + feet).astype(int)
        self.num_rows = self.num_cone_rows + len(self.c)

    def cone_phi(self, F) -> np.ndarray:
        """The cone rows of Φ(F) (N), one per foot; empty for the pyramid."""
        if not self.num_cone_rows:
            return np.zeros(0)
        f = F.reshape(-1, 3)
        return np.hypot(f[:, 0], f[:, 1]) - self.mu_p * f[:, 2]

    def cone_gradient_times(self, F, mu_cone) -> np.ndarray:
        """Σ over cone rows of μ_row ∂Φ_row/∂F (3k)."""
        if not self.num_cone_rows:
            return np.zeros_like(F)
        f = F.reshape(-1, 3)
        rho = np.hypot(f[:, 0], f[:, 1])
        # The cone is not differentiable at zero shear; take the subgradient
        # whose tangential part is zero there.
        safe = np.where(rho > 0, rho, 1.0)
        grad = np.stack([np.where(rho > 0, f[:, 0] / safe, 0.0),
                         np.where(rho > 0, f[:, 1] / safe, 0.0),
                         np.full(len(f), -self.mu_p)], -1)
        return (grad * mu_cone[:, None]).ravel()

    def phi(self, F) -> np.ndarray:
        """Φ(F), one entry per row (N)."""
        return np.concatenate([self.cone_phi(F), self.A @ F - self.c])

    def gradient_times(self, F, mu) -> np.ndarray:
        """∇Φ(F) μ = Σ_rows μ_row ∂Φ_row/∂F (3k)."""
        m = self.num_cone_rows
        return self.cone_gradient_times(F, mu[:m]) + self.A.T @ mu[m:]


def _as_array(name, value, shape=None):
    array = np.asarray(value, dtype=float)
    if shape is not None and array.shape != shape:
        raise ValueError(f"{name}: expected shape {shape}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: must be finite")
    return array


@dataclass
class ForceDistributionProblem:
    """One instance of (15)–(18).

    G: (r × 3k) balance matrix (``grasp_matrix``); r = 6 for a full wrench.
    W: (r) wrench to supply (N, N·m).
    mu: Coulomb friction coefficient (> 0).
    Q: (3k × 3k) symmetric positive definite cost weight; None → identity.
    b: (3k) linear cost; None → zero.
    f_min, f_max: (3k) per-force bounds (N); None → unbounded.
    friction: "pyramid" (eq. (10)) or "cone" (the paper's Φ of eq. (19)).
    extra_rows: (A, c, foot) more linear rows A F ≤ c (A (m × 3k), c (m)),
      each of the foot ``foot`` (m), e.g. ``TorqueLimits.rows`` (``quad_drake.forces.torque_limits``); None → none.
    facets: the pyramid's facet count (``friction_pyramid``; 4 the paper's).
    """

    G: np.ndarray
    W: np.ndarray
    mu: float
    Q: np.ndarray | None = None
    b: np.ndarray | None = None
    f_min: np.ndarray | None = None
    f_max: np.ndarray | None = None
    friction: str = "pyramid"
    extra_rows: tuple | None = None
    facets: int = 4

    def __post_init__(self):
        G = np.asarray(self.G, dtype=float)
        if G.ndim != 2 or G.shape[1] % 3 or G.shape[1] == 0 or not 1 <= G.shape[0] <= 6:
            raise ValueError(f"G: expected shape (r ≤ 6, 3k), got {G.shape}")
        self.G = _as_array("G", G)
        r, n = G.shape
        self.W = _as_array("W", self.W, (r,))
        if not (np.isfinite(self.mu) and self.mu > 0):
            raise ValueError(f"mu: must be a finite number > 0, got {self.mu}")
        self.mu = float(self.mu)
        self.Q = np.eye(n) if self.Q is None else _as_array("Q", self.Q, (n, n))
        if not np.allclose(self.Q, self.Q.T, rtol=0, atol=1e-12 * np.abs(self.Q).max()):
            raise ValueError("Q: must be symmetric")
        if np.linalg.eigvalsh(self.Q).min() <= 0:
            raise ValueError("Q: must be positive definite (the paper's "
                             "diag[1, 0] is not; the default is the identity)")
        self.b = np.zeros(n) if self.b is None else _as_array("b", self.b, (n,))
        for name in ("f_min", "f_max"):
            value = getattr(self, name)
            if value is not None:
                setattr(self, name, _as_array(name, value, (n,)))
        if (self.f_min is not None and self.f_max is not None
                and np.any(self.f_min > self.f_max)):
            raise ValueError("f_min, f_max: f_min must not exceed f_max")
        if self.friction not in FRICTION_MODELS:
            raise ValueError(f"friction: expected one of {FRICTION_MODELS}, "
                             f"got {self.friction!r}")
        check_facets(self.facets)
        if self.extra_rows is not None:
            A_x, c_x, foot_x = self.extra_rows
            A_x = _as_array("extra_rows A", A_x)
            if A_x.ndim != 2 or A_x.shape[1] != n:
                raise ValueError(f"extra_rows A: expected shape (m, {n}), got {A_x.shape}")
            c_x = _as_array("extra_rows c", c_x, (len(A_x),))
            foot_x = np.asarray(foot_x, dtype=int)
            if foot_x.shape != (len(A_x),) or np.any((foot_x < 0) | (foot_x >= n // 3)):
                raise ValueError("extra_rows foot: one foot index per row")
            self.extra_rows = (A_x, c_x, foot_x)

    @property
    def num_feet(self) -> int:
        return self.G.shape[1] // 3

    def constraints(self) -> InequalityConstraints:
        return InequalityConstraints(self.num_feet, self.mu, self.f_min,
                                     self.f_max, self.friction, self.extra_rows, self.facets)

    def residuals(self, F):
        """(‖G F − W‖, max Φ(F)): equality residual and worst violation."""
        return (float(np.linalg.norm(self.G @ F - self.W)),
                float(np.max(self.constraints().phi(F), initial=-np.inf)))


def paper_problem(G, W, mu=0.6, **kwargs) -> ForceDistributionProblem:
    """A problem with the paper's per-foot bounds (Sec. V)."""
    k = np.shape(G)[1] // 3
    return ForceDistributionProblem(
        G=G, W=W, mu=mu, f_min=np.tile(PAPER_F_MIN, k),
        f_max=np.tile(PAPER_F_MAX, k), **kwargs)


def infeasibility_reason(problem: ForceDistributionProblem) -> str:
    """A cheap explanation of why no admissible F balances W."""
    G, W = problem.G, problem.W
    F_ls = np.linalg.lstsq(G, W, rcond=None)[0]
    gap = np.linalg.norm(G @ F_ls - W)
    if gap > 1e-9 * max(1.0, np.linalg.norm(W)):
        return (f"G F = W has no solution at all: W is not in the range of G "
                f"(rank {np.linalg.matrix_rank(G)} of {len(W)} rows; "
                f"least-squares residual {gap:.3g})")
    k = problem.num_feet
    # Every foot in one contact frame R (flat ground: the world's; a
    # plane): the net force's parts along its tangents and normal.
    R = G[:3, :3]
    if G.shape[0] == 6 and np.allclose(G[:3], np.tile(R, k)) and np.allclose(
            R.T @ R, np.eye(3)):
        fx, fy, fz = R.T @ W[:3]
        mu_p = pyramid_coefficient(problem.mu)
        if fz <= 0:
            return f"the wrench needs a net pull from the ground (f_n sum {fz:.3g} N ≤ 0)"
        if problem.f_max is not None and fz > problem.f_max[2::3].sum():
            return (f"too heavy for the bounds: needs {fz:.3g} N of normal force, "
                    f"the feet may give at most {problem.f_max[2::3].sum():.3g} N")
        if problem.friction == "cone":
            shear, most = np.hypot(fx, fy), mu_p * fz
        else:
            # The net force against the polyhedron's own facets (the same on
            # every foot, so the sum's limit is the feet's summed).
            S = friction_pyramid(problem.mu, 1, problem.facets)
            shear, most = float(np.max(S[:, :2] @ [fx, fy])), float(-S[0, 2] * fz)
        if shear > most:
            return (f"too much shear for μ = {problem.mu}: {shear:.3g} N of "
                    f"tangential force against at most {most:.3g} N "
                    f"({problem.friction}, {problem.facets} facets)")
    if problem.extra_rows is not None:
        return ("no force satisfies friction, bounds and the extra rows (the actuators' "
                "torque limits) together")
    return ("no force satisfies friction and bounds together (e.g. the moment "
            "puts the centre of pressure outside the support polygon)")


def add_admissible_set(prog, F, constraints: InequalityConstraints):
    """Adds Φ(F) ≤ 0 to the ``MathematicalProgram`` ``prog`` for its
    variables ``F`` (3k): the linear rows, and for the cone one Lorentz
    cone per foot. Returns the linear rows' binding (None without any)."""
    linear = None
    if len(constraints.c):
        linear = prog.AddLinearConstraint(
            constraints.A, np.full(len(constraints.c), -np.inf), constraints.c, F)
    if constraints.friction == "cone":
        # z = [μ_p f_n, f_o, f_t] in the Lorentz cone.
        A_cone = np.array([[0.0, 0.0, constraints.mu_p],
                           [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
        for i in range(constraints.num_feet):
            prog.AddLorentzConeConstraint(A_cone, np.zeros(3), F[3 * i:3 * i + 3])
    return linear


class ReferenceSolver:
    """Drake MathematicalProgram for a fixed problem structure (k, μ, Q, b,
    bounds, friction model), reused when only G and W change."""

    def __init__(self, template: ForceDistributionProblem):
        self._template = template
        n = 3 * template.num_feet
        prog = MathematicalProgram()
        self._F = prog.NewContinuousVariables(n, "F")
        self._cost = prog.AddQuadraticCost(template.Q, template.b, self._F,
                                           is_convex=True)
        self._equality = prog.AddLinearEqualityConstraint(
            template.G, template.W, self._F)
        self._linear = add_admissible_set(prog, self._F, template.constraints())
        self._prog = prog
        self._solver = ClarabelSolver()

    def solve(self, G=None, W=None, Q=None, extra_rows=None) -> np.ndarray:
        """The optimal F for (G, W) (the template's when omitted), with the
        cost weight Q instead of the template's when given, and the extra
        rows ``extra_rows`` (as many as the template's) in place of the
        template's."""
        template = self._template
        G = template.G if G is None else np.asarray(G, dtype=float)
        W = template.W if W is None else np.asarray(W, dtype=float)
        self._equality.evaluator().UpdateCoefficients(G, W)
        if Q is not None:
            self._cost.evaluator().UpdateCoefficients(Q, template.b)
        if extra_rows is not None:
            constraints = InequalityConstraints(
                template.num_feet, template.mu, template.f_min, template.f_max,
                template.friction, extra_rows, template.facets)
            self._linear.evaluator().UpdateCoefficients(
                constraints.A, np.full(len(constraints.c), -np.inf), constraints.c)
        result = self._solver.Solve(self._prog)
        if not result.is_success():
            problem = ForceDistributionProblem(
                G=G, W=W, mu=template.mu, Q=template.Q, b=template.b,
                f_min=template.f_min, f_max=template.f_max, friction=template.friction,
                extra_rows=template.extra_rows if extra_rows is None else extra_rows,
                facets=template.facets)
            raise NotResistibleError(
                f"not resistible ({result.get_solution_result()}): "
                f"{infeasibility_reason(problem)}")
        return result.GetSolution(self._F)


def solve_reference(problem: ForceDistributionProblem) -> np.ndarray:
    """The optimum of (15)–(18) by Clarabel (N, 3k); raises
    NotResistibleError when no admissible F exists."""
    return ReferenceSolver(problem).solve()


def is_resistible(problem: ForceDistributionProblem) -> bool:
    """Contact force feasibility: does any admissible F give G F = W?"""
    try:
        solve_reference(problem)
    except NotResistibleError:
        return False
    return True
