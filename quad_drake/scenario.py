"""Scenarios: everything a run depends on, as typed YAML.

``diagrams/scenarios.yaml`` holds named scenarios, each a map read into
``Scenario`` with ``pydrake.common.yaml.yaml_load_typed`` on top of the
defaults below; ``--scenario_text`` overrides fields afterwards, as in Drake's
``examples/hardware_sim``. The controller and the motion are tagged unions,
chosen by their config's type: ``controller: !FuzzyAdaptive {K_f: 1.0}``.
"""

import dataclasses
import math
import typing
from dataclasses import dataclass, field

import numpy as np
import yaml

from pydrake.common.yaml import yaml_dump, yaml_dump_typed, yaml_load, yaml_load_typed
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.analysis import SimulatorConfig

from quad_drake.control.nominal_model import NominalModel, check_kinematic_error
from quad_drake.control.pd_gravity import PdGravity
from quad_drake.controllers import ControllerConfig
from quad_drake.estimation.contact import ContactDetection
from quad_drake.estimation.feet import FOOT_SENSING
from quad_drake.estimation.trunk import TrunkEstimator
from quad_drake.forces.network import ForceOptimizerConfig
from quad_drake.forces.optimizer import (
    ForceProblemConfig, check_initial_wrench, initial_wrench_problem)
from quad_drake.forces.push_observer import PushObserverConfig
from quad_drake.forces.wrench import PUSH_KNOWLEDGE
from quad_drake.forces.balance_qp import BalanceQp
from quad_drake.motion.crawl import Crawl
from quad_drake.motion.gait import Gait
from quad_drake.motion.registry import MotionConfig
from quad_drake.motion.stance import Stance
from quad_drake.plant.disturbance import DisturbanceConfig, Sinusoid
from quad_drake.plant.model import Payload
from quad_drake.plant.sensors import SensorNoise
from quad_drake.robot.config import Robot
from quad_drake.robot.description import RobotDescription, described
from quad_drake.robot.similarity import Similarity, filled_in, scaled
from quad_drake.terrain import Flat, Slope, Steps, TerrainConfig


TORQUE_SENSING = ("contact", "none")
TRUNK_STATE_SOURCES = ("estimated", "truth")


class ScenarioError(ValueError):
    """A scenario file, name or field that cannot be used."""


@dataclass
class Scenario:
    """One simulation run."""

    # Simulated time (s).
    duration: float = 2.0
    # The robot (truth: its model file is the plant; the belief starts
    # from its description): a shipped one by name, or a user's URDF with
    # its names (quad_drake.robot.config.Robot, docs/design.md "Robots").
    robot: Robot = field(default_factory=Robot)
    # The controller, chosen by its config's tag, each with its own gains:
    # !FuzzyAdaptive (the paper), !PdGravity, !ComputedTorque (with a wrong
    # model by default, the oracle with mass_scale 1 and kinematic_error 0),
    # !ZeroTorque (no torque, for timing). See quad_drake.controllers.
    controller: ControllerConfig = field(default_factory=PdGravity)
    # The desired foot motion, chosen by its config's tag: !Stance, !Sway.
    motion: MotionConfig = field(default_factory=Stance)
    # Seed of the Context's random generator (sensor noise).
    random_seed: int = 0
    # Weld the trunk to the world at the stance height (single-leg test rig).
    weld_trunk: bool = False
    # The plant (truth): discrete SAP with point contact at 1 ms by default.
    plant_config: MultibodyPlantConfig = field(
        default_factory=lambda: MultibodyPlantConfig(
            time_step=1e-3, discrete_contact_approximation="sap",
            contact_model="point"))
    # Drake's simulator and integrator for the continuous states. The force
    # network is stiff (eigenvalues to ≈ 3 Λ_rnn, complex): fixed-step RK3
    # at h Λ_rnn = 0.25, half its stability limit (docs/results.md).
    simulator_config: SimulatorConfig = field(
        default_factory=lambda: SimulatorConfig(
            integration_scheme="runge_kutta3", max_step_size=5e-4,
            use_error_control=False, target_realtime_rate=0.0,
            publish_every_time_step=False))
    # The external push on the trunk, chosen by its config's tag:
    # !Sinusoid (the paper's; an untagged map) or !Impulse (a force pulse).
    disturbance: DisturbanceConfig = field(default_factory=Sinusoid)
    # Measurement noise of the sensors (all zero: noise-free).
    sensor_noise: SensorNoise = field(default_factory=SensorNoise)
    # Where the belief's foot positions x_foot, xdot_foot come from:
    # "exact" (the paper's premise: a foot sensor independent of the
    # kinematic model, with the encoders' noise), "encoders" (A(q) θ_b from
    # the encoders and the fixed believed lengths θ_b, as a robot computes
    # them) or "adapted" (the same with the controller's current θ̂).
    # quad_drake.estimation.feet.
    foot_sensing: str = "exact"
    # "contact": a joint-torque sensor reads the contact torques Jᵀ F (up to
    # the force noise; the paper's premise for e_J, eq. (31)); "none": no
    # such sensor (the A1, Go1), the adaptive law runs without e_J.
    torque_sensing: str = "contact"
    # The thresholds of the belief's contact flags on the measured normal
    # forces, by default set against the force noise
    # (quad_drake.estimation.contact).
    contact_detection: ContactDetection = field(default_factory=ContactDetection)
    # The trunk state estimator's gains and noise model (the IMU's attitude
    # filter and the legs' Kalman filter; quad_drake.estimation.trunk).
    trunk_estimator: TrunkEstimator = field(default_factory=TrunkEstimator)
    # What a controller reads as the trunk's state: "estimated" (the
    # trunk estimator's) or "truth" (the plant's: an oracle row of
    # `quad-drake compare`, never a robot's).
    trunk_state_source: str = "estimated"
    # The controller's belief about the robot (never read from the plant):
    # what it gets wrong; every unset field is the robot description's.
    nominal_model: NominalModel = field(default_factory=NominalModel)
    # What the force optimizer knows of the push: "measured" (the paper's
    # assumption: a force sensor at its point), "estimated" (from measured
    # signals by push_observer), "unknown" (the nominal weight alone).
    push_knowledge: str = "measured"
    # The momentum observer of push_knowledge: estimated.
    push_observer: PushObserverConfig = field(default_factory=PushObserverConfig)
    # The force problem, chosen by its tag: the foot-force distribution QP
    # and its neural network (eq. (22); an untagged map), or !ConvexMpc
    # (the field's MPC for dynamic gaits, quad_drake.forces.convex_mpc).
    force_optimizer: ForceProblemConfig = field(default_factory=ForceOptimizerConfig)
    # Kinematic uncertainty, relative per link: 3 entries (L1, L2, L3 of
    # every leg) or 12 (per leg and link, leg-major). The adaptive controller
    # starts from θ̂(0) = (1 + kinematic_error) · nominal link lengths, and
    # the baselines believe those lengths.
    kinematic_error: list[float] = field(default_factory=lambda: [0.1, 0.1, 0.1])
    # The ground's true Coulomb friction (truth; the force optimizer's mu is
    # what the controller believes).
    ground_friction: float = 0.6
    # The ground (truth: the plant's boxes, the starting stance on it),
    # chosen by its tag: !Flat {}, !Slope {angle_deg, heading_deg} or
    # !Steps {rise, run, count, start_x} (quad_drake.terrain).
    terrain: TerrainConfig = field(default_factory=Flat)
    # The ground the controller plans on and takes its feet's contact
    # frames from (belief); unset: the true terrain.
    believed_terrain: TerrainConfig | None = None
    # The trunk's attitude the stance is designed for: "level" (the
    # paper's), or "terrain": parallel to the ground under the stance (on a
    # slope; level on flat ground and stairs). The plant starts so on the
    # true terrain, the belief plans so on the believed one.
    trunk_attitude: str = "level"
    # Where the belief takes the trunk's attitude from wherever it turns
    # world-frame quantities (gravity, the push, the contact frames, the
    # measured forces) into the trunk frame: "design" (the trunk taken at
    # its designed attitude; level: the paper's premise), or "imu" (the
    # trunk estimator's roll and pitch; quad_drake.trunk_attitude).
    attitude_source: str = "design"
    # An unknown load on the trunk (truth only: the belief's mass is
    # nominal_model's): a point mass (kg) at p_BP in the trunk frame (m).
    payload: Payload = field(default_factory=Payload)
    # Rate of log.npz samples (Hz), rounded to a whole number of plant steps
    # (``period_of``).
    log_rate: float = 200.0
    # Frame rate of the Meshcat recording (frames per simulated second),
    # rounded the same way.
    recording_rate: float = 32.0
    # The run stops early ("fell") when the trunk frame's origin drops
    # below this height over the true terrain under it (m); unset: half
    # the robot's stance height.
    fall_height: float | None = None
    # The run stops early ("infeasible", naming the cause) when the desired
    # wrench stays unresistible by the stance feet longer than this (s);
    # unset: never (a robot may ride out a lifted foot, as paper_realistic's
    # does for 0.8 s at a time), and a wrench unresistible at t = 0 is a
    # scenario error.
    infeasible_after: float | None = None

    def period_of(self, rate) -> float:
        """1/rate (s) rounded to a whole number of plant steps (for a
        discrete plant): an event between two steps would split the fixed
        steps of the continuous states' integrator, and a recorded run
        would differ from an unrecorded one."""
        step = self.plant_config.time_step
        if not step > 0:
            return 1.0 / rate
        return max(1, round(1.0 / (rate * step))) * step

    def plant_step(self) -> float:
        """The step (s) at which the controllers and sensors sample: the
        plant's, or 1 ms for a continuous plant."""
        return self.plant_config.time_step or 1e-3

    def description(self) -> RobotDescription:
        """The robot's description (read once per process per robot)."""
        try:
            return described(self.robot)
        except ValueError as e:
            raise ScenarioError(str(e)) from None

    def true_mass(self) -> float:
        """The simulated robot's mass with its payload (kg; truth, for the
        metrics)."""
        return float(self.description().total_mass + self.payload.mass)

    def force_problem(self):
        """``force_optimizer`` with the fields its robot decides filled in
        (``for_robot``: the network's bounds, the MPC's scaled times), as
        every reader of the force problem takes it."""
        try:
            return self.force_optimizer.for_robot(self.description())
        except ValueError as e:
            raise ScenarioError(f"force_optimizer.{e}") from None

    def filled_in(self) -> dict:
        """{dotted path: value} of every field of the controller, the motion
        and the force problem that the similarity rule filled in for this
        robot (``quad_drake.robot.similarity``; the controller's with its
        damping caps at the plant step), for summary.json."""
        description = self.description()
        out = {}
        for name, similarity in (
                ("controller", Similarity.of(description, self.plant_step())),
                ("motion", Similarity.of(description))):
            config = getattr(self, name)
            if hasattr(type(config), "SCALED"):
                # A controller with a rule of its own beyond the scaling.
                chosen = (config.for_robot(description, self.plant_step())
                          if name == "controller" and hasattr(config, "for_robot")
                          else scaled(config, similarity))
                out |= filled_in(config, chosen, f"{name}.")
        # The force problem's own rule (``for_robot``: the MPC's scaled
        # times, the network's bounds).
        return out | filled_in(self.force_optimizer, self.force_problem(), "force_optimizer.")

    def belief(self) -> NominalModel:
        """``nominal_model`` resolved against the robot's description,
        standing on the believed terrain."""
        try:
            resolved = self.nominal_model.resolve(self.description())
        except ValueError as e:
            raise ScenarioError(f"nominal_model.{e}") from None
        try:
            return resolved.on_terrain(self.believed_ground()).with_trunk(
                self.trunk_attitude, self.attitude_source)
        except ValueError as e:
            raise ScenarioError(str(e)) from None

    def believed_ground(self):
        """``believed_terrain``, or the true terrain where it is unset."""
        return self.terrain if self.believed_terrain is None else self.believed_terrain

    def push(self):
        """``disturbance`` with its point resolved: unset, the trunk's
        rear-middle point, between the rear hips."""
        if self.disturbance.p_BQ is not None:
            return self.disturbance
        p_BH = self.description().p_BH
        return dataclasses.replace(self.disturbance, p_BQ=[float(v) for v in 0.5 * (
            p_BH[2] + p_BH[3])])

    def fall_height_m(self) -> float:
        """The height (m) below which the run stops as fallen."""
        if self.fall_height is not None:
            return self.fall_height
        return 0.5 * self.description().stance_height

    def _check_start_on_flat(self):
        """Stairs start ahead of the robot: every foot of the stance (and
        its radius) on the ground before the first riser."""
        for name in ("terrain", "believed_terrain"):
            terrain = getattr(self, name)
            if not isinstance(terrain, Steps):
                continue
            d = self.description()
            front = float(np.max(d.p_BH[:, 0] + d.foot_radii))
            if not front < terrain.start_x:
                raise ScenarioError(f"{name}.start_x: the robot starts on the flat before "
                                    f"the first riser, its front feet reaching x = "
                                    f"{front:.3f} m; got start_x {terrain.start_x}")

    def _check_crawl_slope(self):
        """A crawl on a slope steeper than it is held to
        (``Crawl.max_slope_deg``), true or believed, is refused naming both
        fields."""
        if not isinstance(self.motion, Crawl):
            return
        for name in ("terrain", "believed_terrain"):
            terrain = getattr(self, name)
            if isinstance(terrain, Slope):
                try:
                    self.motion.check_slope(terrain.angle_deg)
                except ValueError as e:
                    raise ScenarioError(f"{name}.angle_deg, motion.max_slope_deg: {e}") from None

    def validate(self) -> "Scenario":
        """Raises ScenarioError naming the first unusable field; each
        config checks its own fields."""
        for name in ("duration", "log_rate", "recording_rate", "infeasible_after"):
            value = getattr(self, name)
            if value is None and name == "infeasible_after":
                continue
            if not 0 < value < float("inf"):
                raise ScenarioError(f"{name}: must be a finite number > 0, got {value}")
        # The project's plant is discrete (SAP); its step sets the samplers'.
        if not 0 < self.plant_config.time_step < float("inf"):
            raise ScenarioError(f"plant_config.time_step: must be a finite number > 0, "
                                f"got {self.plant_config.time_step}")
        if not 0 < self.simulator_config.max_step_size < float("inf"):
            raise ScenarioError(f"simulator_config.max_step_size: must be a finite number "
                                f"> 0, got {self.simulator_config.max_step_size}")
        for name in ("terrain", "believed_terrain"):
            try:
                if getattr(self, name) is not None:
                    getattr(self, name).validate()
            except ValueError as e:
                raise ScenarioError(f"{name}.{e}") from e
        try:
            self.description().stance_joint_positions(self.terrain, self.trunk_attitude)
        except ValueError as e:
            raise ScenarioError(str(e)) from None
        self._check_start_on_flat()
        stance_height = self.description().stance_height
        if not self.fall_height_m() < stance_height:
            raise ScenarioError(f"fall_height: must be below the stance height "
                                f"{stance_height} m, got {self.fall_height}")
        try:
            check_kinematic_error(self.kinematic_error)
        except ValueError as e:
            raise ScenarioError(f"kinematic_error: {e}") from e
        if not 0 < self.ground_friction < float("inf"):
            raise ScenarioError(
                f"ground_friction: must be a finite number > 0, got {self.ground_friction}")
        if isinstance(self.random_seed, bool) or not 0 <= self.random_seed < 2**32:
            raise ScenarioError(f"random_seed: must be an integer in [0, 2^32 - 1], "
                                f"got {self.random_seed}")
        if self.foot_sensing not in FOOT_SENSING:
            raise ScenarioError(f"foot_sensing: expected one of {', '.join(FOOT_SENSING)}, "
                                f"got {self.foot_sensing!r}")
        if self.torque_sensing not in TORQUE_SENSING:
            raise ScenarioError(f"torque_sensing: expected one of "
                                f"{', '.join(TORQUE_SENSING)}, got {self.torque_sensing!r}")
        if self.trunk_state_source not in TRUNK_STATE_SOURCES:
            raise ScenarioError(f"trunk_state_source: expected one of "
                                f"{', '.join(TRUNK_STATE_SOURCES)}, "
                                f"got {self.trunk_state_source!r}")
        if self.push_knowledge not in PUSH_KNOWLEDGE:
            raise ScenarioError(f"push_knowledge: expected one of "
                                f"{', '.join(PUSH_KNOWLEDGE)}, got {self.push_knowledge!r}")
        self.belief()
        if isinstance(self.motion, Gait) and isinstance(self.controller, BalanceQp):
            raise ScenarioError("controller: the balance QP reads x_des relative to the "
                                "planned trunk; a !Gait's x_des is relative to the estimated "
                                "one (quad_drake.motion.gait): choose a controller that "
                                "tracks F_des")
        for name in ("controller", "motion", "disturbance", "sensor_noise",
                     "force_optimizer", "push_observer", "trunk_estimator", "payload"):
            try:
                getattr(self, name).validate()
                if hasattr(getattr(self, name), "for_robot"):
                    getattr(self, name).for_robot(self.description())
            except ValueError as e:
                raise ScenarioError(f"{name}.{e}") from e
        self._check_crawl_slope()
        try:
            self.contact_detection.validate(self.sensor_noise.force_std)
        except ValueError as e:
            raise ScenarioError(f"contact_detection.{e}") from e
        if not self.weld_trunk and self.infeasible_after is None:
            # (With infeasible_after set, an unresistible start is a run
            # that stops "infeasible", as a sweep past the limit wants.)
            # The push as sensed at t = 0 (the body it acts on does not matter).
            push = self.disturbance.force_W(0.0)
            try:
                check_initial_wrench(initial_wrench_problem(
                    self.force_problem(), self.belief(), push, self.push().p_BQ,
                    self.push_knowledge))
            except ValueError as e:
                raise ScenarioError(f"nominal_model, disturbance, force_optimizer: {e}") from e
        return self


def _schema_fields(schema):
    """Field name -> type of a dataclass or of a Drake config struct."""
    if dataclasses.is_dataclass(schema):
        return typing.get_type_hints(schema)
    if hasattr(schema, "__fields__"):
        return {f.name: f.type for f in schema.__fields__}
    return None


def _union_members(expected):
    """The config types of a tagged union field, or None."""
    if typing.get_origin(expected) is not typing.Union:
        return None
    members = [t for t in typing.get_args(expected) if t is not type(None)]
    return members if all(_schema_fields(t) is not None for t in members) else None


def _checked(data, schema, path="", current=None) -> dict:
    """``data`` checked against a scenario schema, naming the first key that
    is unknown or of the wrong type (yaml_load_typed's own messages do not
    always name it), with every tagged union's tag filled in.

    ``current`` is the value the data will be merged onto. An untagged map
    for a tagged union means the current config's type (Drake's reader
    would take the union's first type), so that ``{controller: {K_x: 200}}``
    tunes the scenario's own controller."""
    fields = _schema_fields(schema)
    if not isinstance(data, dict):
        raise ScenarioError(f"{path or 'scenario'}: expected a map, got {data!r}")
    if "_tag" in data:
        raise ScenarioError(f"{path}: takes no type tag, got {data['_tag']}")
    result = {}
    for key, value in data.items():
        name = f"{path}.{key}" if path else key
        if key not in fields:
            raise ScenarioError(
                f"{name}: unknown key; known keys: {', '.join(fields)}")
        expected = fields[key]
        below = getattr(current, key, None)
        members = _union_members(expected)
        if members is not None and value is None and type(None) in typing.get_args(expected):
            result[key] = None
            continue
        if members is not None:
            if not isinstance(value, dict):
                raise ScenarioError(f"{name}: expected a tagged map such as "
                                    f"!{members[0].__name__} {{...}}, got {value!r}")
            value = dict(value)
            # `_replace: true`: the type's defaults and the given fields, not
            # the current config's values (with_overrides starts it afresh).
            replace = value.pop("_replace", False)
            if not isinstance(replace, bool):
                raise ScenarioError(f"{name}._replace: expected true or false, got {replace!r}")
            # Untagged: the current config's type, or (none set) the
            # union's first, as Drake's writer leaves it untagged.
            tag = value.pop("_tag", None) or (
                f"!{type(below).__name__}" if type(below) in members
                else f"!{members[0].__name__}")
            chosen = next((t for t in members if f"!{t.__name__}" == tag), None)
            if chosen is None:
                raise ScenarioError(
                    f"{name}: unknown type {tag}; choose one of "
                    f"{', '.join('!' + t.__name__ for t in members)}")
            value = _checked(value, chosen, name,
                             below if type(below) is chosen and not replace else None)
            value["_tag"] = tag
            if replace:
                value["_replace"] = True
        elif _schema_fields(expected) is not None:
            value = _checked(value, expected, name, below)
        elif typing.get_origin(expected) is list or (
                typing.get_origin(expected) is typing.Union
                and typing.get_origin(typing.get_args(expected)[0]) is list):
            if typing.get_origin(expected) is typing.Union and value is None:
                result[key] = value
                continue
            list_type = expected if typing.get_origin(expected) is list \
                else typing.get_args(expected)[0]
            (item,) = typing.get_args(list_type)
            if not isinstance(value, list) or not all(
                    _is_instance(v, item) for v in value):
                raise ScenarioError(
                    f"{name}: expected a list of {item.__name__}, got {value!r}")
            if item is float and not all(math.isfinite(float(v)) for v in value):
                raise ScenarioError(f"{name}: every entry must be finite, got {value}")
        else:
            optional = [t for t in typing.get_args(expected) if t is not type(None)]
            scalar = optional[0] if typing.get_origin(expected) is typing.Union \
                and len(optional) == 1 else expected
            if scalar in (float, int, bool, str) and not (
                    _is_instance(value, scalar) or (scalar is not expected and value is None)):
                raise ScenarioError(
                    f"{name}: expected {scalar.__name__}, got {value!r}")
            if scalar is float and value is not None and not math.isfinite(float(value)):
                raise ScenarioError(f"{name}: must be finite, got {value}")
        result[key] = value
    return result


def type_of_tag(schema, key, tag):
    """The member of ``schema``'s union field ``key`` named by ``tag`` (!Name)."""
    members = _union_members(_schema_fields(schema)[key])
    return next(t for t in members if f"!{t.__name__}" == tag)


def _is_instance(value, expected):
    if expected is float:
        if isinstance(value, str):
            # YAML 1.1 reads 1e-6 (no dot) as a string; Drake parses it.
            try:
                float(value)
            except ValueError:
                return False
            return True
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if expected is int:
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, expected)


def _parse(data, where, defaults):
    """yaml_load_typed of already-checked YAML text onto ``defaults``."""
    try:
        return yaml_load_typed(schema=Scenario, data=data, defaults=defaults)
    except (RuntimeError, ValueError, TypeError) as e:
        raise ScenarioError(f"{where}: {e}") from e


def read_yaml(where, filename=None, data=None):
    """YAML from a file or text, untyped; ScenarioError (one line, naming
    ``where``) for a missing file or malformed YAML."""
    try:
        return yaml_load(filename=str(filename)) if filename is not None \
            else yaml_load(data=data)
    except (RuntimeError, OSError, yaml.YAMLError) as e:
        raise ScenarioError(f"{where}: {' '.join(str(e).split())}") from e


def scenario_names(filename) -> list[str]:
    """The names of the scenarios in a scenario file."""
    data = read_yaml(f"cannot read scenario file {filename}", filename=filename)
    if not isinstance(data, dict):
        raise ScenarioError(f"{filename}: expected a map of named scenarios")
    return list(data)


def load_scenario(filename, scenario_name: str,
                  scenario_text: str = "{}") -> Scenario:
    """Reads ``scenario_name`` from ``filename``, then applies the overrides
    of ``scenario_text`` (YAML); raises ScenarioError on an unknown name, an
    unknown key or a wrong type."""
    names = scenario_names(filename)
    if scenario_name not in names:
        raise ScenarioError(
            f"unknown scenario name '{scenario_name}' in {filename}; "
            f"available: {', '.join(names)}")
    where = f"{filename}, scenario '{scenario_name}'"
    entry = read_yaml(where, filename=filename)[scenario_name] or {}
    scenario = with_overrides(Scenario(), entry, where, validate=False)
    overrides = read_yaml("--scenario_text", data=scenario_text) or {}
    return with_overrides(scenario, overrides, "--scenario_text")


def with_overrides(scenario: Scenario, overrides: dict, where: str,
                   validate=True) -> Scenario:
    """``scenario`` with the fields of ``overrides`` (a map as YAML reads
    it) replaced, checked key by key; raises ScenarioError naming ``where``
    and the key."""
    try:
        checked = _checked(overrides, Scenario, current=scenario)
    except ScenarioError as e:
        raise ScenarioError(f"{where}: {e}") from e
    # A config given with `_replace: true` starts from its type's defaults.
    fresh = {key: type_of_tag(Scenario, key, value["_tag"])()
             for key, value in checked.items()
             if isinstance(value, dict) and value.pop("_replace", False)}
    if fresh:
        scenario = dataclasses.replace(scenario, **fresh)
    scenario = _parse(yaml_dump(checked), where, scenario)
    return scenario.validate() if validate else scenario


def scenario_from_yaml(text: str, where="scenario") -> Scenario:
    """A scenario from its whole YAML (``scenario_to_yaml``'s output)."""
    return with_overrides(Scenario(), read_yaml(where, data=text) or {}, where)


def scenario_to_yaml(scenario: Scenario) -> str:
    """The resolved scenario as YAML (written to summary.json)."""
    return yaml_dump_typed(scenario)
