"""The controllers a scenario can choose, by the type of its config.

``controller: !FuzzyAdaptive {K_f: 1.0}`` in a scenario selects
``FuzzyAdaptive`` and its gains. Each controller is one module with a config
dataclass (named as its YAML tag) that has ``validate()`` and
``make_controller(nominal, kinematic_error, torque_sensing) -> LeafSystem``;
the system has a ``tau`` and a ``theta_hat`` output and any inputs named as
the signals of ``quad_drake.station`` (q, v, x_foot, xdot_foot, F_meas,
tau_contact, F_des, x_des, load, the trunk estimate p_WB_est, v_WB_est,
rpy_WB_est, omega_B_est, the planned trunk path p_WB_des, v_WB_des,
a_WB_des and the push wrench w_ext_C; tau_contact only with
``torque_sensing`` "contact"). A config whose ``DIAGRAM_ARGUMENTS`` names
``force_problem`` (the force optimizer's admissible set, as
``ForceOptimizerConfig.problem_fields()``), ``force_cost`` (its cost weight
Q, ``ForceOptimizerConfig.cost_weight``, None for the identity) or
``plant_step`` (s) gets them too. Adding a controller is its module and one line below.
"""

import typing

from quad_drake.control.computed_torque import ComputedTorque
from quad_drake.control.fuzzy_adaptive import FuzzyAdaptive
from quad_drake.control.pd_gravity import PdGravity
from quad_drake.control.task_space_pd import TaskSpacePd
from quad_drake.control.zero_torque import ZeroTorque
from quad_drake.forces.balance_qp import BalanceQp
from quad_drake.wiring import connect_inputs

# The first type is the scenario's default: YAML written without a tag
# means it (docs/design.md).
ControllerConfig = typing.Union[
    PdGravity,
    FuzzyAdaptive,
    ComputedTorque,
    TaskSpacePd,
    BalanceQp,
    ZeroTorque,
]


def add_controller(builder, config: ControllerConfig, nominal, kinematic_error,
                   sources: dict, torque_sensing="contact", **diagram):
    """Adds the controller ``config`` selects, named "controller", its inputs
    connected by name from ``sources`` (name -> OutputPort); ``diagram``
    holds what a config's ``DIAGRAM_ARGUMENTS`` may ask for (what it
    leaves out, the config's default)."""
    extra = {name: diagram[name] for name in getattr(config, "DIAGRAM_ARGUMENTS", ())
             if name in diagram}
    controller = builder.AddNamedSystem(
        "controller", config.make_controller(nominal, kinematic_error, torque_sensing,
                                             **extra))
    connect_inputs(builder, controller, sources)
    return controller
