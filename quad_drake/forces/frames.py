"""The feet's forces in the trunk frame the controllers work in."""

import numpy as np

from quad_drake.conventions import NUM_JOINTS, NUM_LEGS
from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.trunk_attitude import BeliefAttitude


class FeetForcesToTrunk(WitnessFreeLeafSystem):
    """F_B,i = R_WBᵀ R_i F_i for each foot: its force from its frame R_i
    (``R_WC``, 4 × 3 × 3, the believed contact frames; None: the world
    frame) into the trunk frame, by the belief's attitude R_WB
    (``BeliefAttitude`` of ``nominal``). Belief side: never the true
    attitude.

    Input ports:
      F (N): the feet's forces in their frames (12), leg-major.
      rpy_WB_est (rad, ``attitude_source`` imu only): the trunk estimate.
    Output ports:
      F_B (N): the same forces in the trunk (hip) frames (12).
    """

    def __init__(self, nominal, R_WC=None):
        super().__init__()
        self._R_WC = None if R_WC is None else np.asarray(R_WC, dtype=float)
        self.F_input = self.DeclareVectorInputPort("F", NUM_JOINTS)
        self._attitude = BeliefAttitude(self, nominal)
        self.F_B_output = self.DeclareVectorOutputPort(
            "F_B", NUM_JOINTS, self._calc_F_B,
            prerequisites_of_calc={self.F_input.ticket()} | self._attitude.tickets)

    def _calc_F_B(self, context, output):
        F = self.F_input.Eval(context).reshape(NUM_LEGS, 3)
        if self._R_WC is not None:
            F = np.einsum("lij,lj->li", self._R_WC, F)
        output.SetFromVector((F @ self._attitude.R_WB(context)).ravel())
