"""``quad-drake bench force``: the force network (22) against the reference
QP, its convergence, and the closed loop's integrators."""

import sys
import time

import numpy as np
from pydrake.solvers import MathematicalProgram, OsqpSolver

from quad_drake.bench.problems import random_feasible_problems
from quad_drake.bench.timing import median_time, save_report
from quad_drake.forces.distribution import ReferenceSolver, paper_problem, solve_reference
from quad_drake.statics import grasp_matrix
from quad_drake.forces.network import (
    DEFAULT_GAIN, NeuralForceOptimizer, network_simulator)
from quad_drake.scenario import load_scenario
from quad_drake.simulation import simulate


def _stance_problem():
    feet = np.array([[0.75, 0.65, -1.03], [0.75, -0.65, -1.03],
                     [-0.75, 0.65, -1.03], [-0.75, -0.65, -1.03]])
    return paper_problem(grasp_matrix(feet), [-15.0, 0.0, 293.6, 0.0, 0.0, 0.0])


def solver_costs(repeats=7, number=200):
    """One network derivative evaluation vs one reference solve vs OSQP."""
    problem = _stance_problem()
    network = NeuralForceOptimizer.for_problem(problem)
    context = network.CreateDefaultContext()
    network.W_input.FixValue(context, problem.W)
    network.G_input.FixValue(context, problem.G.ravel())
    network.load_input.FixValue(context, np.ones(4))
    context.SetContinuousState(np.random.default_rng(0).normal(
        size=network.num_continuous_states()))
    derivatives = network.AllocateTimeDerivatives()
    reference = ReferenceSolver(problem)

    osqp_program = MathematicalProgram()
    F = osqp_program.NewContinuousVariables(12)
    osqp_program.AddQuadraticCost(problem.Q, problem.b, F, is_convex=True)
    osqp_program.AddLinearEqualityConstraint(problem.G, problem.W, F)
    constraints = problem.constraints()
    osqp_program.AddLinearConstraint(
        constraints.A, np.full(len(constraints.c), -np.inf), constraints.c, F)
    osqp = OsqpSolver()

    derivative = median_time(
        lambda: network.CalcTimeDerivatives(context, derivatives), repeats, number)
    clarabel = median_time(lambda: reference.solve(), repeats, number // 10)
    osqp_time = median_time(lambda: osqp.Solve(osqp_program), repeats, number // 10)
    return {
        "rnn_derivative_s": derivative,
        "reference_clarabel_s": clarabel,
        "osqp_direct_s": osqp_time,
        "ratio_derivative_to_reference": derivative / clarabel,
        "ratio_derivative_to_osqp": derivative / osqp_time,
    }


def convergence_times(count=50, seed=5, gain=DEFAULT_GAIN, horizon=0.5, tol=1e-4):
    """Network time to reach ``tol`` relative error on random problems, with
    and without the equality preconditioner (s)."""
    out = {}
    problems = random_feasible_problems(count, seed)
    for precondition in (True, False):
        times = []
        for problem in problems:
            F_ref = solve_reference(problem)
            simulator, net = network_simulator(problem, gain, precondition)
            context = simulator.get_context()
            last_outside = 0.0
            for t in np.arange(1, int(round(horizon / 1e-3)) + 1) * 1e-3:
                simulator.AdvanceTo(t)
                error = np.linalg.norm(net.network_forces(context) - F_ref)
                if error > tol * np.linalg.norm(F_ref):
                    last_outside = t
            times.append(last_outside)
        key = "preconditioned" if precondition else "printed_eq22"
        out[key] = {"median_s": float(np.median(times)),
                    "p90_s": float(np.percentile(times, 90)),
                    "max_s": float(np.max(times))}
    out.update(gain=gain, problems=count, tolerance=tol)
    return out


INTEGRATORS = [
    # (label, integration_scheme, max_step_size, use_error_control, plant
    # time step: the scenario's 1 ms unless given)
    ("explicit_euler h=0.25ms", "explicit_euler", 2.5e-4, False, None),
    ("explicit_euler h=1ms", "explicit_euler", 1e-3, False, None),
    ("explicit_euler h=1.5ms, plant 1.5ms (the paper scenarios)",
     "explicit_euler", 1.5e-3, False, 1.5e-3),
    ("runge_kutta2 h=0.5ms", "runge_kutta2", 5e-4, False, None),
    ("runge_kutta3 h=0.5ms", "runge_kutta3", 5e-4, False, None),
    ("runge_kutta3 error-controlled 1e-3", "runge_kutta3", 1e-3, True, None),
    ("radau1 h=1ms", "radau1", 1e-3, False, None),
    ("radau3 h=1ms", "radau3", 1e-3, False, None),
    ("implicit_euler h=1ms", "implicit_euler", 1e-3, False, None),
]


def _closed_loop(scenario_file, name, duration, gain, scheme, h, error_control,
                 plant_step=None):
    plant = f", plant_config: {{time_step: {plant_step}}}" if plant_step else ""
    text = (f"{{duration: {duration}, force_optimizer: {{gain: {gain}}}, "
            f"simulator_config: {{integration_scheme: {scheme}, "
            f"max_step_size: {h}, use_error_control: {str(error_control).lower()}, "
            f"accuracy: 1.0e-3}}{plant}}}")
    result = simulate(load_scenario(scenario_file, name, text))
    logs = result.logs
    after = logs["t"] >= min(0.1, duration / 2)
    F_des, F_qp = logs["F_des"][after], logs["F_qp"][after]
    return {
        "status": result.status,
        "wall_per_simulated_s": result.wall_time / max(result.simulated_time, 1e-9),
        "force_error_rel": float(np.sqrt(np.nanmean((F_des - F_qp) ** 2))
                                 / np.sqrt(np.nanmean(F_qp ** 2))),
    }


def closed_loop_integrators(scenario_file, duration=1.0, gain=500.0,
                            progress=sys.stderr):
    """Wall time per simulated second and force tracking per integrator, on
    the push (moving optimum) and the plain stand (equilibrium)."""
    rows = []
    for label, scheme, h, error_control, plant_step in INTEGRATORS:
        row = {"integrator": label, "gain": gain}
        for name in ("stand_push", "stand"):
            row[name] = _closed_loop(scenario_file, name, duration, gain,
                                     scheme, h, error_control, plant_step)
        rows.append(row)
        if progress:
            progress.write(f"  {label}: {row['stand_push']['wall_per_simulated_s']:.2f} s/s "
                           f"(push), {row['stand']['wall_per_simulated_s']:.2f} s/s (stand)\n")
    return rows


def closed_loop_gains(scenario_file, duration=1.0, gains=(250.0, 500.0, 1000.0, 2000.0),
                      progress=sys.stderr):
    """Force tracking vs Λ_rnn with fixed-step RK3 at h Λ = 0.25."""
    rows = []
    for gain in gains:
        h = min(1e-3, 0.25 / gain)
        row = {"gain": gain, "max_step_size": h,
               **_closed_loop(scenario_file, "stand_push", duration, gain,
                              "runge_kutta3", h, False)}
        rows.append(row)
        if progress:
            progress.write(f"  Λ_rnn = {gain:g}: RMS error {100 * row['force_error_rel']:.3f} %, "
                           f"{row['wall_per_simulated_s']:.2f} s/s\n")
    return rows


def bench_force(scenario_file, out_dir, quick=False, progress=sys.stderr):
    """The force-optimizer benchmark of the force-distribution issue."""
    duration = 0.2 if quick else 1.0
    report = {"date": time.strftime("%Y-%m-%d"), "quick": quick}
    progress.write("solver costs ...\n")
    report["solver_costs"] = solver_costs(repeats=3 if quick else 7,
                                          number=50 if quick else 200)
    progress.write("convergence on random problems ...\n")
    report["convergence"] = convergence_times(count=5 if quick else 50,
                                              horizon=0.2 if quick else 0.5)
    progress.write("closed-loop tracking vs Λ_rnn ...\n")
    report["gains"] = closed_loop_gains(
        scenario_file, duration, (500.0,) if quick else (250.0, 500.0, 1000.0, 2000.0),
        progress)
    progress.write("closed-loop integrators ...\n")
    report["integrators"] = closed_loop_integrators(scenario_file, duration,
                                                    progress=progress)
    return save_report(report, out_dir, "bench_force")


def format_force_report(report) -> str:
    """Markdown tables of ``bench_force``."""
    c = report["solver_costs"]
    lines = [
        "| cost of one call | µs |", "|---|---|",
        f"| RNN derivative (eq. 22) | {1e6 * c['rnn_derivative_s']:.1f} |",
        f"| solve_reference (Clarabel, program reused) | {1e6 * c['reference_clarabel_s']:.1f} |",
        f"| OSQP called directly | {1e6 * c['osqp_direct_s']:.1f} |",
        f"| **ratio derivative / reference** | **{c['ratio_derivative_to_reference']:.3f}** |",
        f"| ratio derivative / OSQP | {c['ratio_derivative_to_osqp']:.3f} |",
        "",
    ]
    conv = report["convergence"]
    lines += [
        f"Network time to 1e-4 on {conv['problems']} random problems, Λ_rnn = {conv['gain']:g}:",
        "", "| network | median (ms) | 90 % (ms) | max (ms) |", "|---|---|---|---|",
    ]
    for key in ("preconditioned", "printed_eq22"):
        v = conv[key]
        lines.append(f"| {key} | {1e3 * v['median_s']:.0f} | {1e3 * v['p90_s']:.0f} "
                     f"| {1e3 * v['max_s']:.0f} |")
    lines += ["", "| Λ_rnn | RK3 step (ms) | RMS |F_des − F_qp| / RMS |F_qp| | wall s per sim s |",
              "|---|---|---|---|"]
    for row in report["gains"]:
        lines.append(f"| {row['gain']:g} | {1e3 * row['max_step_size']:.3g} | "
                     f"{100 * row['force_error_rel']:.3f} % | {row['wall_per_simulated_s']:.2f} |")
    lines += ["", "| integrator (Λ_rnn = 500) | wall s per sim s, push | error, push "
              "| wall s per sim s, stand |", "|---|---|---|---|"]
    for row in report["integrators"]:
        push, stand = row["stand_push"], row["stand"]
        lines.append(f"| {row['integrator']} | {push['wall_per_simulated_s']:.2f} | "
                     f"{100 * push['force_error_rel']:.3f} % | {stand['wall_per_simulated_s']:.2f} |")
    return "\n".join(lines)
