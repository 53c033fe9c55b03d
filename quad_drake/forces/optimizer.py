"""The force optimizer as a diagram sees it: the desired wrench, its sampled
problem, and the neural network (22) tracking the problem's optimum."""

import typing

import numpy as np
from pydrake.systems.primitives import ConstantVectorSource, MatrixGain, ZeroOrderHold

from quad_drake.forces.contact_load import ContactLoad
from quad_drake.forces.convex_mpc import ConvexMpc, ConvexMpcController
from quad_drake.forces.distribution import (
    ForceDistributionProblem, infeasibility_reason, is_resistible)
from quad_drake.forces.feasibility import ResistibleWrench
from quad_drake.forces.frames import FeetForcesToTrunk
from quad_drake.forces.network import ForceOptimizerConfig, NeuralForceOptimizer
from quad_drake.forces.push_observer import PushObserver, PushObserverConfig
from quad_drake.conventions import NUM_LEGS, rpy_of_rotation
from quad_drake.forces.torque_limits import STATICS_PER_LEG, LegStatics
from quad_drake.forces.wrench import DesiredWrench
from quad_drake.trunk_attitude import is_level_belief
from quad_drake.wiring import connect_inputs

# The force problems a scenario can choose, by its config's tag; the first is
# the default (an untagged map keeps the scenario's own type). Each offers
# problem_fields(), cost_weight(), torque_rows(), load_ramp() and
# sample_period to the diagram and its readers.
ForceProblemConfig = typing.Union[
    ForceOptimizerConfig,
    ConvexMpc,
]


def add_force_optimizer(builder, config: ForceProblemConfig, nominal, p_BQ,
                        signals: dict, plant_step, push_knowledge="measured",
                        observer: PushObserverConfig = PushObserverConfig(),
                        theta_belief=None):
    """Adds "desired_wrench", its sample-and-holds "sampled_W", "sampled_G",
    "sampled_p_CF", "sampled_w_ext_C", the feet's load weights "stance_load"
    (``ContactLoad``), "resistible_wrench" (the sampled W, or the closest
    wrench the stance feet can supply) and the network "force_optimizer";
    returns the network (output ``F_des``), whose cost weights each foot by
    the inverse of its load weight.

    The network's problem is sampled and held every ``config.sample_period``
    (every plant step if 0): the network's integrator then sees inputs that
    stay cached, and W, G are computed once per sample. ``signals`` (name ->
    OutputPort) must hold the measured signals (q, x_foot, contact, and
    f_ext_W when the push is measured) and the motion's (load_planned,
    a_WB_des). With ``push_knowledge`` "estimated"
    a "push_observer" (``PushObserver``, with the believed link lengths
    ``theta_belief``) estimates the push wrench. Where the actuators'
    limits can bind (``ForceOptimizerConfig.torque_rows``) "leg_statics"
    (``LegStatics``; its input theta_hat left for the controller's) and its
    hold "sampled_leg_statics" feed the torque rows of the network and of
    "resistible_wrench".

    With a ``ConvexMpc`` config "force_optimizer" is the MPC
    (``ConvexMpcController``) in place of the network, reading the trunk
    estimate, the motion's plan and the same load weights, push wrench and
    leg statics; the wrench, its holds and "resistible_wrench" stay for the
    log and the run's checks."""
    if push_knowledge == "estimated":
        push = builder.AddNamedSystem("push_observer",
                                      PushObserver(nominal, observer, theta_belief))
        connect_inputs(builder, push, signals)
        signals = dict(signals, w_ext_C=push.w_ext_output)
    wrench = builder.AddNamedSystem(
        "desired_wrench", DesiredWrench(nominal, p_BQ, push_knowledge))
    connect_inputs(builder, wrench, signals)
    torque_limits = config.torque_rows(nominal)
    mpc = isinstance(config, ConvexMpc)
    if mpc:
        network = builder.AddNamedSystem("force_optimizer", ConvexMpcController(
            config, nominal, plant_step, theta_belief, with_gait=("gait" in signals)))
    else:
        network = builder.AddNamedSystem(
            "force_optimizer", NeuralForceOptimizer.from_config(
                config, torque_limits=torque_limits, R_WC=nominal.contact_frames()))
    resistible = builder.AddNamedSystem(
        "resistible_wrench", ResistibleWrench(**config.problem_fields(),
                                              torque_limits=torque_limits))
    period = config.sample_period or plant_step
    if torque_limits is not None:
        statics = builder.AddNamedSystem("leg_statics", LegStatics(nominal))
        builder.Connect(signals["q"], statics.q_input)
        if statics.HasInputPort("rpy_WB_est"):
            builder.Connect(signals["rpy_WB_est"], statics.GetInputPort("rpy_WB_est"))
        hold = builder.AddNamedSystem("sampled_leg_statics", ZeroOrderHold(
            period, statics.statics_output.size()))
        builder.Connect(statics.statics_output, hold.get_input_port())
        builder.Connect(hold.get_output_port(), network.GetInputPort("leg_statics"))
        builder.Connect(hold.get_output_port(), resistible.leg_statics_input)
    load = builder.AddNamedSystem("stance_load", ContactLoad(period, config.load_ramp()))
    connect_inputs(builder, load, signals)
    builder.Connect(load.load_output, resistible.load_input)
    builder.Connect(load.load_output, network.GetInputPort("load"))
    for name, source, sinks in (
            ("W", wrench.W_output, [resistible.W_input]),
            ("G", wrench.G_output, [resistible.G_input] + ([] if mpc else [network.G_input])),
            ("p_CF", wrench.p_CF_output, []),
            ("w_ext_C", wrench.w_ext_output, [])):
        hold = builder.AddNamedSystem(f"sampled_{name}", ZeroOrderHold(
            period, source.size()))
        builder.Connect(source, hold.get_input_port())
        for sink in sinks:
            builder.Connect(hold.get_output_port(), sink)
    if mpc:
        connected = {"leg_statics", "load"}
        connect_inputs(builder, network, {
            name: port for name, port in dict(
                signals, w_ext_C=builder.GetSubsystemByName("sampled_w_ext_C")
                .get_output_port()).items()
            if name not in connected}, skip=connected)
    else:
        builder.Connect(resistible.W_output, network.W_input)
    return network


def contact_frame_rotation(R_WC) -> np.ndarray:
    """The 12 × 12 block-diagonal map of the feet's contact-frame forces
    [f_o, f_t, f_n] to the world frame (its transpose the other way)."""
    R = np.zeros((3 * NUM_LEGS, 3 * NUM_LEGS))
    for leg in range(NUM_LEGS):
        R[3 * leg:3 * leg + 3, 3 * leg:3 * leg + 3] = R_WC[leg]
    return R


def add_contact_frames(builder, nominal, signals: dict) -> tuple[dict, dict]:
    """The forces the controllers and the log read, where they are not the
    world frame's. The controllers apply forces through hip-frame
    Jacobians: off flat ground with a level trunk "F_des_to_world" turns the
    network's contact-frame F_des into the world frame (the level trunk's);
    with a trunk that is not level by design (``trunk_attitude``,
    ``attitude_source``) "F_des_to_trunk" and "F_meas_to_trunk"
    (``FeetForcesToTrunk``, their rpy_WB_est from ``signals``) turn F_des
    and the sensors' world-frame F_meas into the trunk frame. Off flat
    ground "F_meas_to_contact" turns F_meas into the believed contact
    frames for the log. Returns ({"F_des", "F_meas": the controllers'
    sources}, {"F_meas": the logger's}), without the entries that stay the
    world frame's."""
    R_WC = nominal.contact_frames()
    controllers, logged = {}, {}
    if R_WC is not None:
        R = contact_frame_rotation(R_WC)
        to_contact = builder.AddNamedSystem("F_meas_to_contact", MatrixGain(R.T))
        builder.Connect(signals["F_meas"], to_contact.get_input_port())
        logged["F_meas"] = to_contact.get_output_port()
    if not is_level_belief(nominal):
        for name, frames in (("F_des", R_WC), ("F_meas", None)):
            to_trunk = builder.AddNamedSystem(f"{name}_to_trunk",
                                              FeetForcesToTrunk(nominal, frames))
            connect_inputs(builder, to_trunk, dict(signals, F=signals[name]))
            controllers[name] = to_trunk.F_B_output
    elif R_WC is not None:
        to_world = builder.AddNamedSystem("F_des_to_world", MatrixGain(R))
        builder.Connect(signals["F_des"], to_world.get_input_port())
        controllers["F_des"] = to_world.get_output_port()
    return controllers, logged


def connect_leg_statics(builder, controller) -> dict:
    """Connects the controller's θ̂ (a state output: no loop) to
    "leg_statics" where ``add_force_optimizer`` added it; returns the
    logger's source for the signal "leg_statics" where it did not (zeros)."""
    if builder.HasSubsystemNamed("leg_statics"):
        builder.Connect(controller.GetOutputPort("theta_hat"),
                        builder.GetSubsystemByName("leg_statics").GetInputPort("theta_hat"))
        return {}
    zeros = builder.AddNamedSystem("no_leg_statics", ConstantVectorSource(
        np.zeros(STATICS_PER_LEG * NUM_LEGS)))
    return {"leg_statics": zeros.get_output_port()}


def stance_wrench_context(wrench: DesiredWrench, nominal, push_force_W=(0.0, 0.0, 0.0)):
    """A context of ``wrench`` at the belief ``nominal``'s stance, at rest,
    with the push ``push_force_W`` (N; a measured push) or none estimated,
    the trunk at its designed attitude where the wrench reads the estimate."""
    context = wrench.CreateDefaultContext()
    wrench.q_input.FixValue(context, nominal.stance_joint_positions())
    wrench.x_foot_input.FixValue(context, nominal.stance_feet_H().ravel())
    wrench.a_WB_input.FixValue(context, np.zeros(3))
    wrench.w_legs_input.FixValue(context, np.zeros(6))
    if wrench.HasInputPort("f_ext_W"):
        wrench.f_ext_input.FixValue(context, push_force_W)
    elif wrench.HasInputPort("w_ext_C"):
        wrench.w_ext_input.FixValue(context, np.zeros(6))
    if wrench.HasInputPort("rpy_WB_est"):
        wrench.GetInputPort("rpy_WB_est").FixValue(context, rpy_of_rotation(nominal.R_WB_design()))
    return context


def initial_wrench_problem(config: ForceOptimizerConfig, nominal, push_force_W, p_BQ,
                           push_knowledge="measured") -> ForceDistributionProblem:
    """The force distribution problem of the nominal stance with the push
    ``push_force_W`` (N, as the optimizer would know it at the start)."""
    wrench = DesiredWrench(nominal, p_BQ, push_knowledge)
    context = stance_wrench_context(wrench, nominal, push_force_W)
    G = wrench.G_output.Eval(context).reshape(6, -1)
    return ForceDistributionProblem(G=G, W=wrench.W_output.Eval(context),
                                    **config.problem_fields(G.shape[1] // 3))


def check_initial_wrench(problem: ForceDistributionProblem):
    """Raises ValueError saying why when no admissible force balances the
    starting wrench."""
    if not is_resistible(problem):
        raise ValueError(f"no admissible foot force balances the wrench at t = 0 "
                         f"(W = {np.round(problem.W, 1).tolist()}): "
                         f"{infeasibility_reason(problem)}")
