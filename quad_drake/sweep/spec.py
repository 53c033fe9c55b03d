"""Sweep files: which scenarios a sweep runs, resolved into one scenario each.

A sweep file (YAML) holds:

    base:                      # the scenario every run starts from
      scenario_name: paper     # from the default scenario file, or
      scenario_file: F         #   from this one (relative to the sweep file)
      scenario_text: "{duration: 6.0}"   # optional overrides
    controllers: compared      # optional: "compared" (the rows quad-drake
                               #   compare runs for the base's family, the
                               #   oracle with the truth as its belief, left
                               #   out of sweeps over the belief), a
                               #   list of tagged configs, or a map name ->
                               #   config; default: the base's controller
    seeds: 3                   # random_seed 0 … seeds−1 for every point
    grid:                      # dotted scenario path -> values; the product
      disturbance.amplitude: [15.0, 60.0]
    random:                    # and/or seeded random points: with a grid,
      samples: 20              #   these samples at every grid point (the
      seed: 0                  #   same draws at each: paired cells)
      paths: {disturbance.amplitude: {uniform: [0.0, 150.0]},
              ground_friction: {choice: [0.3, 0.6]}}
      skip_invalid: false      #   true: a point whose scenario does not
                               #   validate is left out (counted in the
                               #   report) instead of an error
    success:                   # optional: what a surviving run is
      max_slip_m: 0.01         #   metric -> its largest value (any metric of
      max_tilt_deg: 5.0        #   run_metrics, e.g. recovery_error_m)
      require_contact: true    #   every foot down throughout (a walk: the
                               #   support kept); false for push recovery
    report:                    # optional
      split_by: push_support_legs   # a metric whose values split the tables
      worst: {min_stability_margin_m: min}  # per swept value, each metric's
                                    #   worst (min or max) over the runs

Each run is the base scenario with the point's values, the controller and
the seed applied, checked as any scenario is; its id is a hash of its
resolved YAML, so that a rerun finds the runs already done.
"""

import copy
import hashlib
import itertools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed, yaml_load

from quad_drake.analysis.metrics import METRIC_NAMES
from quad_drake.comparison import (
    DEFAULT_BASELINES_FILE, belief_overrides, compared_controllers)
from quad_drake.scenario import (
    Scenario, ScenarioError, load_scenario, read_yaml, scenario_to_yaml, with_overrides)

KEYS = ("base", "controllers", "seeds", "grid", "random", "success", "report")
BASE_KEYS = ("scenario_name", "scenario_file", "scenario_text")
RANDOM_KEYS = ("samples", "seed", "paths", "skip_invalid")
REPORT_KEYS = ("split_by", "worst")


@dataclass
class Run:
    """One run of a sweep."""

    id: str
    # The resolved scenario, as YAML.
    scenario_yaml: str
    # Dotted path -> value of this run's point.
    point: dict
    controller: str
    seed: int


@dataclass
class SweepSpec:
    """A parsed sweep file."""

    name: str
    paths: list
    runs: list
    # Metric -> largest value a surviving run may have.
    success: dict = field(default_factory=lambda: {"max_slip_m": 0.01, "max_tilt_deg": 5.0})
    # Whether a surviving run keeps every foot down (a walk: its support).
    require_contact: bool = True
    # A metric whose values split the report's tables, or None.
    split_by: str | None = None
    # The grid's paths (the rest of ``paths`` are random).
    grid_paths: list = field(default_factory=list)
    # Metric -> "min" or "max": the report's worst value per swept value.
    worst: dict = field(default_factory=dict)
    # (point, error) of each random point left out as not validating.
    refused: list = field(default_factory=list)


def _nested(point: dict) -> dict:
    """{"a.b": 1, "a.c": 2} -> {"a": {"b": 1, "c": 2}}."""
    tree = {}
    for path, value in point.items():
        node = tree
        *parents, leaf = path.split(".")
        for key in parents:
            node = node.setdefault(key, {})
        node[leaf] = value
    return tree


def _require_map(value, where, keys):
    if not isinstance(value, dict):
        raise ScenarioError(f"{where}: expected a map, got {value!r}")
    for key in value:
        if key not in keys:
            raise ScenarioError(f"{where}.{key}: unknown key; known keys: {', '.join(keys)}")
    return value


def _points(data, where):
    """The sweep's points: the grid's product, the random samples, or both
    (every grid point with each sample); (paths, grid paths, points)."""
    if "grid" not in data and "random" not in data:
        raise ScenarioError(f"{where}: give a grid, random points or both")
    grid_paths, grid_points = [], [{}]
    if "grid" in data:
        grid = data["grid"]
        if not isinstance(grid, dict) or not grid:
            raise ScenarioError(f"{where}: grid: give at least one path")
        for path, values in grid.items():
            if not isinstance(values, list) or not values:
                raise ScenarioError(f"{where}: grid.{path}: expected a non-empty list")
        grid_paths = list(grid)
        grid_points = [dict(zip(grid_paths, values))
                       for values in itertools.product(*grid.values())]
    if "random" not in data:
        return grid_paths, grid_paths, grid_points
    random_paths, samples = _random_points(data, where)
    if set(random_paths) & set(grid_paths):
        raise ScenarioError(f"{where}: random.paths: "
                            f"{sorted(set(random_paths) & set(grid_paths))} also in the grid")
    return (grid_paths + random_paths, grid_paths,
            [g | r for g in grid_points for r in samples])


def _random_points(data, where):
    """The random paths and their seeded samples."""
    spec = _require_map(data["random"], f"{where}: random", RANDOM_KEYS)
    samples, seed = spec.get("samples"), spec.get("seed", 0)
    if not isinstance(samples, int) or isinstance(samples, bool) or samples < 1:
        raise ScenarioError(f"{where}: random.samples: expected an integer >= 1, got {samples!r}")
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise ScenarioError(f"{where}: random.seed: expected an integer, got {seed!r}")
    laws = spec.get("paths")
    if not isinstance(laws, dict) or not laws:
        raise ScenarioError(f"{where}: random.paths: give at least one path")
    rng = np.random.default_rng(seed)
    draws = {}
    for path, law in laws.items():
        law = _require_map(law, f"{where}: random.paths.{path}", ("uniform", "choice"))
        if len(law) != 1:
            raise ScenarioError(f"{where}: random.paths.{path}: give uniform or choice")
        if "uniform" in law:
            bounds = law["uniform"]
            if (not isinstance(bounds, list) or len(bounds) != 2
                    or not all(isinstance(b, (int, float)) for b in bounds)
                    or not bounds[0] < bounds[1]):
                raise ScenarioError(f"{where}: random.paths.{path}.uniform: expected "
                                    f"[lo, hi] with lo < hi, got {bounds!r}")
            draws[path] = [float(x) for x in rng.uniform(bounds[0], bounds[1], samples)]
        else:
            choices = law["choice"]
            if not isinstance(choices, list) or not choices:
                raise ScenarioError(f"{where}: random.paths.{path}.choice: expected a "
                                    "non-empty list")
            draws[path] = [choices[i] for i in rng.integers(len(choices), size=samples)]
    paths = list(laws)
    return paths, [{p: draws[p][i] for p in paths} for i in range(samples)]


def _untyped_controller(config) -> dict:
    """A controller config as YAML reads a tagged map: fields and "_tag"."""
    dumped = yaml_load(data=yaml_dump_typed(Scenario(controller=config)))["controller"]
    # The union's first type is written without its tag.
    return dict(dumped or {}, _tag=f"!{type(config).__name__}")


def _controllers(data, base, where, baselines_file):
    """name -> override map {"controller": tagged config}, or None for the
    base's own controller."""
    value = data.get("controllers")
    if value is None:
        return {type(base.controller).__name__: None}
    if value == "compared":
        configs, _ = compared_controllers(base, baselines_file)
        return {name: {"controller": _untyped_controller(config), **belief_overrides(name)}
                for name, config in configs.items()}
    if isinstance(value, list):
        named, counts = {}, {}
        for entry in value:
            tag = entry.get("_tag", "!?")[1:] if isinstance(entry, dict) else "?"
            counts[tag] = counts.get(tag, 0) + 1
            named[tag if counts[tag] == 1 else f"{tag}_{counts[tag]}"] = entry
        value = named
    if not isinstance(value, dict) or not value:
        raise ScenarioError(f"{where}: controllers: expected \"compared\", a list of tagged "
                            f"configs or a map of them, got {value!r}")
    return {name: {"controller": entry} for name, entry in value.items()}


def load_sweep(filename, default_scenario_file) -> SweepSpec:
    """Parses and resolves a sweep file; raises ScenarioError naming the
    file and the key of the first problem."""
    filename = Path(filename)
    where = str(filename)
    data = read_yaml(f"cannot read sweep file {filename}", filename=filename)
    _require_map(data, where, KEYS)
    base_spec = _require_map(data.get("base"), f"{where}: base", BASE_KEYS)
    if "scenario_name" not in base_spec:
        raise ScenarioError(f"{where}: base.scenario_name: required")
    scenario_file = base_spec.get("scenario_file")
    scenario_file = (filename.parent / scenario_file) if scenario_file else default_scenario_file
    try:
        base = load_scenario(scenario_file, base_spec["scenario_name"],
                             base_spec.get("scenario_text", "{}"))
    except ScenarioError as e:
        raise ScenarioError(f"{where}: base: {e}") from e
    seeds = data.get("seeds", 1)
    if not isinstance(seeds, int) or isinstance(seeds, bool) or seeds < 1:
        raise ScenarioError(f"{where}: seeds: expected an integer >= 1, got {seeds!r}")
    success = dict(SweepSpec.__dataclass_fields__["success"].default_factory())
    given = dict(data.get("success") or {})
    if not isinstance(data.get("success") or {}, dict):
        raise ScenarioError(f"{where}: success: expected a map")
    require_contact = given.pop("require_contact", True)
    if not isinstance(require_contact, bool):
        raise ScenarioError(f"{where}: success.require_contact: expected true or false")
    known = set(METRIC_NAMES)
    for key, value in given.items():
        if key not in known:
            raise ScenarioError(f"{where}: success.{key}: unknown metric; known: "
                                f"require_contact, {', '.join(sorted(known))}")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value >= 0:
            raise ScenarioError(f"{where}: success.{key}: expected a number >= 0")
        success[key] = float(value)
    report = _require_map(data.get("report") or {}, f"{where}: report", REPORT_KEYS)
    split_by = report.get("split_by")
    if split_by is not None and split_by not in known:
        raise ScenarioError(f"{where}: report.split_by: unknown metric {split_by!r}")
    worst = report.get("worst") or {}
    if not isinstance(worst, dict):
        raise ScenarioError(f"{where}: report.worst: expected a map metric -> min or max")
    for key, sense in worst.items():
        if key not in known:
            raise ScenarioError(f"{where}: report.worst.{key}: unknown metric")
        if sense not in ("min", "max"):
            raise ScenarioError(f"{where}: report.worst.{key}: expected min or max, "
                                f"got {sense!r}")
    skip_invalid = (data.get("random") or {}).get("skip_invalid", False)
    if not isinstance(skip_invalid, bool):
        raise ScenarioError(f"{where}: random.skip_invalid: expected true or false")
    paths, grid_paths, points = _points(data, where)
    controllers = _controllers(data, base, where, DEFAULT_BASELINES_FILE)
    if data.get("controllers") == "compared":
        # The oracle's belief is the truth: in a sweep over the belief its
        # runs would all be one run.
        for name in list(controllers):
            if any(path.split(".")[0] in belief_overrides(name) for path in paths):
                del controllers[name]
    runs, refused = [], []
    for point, (name, controller), seed in itertools.product(
            points, controllers.items(), range(seeds)):
        overrides = _nested(point)
        if controller is not None:
            overrides.update(copy.deepcopy(controller))
        overrides["random_seed"] = seed
        label = f"{where}: point {point}, controller {name}, seed {seed}"
        try:
            scenario = with_overrides(base, overrides, label)
        except ScenarioError as e:
            if not skip_invalid:
                raise
            refused.append((point, str(e).removeprefix(label + ": ")))
            continue
        text = scenario_to_yaml(scenario)
        runs.append(Run(id=hashlib.sha256(text.encode()).hexdigest()[:16],
                        scenario_yaml=text, point=point, controller=name, seed=seed))
    if refused and not runs:
        raise ScenarioError(f"{where}: every point is refused; the first: {refused[0][1]}")
    return SweepSpec(name=filename.stem, paths=paths, runs=runs, success=success,
                     require_contact=require_contact, split_by=split_by,
                     grid_paths=grid_paths, worst=worst, refused=refused)
