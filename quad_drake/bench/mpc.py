"""The convex MPC's QP solver, measured on the QPs a gait poses.

Two solvers on the same recorded QPs (every replan of a run, the MPC's own
data: ``MpcSolver.qp``):

* DAQP, as ``quad_drake.forces.convex_mpc`` calls it: dense, the swing
  feet's variables left out (the problem's size changes with the contact
  schedule), solved cold;
* OSQP (``osqp``, the bench's extra: ``pip install quad_drake[bench]``):
  sparse, every foot's variables with a swing foot's normal force bounded
  to 0, so that the sparsity pattern is one for the whole run (the union of
  every replan's) and each replan only updates the data (``update``: P's
  and A's values, q, the bounds) and starts from the last solution
  (``warm_starting``), as the issue's "updated, not rebuilt" asks.

Each QP is timed alone (the median of ``repeats`` calls; OSQP's warm start
is the previous replan's solution, restored before each repeat). Both
solutions are compared: the largest difference of a force (N) and of the
objective, relative to DAQP's.
"""

import contextlib
import statistics
import sys
import time
from importlib.metadata import version

import daqp
import numpy as np

from quad_drake.bench.timing import save_report
from quad_drake.forces.convex_mpc import MpcSolver
from quad_drake.scenario import load_scenario
from quad_drake.simulation import simulate

# OSQP's tolerances: the forces to about 0.01 N at the A1's scale.
OSQP_SETTINGS = dict(eps_abs=1e-5, eps_rel=1e-5, polishing=True, verbose=False,
                     warm_starting=True, max_iter=20000)


@contextlib.contextmanager
def recorded_qps():
    """Yields a list that collects (solver, problem, leg_statics) of every
    ``MpcSolver.solve`` while the context is open."""
    calls, original = [], MpcSolver.solve

    def recording(self, problem, leg_statics=None):
        calls.append((self, problem, None if leg_statics is None else np.copy(leg_statics)))
        return original(self, problem, leg_statics)

    MpcSolver.solve = recording
    try:
        yield calls
    finally:
        MpcSolver.solve = original


def _median_time(call, repeats):
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = call()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples), result


def _objective(H, f, x):
    return 0.5 * x @ H @ x + f @ x


def _stats(seconds):
    s = np.asarray(seconds) * 1e3
    return {"median_ms": float(np.median(s)), "p99_ms": float(np.percentile(s, 99)),
            "max_ms": float(s.max())}


def compare_solvers(calls, repeats=3):
    """The two solvers on the recorded ``calls`` (module docstring); a
    report dict, the OSQP rows None without the package."""
    qps = [(solver.qp(problem, statics), solver.qp(problem, statics, every_foot=True))
           for solver, problem, statics in calls if np.asarray(problem.contact).any()]
    daqp_times, solutions = [], []
    for (H, f, A, upper, lower, active), _ in qps:
        seconds, (x, _, exitflag, _) = _median_time(
            lambda: daqp.solve(H, f, A, upper, lower), repeats)
        daqp_times.append(seconds)
        U = np.zeros((len(active), 3))
        U[active] = np.asarray(x).reshape(-1, 3)
        solutions.append((U.ravel(), exitflag >= 1, _objective(H, f, np.asarray(x))))
    report = {"qps": len(qps), "daqp": _stats(daqp_times) | {
        "failed": sum(not ok for _, ok, _ in solutions),
        "variables_median": float(np.median([len(q[0][1]) for q in qps]))}}
    try:
        import osqp
        from scipy import sparse
    except ImportError:
        report["osqp"] = None
        return report
    full = [q for _, q in qps]
    P_mask = np.any([np.triu(H) != 0 for H, *_ in full], axis=0)
    A_mask = np.any([A != 0 for _, _, A, *_ in full], axis=0)
    # (column, row) of every entry of the patterns, column by column: the
    # order of a CSC matrix's values, which ``update`` takes.
    P_entries, A_entries = np.nonzero(P_mask.T), np.nonzero(A_mask.T)

    def values(M, entries):
        return M[entries[1], entries[0]]

    def csc(M, entries):
        return sparse.csc_matrix((values(M, entries), (entries[1], entries[0])), shape=M.shape)

    H, f, A, upper, lower, _ = full[0]
    solver = osqp.OSQP()
    solver.setup(P=csc(H, P_entries), q=f, A=csc(A, A_entries),
                 l=np.maximum(lower, -1e30), u=upper, **OSQP_SETTINGS)
    osqp_times, differences, gaps, failed, iterations = [], [], [], 0, []
    x_warm = y_warm = None
    for (H, f, A, upper, lower, _), (U_daqp, ok, cost) in zip(full, solutions):
        Px, Ax = values(H, P_entries), values(A, A_entries)

        def solve():
            if x_warm is not None:
                solver.warm_start(x=x_warm, y=y_warm)
            solver.update(Px=Px, Ax=Ax, q=f, l=np.maximum(lower, -1e30), u=upper)
            return solver.solve(raise_error=False)

        seconds, result = _median_time(solve, repeats)
        osqp_times.append(seconds)
        iterations.append(result.info.iter)
        if result.info.status_val not in (1, 2):  # solved, solved inaccurate
            failed += 1
            continue
        x_warm, y_warm = result.x, result.y
        if ok:
            differences.append(float(np.abs(result.x - U_daqp).max()))
            gaps.append(float((_objective(H, f, result.x) - cost) / max(abs(cost), 1e-9)))
    report["osqp"] = _stats(osqp_times) | {
        "failed": failed, "iterations_median": float(np.median(iterations)),
        "variables": int(P_mask.shape[0]), "force_difference_max_N": max(differences),
        "force_difference_median_N": float(np.median(differences)),
        "objective_gap_max": max(gaps), "version": osqp.__version__}
    report["ratio_osqp_to_daqp_median"] = (report["osqp"]["median_ms"]
                                           / report["daqp"]["median_ms"])
    return report


SCENARIOS = ("a1_trot", "a1_bound")


def bench_mpc(scenario_file, out_dir, quick=False, progress=sys.stderr):
    """``compare_solvers`` on the QPs of 3 s (quick: 1 s) of each of
    ``SCENARIOS``."""
    report = {"date": time.strftime("%Y-%m-%d"), "quick": quick, "scenarios": {}}
    for name in SCENARIOS:
        progress.write(f"  {name}: recording its QPs ...\n")
        scenario = load_scenario(scenario_file, name,
                                 "{duration: %s}" % (1.0 if quick else 3.0))
        with recorded_qps() as calls:
            simulate(scenario)
        progress.write(f"  {name}: {len(calls)} QPs, solving each with both ...\n")
        report["scenarios"][name] = compare_solvers(calls, repeats=1 if quick else 3)
    return save_report(report, out_dir, "bench_mpc")


def format_mpc_report(report) -> str:
    """A markdown table of ``bench_mpc``."""
    lines = ["| scenario | solver | QPs | variables | median (ms) | p99 (ms) | max (ms) "
             "| failed | max force difference (N) |", "|---|---|---|---|---|---|---|---|---|"]
    for name, row in report["scenarios"].items():
        d = row["daqp"]
        lines.append(f"| {name} | DAQP {version('daqp')} (dense, cold) | {row['qps']} | {d['variables_median']:.0f} (median) | "
                     f"{d['median_ms']:.3f} | {d['p99_ms']:.3f} | {d['max_ms']:.3f} | "
                     f"{d['failed']} | – |")
        o = row["osqp"]
        if o is None:
            lines.append(f"| {name} | OSQP: not installed (pip install quad_drake[bench]) "
                         "| | | | | | | |")
            continue
        lines.append(f"| {name} | OSQP {o['version']} (sparse, updated, warm) | {row['qps']} | "
                     f"{o['variables']} | {o['median_ms']:.3f} | {o['p99_ms']:.3f} | "
                     f"{o['max_ms']:.3f} | {o['failed']} | {o['force_difference_max_N']:.3f} |")
    return "\n".join(lines)
