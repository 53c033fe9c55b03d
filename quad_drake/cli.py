"""The ``quad-drake`` command."""

import argparse
import os
import sys
from importlib.resources import files
from pathlib import Path

from quad_drake.files import write_atomically
from quad_drake.scenario import ScenarioError, load_scenario
from quad_drake.simulation import STATUS_INTERRUPTED, STATUS_TERMINATED

# A run ended by a signal exits as a shell reports the signal.
SIGNAL_EXIT_CODES = {STATUS_INTERRUPTED: 130, STATUS_TERMINATED: 143}
DEFAULT_SCENARIO_FILE = str(files("quad_drake.diagrams").joinpath("scenarios.yaml"))
DEFAULT_SCENARIO_NAME = "paper"


class UsageError(ValueError):
    """A command-line argument that cannot be used (exit code 2)."""


def output_dir(path) -> Path:
    """``path`` as an output folder, created if needed; UsageError if it is a
    file or cannot be created."""
    path = Path(path)
    existing = next(p for p in (path, *path.parents) if p.exists())
    if not existing.is_dir():
        raise UsageError(f"--out: {existing} exists and is not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise UsageError(f"--out: cannot create {path}: {e.strerror or e}") from e
    return path


def positive_int(text) -> int:
    """An argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return value


def add_scenario_arguments(parser):
    """--scenario_file, --scenario_name, --scenario_text, as hardware_sim.py."""
    parser.add_argument(
        "--scenario_file", default=DEFAULT_SCENARIO_FILE,
        help="YAML file of named scenarios (default: the packaged "
             "diagrams/scenarios.yaml)")
    parser.add_argument(
        "--scenario_name", default=DEFAULT_SCENARIO_NAME,
        help=f"scenario in the file (default: {DEFAULT_SCENARIO_NAME})")
    parser.add_argument(
        "--scenario_text", default="{}",
        help="YAML overriding scenario fields, e.g. '{duration: 1.0}'")


def _simulate(args):
    from quad_drake.simulation import run_scenario

    scenario = load_scenario(args.scenario_file, args.scenario_name,
                             args.scenario_text)
    out_dir = output_dir(Path(args.out) / args.scenario_name)
    if args.graphviz:
        from quad_drake.station import build_diagram

        write_atomically(args.graphviz,
                         build_diagram(scenario).diagram.GetGraphvizString(max_depth=2))
        print(f"diagram written to {Path(args.graphviz).resolve()}")
    summary = run_scenario(scenario, out_dir, args.scenario_name,
                           recording=not args.no_recording,
                           figures=not args.no_figures)
    print(f"status: {summary['status']}; simulated {summary['simulated_time']:.2f} s "
          f"in {summary['wall_time']:.1f} s (real-time factor "
          f"{summary['real_time_factor']:.2f})")
    print(f"outputs in {out_dir.resolve()}/:")
    for name in ("log.npz", "summary.json", "recording.html", "figures/"):
        if (out_dir / name).exists():
            print(f"  {name}")
    return SIGNAL_EXIT_CODES.get(summary["status"],
                                 0 if summary["status"] == "completed" else 1)


def _compare(args):
    from quad_drake.comparison import DEFAULT_BASELINES_FILE, compare, format_comparison

    scenario = load_scenario(args.scenario_file, args.scenario_name,
                             args.scenario_text)
    out_dir = output_dir(Path(args.out) / args.scenario_name)
    report = compare(scenario, args.scenario_name, out_dir,
                     args.baselines_file or DEFAULT_BASELINES_FILE)
    print(format_comparison(report))
    print(f"\noutputs in {out_dir.resolve()}/: comparison.json, comparison.md, "
          "comparison_tracking.png, comparison_forces.png")
    return SIGNAL_EXIT_CODES.get(list(report["statuses"].values())[-1], 0)


def _plot(args):
    import numpy as np

    from quad_drake.analysis.figures import write_figures

    log_path = Path(args.dir) / "log.npz"
    if not log_path.exists():
        print(f"quad-drake: no log.npz in {args.dir}", file=sys.stderr)
        return 2
    with np.load(log_path) as data:
        log = dict(data)
    # The run's robot (its lengths and limits) from the scenario it recorded.
    summary_path = Path(args.dir) / "summary.json"
    robot = None
    if summary_path.exists():
        import json

        from quad_drake.scenario import scenario_from_yaml
        robot = scenario_from_yaml(json.loads(summary_path.read_text())["scenario"],
                                   str(summary_path)).description()
    try:
        paths = write_figures(log, Path(args.dir) / "figures", robot)
    except KeyError as e:
        print(f"quad-drake: {log_path} has no {e}: written by another version of "
              f"quad_drake; simulate the scenario again", file=sys.stderr)
        return 2
    for path in paths:
        print(path)
    return 0


def _tune(args):
    from quad_drake.tuning import FAMILIES, format_tuning, tune

    chosen, rows = tune(args.scenario_file, args.out, workers=args.workers,
                        families=args.family or tuple(FAMILIES))
    print(format_tuning(rows))
    out = Path(args.out).resolve()
    print(f"\nchosen gains: {out / 'baselines.yaml'}, every run: {out / 'tuning.json'} "
          f"(the project keeps them as diagrams/baselines.yaml and "
          f"diagrams/tuning_record.json)")
    return 0


def _sweep(args):
    from quad_drake.sweep.report import load_records, write_report, write_results
    from quad_drake.sweep.runner import SchedulerError, run_sweep
    from quad_drake.sweep.spec import load_sweep

    spec = load_sweep(args.sweep_file, DEFAULT_SCENARIO_FILE)
    out_dir = output_dir(args.out or Path("out") / "sweeps" / spec.name)
    try:
        ran, skipped, status = run_sweep(
            spec, out_dir, scheduler=args.scheduler, workers=args.workers,
            resume=not args.no_resume, dashboard=args.dashboard)
    except SchedulerError as e:
        raise UsageError(str(e)) from e
    records = load_records(spec, out_dir)
    write_results(spec, records, out_dir)
    write_report(spec, records, out_dir)
    failed = sum(r["status"] != "completed" for r in records)
    print(f"sweep {spec.name}: {status}; {len(spec.runs)} runs, {ran} run now, "
          f"{skipped} already done, {len(records)} on disk ({failed} not completed)")
    print(f"outputs in {out_dir.resolve()}/: results.csv, report.md, runs/")
    return 0 if status == "completed" else 130


def _slope_limit(args):
    from quad_drake.forces.static_limit import slope_limit_table

    scenario = load_scenario(args.scenario_file, args.scenario_name, args.scenario_text)
    stance = "level" if scenario.trunk_attitude == "level" else "parallel to the slope"
    print(f"The steepest slope the belief's stance of {args.scenario_name} ({stance}) holds "
          f"(degrees; the force problem's feasibility LP):\n")
    print("| heading (deg) | polyhedron | no push | with the push's peaks |")
    print("|---|---|---|---|")
    for row in slope_limit_table(scenario, args.heading or [0.0, 45.0, 90.0]):
        print(f"| {row['heading_deg']:g} | {row['polyhedron']} | {row['no_push_deg']:.2f} | "
              f"{row['push_deg']:.2f} |")
    return 0


def _signals(args):
    from quad_drake.signals import markdown_table

    print(markdown_table())
    return 0


def _bench(args):
    from quad_drake.bench import force, memory, mpc, speed

    benches = {"speed": (speed.bench_speed, speed.format_speed_report),
               "force": (force.bench_force, force.format_force_report),
               "memory": (memory.bench_memory, memory.format_memory_report),
               "mpc": (mpc.bench_mpc, mpc.format_mpc_report)}
    for name, (run, table) in benches.items():
        if args.what in (name, "all"):
            sys.stderr.write(f"bench {name} ...\n")
            print(table(run(args.scenario_file, args.out, quick=args.quick)))
            print(f"\nwritten: {Path(args.out).resolve() / f'bench_{name}.json'}\n")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="quad-drake",
        description="Fuzzy adaptive quadruped control (Li, Xiao, Ge) on Drake.")
    commands = parser.add_subparsers(dest="command", required=True)
    simulate = commands.add_parser("simulate", help="run one scenario")
    add_scenario_arguments(simulate)
    simulate.add_argument("--out", default="out",
                          help="output folder; the run goes to OUT/<scenario_name>/")
    simulate.add_argument("--no-recording", action="store_true",
                          help="skip the Meshcat recording")
    simulate.add_argument("--no-figures", action="store_true",
                          help="skip the PNG figures")
    simulate.add_argument("--graphviz", metavar="FILE",
                          help="also write the built diagram as Graphviz dot to FILE")
    simulate.set_defaults(run=_simulate)
    compare = commands.add_parser(
        "compare", help="every controller on the same scenario, side by side")
    add_scenario_arguments(compare)
    compare.add_argument("--out", default="out/compare",
                         help="output folder; results go to OUT/<scenario_name>/")
    compare.add_argument(
        "--baselines_file", default=None,
        help="YAML of the compared controllers per family (default: the packaged "
             "diagrams/baselines.yaml, written from `quad-drake tune`)")
    compare.set_defaults(run=_compare)
    tune = commands.add_parser(
        "tune", help="search every compared controller's gains on the tuning scenarios "
                     "(about 40 min on 2 cores)")
    tune.add_argument("--scenario_file", default=DEFAULT_SCENARIO_FILE)
    tune.add_argument("--out", default="out/tune")
    from quad_drake.tuning import FAMILIES
    tune.add_argument("--family", action="append", choices=list(FAMILIES),
                      help="tune only this family (repeatable; default: all)")
    tune.add_argument("--workers", type=positive_int, default=2,
                      help="simulations run at once, one per process (default: 2)")
    tune.set_defaults(run=_tune)
    sweep = commands.add_parser(
        "sweep", help="a robustness sweep on Dask (embedded LocalCluster by default)")
    sweep.add_argument("sweep_file", help="YAML sweep file, e.g. diagrams/sweeps/push.yaml")
    sweep.add_argument("--out", help="output folder (default: out/sweeps/<file stem>)")
    sweep.add_argument("--scheduler", metavar="ADDRESS",
                       help="a running Dask scheduler, e.g. tcp://127.0.0.1:8786")
    sweep.add_argument("--workers", type=positive_int,
                       help="worker processes of the embedded cluster (default: cores)")
    sweep.add_argument("--no-resume", action="store_true",
                       help="rerun the runs already on disk")
    sweep.add_argument("--dashboard", action="store_true",
                       help="serve Dask's dashboard on 127.0.0.1:8787")
    sweep.set_defaults(run=_sweep)
    limit = commands.add_parser(
        "slope-limit", help="the steepest slope a scenario's stance holds, per heading and "
                            "friction polyhedron (the feasibility LP)")
    add_scenario_arguments(limit)
    limit.add_argument("--heading", type=float, action="append",
                       help="the slope's heading (deg; repeatable; default: 0, 45, 90)")
    limit.set_defaults(run=_slope_limit)
    signals = commands.add_parser("signals", help="the keys of log.npz, as a table")
    signals.set_defaults(run=_signals)
    plot = commands.add_parser("plot", help="figures from a saved run")
    plot.add_argument("dir", help="a run's output folder (holding log.npz)")
    plot.set_defaults(run=_plot)
    bench = commands.add_parser(
        "bench", help="benchmarks: tables on the terminal, JSON in --out")
    bench.add_argument("what", nargs="?", default="all",
                       choices=["all", "speed", "force", "memory", "mpc"],
                       help="which benchmark (default: all)")
    bench.add_argument("--scenario_file", default=DEFAULT_SCENARIO_FILE)
    bench.add_argument("--out", default="out/bench")
    bench.add_argument("--quick", action="store_true",
                       help="short runs, for a smoke test")
    bench.set_defaults(run=_bench)
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except ScenarioError as e:
        print(f"quad-drake: scenario error: {e}", file=sys.stderr)
        return 2
    except UsageError as e:
        print(f"quad-drake: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # The reader closed the pipe (`quad-drake signals | head`): stop
        # quietly, as a Unix tool does, with SIGPIPE's status; the rest of
        # the output goes nowhere.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141


if __name__ == "__main__":
    sys.exit(main())
