"""The quad_drake diagram: the station (truth) and the systems around it.

::

    ┌──────────────────── station (QuadrupedStation) ────────────────────┐
    │ DisturbanceSource ─▶ MultibodyPlant ─▶ QuadrupedSensors ─▶ q, v,   │
    │                          │          └▶ GroundTruth ─▶ p_WB, ...    │ ─▶ motion, force_optimizer,
    │                          ▲ actuation                               │    controller, logger
    └──────────────────────────┼─────────────────────────────────────────┘
                               └───────────── controller.tau

``build_station`` builds the station as a Diagram with exported ports, as
Drake's ``examples/hardware_sim`` builds its hardware station: the plant, the
push, the sensors, the ground truth (and the Meshcat visualization when
recording). ``build_diagram`` adds the desired motion, the force optimizer,
the controller and the logger around it, each by a small ``add_*``
function, and wires them by signal name.
"""

from dataclasses import dataclass

from pydrake.common import RandomDistribution
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain, RandomSource

from quad_drake.controllers import add_controller
from quad_drake.estimation.sensing import add_estimators, connect_adapted_feet
from quad_drake.forces.optimizer import (
    add_contact_frames, add_force_optimizer, connect_leg_statics)
from quad_drake.motion.base import motion_signals
from quad_drake.motion.registry import add_motion
from quad_drake.plant.imu import add_accelerometer
from quad_drake.plant.model import add_quadruped
from quad_drake.plant.sensors import MEASUREMENTS, TRUTH, GroundTruth, QuadrupedSensors
from quad_drake.scenario import Scenario, ScenarioError
from quad_drake.signals import add_logger
from quad_drake.visualization import add_plan_visualization, add_visualization

# The station's exported outputs that a controller may read: the measured
# signals and the measured push (read only with push_knowledge: measured).
MEASURED_PORTS = tuple(name for name, _ in MEASUREMENTS) + ("accel_B", "f_ext_W")
# The truth that stands in for the trunk estimate in an oracle row
# (trunk_state_source: truth).
TRUE_TRUNK_STATE = {"p_WB_est": "p_WB", "v_WB_est": "v_WB", "rpy_WB_est": "rpy_WB",
                    "omega_B_est": "omega_B_true"}
# Outputs for logs and tests only, never for a controller.
TRUTH_PORTS = tuple(name for name, _ in TRUTH) + ("p_WQ", "tau_applied")


class QuadrupedStation(Diagram):
    """The truth side of every diagram; see ``build_station``.

    Input port: actuation (N·m, 12): joint torques, actuator order.
    Output ports: those of ``MEASURED_PORTS`` (q, v, F_meas, x_foot_sensor,
    xdot_foot_sensor, tau_contact, omega_B, accel_B: the IMU's specific
    force in the trunk frame, m/s², ``quad_drake.plant.imu``; f_ext_W) and
    ``TRUTH_PORTS`` (p_WB, rpy_WB, p_WF, p_WCoM, v_slip, contact_true,
    x_foot_true, v_WB, omega_B_true, p_WQ, and
    tau_applied: the joint torques the plant applied, the actuation within
    the effort limits, N·m); units as in
    ``QuadrupedSensors``, ``GroundTruth`` and ``DisturbanceSource``.
    """

    # The robot in the station's plant.
    handles: object = None

    def plant(self):
        return self.handles.plant


def build_station(scenario: Scenario, meshcat=None) -> QuadrupedStation:
    """The station of ``scenario``; with ``meshcat``, also its visualization
    at the scenario's recording rate."""
    builder = DiagramBuilder()
    # The plant: the scenario's robot on its terrain (truth).
    handles = add_quadruped(builder, scenario.plant_config, scenario.weld_trunk,
                            scenario.ground_friction, robot=scenario.robot,
                            payload=scenario.payload, terrain=scenario.terrain,
                            trunk_attitude=scenario.trunk_attitude)
    plant = handles.plant
    # Leg-major canonical torques in; the model's actuator order and joint
    # signs into the plant (a gain only where they differ).
    actuation_map = handles.actuation_map()
    if actuation_map is None:
        builder.ExportInput(plant.get_actuation_input_port(), "actuation")
    else:
        to_actuators = builder.AddNamedSystem("to_actuators", MatrixGain(actuation_map))
        builder.Connect(to_actuators.get_output_port(), plant.get_actuation_input_port())
        builder.ExportInput(to_actuators.get_input_port(), "actuation")

    # The push on the trunk, applied to the plant through the floating
    # root, which shares the trunk's frame.
    trunk = handles.trunk
    push = builder.AddNamedSystem(
        "disturbance", scenario.push().make_source(plant, handles.root))
    builder.Connect(plant.get_state_output_port(), push.plant_state_input)
    builder.Connect(push.generalized_forces_output,
                    plant.get_applied_generalized_force_input_port())

    # The sensors: what a controller may see, with seeded noise if any,
    # drawn once per plant step (1 ms for a continuous plant).
    sensors = builder.AddNamedSystem(
        "sensors", QuadrupedSensors(handles, scenario.sensor_noise))
    builder.Connect(plant.get_state_output_port(), sensors.plant_state_input)
    builder.Connect(plant.get_contact_results_output_port(),
                    sensors.contact_results_input)
    if scenario.sensor_noise.any():
        noise = builder.AddNamedSystem("sensor_noise", RandomSource(
            RandomDistribution.kGaussian, sensors.noise_input.size(),
            scenario.plant_step()))
        builder.Connect(noise.get_output_port(), sensors.noise_input)

    # The IMU's accelerometer, held every plant step (the gyro is a
    # measurement above), its noise from its own source.
    accelerometer = add_accelerometer(builder, handles, trunk,
                                      scenario.plant_step(),
                                      scenario.sensor_noise.accel_std)

    # The ground truth, for logs and tests.
    truth = builder.AddNamedSystem("ground_truth", GroundTruth(handles))
    builder.Connect(plant.get_state_output_port(), truth.plant_state_input)
    builder.Connect(plant.get_contact_results_output_port(),
                    truth.contact_results_input)

    # The exported outputs: measurements, the sensed push, the truth.
    for name, _ in MEASUREMENTS:
        builder.ExportOutput(sensors.GetOutputPort(name), name)
    builder.ExportOutput(accelerometer.accel_output, "accel_B")
    builder.ExportOutput(push.f_ext_output, "f_ext_W")
    for name, _ in TRUTH:
        builder.ExportOutput(truth.GetOutputPort(name), name)
    builder.ExportOutput(push.p_WQ_output, "p_WQ")
    applied = plant.get_net_actuation_output_port(handles.instance)
    if actuation_map is not None:
        # Back to leg-major canonical torques (the map is a signed permutation).
        from_actuators = builder.AddNamedSystem("from_actuators", MatrixGain(actuation_map.T))
        builder.Connect(applied, from_actuators.get_input_port())
        applied = from_actuators.get_output_port()
    builder.ExportOutput(applied, "tau_applied")

    # The Meshcat visualization of a recorded run.
    if meshcat is not None:
        add_visualization(builder, handles, push, meshcat,
                          scenario.period_of(scenario.recording_rate))

    station = QuadrupedStation()
    builder.BuildInto(station)
    station.set_name("station")
    station.handles = handles
    return station


@dataclass
class QuadrupedDiagram:
    """A built closed-loop diagram and its parts."""

    diagram: Diagram
    station: QuadrupedStation
    controller: object
    # One VectorLogSink of every logged signal (``quad_drake.signals``).
    logger: object
    # log.npz key -> its columns in the logger's data.
    log_columns: dict


def build_diagram(scenario: Scenario, meshcat=None) -> QuadrupedDiagram:
    """The closed loop of ``scenario``: the station, the belief's
    estimators of the feet and their contact, then the motion, the force
    optimizer and the controller wired by signal name, and the logger."""
    builder = DiagramBuilder()
    station = builder.AddSystem(build_station(scenario, meshcat))
    signals = {name: station.GetOutputPort(name) for name in MEASURED_PORTS}
    nominal = scenario.belief()
    plant_step = scenario.plant_step()

    # What the belief makes of the sensors: the feet (foot_sensing), their
    # contact flags from the measured forces, the trunk's state from the
    # IMU and the feet.
    signals = add_estimators(builder, signals, scenario.foot_sensing,
                             nominal.believed_lengths(scenario.kinematic_error),
                             scenario.contact_detection, plant_step, scenario.torque_sensing,
                             scenario.sensor_noise.force_std, nominal, scenario.trunk_estimator)

    if scenario.trunk_state_source == "truth":
        # The oracle row: the true trunk state in place of the estimate,
        # wherever the belief reads it.
        signals.update({estimate: station.GetOutputPort(truth)
                        for estimate, truth in TRUE_TRUNK_STATE.items()})

    # The desired foot motion, from the belief.
    try:
        motion = add_motion(builder, scenario.motion, nominal, signals, plant_step)
    except ValueError as e:
        # A plan made from the fields (a crawl's path, footholds and
        # reach) that cannot hold: the scenario's error, named by its fields.
        raise ScenarioError(f"motion: {e}") from None
    signals.update(motion_signals(motion))

    # The force optimizer: desired wrench, sampled problem, network (22).
    force_problem = scenario.force_problem()
    optimizer = add_force_optimizer(
        builder, force_problem, nominal, scenario.push().p_BQ,
        signals, plant_step, scenario.push_knowledge, scenario.push_observer,
        nominal.believed_lengths(scenario.kinematic_error))
    signals["F_des"] = optimizer.GetOutputPort("F_des")
    if optimizer.HasOutputPort("p_WC_predicted"):
        signals["p_WC_predicted"] = optimizer.GetOutputPort("p_WC_predicted")
    if meshcat is not None:
        add_plan_visualization(builder, meshcat, scenario.period_of(scenario.recording_rate),
                               signals, 1.5 * nominal.foot_radius)
    # Off flat ground the network's forces are in the believed contact
    # frames; the controllers get them (and F_meas) in the trunk frame, by
    # the belief's attitude (the world's with a level trunk), the log gets
    # the measured ones in the contact frames.
    controller_forces, logged = add_contact_frames(builder, nominal, signals)
    signals.update(controller_forces)
    signals["load"] = builder.GetSubsystemByName("stance_load").GetOutputPort("load")
    signals["w_ext_C"] = builder.GetSubsystemByName("desired_wrench").GetOutputPort("w_ext_C")

    # The controller the scenario's config selects, driving the plant.
    controller = add_controller(builder, scenario.controller, nominal,
                                scenario.kinematic_error, signals,
                                torque_sensing=scenario.torque_sensing,
                                force_problem=force_problem.problem_fields(),
                                force_cost=force_problem.cost_weight(
                                    nominal.contact_frames()),
                                plant_step=plant_step)
    builder.Connect(controller.GetOutputPort("tau"),
                    station.GetInputPort("actuation"))
    connect_adapted_feet(builder, controller)
    sources = connect_leg_statics(builder, controller) | logged

    # The logger of every signal of quad_drake.signals; F_des is the
    # controller's own where it distributes the forces itself.
    if controller.HasOutputPort("F_des"):
        sources["F_des"] = controller.GetOutputPort("F_des")
    logger, log_columns = add_logger(builder, scenario.period_of(scenario.log_rate), sources)

    diagram = builder.Build()
    diagram.set_name("quad_drake")
    return QuadrupedDiagram(diagram=diagram, station=station, controller=controller,
                            logger=logger, log_columns=log_columns)
