"""The base class of every quad_drake LeafSystem.

After every unrestricted update, Drake's ``Simulator`` asks each system of
the diagram for its witness functions; a discrete ``MultibodyPlant`` with
sampled output ports makes one such update every plant step. For a Python
LeafSystem the bindings then look for a Python override of
``DoGetWitnessFunctions`` by name, a failed attribute lookup each time
(pydrake binds no such method for the lookup to find): about 1 µs per
system warm, 2–3 µs inside a running simulation, on every plant step.
pybind11 caches "not overridden" once it finds a C++ function under the
name, so this base class names one there: ``System.GetWitnessFunctions``,
which returns the same thing (no witness functions). A subclass that does
declare witness functions overrides ``DoGetWitnessFunctions`` as usual.
"""

from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem, System
from pydrake.systems.primitives import Selector, SelectorParams


class WitnessFreeLeafSystem(LeafSystem):
    """A ``LeafSystem`` that has no witness functions, and tells the
    bindings so (module docstring)."""

    DoGetWitnessFunctions = System.GetWitnessFunctions


class SplitVector(Diagram):
    """A diagram of ``source``, a system whose one output is a vector of the
    named slices ``layout`` ((name, size), ...), and a Drake ``Selector``,
    ``split``, that serves each slice as its own output port without a Python
    call. ``source``'s input ports and the slices are exported under their
    names, and reachable as the ``<name>_input`` and ``<name>_output``
    attributes."""

    def __init__(self, source, layout):
        super().__init__()
        builder = DiagramBuilder()
        builder.AddNamedSystem("compute", source)
        params = SelectorParams
        outputs, start = [], 0
        for name, size in layout:
            outputs.append(params.OutputPortParams(name=name, selections=[
                params.OutputSelection(input_port_index=0, input_offset=i)
                for i in range(start, start + size)]))
            start += size
        split = builder.AddNamedSystem("split", Selector(params(
            inputs=[params.InputPortParams(name="all", size=start)],
            outputs=outputs)))
        builder.Connect(source.get_output_port(), split.get_input_port())
        inputs = [source.get_input_port(i).get_name()
                  for i in range(source.num_input_ports())]
        for name in inputs:
            builder.ExportInput(source.GetInputPort(name), name)
        for name, _ in layout:
            builder.ExportOutput(split.GetOutputPort(name), name)
        builder.BuildInto(self)
        for name in inputs:
            setattr(self, f"{name}_input", self.GetInputPort(name))
        for name, _ in layout:
            setattr(self, f"{name}_output", self.GetOutputPort(name))
