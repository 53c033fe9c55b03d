"""A controller that commands no torque: the zero-work timing baseline."""

import numpy as np
from pydrake.systems.framework import LeafSystem


class ZeroTorqueController(LeafSystem):
    """The ports of ``JointPdGravityController`` with τ = 0.

    Input ports: q, v, F_des (ignored). Output port: tau = 0 (N·m), which
    depends on nothing, so the diagram around it does all of its other work.
    """

    def __init__(self, num_joints):
        super().__init__()
        self.q_input = self.DeclareVectorInputPort("q", num_joints)
        self.v_input = self.DeclareVectorInputPort("v", num_joints)
        self.F_des_input = self.DeclareVectorInputPort("F_des", num_joints)
        zeros = np.zeros(num_joints)
        self.tau_output = self.DeclareVectorOutputPort(
            "tau", num_joints, lambda context, output: output.SetFromVector(zeros),
            prerequisites_of_calc={self.nothing_ticket()})
