"""The wall between truth and belief: nothing on the belief's side reads the
plant, its parameters or the truth's signals."""

import dataclasses
from importlib.resources import files

import numpy as np
import pytest

from conftest import named_scenario
from quad_drake.robot.similarity import scaled
from quad_drake.control.computed_torque import ComputedTorque
from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive
from quad_drake.control.pd_gravity import PdGravity
from quad_drake.control.task_space_pd import TaskSpacePd
from quad_drake.conventions import stance_feet_H, stance_joint_positions
from quad_drake.plant.model import Payload
from quad_drake.robot.config import SHIPPED, Robot
from quad_drake.station import MEASURED_PORTS, build_diagram

# Every gain stated (a gain left unset scales with the robot's description,
# like an unset belief).
CONTROLLERS = [scaled(config) for config in (
    FuzzyAdaptive(K_f=1.0, omega=0.003, K_force_integral=20.0, omega_J=2.0),
    PdGravity(), TaskSpacePd(), ComputedTorque())]
# The belief's systems: the estimators, the motion, the force optimizer's
# chain and the controller.
BELIEF = {"foot_estimator", "contact_estimator", "motion", "push_observer", "desired_wrench",
          "force_optimizer", "resistible_wrench", "stance_load", "sampled_W", "sampled_G",
          "sampled_p_CF", "sampled_w_ext_C", "controller", "leg_statics",
          "sampled_leg_statics"}


@pytest.fixture(scope="module")
def heavier_robot(tmp_path_factory):
    """The project's robot description with every link and the trunk 1.5 ×
    heavier (a truth the belief knows nothing of)."""
    text = files("quad_drake.models").joinpath("quadruped.urdf").read_text()
    out = []
    for line in text.splitlines():
        if "<mass value=" in line:
            value = float(line.split('"')[1])
            line = line.replace(f'"{line.split(chr(34))[1]}"', f'"{1.5 * value!r}"')
        out.append(line)
    path = tmp_path_factory.mktemp("model") / "heavier.urdf"
    path.write_text("\n".join(out))
    return str(path)


def outputs_for_fixed_inputs(built, system_name, output_names, rng_seed=0):
    """The named outputs of one belief system with every input fixed to the
    same pseudo-random values."""
    system = built.diagram.GetSubsystemByName(system_name)
    context = system.CreateDefaultContext()
    rng = np.random.default_rng(rng_seed)
    # About the stance: the joints, the feet below the hips, 73 N per foot.
    near = {"q": stance_joint_positions(), "F_meas": np.tile([0.0, 0.0, 73.0], 4),
            "x_des": np.concatenate([stance_feet_H(0.4).ravel(), np.zeros(24)]),
            "x_foot": stance_feet_H(0.4).ravel(), "x_foot_sensor": stance_feet_H(0.4).ravel()}
    for i in range(system.num_input_ports()):
        port = system.get_input_port(i)
        port.FixValue(context, near.get(port.get_name(), 0.0)
                      + 0.01 * rng.normal(size=port.size()))
    return [system.GetOutputPort(name).Eval(context).copy() for name in output_names]


@pytest.mark.parametrize("config", CONTROLLERS, ids=lambda c: type(c).__name__)
def test_no_belief_output_changes_when_only_the_plant_s_masses_change(config, heavier_robot):
    scenario = named_scenario("paper_realistic", "{duration: 0.1}")
    scenario.controller = config
    # Every field of the belief stated (the paper robot's, with the
    # scenario's errors), so that only the plant's model file differs.
    scenario.nominal_model = scenario.belief()
    built = {}
    for model in (None, heavier_robot):
        scenario.robot = (Robot() if model is None else
                          dataclasses.replace(SHIPPED["paper"], model=model))
        built[model] = build_diagram(scenario)
    # The heavier plant is really heavier.
    masses = [b.station.plant().CalcTotalMass(b.station.plant().CreateDefaultContext())
              for b in built.values()]
    assert masses[1] == pytest.approx(1.5 * masses[0])
    for name, outputs in (("controller", ["tau"]), ("desired_wrench", ["W", "G"]),
                          ("push_observer", ["w_ext_C"]), ("foot_estimator", ["x_foot"])):
        same, heavier = (outputs_for_fixed_inputs(b, name, outputs) for b in built.values())
        for a, b in zip(same, heavier):
            np.testing.assert_array_equal(a, b)


def test_an_unknown_payload_changes_the_plant_and_no_belief_output():
    scenario = named_scenario("paper_realistic", "{duration: 0.1}")
    scenario.controller = CONTROLLERS[0]
    built = [build_diagram(scenario)]
    scenario.payload = Payload(mass=6.0, p_BP=[0.1, 0.0, 0.05])
    built.append(build_diagram(scenario))
    masses = [b.station.plant().CalcTotalMass(b.station.plant().CreateDefaultContext())
              for b in built]
    assert masses[1] == pytest.approx(masses[0] + 6.0)
    for name, outputs in (("controller", ["tau"]), ("desired_wrench", ["W", "G"]),
                          ("push_observer", ["w_ext_C"])):
        for a, b in zip(*(outputs_for_fixed_inputs(b, name, outputs) for b in built)):
            np.testing.assert_array_equal(a, b)


def test_computed_torque_changes_with_its_belief():
    scenario = named_scenario("paper_realistic", "{duration: 0.1}")
    scenario.controller = ComputedTorque()
    believed = build_diagram(scenario)
    scenario.nominal_model = dataclasses.replace(scenario.nominal_model,
                                                 link_masses=[0.6, 2.0, 1.5])
    other = build_diagram(scenario)
    (tau_a,), (tau_b,) = (outputs_for_fixed_inputs(b, "controller", ["tau"])
                          for b in (believed, other))
    assert np.abs(tau_a - tau_b).max() > 1.0


@pytest.mark.parametrize("name,text", [
    ("paper_realistic", "{}"), ("paper", "{}"), ("crawl_realistic", "{}"), ("a1_realistic", "{}"),
    ("paper_realistic_hybrid", "{foot_sensing: adapted, torque_sensing: none}")])
def test_belief_inputs_connect_only_to_measured_ports_and_other_belief_systems(name, text):
    built = build_diagram(named_scenario(name, text))
    for (sink, _), (source, port) in built.diagram.connection_map().items():
        if sink.get_name() not in BELIEF:
            continue
        if source.get_name() == "station":
            assert source.get_output_port(port).get_name() in MEASURED_PORTS, sink.get_name()
            assert source.get_output_port(port).get_name() not in (
                "x_foot_sensor", "xdot_foot_sensor") or sink.get_name() == "foot_estimator"
        else:
            assert source.get_name() in BELIEF, (sink.get_name(), source.get_name())


def test_without_a_torque_sensor_no_belief_system_reads_it():
    built = build_diagram(named_scenario("paper_realistic_hybrid", "{torque_sensing: none}"))
    for (sink, _), (source, port) in built.diagram.connection_map().items():
        if source.get_name() == "station" and sink.get_name() in BELIEF:
            assert source.get_output_port(port).get_name() != "tau_contact"
