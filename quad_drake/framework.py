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

from pydrake.systems.framework import LeafSystem, System


class WitnessFreeLeafSystem(LeafSystem):
    """A ``LeafSystem`` that has no witness functions, and tells the
    bindings so (module docstring)."""

    DoGetWitnessFunctions = System.GetWitnessFunctions
