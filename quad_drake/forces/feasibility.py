"""The wrench the feet can supply: contact force feasibility in closed loop.

With fewer than three feet in stance, or a push larger than friction and the
force bounds allow (e.g. 150 N against the paper's 30 N shear bound per
foot), no admissible F balances the desired wrench W. The network (22) would
then never reach a fixed point: λ̇ = Λ (W − G F) stays nonzero and λ, with
F_des, grows without bound. ``ResistibleWrench`` sits between the sampled
problem and the network and hands it W when W is resistible, and otherwise
the closest wrench the stance feet can supply, W' = G F_ls with

    F_ls = argmin ½ ‖G F − W‖² + ½ δ ‖F‖²   subject to Φ(F) ≤ 0,

so that the network converges to the least-squares-closest admissible force
and flags the sample (``feasible`` = 0).
"""

import numba
import numpy as np
from pydrake.common.value import Value
from pydrake.solvers import ClarabelSolver, MathematicalProgram
from pydrake.systems.framework import ValueProducer

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.forces.distribution import (
    ForceDistributionProblem, InequalityConstraints, NotResistibleError, ReferenceSolver,
    infeasibility_reason)
from quad_drake.forces.torque_limits import STATICS_PER_LEG
from quad_drake.numerics import cholesky, cholesky_solve

# δ of the least-squares problem: a tie-break among equally close forces
# (N⁻¹ scale: it moves the closest wrench by ~1e-6 of |F|).
_REGULARIZATION = 1e-6


class ClosestResistible:
    """F_ls of the module docstring for a fixed number of feet, the
    program reused when G, W and the torque rows change."""

    def __init__(self, template: ForceDistributionProblem):
        n = 3 * template.num_feet
        prog = MathematicalProgram()
        self._F = prog.NewContinuousVariables(n, "F")
        self._cost = prog.AddQuadraticCost(np.eye(n), np.zeros(n), self._F,
                                           is_convex=True)
        constraints = template.constraints()
        self._linear = prog.AddLinearConstraint(
            constraints.A, np.full(len(constraints.c), -np.inf), constraints.c, self._F)
        self._prog = prog
        self._solver = ClarabelSolver()
        self._n = n

    def solve(self, G, W, A=None, c=None) -> np.ndarray:
        """F_ls for (G, W), with the linear rows A F ≤ c in place of the
        template's when given."""
        self._cost.evaluator().UpdateCoefficients(
            G.T @ G + _REGULARIZATION * np.eye(self._n), -G.T @ W)
        if A is not None:
            self._linear.evaluator().UpdateCoefficients(A, np.full(len(c), -np.inf), c)
        result = self._solver.Solve(self._prog)
        if not result.is_success():
            raise RuntimeError(f"closest resistible wrench: {result.get_solution_result()}")
        return result.GetSolution(self._F)


class ResistibleWrench(WitnessFreeLeafSystem):
    """W, or the closest wrench the stance feet can supply.

    Only the pyramid friction model is supported (the cone's Φ is not linear).

    Input ports:
      W: (6) the desired wrench (N, N·m), e.g. sampled ``DesiredWrench.W``.
      G: (6·3k) its balance matrix for all k feet, row-major.
      load: (k) each foot's load weight in [0, 1]; a foot with load > 0 is
        in stance (``NeuralForceOptimizer``).
      leg_statics: (48) with ``torque_limits`` only: the data of the
        torque-limit rows (``LegStatics``), which join friction and bounds.
    Output ports:
      W: (6) W if resistible by the stance feet, else G F_ls (N, N·m).
      feasible: (1) 1 if W was resistible, 0 if replaced.
    """

    def __init__(self, num_feet=4, mu=0.6, f_min=None, f_max=None, friction="pyramid",
                 torque_limits=None, facets=4):
        super().__init__()
        if friction != "pyramid":
            raise ValueError("ResistibleWrench: only the pyramid friction model")
        self._k = num_feet
        self._torque_limits = torque_limits
        self._fields = dict(mu=mu, friction=friction, facets=facets)
        # The same bounds on every foot (as ForceOptimizerConfig gives), so
        # that one program serves any k stance feet.
        self._bounds = []
        for bound in (f_min, f_max):
            per_foot = None if bound is None else np.asarray(bound, float).reshape(num_feet, 3)
            if per_foot is not None and not np.all(per_foot == per_foot[0]):
                raise ValueError("ResistibleWrench: the bounds must be the same on every foot")
            self._bounds.append(None if per_foot is None else per_foot[0])
        # Stance feet (their count without torque rows, which differ per
        # leg) -> (template, its constraints, ReferenceSolver, ClosestResistible).
        self._solvers = {}
        self.W_input = self.DeclareVectorInputPort("W", 6)
        self.G_input = self.DeclareVectorInputPort("G", 18 * num_feet)
        self.load_input = self.DeclareVectorInputPort("load", num_feet)
        self.leg_statics_input = None if torque_limits is None else self.DeclareVectorInputPort(
            "leg_statics", STATICS_PER_LEG * num_feet)
        # [W' (6); feasible]: the inputs are sampled and held, so this is
        # computed once per sample.
        self._result = self.DeclareCacheEntry(
            "result", ValueProducer(allocate=Value(np.zeros(7)).Clone,
                                    calc=self._calc_result),
            {self.all_input_ports_ticket()})
        self.W_output = self.DeclareVectorOutputPort(
            "W", 6, lambda context, output: output.SetFromVector(
                self._result.Eval(context)[:6]),
            prerequisites_of_calc={self._result.ticket()})
        self.feasible_output = self.DeclareVectorOutputPort(
            "feasible", 1, lambda context, output: output.SetFromVector(
                self._result.Eval(context)[6:]),
            prerequisites_of_calc={self._result.ticket()})

    def _solvers_for(self, feet, extra_rows):
        k = len(feet)
        key = k if extra_rows is None else tuple(feet)
        if key not in self._solvers:
            f_min, f_max = self._bounds
            template = ForceDistributionProblem(
                G=np.zeros((6, 3 * k)), W=np.zeros(6),
                f_min=None if f_min is None else np.tile(f_min, k),
                f_max=None if f_max is None else np.tile(f_max, k), extra_rows=extra_rows,
                **self._fields)
            self._solvers[key] = (template, template.constraints(), ReferenceSolver(template),
                                  ClosestResistible(template))
        return self._solvers[key]

    def closest(self, W, G, load, leg_statics=None):
        """(W or its closest resistible wrench (6), 1.0 or 0.0); with torque
        rows, ``leg_statics`` (48) is their data."""
        feet = np.flatnonzero(np.asarray(load) > 0)
        if not len(feet):
            return np.zeros(6), float(np.allclose(W, 0.0))
        columns = (3 * feet[:, None] + np.arange(3)).ravel()
        G = np.asarray(G).reshape(6, 3 * self._k)[:, columns]
        W = np.asarray(W, dtype=float)
        extra_rows = (None if self._torque_limits is None
                      else self._torque_limits.rows(leg_statics, feet))
        template, constraints, reference, closest = self._solvers_for(feet, extra_rows)
        if extra_rows is not None:
            constraints = InequalityConstraints(
                len(feet), template.mu, template.f_min, template.f_max, template.friction,
                extra_rows, template.facets)
        # Usually the least-norm balancing force is admissible already, which
        # proves W resistible without a solver call.
        if least_norm_force_is_admissible(G, W, constraints.A, constraints.c):
            return W, 1.0
        try:
            reference.solve(G, W, extra_rows=extra_rows)
            return W, 1.0
        except NotResistibleError:
            A, c = (None, None) if extra_rows is None else (constraints.A, constraints.c)
            return G @ closest.solve(G, W, A, c), 0.0

    def reason(self, context) -> str:
        """Why the stance feet cannot resist the input W at ``context``
        (``infeasibility_reason``; a run's ``infeasible`` status)."""
        load = self.load_input.Eval(context)
        feet = np.flatnonzero(load > 0)
        if not len(feet):
            return "no foot in stance"
        columns = (3 * feet[:, None] + np.arange(3)).ravel()
        G = self.G_input.Eval(context).reshape(6, 3 * self._k)[:, columns]
        extra_rows = (None if self._torque_limits is None else self._torque_limits.rows(
            self.leg_statics_input.Eval(context), feet))
        template = self._solvers_for(feet, extra_rows)[0]
        return infeasibility_reason(ForceDistributionProblem(
            G=G, W=self.W_input.Eval(context), mu=template.mu, f_min=template.f_min,
            f_max=template.f_max, friction=template.friction, extra_rows=extra_rows,
            facets=template.facets))

    def _calc_result(self, context, abstract_value):
        W, feasible = self.closest(
            self.W_input.Eval(context), self.G_input.Eval(context),
            self.load_input.Eval(context),
            None if self.leg_statics_input is None else self.leg_statics_input.Eval(context))
        abstract_value.set_value(np.append(W, feasible))


def least_norm_force_is_admissible_reference(G, W, A, c) -> bool:
    """The numpy statement of ``least_norm_force_is_admissible``."""
    try:
        F0 = G.T @ np.linalg.solve(G @ G.T, W)
    except np.linalg.LinAlgError:
        return False
    # With fewer than three feet G has rank < 6 (G Gᵀ may still invert
    # numerically): F0 counts only if it balances W.
    return bool(np.abs(G @ F0 - W).max() <= 1e-9 * max(1.0, np.abs(W).max())
                and np.all(A @ F0 <= c))


@numba.njit(cache=True)
def least_norm_force_is_admissible(G, W, A, c) -> bool:
    """Whether F0 = Gᵀ (G Gᵀ)⁻¹ W (Cholesky; False if G Gᵀ is not positive
    definite numerically) balances W to 1e-9 and satisfies A F0 ≤ c: a
    proof that W is resistible. Compiled."""
    r, n = G.shape
    S = np.zeros((r, r))
    for i in range(r):
        for j in range(r):
            acc = 0.0
            for k in range(n):
                acc += G[i, k] * G[j, k]
            S[i, j] = acc
    L = cholesky(S)
    if L is None:
        return False
    y = cholesky_solve(L, W)
    F0 = np.zeros(n)
    for k in range(n):
        for i in range(r):
            F0[k] += G[i, k] * y[i]
    scale = 1.0
    for i in range(r):
        scale = max(scale, abs(W[i]))
    for i in range(r):
        acc = -W[i]
        for k in range(n):
            acc += G[i, k] * F0[k]
        if not abs(acc) <= 1e-9 * scale:
            return False
    for i in range(A.shape[0]):
        acc = 0.0
        for k in range(n):
            acc += A[i, k] * F0[k]
        if not acc <= c[i]:
            return False
    return True
