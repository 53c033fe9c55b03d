"""Small helpers for wiring LeafSystems into a DiagramBuilder by port name."""

import numpy as np


def connect_inputs(builder, system, sources: dict, skip=()):
    """Connects every input port of ``system`` but those named in ``skip``
    (connected otherwise) to the output port of the same name in
    ``sources`` (name -> OutputPort); a port with no source is an error, so
    that a system's declared inputs are its whole contract."""
    for i in range(system.num_input_ports()):
        port = system.get_input_port(i)
        if port.get_name() in skip:
            continue
        if port.get_name() not in sources:
            raise ValueError(
                f"{system.get_name()}: no signal named '{port.get_name()}' for "
                f"its input; available: {', '.join(sources)}")
        builder.Connect(sources[port.get_name()], port)


def declare_constant_output(system, name, value):
    """A vector output port of ``system`` that depends on nothing."""
    value = np.array(value, dtype=float)
    return system.DeclareVectorOutputPort(
        name, len(value), lambda context, output: output.SetFromVector(value),
        prerequisites_of_calc={system.nothing_ticket()})
