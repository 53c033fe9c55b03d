"""Scenarios: everything a run depends on, as typed YAML.

``diagrams/scenarios.yaml`` holds named scenarios, each a map read into
``Scenario`` with ``pydrake.common.yaml.yaml_load_typed`` on top of the
defaults below; ``--scenario_text`` overrides fields afterwards, as in Drake's
``examples/hardware_sim``.
"""

import dataclasses
import typing
from dataclasses import dataclass, field

from pydrake.common.yaml import yaml_dump, yaml_dump_typed, yaml_load, yaml_load_typed
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.analysis import SimulatorConfig

from quad_drake.control.computed_torque import ComputedTorqueGains
from quad_drake.forces.network import ForceOptimizerConfig
from quad_drake.control.fuzzy_adaptive import FuzzyAdaptiveGains
from quad_drake.conventions import P_B_REAR_MIDDLE
from quad_drake.control.nominal_model import NominalModel
from quad_drake.control.pd_gravity import PdGains
from quad_drake.plant.sensors import SensorNoise
from quad_drake.motion.stance import DesiredFeetConfig

# "zero" commands no torque: the zero-work baseline of the speed benchmark.
CONTROLLERS = ("pd_gravity", "fuzzy_adaptive", "computed_torque_true",
               "computed_torque_perturbed", "zero")


class ScenarioError(ValueError):
    """A scenario file, name or field that cannot be used."""


@dataclass
class DisturbanceConfig:
    """The push f_ext(t) = amplitude · sin(2π frequency t + phase) · direction."""

    # Peak force (N); 0 disables the push.
    amplitude: float = 15.0
    # Frequency (Hz).
    frequency: float = 1.0
    # Phase (rad).
    phase: float = 0.0
    # Direction in the world frame (unit-normalized; +x is forward).
    direction_W: list[float] = field(default_factory=lambda: [1.0, 0.0, 0.0])
    # Application point in the trunk frame (m); default the rear-middle point.
    p_BQ: list[float] = field(default_factory=lambda: list(P_B_REAR_MIDDLE))


@dataclass
class Scenario:
    """One simulation run."""

    # Simulated time (s).
    duration: float = 2.0
    # Controller: fuzzy_adaptive (the paper); baselines pd_gravity,
    # computed_torque_true (oracle model), computed_torque_perturbed (masses
    # × 1.2, lengths × (1 + kinematic_error)); zero (no torque, for timing).
    controller: str = "pd_gravity"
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
    # at h Λ_rnn = 0.25, half its stability limit. Implicit schemes cost 1.6×
    # (Λ_rnn = 500) to 4.6× (Λ_rnn = 5000) more at equilibrium, where Drake's
    # Newton iteration keeps recomputing the finite-difference Jacobian
    # (README).
    simulator_config: SimulatorConfig = field(
        default_factory=lambda: SimulatorConfig(
            integration_scheme="runge_kutta3", max_step_size=5e-4,
            use_error_control=False, target_realtime_rate=0.0,
            publish_every_time_step=False))
    # The external push on the trunk.
    disturbance: DisturbanceConfig = field(default_factory=DisturbanceConfig)
    # Measurement noise of the sensors (all zero: noise-free).
    sensor_noise: SensorNoise = field(default_factory=SensorNoise)
    # The controller's belief about the robot (never read from the plant).
    nominal_model: NominalModel = field(default_factory=NominalModel)
    # The foot-force distribution QP and its neural network (eq. (22)).
    force_optimizer: ForceOptimizerConfig = field(default_factory=ForceOptimizerConfig)
    # Gains of the pd_gravity controller.
    pd_gravity: PdGains = field(default_factory=PdGains)
    # Gains of the fuzzy_adaptive controller (the paper's Sec. V values).
    fuzzy_adaptive: FuzzyAdaptiveGains = field(default_factory=FuzzyAdaptiveGains)
    # Gains of the computed-torque baselines.
    computed_torque: ComputedTorqueGains = field(default_factory=ComputedTorqueGains)
    # Kinematic uncertainty: the adaptive controller starts from
    # θ̂(0) = (1 + kinematic_error) · nominal link lengths, and pd_gravity and
    # computed_torque_perturbed believe those lengths.
    kinematic_error: float = 0.1
    # The desired foot trajectory (hold the stance, optional trunk sway).
    desired_feet: DesiredFeetConfig = field(default_factory=DesiredFeetConfig)
    # Rate of log.npz samples (Hz).
    log_rate: float = 200.0
    # Frame rate of the Meshcat recording (frames per simulated second).
    recording_rate: float = 32.0
    # The run stops early ("fell") when the trunk CoM drops below this (m).
    fall_height: float = 0.5

    def validate(self) -> "Scenario":
        """Raises ScenarioError naming the first unusable field."""
        if self.controller not in CONTROLLERS:
            raise ScenarioError(
                f"controller: unknown controller '{self.controller}'; "
                f"choose one of {', '.join(CONTROLLERS)}")
        for name in ("duration", "log_rate", "recording_rate"):
            value = getattr(self, name)
            if not value > 0:
                raise ScenarioError(f"{name}: must be > 0, got {value}")
        if len(self.disturbance.direction_W) != 3:
            raise ScenarioError("disturbance.direction_W: must have 3 entries")
        if len(self.disturbance.p_BQ) != 3:
            raise ScenarioError("disturbance.p_BQ: must have 3 entries")
        nominal = self.nominal_model
        for name in ("link_lengths", "link_masses"):
            if len(getattr(nominal, name)) != 3:
                raise ScenarioError(f"nominal_model.{name}: must have 3 entries")
        if not (nominal.trunk_mass > 0 and min(nominal.link_masses) >= 0
                and min(nominal.link_lengths) > 0 and nominal.gravity > 0):
            raise ScenarioError(
                "nominal_model: trunk_mass, link_lengths and gravity must be "
                "> 0 and link_masses >= 0")
        try:
            self.fuzzy_adaptive.validate()
        except ValueError as e:
            raise ScenarioError(str(e)) from e
        if not self.kinematic_error > -1.0:
            raise ScenarioError("kinematic_error: must be > -1")
        if self.force_optimizer.sample_period < 0:
            raise ScenarioError("force_optimizer.sample_period: must be >= 0")
        for f in dataclasses.fields(self.sensor_noise):
            if getattr(self.sensor_noise, f.name) < 0:
                raise ScenarioError(f"sensor_noise.{f.name}: must be >= 0")
        return self


def _schema_fields(schema):
    """Field name -> type of a dataclass or of a Drake config struct."""
    if dataclasses.is_dataclass(schema):
        return typing.get_type_hints(schema)
    if hasattr(schema, "__fields__"):
        return {f.name: f.type for f in schema.__fields__}
    return None


def _check_fields(data, schema, path=""):
    """Checks YAML data against a scenario schema, naming the first key that
    is unknown or of the wrong type (yaml_load_typed's own messages do not
    always name it)."""
    fields = _schema_fields(schema)
    if not isinstance(data, dict):
        raise ScenarioError(f"{path or 'scenario'}: expected a map, got {data!r}")
    for key, value in data.items():
        name = f"{path}.{key}" if path else key
        if key not in fields:
            raise ScenarioError(
                f"{name}: unknown key; known keys: {', '.join(fields)}")
        expected = fields[key]
        if _schema_fields(expected) is not None:
            _check_fields(value, expected, name)
        elif typing.get_origin(expected) is list:
            (item,) = typing.get_args(expected)
            if not isinstance(value, list) or not all(
                    _is_instance(v, item) for v in value):
                raise ScenarioError(
                    f"{name}: expected a list of {item.__name__}, got {value!r}")
        elif expected in (float, int, bool, str) and not _is_instance(value, expected):
            raise ScenarioError(
                f"{name}: expected {expected.__name__}, got {value!r}")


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


def scenario_names(filename) -> list[str]:
    """The names of the scenarios in a scenario file."""
    try:
        data = yaml_load(filename=str(filename))
    except (RuntimeError, OSError) as e:
        raise ScenarioError(f"cannot read scenario file {filename}: {e}") from e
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
    entry = yaml_load(filename=str(filename))[scenario_name] or {}
    try:
        _check_fields(entry, Scenario)
    except ScenarioError as e:
        raise ScenarioError(f"{where}: {e}") from e
    scenario = _parse(yaml_dump(entry), where, Scenario())
    try:
        overrides = yaml_load(data=scenario_text) or {}
        _check_fields(overrides, Scenario)
    except (RuntimeError, ScenarioError) as e:
        raise ScenarioError(f"--scenario_text: {e}") from e
    scenario = _parse(scenario_text, "--scenario_text", scenario)
    return scenario.validate()


def scenario_to_yaml(scenario: Scenario) -> str:
    """The resolved scenario as YAML (written to summary.json)."""
    return yaml_dump_typed(scenario)
