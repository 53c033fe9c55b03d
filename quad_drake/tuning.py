"""``quad-drake tune``: every compared controller's gains, by one documented search.

A comparison is fair only if every controller, the paper's law included,
gets the same effort. The rule, the same for every controller:

* families: each evaluation scenario belongs to one family (``family_of``):
  ``stance`` (the paper's stance, pushed, swaying; 1.5 ms), ``realistic``
  (noise, estimated push, belief errors, the feet sensed through the
  encoders; 1 ms) and ``crawl`` (the walk; 1.5 ms). Each family is tuned
  on its own scenario of ``diagrams/scenarios.yaml``, never an evaluation
  scenario (``FAMILIES``: other pushes, length errors, mass beliefs, seeds
  and gait), long enough to score at least three periods of its slowest
  input after the metrics' 2 s settling (the 0.7 Hz push: 4.5 s scored;
  the crawl: three 3 s cycles).
* search (``coordinate_search``): from each controller's starting gains
  (``SEARCHES``: the gains in use before this contest), a coordinate search
  on a logarithmic lattice: for each gain group in turn, the current gains
  with that group × 2 and ÷ 2; the best run so far becomes the current
  point; a pass over every group that improves nothing halves the
  exponent step (× √2, then × 2^¼). It has no edges, so an optimum at the
  end of a range is always extended past. Budget: ``BUDGET`` simulated
  runs per controller and family (a gain set a config refuses, such as
  K_x ≤ ½, is recorded and costs nothing).
* criterion (``choose``): among the admissible runs — completed, every
  foot truly down after touchdown (in a walk: the support never lost),
  no foot slipping more than 5 mm within a stance, in a walk at least 90 %
  of the commanded speed — the least true foot RMS (``foot_rms_m``);
  ties within 1 % go to the smaller force RMS. If none is admissible, the
  completed run whose feet slip least (reported as such).

The chosen gains are what ``diagrams/baselines.yaml`` stores and
``quad-drake compare`` runs; every run of the search is the record
(``diagrams/tuning_record.json``), and a test checks that each stored gain
is its record's choice. One simulation per process.
"""

import concurrent.futures
import copy
import dataclasses
import json
import math
import multiprocessing
import sys
import typing
from dataclasses import dataclass, field
from pathlib import Path

from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from quad_drake.analysis.metrics import contact_lost, run_metrics
from quad_drake.control.computed_torque import ComputedTorque
from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive
from quad_drake.control.pd_gravity import PdGravity
from quad_drake.forces.balance_qp import BalanceQp
from quad_drake.controllers import ControllerConfig
from quad_drake.control.task_space_pd import TaskSpacePd
from quad_drake.files import write_atomically
from quad_drake.motion.crawl import Crawl
from quad_drake.scenario import ScenarioError, load_scenario
from quad_drake.robot.similarity import Similarity, scaled, transferred
from quad_drake.simulation import simulate

# Family -> its tuning scenario in diagrams/scenarios.yaml: the paper robot's
# three, and the A1's and the Go1's own standing and crawling (a shipped
# robot's family is "<robot>_<kind>"; a robot without its own is compared
# with the paper robot's sets carried to it by the defaults' rule).
FAMILIES = {"stance": "tune_stance", "realistic": "tune_realistic", "crawl": "tune_crawl",
            "a1_stance": "tune_a1_stance", "a1_crawl": "tune_a1_crawl",
            "go1_stance": "tune_go1_stance", "go1_crawl": "tune_go1_crawl"}
# The families tuned on the paper robot.
PAPER_FAMILIES = ("stance", "realistic", "crawl")
# Row name -> (starting config, every gain stated: the paper robot's,
# gain groups: the fields each search coordinate scales together).
SEARCHES = {name: (scaled(base), groups) for name, (base, groups) in {
    "fuzzy_adaptive": (FuzzyAdaptive(K_f=1.0, omega=0.003),
                       (("K_x",), ("K_f",), ("omega",), ("gamma1", "gamma2"))),
    "fuzzy_adaptive_hybrid": (FuzzyAdaptive(K_f=1.0, omega=0.003, K_force_integral=20.0),
                              (("K_x",), ("K_f",), ("omega",), ("gamma1", "gamma2"),
                               ("K_force_integral",))),
    "pd_gravity": (PdGravity(), (("kp",), ("kd",))),
    "task_space_pd": (TaskSpacePd(), (("kp",), ("kd",))),
    "computed_torque": (ComputedTorque(), (("kp",), ("kd",))),
    "balance_qp": (BalanceQp(), (("kp_linear",), ("kd_linear",), ("kp_angular",),
                                 ("kd_angular",))),
}.items()}
BUDGET = 24
# The first lines of the chosen gains' file.
BASELINES_HEADER = """\
# The controllers `quad-drake compare` runs, one set per family, as
# `quad-drake tune` chose them (quad_drake/tuning.py; every run of the search
# in diagrams/tuning_record.json). Written by the tune command: rerun it
# rather than edit by hand.
"""
MAX_SLIP_M = 0.005
MIN_SPEED_FRACTION = 0.9
# The search stops refining below this exponent step (a factor 2^⅛).
_SMALLEST_STEP = 0.25


def family_of(scenario) -> str:
    """The tuning family an evaluation scenario belongs to: its kind
    (stance, realistic, crawl), prefixed by its shipped robot's name where
    that robot has a family of its own."""
    if isinstance(scenario.motion, Crawl):
        kind = "crawl"
    elif scenario.sensor_noise.any() or scenario.foot_sensing != "exact":
        kind = "realistic"
    else:
        kind = "stance"
    own = f"{scenario.robot.model}_{kind}"
    return own if own in FAMILIES else kind


@dataclass
class BaselineSet:
    """The controllers compared in one family."""

    # The tuning family (FAMILIES).
    family: str = "stance"
    # The tuning scenario and its plant time step (s).
    scenario: str = "tune_stance"
    time_step: float = 1.5e-3
    # Row name -> controller config, as ``quad-drake compare`` reports them.
    controllers: typing.Dict[str, ControllerConfig] = field(default_factory=dict)


@dataclass
class Baselines:
    """``diagrams/baselines.yaml``: the tuned controllers, one set per family."""

    sets: typing.List[BaselineSet] = field(default_factory=list)

    def for_family(self, family) -> BaselineSet | None:
        return next((s for s in self.sets if s.family == family), None)


def load_baselines(filename) -> Baselines:
    try:
        return yaml_load_typed(schema=Baselines, filename=str(filename))
    except (RuntimeError, OSError) as e:
        raise ScenarioError(f"{filename}: {e}") from e


def search_base(name, scenario):
    """``SEARCHES[name]``'s starting config carried to the robot of the
    tuning ``scenario`` by the defaults' rule (the paper robot's as it is)."""
    return transferred(SEARCHES[name][0], Similarity.of(
        scenario.description(), scenario.plant_step()))


def gains_of(base, groups, exponents) -> dict:
    """{field: value} of ``base``'s groups scaled by 2^exponent each."""
    return {name: getattr(base, name) * 2.0 ** e
            for group, e in zip(groups, exponents) for name in group}


def _run(scenario_file, family, config):
    """One tuning run's row (in a worker process); an error is a row too."""
    try:
        return _simulated_row(scenario_file, family, config)
    except Exception as e:  # a failure is a result of the search, not its end
        return {"status": f"error: {type(e).__name__}: {' '.join(str(e).split())[:300]}",
                "admissible": False, "in_contact": False}


def _simulated_row(scenario_file, family, config):
    scenario = load_scenario(scenario_file, FAMILIES[family])
    scenario.controller = config
    result = simulate(scenario)
    logs = result.logs
    metrics = run_metrics(logs, result.simulated_time / max(result.wall_time, 1e-9),
                          scenario.description().effort_limits, scenario.true_mass())
    in_contact = not contact_lost(logs)
    fast_enough = True
    if isinstance(scenario.motion, Crawl):
        speed = metrics.get("mean_speed_mps", float("nan"))
        fast_enough = speed >= MIN_SPEED_FRACTION * scenario.motion.for_robot(
            scenario.description()).forward_speed
    admissible = (result.status == "completed" and in_contact and fast_enough
                  and metrics["max_slip_m"] <= MAX_SLIP_M)
    return {"status": result.status, "in_contact": in_contact, "admissible": admissible,
            **{k: (None if isinstance(v, float) and not math.isfinite(v) else v)
               for k, v in metrics.items()}}


def choose(rows):
    """The criterion of the module docstring: the admissible row with the
    least foot RMS, ties within 1 % to the least force RMS; else the
    completed row with the least slip; None if no run completed."""
    admissible = [row for row in rows if row["admissible"]]
    if not admissible:
        completed = [row for row in rows if row["status"] == "completed"]
        return min(completed, key=lambda row: row["max_slip_m"]) if completed else None
    best = min(row["foot_rms_m"] for row in admissible)
    return min((row for row in admissible if row["foot_rms_m"] <= 1.01 * best),
               key=lambda row: row["force_rms_N"])


def coordinate_search(base, groups, budget=BUDGET):
    """The search of the module docstring as a generator: it yields lists of
    exponent tuples to run and is sent back their rows (each with
    "exponents"); it returns when the budget is spent or the step is below
    ``_SMALLEST_STEP``."""
    rows, spent = [], 0

    def fresh(points):
        seen = {tuple(r["exponents"]) for r in rows}
        return [p for p in dict.fromkeys(points) if p not in seen]

    start = tuple(0.0 for _ in groups)
    new = yield [start]
    rows += new
    spent += sum(r["status"] != "invalid" for r in new)
    step = 1.0
    while spent < budget and step >= _SMALLEST_STEP:
        improved = False
        for g in range(len(groups)):
            best = choose(rows)
            current = tuple(best["exponents"]) if best else start
            points = fresh([current[:g] + (current[g] + sign * step,) + current[g + 1:]
                            for sign in (1.0, -1.0)])[:budget - spent]
            if not points:
                continue
            new = yield points
            rows += new
            spent += sum(r["status"] != "invalid" for r in new)
            after = choose(rows)
            improved = improved or (after is not None and tuple(after["exponents"]) != current)
            if spent >= budget:
                break
        if not improved:
            step /= 2.0


def _record(out_dir, rows, budget, done):
    write_atomically(Path(out_dir) / "tuning.json", json.dumps(
        {"criterion": __doc__, "budget": budget, "complete": done, "runs": rows},
        indent=1) + "\n")


def _key(row):
    return (row["family"], row["controller"], tuple(row["exponents"]))


def tune(scenario_file, out_dir, workers=2, progress=sys.stderr, families=tuple(FAMILIES),
         searches=tuple(SEARCHES), budget=BUDGET):
    """Runs every search of every family, all at once on ``workers``
    processes; writes ``tuning.json`` (every run, after every round of the
    searches, so that a stopped tuning keeps what it ran) and
    ``baselines.yaml`` (the choice) to ``out_dir``; returns (the chosen
    ``Baselines``, the rows). Rerun on the same ``out_dir`` it takes the
    runs already recorded there instead of simulating them again (the
    searches are deterministic, so they ask for the same points)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    recorded = {}
    if (out_dir / "tuning.json").exists():
        recorded = {_key(r): r for r in json.loads(
            (out_dir / "tuning.json").read_text())["runs"] if r["status"] != "invalid"}
    active, bases = {}, {}
    for family in families:
        tuning_scenario = load_scenario(scenario_file, FAMILIES[family])
        for name in searches:
            bases[(family, name)] = search_base(name, tuning_scenario)
            active[(family, name)] = coordinate_search(bases[(family, name)], SEARCHES[name][1],
                                                       budget)
    requests = {key: search.send(None) for key, search in active.items()}
    rows, done_runs = [], 0
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=context) as pool:
        while requests:
            futures = {}
            results = {key: [] for key in requests}
            for (family, name), points in requests.items():
                base, groups = bases[(family, name)], SEARCHES[name][1]
                for exponents in points:
                    gains = gains_of(base, groups, exponents)
                    row = {"family": family, "controller": name, "gains": gains,
                           "exponents": list(exponents)}
                    config = dataclasses.replace(copy.deepcopy(base), **gains)
                    try:
                        config.validate()
                    except ValueError as e:
                        results[(family, name)].append(row | {
                            "status": "invalid", "why": str(e), "admissible": False})
                        continue
                    if _key(row) in recorded:
                        results[(family, name)].append(
                            {k: v for k, v in recorded[_key(row)].items() if k != "chosen"})
                        continue
                    futures[pool.submit(_run, str(scenario_file), family, config)] = \
                        ((family, name), row)
            for future in concurrent.futures.as_completed(futures):
                key, row = futures[future]
                results[key].append(row | future.result())
                done_runs += 1
                progress.write(f"\r[tune] {done_runs} runs")
            # In the order the searches asked (completion order would make a
            # tie's choice depend on the machine).
            for key, new in results.items():
                order = [tuple(p) for p in requests[key]]
                new.sort(key=lambda r: order.index(tuple(r["exponents"])))
                rows += new
            requests = {}
            _record(out_dir, rows, budget, done=False)
            for key, new in results.items():
                try:
                    requests[key] = active[key].send(new)
                except StopIteration:
                    pass
    progress.write("\n")
    chosen = Baselines()
    for family in families:
        scenario = load_scenario(scenario_file, FAMILIES[family])
        controllers = {}
        for name in searches:
            best = choose([r for r in rows if r["family"] == family
                           and r["controller"] == name])
            if best is not None:
                controllers[name] = dataclasses.replace(copy.deepcopy(bases[(family, name)]),
                                                        **best["gains"])
                best["chosen"] = True
        chosen.sets.append(BaselineSet(family=family, scenario=FAMILIES[family],
                                       time_step=float(scenario.plant_config.time_step),
                                       controllers=controllers))
    _record(out_dir, rows, budget, done=True)
    write_atomically(out_dir / "baselines.yaml", BASELINES_HEADER + yaml_dump_typed(chosen))
    return chosen, rows


def format_tuning(rows) -> str:
    """A markdown table of every run, the chosen ones marked."""
    lines = ["| family | controller | gains | foot RMS (mm) | force RMS (N) | max slip (mm) "
             "| admissible | chosen |", "|---|---|---|---|---|---|---|---|"]
    for row in rows:
        gains = ", ".join(f"{k} {v:.4g}" for k, v in row["gains"].items())
        if row["status"] == "invalid":
            lines.append(f"| {row['family']} | {row['controller']} | {gains} | invalid "
                         f"| | | no | |")
            continue
        cell = (lambda key, scale: "–" if row.get(key) is None
                else f"{scale * row[key]:.3f}")
        lines.append(
            f"| {row['family']} | {row['controller']} | {gains} | "
            f"{cell('foot_rms_m', 1e3)} | {cell('force_rms_N', 1)} | "
            f"{cell('max_slip_m', 1e3)} | {'yes' if row['admissible'] else 'no'} | "
            f"{'**yes**' if row.get('chosen') else ''} |")
    return "\n".join(lines)
