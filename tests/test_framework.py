"""The systems' base class: no witness functions, unless a subclass
declares its own; every quad_drake LeafSystem uses it."""

import importlib
import inspect
import pkgutil

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import (
    LeafSystem, PublishEvent, TriggerType, WitnessFunctionDirection)

import quad_drake
from quad_drake.framework import WitnessFreeLeafSystem


class _Falling(WitnessFreeLeafSystem):
    """ẋ = −1 from x = 1."""

    def __init__(self):
        super().__init__()
        self.DeclareContinuousState(1)
        self.DeclareVectorOutputPort("x", 1, lambda context, output: output.SetFromVector(
            context.get_continuous_state_vector().CopyToVector()))

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.get_mutable_vector().SetAtIndex(0, -1.0)


class _Crossing(_Falling):
    """_Falling with a witness function of x = 1/2 that records when."""

    def __init__(self):
        super().__init__()
        self.crossed_at = []
        self._witness = self.MakeWitnessFunction(
            "x = 1/2", WitnessFunctionDirection.kPositiveThenNonPositive,
            lambda context: context.get_continuous_state_vector()[0] - 0.5,
            PublishEvent(trigger_type=TriggerType.kWitness,
                         callback=lambda context, event: self.crossed_at.append(
                             context.get_time())))

    def DoGetWitnessFunctions(self, context):
        return [self._witness]


def _simulate(system):
    simulator = Simulator(system)
    simulator.get_mutable_context().SetContinuousState([1.0])
    # Witness isolation needs an accuracy to isolate to.
    simulator.get_mutable_context().SetAccuracy(1e-8)
    simulator.AdvanceTo(1.0)
    return simulator.get_context().get_continuous_state_vector()[0]


def test_a_system_has_no_witness_functions_and_simulates_as_a_leaf_system():
    system = _Falling()
    assert system.GetWitnessFunctions(system.CreateDefaultContext()) == []
    # The base's stand-in answers the same when called directly.
    assert system.DoGetWitnessFunctions(system.CreateDefaultContext()) == []
    assert abs(_simulate(system)) < 1e-12


def test_a_subclass_that_declares_witness_functions_keeps_them():
    system = _Crossing()
    assert len(system.GetWitnessFunctions(system.CreateDefaultContext())) == 1
    _simulate(system)
    # Drake isolates the crossing in time (to within 1e-8 · its window).
    assert len(system.crossed_at) == 1
    assert np.isclose(system.crossed_at[0], 0.5, atol=1e-6)


def test_every_quad_drake_leaf_system_derives_from_the_base():
    classes = set()
    for module in pkgutil.walk_packages(quad_drake.__path__, "quad_drake."):
        if module.name.startswith(("quad_drake.models", "quad_drake.diagrams")):
            continue
        for _, cls in inspect.getmembers(importlib.import_module(module.name),
                                         inspect.isclass):
            if issubclass(cls, LeafSystem) and cls.__module__.startswith("quad_drake"):
                classes.add(cls)
    assert len(classes) > 15
    offenders = [cls.__qualname__ for cls in classes
                 if not issubclass(cls, WitnessFreeLeafSystem)]
    assert not offenders
