"""``quad-drake tune``: every compared controller's gains, by one documented search.

A comparison is fair only if every controller, the paper's law included,
gets the same effort. The rule, the same for every controller:

* families: each evaluation scenario belongs to one family (``family_of``):
  ``stance`` (the paper's stance, pushed, swaying; 1.5 ms), ``realistic``
  (noise, estimated push, belief errors, the feet sensed through the
  encoders; 1 ms), ``crawl`` (the walk; 1.5 ms), and a robot's own
  (``a1_stance``, ``a1_crawl``, ...) and its dynamic gaits' (``a1_trot``,
  ``go1_trot``, ``a1_pace``, ``a1_bound``: ``GAIT_FAMILIES``). Each family is tuned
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
* dynamic gaits (``GAIT_SEARCHES``): the convex MPC's weights are searched
  first, with the leg controller at its starting gains, and then frozen for
  every tracker's search (the MPC is the gait's, not a tracker's). The
  starts are the gains picked by hand on ``a1_trot`` (their robot's unset
  fields filled in, stated ones kept). Admissible: completed, no slip above
  5 mm, the forward speed within ``GAIT_LIMITS`` of its command, the tilt
  under its bound, the lateral drift under 10 % of the distance, commanded
  torques over the limits at ≤ 0.1 % of the samples; the least planar
  velocity RMS (``velocity_rms_mps``), ties within 1 % to the least cost
  of transport; if none is admissible, the completed run of least velocity
  RMS.

The chosen gains are what ``diagrams/baselines.yaml`` stores and
``quad-drake compare`` runs; every run of the search is the record
(``diagrams/tuning_record.json``), and a test checks that each stored gain
is its record's choice. One simulation per process.
"""

import concurrent.futures
import copy
import dataclasses
import hashlib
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
from quad_drake.forces.convex_mpc import ConvexMpc
from quad_drake.motion.crawl import Crawl
from quad_drake.motion.gait import Gait
from quad_drake.scenario import ScenarioError, load_scenario, scenario_to_yaml
from quad_drake.robot.similarity import Similarity, scaled, transferred
from quad_drake.simulation import simulate

# Family -> its tuning scenario in diagrams/scenarios.yaml: the paper robot's
# three, and the A1's and the Go1's own standing and crawling (a shipped
# robot's family is "<robot>_<kind>"; a robot without its own is compared
# with the paper robot's sets carried to it by the defaults' rule).
FAMILIES = {"stance": "tune_stance", "realistic": "tune_realistic", "crawl": "tune_crawl",
            "a1_stance": "tune_a1_stance", "a1_crawl": "tune_a1_crawl",
            "go1_stance": "tune_go1_stance", "go1_crawl": "tune_go1_crawl",
            "a1_trot": "tune_a1_trot", "go1_trot": "tune_go1_trot",
            "a1_pace": "tune_a1_pace", "a1_bound": "tune_a1_bound"}
# The families of the dynamic gaits (a robot's "<robot>_<pattern>").
GAIT_FAMILIES = ("a1_trot", "go1_trot", "a1_pace", "a1_bound")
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
# The dynamic gaits' searches, as SEARCHES: a row's starting config (the
# gains `a1_trot` and `a1_trot_paper_law` were given by hand, the law's
# force integral `a1_stand_push`'s; unset fields filled in for the
# family's robot) and its gain groups; a gain "f[i]" is
# entry i of the list field f. The MPC's state weights [roll, pitch, yaw, x,
# y, z, ω_x, ω_y, ω_z, v_x, v_y, v_z] in five groups (its zero weights stay
# zero), the leg controller's stance stiffness kp_stance = 0 likewise.
GAIT_SEARCHES = {
    "convex_mpc": (ConvexMpc(state_weights=[2.5, 10.0, 10.0, 2.0, 2.0, 50.0,
                                            0.0, 0.0, 0.3, 1.0, 1.0, 0.1]),
                   (("state_weights[0]", "state_weights[1]"),
                    ("state_weights[2]", "state_weights[8]"),
                    ("state_weights[3]", "state_weights[4]", "state_weights[5]"),
                    ("state_weights[9]", "state_weights[10]", "state_weights[11]"),
                    ("max_position_error",))),
    "task_space_pd": (TaskSpacePd(kp=3000.0, kd=40.0, kp_stance=0.0, kd_stance=5.0),
                      (("kp",), ("kd",), ("kd_stance",))),
    "fuzzy_adaptive_hybrid": (
        FuzzyAdaptive(K_f=1.0, omega=0.0, K_force_integral=178.88543819998318,
                      gamma1=1.0, gamma2=1.0,
                      K_x=40.0, Lambda=75.0, K_x_stance=1.0, Lambda_stance=5.0),
        (("K_x",), ("Lambda",), ("K_x_stance", "Lambda_stance"), ("K_f",),
         ("gamma1", "gamma2"), ("K_force_integral",))),
}
# The searches whose config is the force problem (tuned before the rest).
FORCE_SEARCHES = ("convex_mpc",)
# pattern -> (largest |mean speed / command − 1|, largest tilt in deg).
GAIT_LIMITS = {"trot": (0.10, 5.0), "pace": (0.15, 10.0), "bound": (0.15, 10.0),
               "pronk": (0.15, 10.0), "walk": (0.10, 5.0)}
MAX_DRIFT_FRACTION = 0.10
MAX_TORQUE_OVER_LIMIT = 1e-3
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
    if isinstance(scenario.motion, Gait):
        kind = scenario.motion.pattern
    elif isinstance(scenario.motion, Crawl):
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
    # A dynamic gait's tuned convex MPC, every row's force problem; unset:
    # the scenario's own.
    force_optimizer: typing.Optional[ConvexMpc] = None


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


def searches_of(family) -> dict:
    """The searches of a family: GAIT_SEARCHES for a dynamic gait's,
    SEARCHES for the rest."""
    return GAIT_SEARCHES if family in GAIT_FAMILIES else SEARCHES


def search_base(name, scenario, family=None):
    """The starting config of search ``name`` on the robot of the tuning
    ``scenario``: SEARCHES' carried to it by the defaults' rule (the paper
    robot's as it is), GAIT_SEARCHES' with its unset fields filled in."""
    similarity = Similarity.of(scenario.description(), scenario.plant_step())
    if family in GAIT_FAMILIES:
        return scaled(GAIT_SEARCHES[name][0], similarity)
    return transferred(SEARCHES[name][0], similarity)


def _parse_gain(name):
    """("f", None) for a gain "f", ("f", i) for "f[i]"."""
    if name.endswith("]"):
        field_name, index = name[:-1].split("[")
        return field_name, int(index)
    return name, None


def gain_value(config, name) -> float:
    """The value of gain ``name`` ("f" or "f[i]") in ``config``."""
    field_name, index = _parse_gain(name)
    value = getattr(config, field_name)
    return value if index is None else value[index]


def with_gains(config, gains):
    """A copy of ``config`` with the {gain: value} of ``gains`` set."""
    changes = {}
    for name, value in gains.items():
        field_name, index = _parse_gain(name)
        if index is None:
            changes[field_name] = value
        else:
            entries = list(changes.get(field_name, getattr(config, field_name)))
            entries[index] = value
            changes[field_name] = entries
    return dataclasses.replace(copy.deepcopy(config), **changes)


def gains_of(base, groups, exponents) -> dict:
    """{gain: value} of ``base``'s groups scaled by 2^exponent each."""
    return {name: gain_value(base, name) * 2.0 ** e
            for group, e in zip(groups, exponents) for name in group}


def _run(scenario_file, family, configs):
    """One tuning run's row (in a worker process): the family's tuning
    scenario with ``configs`` ({scenario field: config}); an error is a row
    too."""
    try:
        return _simulated_row(scenario_file, family, configs)
    except Exception as e:  # a failure is a result of the search, not its end
        return {"status": f"error: {type(e).__name__}: {' '.join(str(e).split())[:300]}",
                "admissible": False, "in_contact": False}


def _gait_admissible(metrics, pattern) -> bool:
    speed_error, tilt = GAIT_LIMITS[pattern]
    return (metrics["speed_error_fraction"] <= speed_error
            and metrics["max_tilt_deg"] <= tilt
            and metrics["lateral_drift_fraction"] <= MAX_DRIFT_FRACTION
            and metrics["torque_over_limit_fraction"] <= MAX_TORQUE_OVER_LIMIT)


def _simulated_row(scenario_file, family, configs):
    scenario = load_scenario(scenario_file, FAMILIES[family])
    for name, config in configs.items():
        setattr(scenario, name, config)
    result = simulate(scenario)
    logs = result.logs
    metrics = run_metrics(logs, result.simulated_time / max(result.wall_time, 1e-9),
                          scenario.description().effort_limits, scenario.true_mass())
    fast_enough = True
    if isinstance(scenario.motion, Gait):
        # Feet leave the ground by plan, and no support polygon holds a trot.
        in_contact = True
        fast_enough = _gait_admissible(metrics, scenario.motion.pattern)
    else:
        in_contact = not contact_lost(logs)
    if isinstance(scenario.motion, Crawl):
        speed = metrics.get("mean_speed_mps", float("nan"))
        fast_enough = speed >= MIN_SPEED_FRACTION * scenario.motion.for_robot(
            scenario.description()).forward_speed
    admissible = bool(result.status == "completed" and in_contact and fast_enough
                      and metrics["max_slip_m"] <= MAX_SLIP_M)
    return {"status": result.status, "in_contact": in_contact, "admissible": admissible,
            **{k: (None if isinstance(v, float) and not math.isfinite(v) else v)
               for k, v in metrics.items()}}


def choose(rows, family=None):
    """The criterion of the module docstring: the admissible row with the
    least foot RMS, ties within 1 % to the least force RMS; else the
    completed row with the least slip (a gait family's: velocity RMS, ties
    to the cost of transport; else least velocity RMS); None if no run
    completed."""
    score, tie, fallback = (("velocity_rms_mps", "cost_of_transport_measured",
                             "velocity_rms_mps") if family in GAIT_FAMILIES
                            else ("foot_rms_m", "force_rms_N", "max_slip_m"))
    admissible = [row for row in rows if row["admissible"]]
    if not admissible:
        completed = [row for row in rows if row["status"] == "completed"]
        return min(completed, key=lambda row: row[fallback]) if completed else None
    best = min(row[score] for row in admissible)
    return min((row for row in admissible if row[score] <= 1.01 * best),
               key=lambda row: row[tie])


def coordinate_search(base, groups, budget=BUDGET, family=None):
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
            best = choose(rows, family)
            current = tuple(best["exponents"]) if best else start
            points = fresh([current[:g] + (current[g] + sign * step,) + current[g + 1:]
                            for sign in (1.0, -1.0)])[:budget - spent]
            if not points:
                continue
            new = yield points
            rows += new
            spent += sum(r["status"] != "invalid" for r in new)
            after = choose(rows, family)
            improved = improved or (after is not None and tuple(after["exponents"]) != current)
            if spent >= budget:
                break
        if not improved:
            step /= 2.0


def _record(out_dir, rows, budget, done):
    """``tuning.json``: one run per line (the project keeps it as
    ``diagrams/tuning_record.json``)."""
    head = json.dumps({"budget": budget, "complete": done,
                       "criterion": "quad_drake/tuning.py, module docstring"})[:-1]
    lines = ",\n".join("  " + json.dumps(row) for row in rows)
    write_atomically(Path(out_dir) / "tuning.json", f"{head},\n \"runs\": [\n{lines}\n]}}\n")


def _key(row):
    return (row["family"], row["controller"], tuple(row["exponents"]),
            json.dumps(row.get("force_problem_gains", {}), sort_keys=True),
            row.get("scenario_digest"))


def scenario_digest(scenario) -> str:
    """A digest of a tuning scenario's resolved YAML: a recorded run is
    reused only for the scenario it ran."""
    return hashlib.sha256(scenario_to_yaml(scenario).encode()).hexdigest()[:16]


def tune(scenario_file, out_dir, workers=2, progress=sys.stderr, families=tuple(FAMILIES),
         searches=None, budget=BUDGET):
    """Runs every search of every family (``searches``: names to run, default
    every one of each family's), all at once on ``workers`` processes, a
    gait's force problem first (``FORCE_SEARCHES``) and its trackers with
    the chosen one; writes ``tuning.json`` (every run, after every round of
    the searches, so that a stopped tuning keeps what it ran) and
    ``baselines.yaml`` (the choice) to ``out_dir``; returns (the chosen
    ``Baselines``, the rows). Rerun on the same ``out_dir`` it takes the
    runs already recorded there instead of simulating them again (the
    searches are deterministic, so they ask for the same points), and keeps
    the recorded families it is not asked to tune, so that one family can
    be tuned again on a copy of the project's record."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    recorded = []
    if (out_dir / "tuning.json").exists():
        recorded = [{k: v for k, v in r.items() if k != "chosen"} for r in json.loads(
            (out_dir / "tuning.json").read_text())["runs"]]
    kept = [r for r in recorded if r["family"] not in families and r["family"] in FAMILIES]
    cache = {_key(r): r for r in recorded if r["status"] != "invalid"}
    tuning_scenarios = {family: load_scenario(scenario_file, FAMILIES[family])
                        for family in families}
    digests = {family: scenario_digest(scenario) for family, scenario in tuning_scenarios.items()}
    bases = {(family, name): search_base(name, tuning_scenarios[family], family)
             for family in families for name in searches_of(family)
             if searches is None or name in searches}
    rows = list(kept)
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=context) as pool:
        # The force problems' searches first, then the trackers' on them.
        for force_stage in (True, False):
            stage_bases = {key: base for key, base in bases.items()
                           if (key[1] in FORCE_SEARCHES) == force_stage}
            forces = {family: _chosen_force_problem(rows, bases, family)
                      for family in families}
            rows += _run_searches(pool, scenario_file, stage_bases, forces, digests, cache,
                                  rows, budget, out_dir, progress)
    progress.write("\n")
    chosen = Baselines()
    for family in FAMILIES:
        family_rows = [r for r in rows if r["family"] == family]
        if not family_rows:
            continue
        scenario = tuning_scenarios.get(family) or load_scenario(scenario_file,
                                                                 FAMILIES[family])
        tuned = BaselineSet(family=family, scenario=FAMILIES[family],
                            time_step=float(scenario.plant_config.time_step))
        for name in searches_of(family):
            best = choose([r for r in family_rows if r["controller"] == name], family)
            if best is None:
                continue
            config = with_gains(search_base(name, scenario, family), best["gains"])
            best["chosen"] = True
            if name in FORCE_SEARCHES:
                tuned.force_optimizer = config
            else:
                tuned.controllers[name] = config
        chosen.sets.append(tuned)
    _record(out_dir, rows, budget, done=True)
    write_atomically(out_dir / "baselines.yaml", BASELINES_HEADER + yaml_dump_typed(chosen))
    return chosen, rows


def _chosen_force_problem(rows, bases, family):
    """The chosen force problem of a family whose force problem was
    searched, as ({"force_optimizer": config}, its gains), else ({}, {})."""
    for name in FORCE_SEARCHES:
        best = choose([r for r in rows if r["family"] == family and r["controller"] == name],
                      family)
        if (family, name) in bases and best is not None:
            return ({"force_optimizer": with_gains(bases[(family, name)], best["gains"])},
                    best["gains"])
    return {}, {}


def _run_searches(pool, scenario_file, bases, forces, digests, cache, recorded_rows, budget,
                  out_dir, progress):
    """The coordinate searches of ``bases`` ({(family, name): start}) run
    together; ``forces`` {family: scenario fields every run of the family
    takes, and their gains}, ``digests`` {family: its tuning scenario's
    digest}; the new rows (a tracker's with the force problem's gains it
    ran with)."""
    active = {key: coordinate_search(base, searches_of(key[0])[key[1]][1], budget, key[0])
              for key, base in bases.items()}
    requests = {key: search.send(None) for key, search in active.items()}
    rows, done_runs = [], 0
    while requests:
        futures = {}
        results = {key: [] for key in requests}
        for (family, name), points in requests.items():
            base, groups = bases[(family, name)], searches_of(family)[name][1]
            for exponents in points:
                gains = gains_of(base, groups, exponents)
                row = {"family": family, "controller": name, "gains": gains,
                       "exponents": list(exponents), "scenario_digest": digests[family]}
                fixed, fixed_gains = forces[family]
                if fixed and name not in FORCE_SEARCHES:
                    row["force_problem_gains"] = fixed_gains
                config = with_gains(base, gains)
                try:
                    config.validate()
                except ValueError as e:
                    results[(family, name)].append(row | {
                        "status": "invalid", "why": str(e), "admissible": False})
                    continue
                if _key(row) in cache:
                    results[(family, name)].append(cache[_key(row)])
                    continue
                field_name = "force_optimizer" if name in FORCE_SEARCHES else "controller"
                configs = {**fixed, field_name: config}
                futures[pool.submit(_run, str(scenario_file), family, configs)] = \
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
        _record(out_dir, recorded_rows + rows, budget, done=False)
        for key, new in results.items():
            try:
                requests[key] = active[key].send(new)
            except StopIteration:
                pass
    return rows


def format_tuning(rows) -> str:
    """A markdown table of every run, the chosen ones marked."""
    lines = ["| family | controller | gains | foot RMS (mm) | force RMS (N) | max slip (mm) "
             "| velocity RMS (m/s) | admissible | chosen |", "|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        gains = ", ".join(f"{k} {v:.4g}" for k, v in row["gains"].items())
        if row["status"] == "invalid":
            lines.append(f"| {row['family']} | {row['controller']} | {gains} | invalid "
                         f"| | | | no | |")
            continue
        cell = (lambda key, scale: "–" if row.get(key) is None
                else f"{scale * row[key]:.3f}")
        lines.append(
            f"| {row['family']} | {row['controller']} | {gains} | "
            f"{cell('foot_rms_m', 1e3)} | {cell('force_rms_N', 1)} | "
            f"{cell('max_slip_m', 1e3)} | {cell('velocity_rms_mps', 1)} | "
            f"{'yes' if row['admissible'] else 'no'} | "
            f"{'**yes**' if row.get('chosen') else ''} |")
    return "\n".join(lines)
