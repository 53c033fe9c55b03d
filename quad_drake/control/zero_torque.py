"""A controller that commands no torque: the zero-work timing baseline."""

from dataclasses import dataclass

import numpy as np

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.conventions import NUM_JOINTS
from quad_drake.wiring import declare_constant_output


@dataclass
class ZeroTorque:
    """No torque at all (``controller: !ZeroTorque {}``): the legs fold. The
    speed benchmark's floor, the diagram's cost without a controller's."""

    def validate(self):
        return self

    def make_controller(self, nominal, kinematic_error, torque_sensing="contact"):
        return ZeroTorqueController(nominal.theta().ravel())


class ZeroTorqueController(WitnessFreeLeafSystem):
    """τ = 0, with the ports every controller has.

    Input ports: q, v, F_des (12 each; ignored).
    Output ports: tau = 0 (N·m, 12) and theta_hat (m, 12, the given
    lengths), both depending on nothing, so the diagram around the
    controller does all of its other work.
    """

    def __init__(self, theta):
        super().__init__()
        self.q_input = self.DeclareVectorInputPort("q", NUM_JOINTS)
        self.v_input = self.DeclareVectorInputPort("v", NUM_JOINTS)
        self.F_des_input = self.DeclareVectorInputPort("F_des", NUM_JOINTS)
        self.tau_output = declare_constant_output(self, "tau", np.zeros(NUM_JOINTS))
        self.theta_hat_output = declare_constant_output(self, "theta_hat", theta)
