"""``quad-drake bench speed``: how fast the paper's diagram runs, and where a
plant step goes."""

import contextlib
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

from quad_drake.bench.timing import median_time, save_report, timed_callbacks
from quad_drake.bench.yardsticks import design_floor, plant_alone
from quad_drake.control.fuzzy import FuzzyApproximator, FuzzyConfig
from quad_drake.scenario import load_scenario
from quad_drake.simulation import RunMonitor, simulate


def package_systems() -> tuple:
    """Every LeafSystem class the package defines (its modules imported)."""
    import importlib
    import pkgutil

    from pydrake.systems.framework import LeafSystem

    import quad_drake

    for module in pkgutil.walk_packages(quad_drake.__path__, "quad_drake."):
        importlib.import_module(module.name)
    found, stack = set(), [LeafSystem]
    while stack:
        for cls in stack.pop().__subclasses__():
            stack.append(cls)
            if cls.__module__.startswith("quad_drake."):
                found.add(cls)
    return tuple(sorted(found, key=lambda cls: (cls.__module__, cls.__name__)))


def callback_costs(scenario_file, duration=1.0, name="paper"):
    """Where a plant step of scenario ``name`` goes, from one run with
    every callback of every package LeafSystem timed (``package_systems``;
    the timing adds a little to each): per system class its calls and
    exclusive wall time per step (µs); the framework's counts (leaf
    systems, the Python ones, ports, and the simulator's event dispatches
    per step); the plant alone's cost at the scenario's step
    (``yardsticks.plant_alone``, measured right after); and the rest: what
    the timed callbacks, the plant and the run monitor leave (Drake's
    framework for these systems, ports and events, the C++ ↔ Python
    crossings, and callbacks declared as lambdas)."""
    scenario = load_scenario(scenario_file, name, "{}")
    scenario.duration = duration
    with timed_callbacks(package_systems() + (RunMonitor,)) as totals:
        result = simulate(scenario)
    step = scenario.plant_config.time_step
    steps = result.simulated_time / step
    by_system = {}
    for label, (calls, seconds) in totals.items():
        system = label.split(".")[0]
        row = by_system.setdefault(system, {"system": system, "calls_per_step": 0.0,
                                            "us_per_step": 0.0, "callbacks": {}})
        row["calls_per_step"] += calls / steps
        row["us_per_step"] += 1e6 * seconds / steps
        row["callbacks"][label.split(".", 1)[1]] = 1e6 * seconds / steps
    rows = sorted(by_system.values(), key=lambda row: -row["us_per_step"])
    python = sum(row["us_per_step"] for row in rows)
    diagram = result.built.diagram
    leaves = _leaf_systems(diagram)
    framework = {
        "leaf_systems": len(leaves),
        "python_systems": sum(type(s).__module__.startswith("quad_drake") for s in leaves),
        "input_ports": sum(s.num_input_ports() for s in leaves),
        "output_ports": sum(s.num_output_ports() for s in leaves),
        **{f"{key}_per_step": count / steps for key, count in result.simulator_counts.items()
           if key != "steps"}}
    plant = plant_alone(scenario_file, duration, step)
    wall = 1e6 * result.wall_time / steps
    return {"scenario": name, "time_step": step, "systems": rows,
            "python_us_per_step": python, "framework": framework,
            "plant_us_per_step": plant["us_per_step"], "wall_us_per_step": wall,
            "rest_us_per_step": wall - python - plant["us_per_step"]}


def _leaf_systems(diagram):
    from pydrake.systems.framework import Diagram

    out = []
    for system in diagram.GetSystems():
        out += _leaf_systems(system) if isinstance(system, Diagram) else [system]
    return out


# The scenarios whose step budget the bench reports (issue: speed by design).
BUDGET_SCENARIOS = ("paper", "paper_realistic", "a1_crawl", "a1_trot")


# The paper's diagram at a 1 ms plant step.
PAPER_1MS = ("{plant_config: {time_step: 1.0e-3}, simulator_config: {max_step_size: 1.0e-3}, "
             "force_optimizer: {sample_period: 5.0e-3}, log_rate: 200.0}")


# The walks timed beside `paper`: the A1's crawl and its trot on the MPC.
WALKS = ("a1_crawl", "a1_trot")


def _timed_run(scenario_file, text, duration, progress, label, name="paper") -> dict:
    """One run of scenario ``name`` with ``text`` applied, no recording."""
    scenario = load_scenario(scenario_file, name, text)
    scenario.duration = duration
    # As the zero-work trunk sinks, the feet's wrench problem loses all
    # meaning and the force network's state grows without bound (to
    # overflow after ~8 s); the timing does not depend on its values.
    with (np.errstate(over="ignore", invalid="ignore") if "ZeroTorque" in text
          else contextlib.nullcontext()):
        result = simulate(scenario)
    run = {"status": result.status, "simulated_time": result.simulated_time,
           "wall_time": result.wall_time,
           "real_time_factor": result.simulated_time / result.wall_time,
           "us_per_step": 1e6 * result.wall_time * scenario.plant_step()
           / result.simulated_time}
    progress.write(f"  {label}: {run['real_time_factor']:.2f} × real time\n")
    return run


def bench_speed(scenario_file, out_dir, quick=False, progress=sys.stderr):
    """Real-time factor of ``paper`` (no recording) and its wall time over
    that of the same diagram with a zero-work controller and with the
    joint-PD baseline, in one run; its wall time over that of the plant
    alone at 1.5 ms and 1 ms, each measured twice (a paper run, then the
    plant alone, twice over); the Python callbacks' costs; the fuzzy
    rule-reduction costs; the first run's compilation; peak memory. With
    each plant-alone run, the design's floor (``yardsticks.design_floor``)."""
    duration = 0.5 if quick else 10.0
    runs = {}
    for label, text in (
            # A controller that keeps the robot standing (so the plant's
            # contact solve costs what it costs under `paper`) for little work
            # of its own: the floor that the adaptive law adds its cost to.
            ("joint_pd", "{controller: !PdGravity {}}"),
            # Without torque the legs fold and, as only the feet collide, the
            # trunk sinks through the ground; the timing run goes on to the
            # end regardless.
            ("zero_work", "{controller: !ZeroTorque {}, fall_height: -1.0e9}")):
        runs[label] = _timed_run(scenario_file, text, duration, progress, label)
    steps = (("1.5ms", 1.5e-3, "paper", "{}"), ("1ms", 1e-3, "paper_1ms", PAPER_1MS))
    plant = {step_label: [] for step_label, *_ in steps}
    floor = {step_label: [] for step_label, *_ in steps}
    ratios = {step_label: [] for step_label, *_ in steps}
    floor_ratios = {step_label: [] for step_label, *_ in steps}
    for repeat in range(2):
        for step_label, step, label, text in steps:
            name = label if repeat == 0 else f"{label}_again"
            runs[name] = _timed_run(scenario_file, text, duration, progress, name)
            alone = plant_alone(scenario_file, duration, step)
            least = design_floor(scenario_file, duration, step)
            progress.write(f"  the plant alone, {step_label}: {alone['us_per_step']:.0f} µs "
                           f"per step; the design's floor {least['us_per_step']:.0f} µs\n")
            plant[step_label].append(alone)
            floor[step_label].append(least)
            ratios[step_label].append(runs[name]["wall_time"] / runs[name]["simulated_time"]
                                      / alone["wall_per_simulated_s"])
            floor_ratios[step_label].append(least["wall_per_simulated_s"]
                                            / alone["wall_per_simulated_s"])
    wall_per_s = {label: run["wall_time"] / run["simulated_time"]
                  for label, run in runs.items()}
    walks = {name: _timed_run(scenario_file, "{}", duration, progress, name, name)
             for name in WALKS}
    progress.write("  fuzzy rule bases ...\n")
    report = {
        "date": time.strftime("%Y-%m-%d"), "quick": quick, "duration": duration,
        "runs": runs,
        # Each walk's real-time factor and wall time per plant step.
        "walks": walks,
        # Each scenario's step budget, system by system (``callback_costs``).
        "budgets": {name: callback_costs(scenario_file, 0.2 if quick else 1.0, name)
                    for name in BUDGET_SCENARIOS},
        "fuzzy_rules": fuzzy_rule_costs(repeats=3 if quick else 7,
                                        number=20 if quick else 200),
        # ru_maxrss is in KiB on Linux.
        "peak_memory_MiB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "wall_ratio_paper_to_zero_work": wall_per_s["paper"] / wall_per_s["zero_work"],
        "wall_ratio_paper_to_joint_pd": wall_per_s["paper"] / wall_per_s["joint_pd"],
        "plant_alone": plant,
        "jit": jit_warmup(scenario_file),
        # Each pair (a paper run and the plant alone right after it), and the
        # larger of the two, which a target is judged on.
        "wall_ratio_paper_to_plant_each": ratios["1.5ms"],
        "wall_ratio_paper_to_plant": max(ratios["1.5ms"]),
        "wall_ratio_paper_to_plant_1ms_each": ratios["1ms"],
        "wall_ratio_paper_to_plant_1ms": max(ratios["1ms"]),
        # The design's fewest Python systems doing no work
        # (``yardsticks.design_floor``), over the plant alone after it: what
        # the crossings cost before the method does anything.
        "design_floor": floor,
        "wall_ratio_floor_to_plant_each": floor_ratios["1.5ms"],
        "wall_ratio_floor_to_plant_1ms_each": floor_ratios["1ms"],
    }
    return save_report(report, out_dir, "bench_speed")


def format_speed_report(report) -> str:
    """Markdown table of ``bench_speed``."""
    lines = ["| diagram (paper scenario, no recording) | real-time factor | wall s per sim s |",
             "|---|---|---|"]
    for label, run in report["runs"].items():
        lines.append(f"| {label} | {run['real_time_factor']:.2f} | "
                     f"{run['wall_time'] / run['simulated_time']:.2f} |")
    lines.append(f"| **wall time ratio paper / zero-work** | | "
                 f"**{report['wall_ratio_paper_to_zero_work']:.2f}** |")
    lines.append(f"| wall time ratio paper / joint PD | | "
                 f"{report['wall_ratio_paper_to_joint_pd']:.2f} |")
    for name, key in (("the plant alone", "plant_alone"),
                      ("the design's floor (no work)", "design_floor")):
        for label, runs in report[key].items():
            for k, run in enumerate(runs, 1):
                lines.append(f"| {name}, {label} step, run {k} "
                             f"({run['us_per_step']:.0f} µs per step) "
                             f"| {1 / run['wall_per_simulated_s']:.2f} | "
                             f"{run['wall_per_simulated_s']:.2f} |")
    for key, label in (("paper_to_plant", "1.5 ms"), ("paper_to_plant_1ms", "1 ms"),
                       ("floor_to_plant", "1.5 ms"), ("floor_to_plant_1ms", "1 ms")):
        each = report[f"wall_ratio_{key}_each"]
        # The paper's ratio, the target, in bold.
        what, mark = ("paper", "**") if key.startswith("paper") else ("design's floor", "")
        lines.append(f"| {mark}wall time ratio {what} / plant alone, {label}{mark} (runs "
                     f"{', '.join(f'{ratio:.2f}' for ratio in each)}) | | "
                     f"{mark}{max(each):.2f}{mark} |")
    lines += ["", "| walk (no recording) | real-time factor | µs per plant step |",
              "|---|---|---|"]
    for name, run in report["walks"].items():
        lines.append(f"| {name} | {run['real_time_factor']:.2f} | {run['us_per_step']:.0f} |")
    lines += ["", "| ν | rules per joint, decomposed 2ν² | full ν³ | decomposed (µs) "
              "| full (µs) | full / decomposed |", "|---|---|---|---|---|---|"]
    for row in report["fuzzy_rules"]:
        lines.append(f"| {row['nu']} | {row['rules_decomposed']} | {row['rules_full']} | "
                     f"{1e6 * row['decomposed_s']:.1f} | {1e6 * row['full_s']:.1f} | "
                     f"{row['ratio_full_to_decomposed']:.2f} |")
    for costs in report["budgets"].values():
        lines += ["", _budget_table(costs)]
    lines += ["", f"Peak memory (resident): {report['peak_memory_MiB']:.0f} MiB",
              f"The first 10 ms of paper in a fresh process, imports and "
              f"compilation included: "
              f"{report['jit']['first_call_without_cache_s']:.2f} s without numba's cache, "
              f"{report['jit']['first_call_with_cache_s']:.2f} s with it"]
    return "\n".join(lines)


def _budget_table(costs) -> str:
    """One scenario's ``callback_costs`` as a markdown table."""
    f = costs["framework"]
    lines = [f"| {costs['scenario']} ({1e3 * costs['time_step']:g} ms step): system (timed run) "
             f"| calls per step | µs per step |", "|---|---|---|"]
    for row in costs["systems"]:
        if row["us_per_step"] >= 1.0:
            lines.append(f"| {row['system']} | {row['calls_per_step']:.2f} "
                         f"| {row['us_per_step']:.0f} |")
    lines += [f"| all Python callbacks | | {costs['python_us_per_step']:.0f} |",
              f"| the plant alone (measured after) | | {costs['plant_us_per_step']:.0f} |",
              f"| the rest: Drake's framework ({f['leaf_systems']} leaf systems, "
              f"{f['python_systems']} of them Python, {f['input_ports']} input and "
              f"{f['output_ports']} output ports; {f['discrete_updates_per_step']:.2f} "
              f"discrete-update and {f['publishes_per_step']:.2f} publish dispatches per "
              f"step), crossings, lambdas | | {costs['rest_us_per_step']:.0f} |",
              f"| **wall time per plant step** | | **{costs['wall_us_per_step']:.0f}** |"]
    return "\n".join(lines)


def fuzzy_rule_costs(nus=(3, 5, 7), repeats=7, number=200):
    """Cost of the fuzzy part of one controller evaluation, all 12 joints:
    the decomposed system (2ν² rules per joint, eqs. (27)–(28)) against the
    full one (ν³ rules), basis and consequents Θᵀξ together."""
    rng = np.random.default_rng(0)
    q, qd, qdd = rng.normal(0, 0.3, 12), rng.normal(size=12), rng.normal(0, 10, 12)
    rows = []
    for nu in nus:
        fls = FuzzyApproximator(FuzzyConfig(num_memberships=nu), np.zeros(12))
        theta1, theta2 = rng.normal(size=(12, nu ** 2)), rng.normal(size=(12, nu ** 2))
        theta = rng.normal(size=(12, nu ** 3))

        def decomposed():
            xi1, xi2 = fls.decomposed_bases(q, qd, qdd)
            return (theta1 * xi1).sum(1) + (theta2 * xi2).sum(1)

        def full():
            return (theta * fls.full_basis(q, qd, qdd)).sum(1)

        t_dec = median_time(decomposed, repeats, number)
        t_full = median_time(full, repeats, number)
        rows.append({"nu": nu, "rules_decomposed": fls.rules_decomposed,
                     "rules_full": fls.rules_full, "decomposed_s": t_dec,
                     "full_s": t_full, "ratio_full_to_decomposed": t_full / t_dec})
    return rows


_JIT_PROBE = """
import time
start = time.perf_counter()
from quad_drake.scenario import load_scenario
from quad_drake.simulation import simulate
scenario = load_scenario({file!r}, "paper", "{{duration: 0.01}}")
simulate(scenario)
print(time.perf_counter() - start)
"""


def jit_warmup(scenario_file):
    """The first 10 ms of ``paper`` in a fresh process, imports included,
    which compiles every kernel a run uses (s): with an empty numba cache (a
    fresh machine) and then with the cache it left."""
    probe = _JIT_PROBE.format(file=str(scenario_file))
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        times = [float(subprocess.run([sys.executable, "-c", probe], env=env,
                                      capture_output=True, text=True, check=True
                                      ).stdout.split()[-1])
                 for _ in range(2)]
    return {"first_call_without_cache_s": times[0], "first_call_with_cache_s": times[1]}
