"""The force optimizer as a diagram sees it: the desired wrench, its sampled
problem, and the neural network (22) tracking the problem's optimum."""

from pydrake.systems.primitives import ZeroOrderHold

from quad_drake.forces.network import ForceOptimizerConfig, NeuralForceOptimizer
from quad_drake.forces.wrench import DesiredWrench
from quad_drake.wiring import connect_inputs


def add_force_optimizer(builder, config: ForceOptimizerConfig, nominal, p_BQ,
                        signals: dict, plant_step):
    """Adds "desired_wrench", its sample-and-holds "sampled_W", "sampled_G",
    "sampled_p_CF", "sampled_contact", and the network "force_optimizer";
    returns the network (output ``F_des``).

    The network's problem is sampled and held every ``config.sample_period``
    (every plant step if 0): the network's integrator then sees inputs that
    stay cached, and W, G are computed once per sample. ``signals`` (name ->
    OutputPort) must hold q, x_foot, f_ext_W and contact."""
    wrench = builder.AddNamedSystem("desired_wrench", DesiredWrench(nominal, p_BQ))
    connect_inputs(builder, wrench, signals)
    network = builder.AddNamedSystem(
        "force_optimizer", NeuralForceOptimizer.from_config(config))
    period = config.sample_period or plant_step
    for name, source, sink in (
            ("W", wrench.W_output, network.W_input),
            ("G", wrench.G_output, network.G_input),
            ("p_CF", wrench.p_CF_output, None),
            ("contact", signals["contact"], network.contact_input)):
        hold = builder.AddNamedSystem(f"sampled_{name}", ZeroOrderHold(
            period, source.size()))
        builder.Connect(source, hold.get_input_port())
        if sink is not None:
            builder.Connect(hold.get_output_port(), sink)
    return network
