"""The quad_drake diagram: plant (truth), push, sensors, controller, loggers.

::

    DisturbanceSource ──spatial_forces──▶ MultibodyPlant ──state, contacts──▶ QuadrupedSensors
           │ f_ext_W                          ▲ actuation                       │ q, v, F_meas, ...
           ▼                                  │                                 ▼
        loggers / push arrow              controller ◀──────────────── measured signals + F_des
"""

import dataclasses
from dataclasses import dataclass

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource, LogVectorOutput, Multiplexer, RandomSource, ZeroOrderHold)

from quad_drake.control.computed_torque import ComputedTorqueController
from quad_drake.forces.wrench import DesiredWrench
from quad_drake.plant.disturbance import DisturbanceSource
from quad_drake.forces.network import NeuralForceOptimizer
from quad_drake.conventions import NUM_JOINTS, stance_joint_positions
from quad_drake.plant.model import TRUNK_BODY, add_quadruped
from quad_drake.control.fuzzy_adaptive import FuzzyAdaptiveController
from quad_drake.control.pd_gravity import JointPdGravityController
from quad_drake.scenario import Scenario
from quad_drake.plant.sensors import GroundTruth, QuadrupedSensors
from quad_drake.motion.stance import DesiredFeet
from quad_drake.control.zero_torque import ZeroTorqueController
from quad_drake.visualization import add_visualization


@dataclass
class QuadrupedStation:
    """A built diagram and handles to its parts."""

    diagram: object
    handles: object
    disturbance: DisturbanceSource
    sensors: QuadrupedSensors
    truth: GroundTruth
    controller: object
    optimizer: NeuralForceOptimizer
    # One VectorLogSink of every logged signal stacked, sampled at the
    # scenario's log_rate (one periodic event instead of one per signal).
    logger: object
    # log.npz key -> its columns in the logger's data.
    log_columns: dict


def build_station(scenario: Scenario, meshcat=None) -> QuadrupedStation:
    """Builds the diagram of ``scenario``; with ``meshcat``, also its
    visualization at the scenario's recording rate."""
    builder = DiagramBuilder()
    handles = add_quadruped(builder, scenario.plant_config, scenario.weld_trunk)
    plant = handles.plant
    # The plant's update period, which the samplers share (1 ms for a
    # continuous plant, whose steps have no period of their own).
    plant_step = scenario.plant_config.time_step or 1e-3

    d = scenario.disturbance
    trunk = plant.GetBodyByName(TRUNK_BODY, handles.instance)
    disturbance = builder.AddNamedSystem("disturbance", DisturbanceSource(
        trunk.index(), amplitude=d.amplitude, frequency=d.frequency,
        phase=d.phase, direction_W=d.direction_W, p_BQ=d.p_BQ))
    builder.Connect(plant.get_body_poses_output_port(),
                    disturbance.body_poses_input)
    builder.Connect(disturbance.spatial_forces_output,
                    plant.get_applied_spatial_force_input_port())

    sensors = builder.AddNamedSystem(
        "sensors", QuadrupedSensors(handles, scenario.sensor_noise))
    builder.Connect(plant.get_state_output_port(), sensors.plant_state_input)
    builder.Connect(plant.get_contact_results_output_port(),
                    sensors.contact_results_input)
    if scenario.sensor_noise.any():
        noise = builder.AddNamedSystem("sensor_noise", RandomSource(
            RandomDistribution.kGaussian, sensors.noise_input.size(), plant_step))
        builder.Connect(noise.get_output_port(), sensors.noise_input)

    truth = builder.AddNamedSystem("ground_truth", GroundTruth(handles))
    builder.Connect(plant.get_state_output_port(), truth.plant_state_input)

    desired = builder.AddNamedSystem(
        "desired_feet", DesiredFeet(scenario.desired_feet))
    nominal = scenario.nominal_model
    # The link lengths each controller believes: the oracle (and the
    # torque-free baseline) the nominal ones, every other controller the same
    # wrong ones, (1 + kinematic_error) × nominal (the adaptive one's θ̂(0)).
    exact = scenario.controller in ("computed_torque_true", "zero")
    length_scale = 1.0 if exact else 1.0 + scenario.kinematic_error
    believed = dataclasses.replace(nominal, link_lengths=list(
        length_scale * np.asarray(nominal.link_lengths)))
    if scenario.controller == "fuzzy_adaptive":
        controller = builder.AddNamedSystem("controller", FuzzyAdaptiveController(
            stance_joint_positions(nominal.link_lengths), believed.theta(),
            scenario.fuzzy_adaptive))
        for port in ("x_foot", "xdot_foot", "F_meas", "tau_contact"):
            builder.Connect(getattr(sensors, f"{port}_output"),
                            getattr(controller, f"{port}_input"))
        builder.Connect(desired.x_des_output, controller.x_des_input)
        theta_hat = controller.theta_hat_output
    else:
        if scenario.controller.startswith("computed_torque"):
            perturbed = scenario.controller == "computed_torque_perturbed"
            controller = builder.AddNamedSystem("controller", ComputedTorqueController(
                mass_scale=scenario.computed_torque.mass_scale if perturbed else 1.0,
                length_scale=length_scale, gains=scenario.computed_torque))
            for port in ("x_foot", "xdot_foot"):
                builder.Connect(getattr(sensors, f"{port}_output"),
                                getattr(controller, f"{port}_input"))
            builder.Connect(desired.x_des_output, controller.x_des_input)
        elif scenario.controller == "zero":
            controller = builder.AddNamedSystem(
                "controller", ZeroTorqueController(NUM_JOINTS))
        else:
            controller = builder.AddNamedSystem("controller", JointPdGravityController(
                believed, stance_joint_positions(believed.link_lengths),
                scenario.pd_gravity))
        theta_hat = builder.AddNamedSystem(
            "believed_lengths", ConstantVectorSource(believed.theta().ravel())
        ).get_output_port()
    wrench = builder.AddNamedSystem("desired_wrench", DesiredWrench(
        scenario.nominal_model, scenario.disturbance.p_BQ))
    builder.Connect(sensors.q_output, wrench.q_input)
    builder.Connect(sensors.x_foot_output, wrench.x_foot_input)
    builder.Connect(disturbance.f_ext_output, wrench.f_ext_input)
    optimizer = builder.AddNamedSystem(
        "force_optimizer",
        NeuralForceOptimizer.from_config(scenario.force_optimizer))
    # The network's problem is sampled and held (at the plant step unless
    # the scenario says otherwise): the network's integrator then sees
    # inputs that stay cached, and W, G are computed once per sample.
    problem_period = scenario.force_optimizer.sample_period or plant_step
    problem = {}
    for name, source, sink in (
            ("W", wrench.W_output, optimizer.W_input),
            ("G", wrench.G_output, optimizer.G_input),
            ("p_CF", wrench.p_CF_output, None),
            ("contact", sensors.contact_output, optimizer.contact_input)):
        hold = builder.AddNamedSystem(f"sampled_{name}", ZeroOrderHold(
            problem_period, source.size()))
        builder.Connect(source, hold.get_input_port())
        if sink is not None:
            builder.Connect(hold.get_output_port(), sink)
        problem[name] = hold.get_output_port()

    builder.Connect(sensors.q_output, controller.q_input)
    builder.Connect(sensors.v_output, controller.v_input)
    builder.Connect(optimizer.F_des_output, controller.F_des_input)
    builder.Connect(controller.tau_output, plant.get_actuation_input_port())

    period = 1.0 / scenario.log_rate
    signals = {
        "q": sensors.q_output, "v": sensors.v_output,
        "F_meas": sensors.F_meas_output, "x_foot": sensors.x_foot_output,
        "contact": sensors.contact_output, "tau": controller.tau_output,
        "f_ext": disturbance.f_ext_output, "p_WQ": disturbance.p_WQ_output,
        "p_WB": truth.p_WB_output,
        "rpy_WB": truth.rpy_WB_output, "p_WF": truth.p_WF_output,
        "F_des": optimizer.F_des_output, "W": problem["W"],
        "p_CF": problem["p_CF"], "x_des": desired.x_des_output,
        "stance": problem["contact"],
        "theta_hat": theta_hat, "tau_contact": sensors.tau_contact_output,
    }
    stack = builder.AddNamedSystem("logged_signals", Multiplexer(
        [port.size() for port in signals.values()]))
    log_columns, start = {}, 0
    for i, (key, port) in enumerate(signals.items()):
        builder.Connect(port, stack.get_input_port(i))
        log_columns[key] = slice(start, start + port.size())
        start += port.size()
    logger = LogVectorOutput(stack.get_output_port(), builder, period)

    if meshcat is not None:
        add_visualization(builder, handles, disturbance, meshcat,
                          1.0 / scenario.recording_rate)

    diagram = builder.Build()
    diagram.set_name("quad_drake")
    return QuadrupedStation(
        diagram=diagram, handles=handles, disturbance=disturbance,
        sensors=sensors, truth=truth, controller=controller,
        optimizer=optimizer, logger=logger, log_columns=log_columns)
