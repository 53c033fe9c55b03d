"""The diagrams ``paper``'s speed is measured against, on the `paper` plant
(same time step, contact and ground), standing on its four feet:

- ``plant_alone``: the plant and no Python system at all, held by Drake's
  built-in joint PD about the stance with the stance torques as a constant
  feed-forward;
- ``design_floor``: the plant with the fewest Python systems the design
  allows (its own LeafSystems for the push, the sensors, the force optimizer
  and the controller, the last two with continuous states of `paper`'s
  sizes), each reading its inputs and writing its outputs and doing no other
  work; the torque is the same joint PD in Python. What this costs over the
  plant alone is what the design's framework crossings cost before the
  paper's method does anything.
"""

import time

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.control.kinematics import joint_statics
from quad_drake.conventions import NUM_JOINTS, NUM_LEGS
from quad_drake.forces.network import NeuralForceOptimizer
from quad_drake.plant.leg_kinematics import BodyState
from quad_drake.plant.model import add_quadruped
from quad_drake.plant.sensors import MEASUREMENTS
from quad_drake.scenario import load_scenario

# Joint PD of both yardsticks (N·m/rad, N·m·s/rad).
KP, KD = 3000.0, 100.0
# The size of the sensors' measurements vector.
_NUM_MEASUREMENTS = sum(n for _, n in MEASUREMENTS)


def _timed(simulator, handles, duration, time_step):
    """Advances ``simulator`` to ``duration`` (s); its wall time per
    simulated second (s/s) and per step (µs), and the plant's state at the
    end (trunk height, m; point contacts)."""
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(duration)
    wall = time.perf_counter() - start
    plant = handles.plant
    plant_context = plant.GetMyContextFromRoot(simulator.get_context())
    p_WB = plant.GetPositions(plant_context)[4:7]
    contacts = plant.get_contact_results_output_port().Eval(plant_context)
    return {"time_step": time_step, "wall_per_simulated_s": wall / duration,
            "us_per_step": 1e6 * wall / (duration / time_step), "trunk_height_m": float(p_WB[2]),
            "contacts_at_end": contacts.num_point_pair_contacts()}


def _stance(scenario):
    """The nominal stance's joint positions (rad) and the joint torques that
    hold it (N·m): the legs' weight and each foot's quarter of the robot's."""
    nominal = scenario.belief()
    q_stance = nominal.stance_joint_positions()
    load = np.tile([0.0, 0.0, nominal.total_mass() * nominal.gravity / NUM_LEGS], (NUM_LEGS, 1))
    weights, off_axis = nominal.gravity_weights()
    feed_forward = joint_statics(q_stance.reshape(NUM_LEGS, 3), nominal.theta(),
                                 weights, [0.0, 0.0, -nominal.gravity], -load, off_axis=off_axis)
    return q_stance, feed_forward.ravel()


def plant_alone(scenario_file, duration, time_step):
    """Wall time per simulated second of the `paper` plant alone (s/s), and
    per step (µs): the same plant and contact, standing on its four feet
    under Drake's built-in joint PD about the stance with the stance torques
    (legs' weight and the feet's share of the trunk's) as a constant
    feed-forward, and no Python system at all."""
    scenario = load_scenario(scenario_file, "paper", "{}")
    scenario.plant_config.time_step = time_step
    builder = DiagramBuilder()
    handles = add_quadruped(builder, scenario.plant_config, joint_pd_gains=(KP, KD))
    q_stance, feed_forward = _stance(scenario)
    plant = handles.plant
    builder.ExportInput(plant.get_actuation_input_port(handles.instance), "u")
    builder.ExportInput(plant.get_desired_state_input_port(handles.instance), "x_d")
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    diagram.get_input_port(0).FixValue(context, feed_forward)
    diagram.get_input_port(1).FixValue(context, np.concatenate([q_stance, np.zeros(NUM_JOINTS)]))
    return _timed(simulator, handles, duration, time_step)


class _Push(WitnessFreeLeafSystem):
    """The push's force on the trunk's translational velocities; reads the
    plant's state, as ``DisturbanceSource`` does."""

    def __init__(self, plant, trunk, disturbance):
        super().__init__()
        self._disturbance = disturbance
        self._start = BodyState.of(plant, trunk).velocity_start
        self._nv = plant.num_velocities()
        self.plant_state_input = self.DeclareVectorInputPort(
            "plant_state", plant.num_multibody_states())
        self.DeclareVectorOutputPort(
            "generalized_forces", self._nv, self._calc,
            prerequisites_of_calc={self.time_ticket(), self.plant_state_input.ticket()})

    def _calc(self, context, output):
        self.plant_state_input.Eval(context)
        tau = np.zeros(self._nv)
        tau[self._start + 3:self._start + 6] = self._disturbance.force_W(context.get_time())
        output.SetFromVector(tau)


class _Sensors(WitnessFreeLeafSystem):
    """Reads the plant's state and contact results; the measurements vector
    with q and v copied, the rest zero."""

    def __init__(self, handles):
        super().__init__()
        plant = handles.plant
        self._q = handles.q_index
        self._v = handles.v_index + plant.num_positions()
        self.plant_state_input = self.DeclareVectorInputPort(
            "plant_state", plant.num_multibody_states())
        self.contact_results_input = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareVectorOutputPort(
            "measurements", _NUM_MEASUREMENTS, self._calc,
            prerequisites_of_calc={self.plant_state_input.ticket(),
                                   self.contact_results_input.ticket()})

    def _calc(self, context, output):
        state = self.plant_state_input.Eval(context)
        self.contact_results_input.Eval(context)
        measurements = np.zeros(_NUM_MEASUREMENTS)
        measurements[:NUM_JOINTS] = state[self._q]
        measurements[NUM_JOINTS:2 * NUM_JOINTS] = state[self._v]
        output.SetFromVector(measurements)


class _Optimizer(WitnessFreeLeafSystem):
    """Continuous state of the force network's size, at rest; F its first
    12 entries."""

    def __init__(self, num_states):
        super().__init__()
        self.DeclareContinuousState(num_states)
        self.measurements_input = self.DeclareVectorInputPort("measurements", _NUM_MEASUREMENTS)
        self.DeclareVectorOutputPort("F_des", NUM_JOINTS, self._calc,
                                     prerequisites_of_calc={self.xc_ticket()})

    def _calc(self, context, output):
        output.SetFromVector(context.get_continuous_state_vector().CopyToVector()[:NUM_JOINTS])

    def DoCalcTimeDerivatives(self, context, derivatives):
        self.measurements_input.Eval(context)
        x = context.get_continuous_state_vector().CopyToVector()
        derivatives.get_mutable_vector().SetFromVector(np.zeros_like(x))


class _Controller(WitnessFreeLeafSystem):
    """Continuous state of the adaptive controller's size, at rest; τ the
    stance torques plus the joint PD about the stance."""

    def __init__(self, num_states, q_stance, feed_forward):
        super().__init__()
        self._q_stance, self._feed_forward = q_stance, feed_forward
        self.DeclareContinuousState(num_states)
        self.measurements_input = self.DeclareVectorInputPort("measurements", _NUM_MEASUREMENTS)
        self.F_des_input = self.DeclareVectorInputPort("F_des", NUM_JOINTS)
        self.DeclareVectorOutputPort("tau", NUM_JOINTS, self._calc)

    def _read(self, context):
        """What the adaptive controller reads every call (its inputs and
        its state), for the same crossings; the measurements."""
        self.F_des_input.Eval(context)
        context.get_continuous_state_vector().CopyToVector()
        return self.measurements_input.Eval(context)

    def _calc(self, context, output):
        measured = self._read(context)
        output.SetFromVector(self._feed_forward + KP * (self._q_stance - measured[:NUM_JOINTS])
                             - KD * measured[NUM_JOINTS:2 * NUM_JOINTS])

    def DoCalcTimeDerivatives(self, context, derivatives):
        self._read(context)
        derivatives.get_mutable_vector().SetFromVector(
            np.zeros(context.num_continuous_states()))


def design_floor(scenario_file, duration, time_step):
    """As ``plant_alone``, for the `paper` plant with the design's fewest
    Python systems doing no work (module docstring), integrated as `paper`
    is (its simulator config, the step at ``time_step``)."""
    scenario = load_scenario(scenario_file, "paper", "{}")
    scenario.plant_config.time_step = time_step
    scenario.simulator_config.max_step_size = time_step
    builder = DiagramBuilder()
    handles = add_quadruped(builder, scenario.plant_config)
    plant = handles.plant
    q_stance, feed_forward = _stance(scenario)
    state = plant.get_state_output_port()

    push = builder.AddSystem(_Push(plant, handles.root,
                                   scenario.push()))
    builder.Connect(state, push.plant_state_input)
    builder.Connect(push.get_output_port(), plant.get_applied_generalized_force_input_port())
    sensors = builder.AddSystem(_Sensors(handles))
    builder.Connect(state, sensors.plant_state_input)
    builder.Connect(plant.get_contact_results_output_port(), sensors.contact_results_input)
    # `paper`'s network and controller, built for their state sizes only.
    network = NeuralForceOptimizer.from_config(scenario.force_problem())
    optimizer = builder.AddSystem(_Optimizer(network.num_continuous_states()))
    builder.Connect(sensors.get_output_port(), optimizer.measurements_input)
    adaptive = scenario.controller.make_controller(scenario.belief(),
                                                   scenario.kinematic_error)
    controller = builder.AddSystem(_Controller(adaptive.num_continuous_states(),
                                               q_stance, feed_forward))
    builder.Connect(sensors.get_output_port(), controller.measurements_input)
    builder.Connect(optimizer.get_output_port(), controller.F_des_input)
    builder.Connect(controller.get_output_port(), plant.get_actuation_input_port())

    simulator = Simulator(builder.Build())
    ApplySimulatorConfig(scenario.simulator_config, simulator)
    return _timed(simulator, handles, duration, time_step)
