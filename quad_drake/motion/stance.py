"""Desired foot trajectories x_d(t) in the hip frames (the task of Sec. IV)."""

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import LeafSystem

from quad_drake.conventions import FOOT_RADIUS, LEG_SIDES, NUM_JOINTS, STANCE_HEIGHT


@dataclass
class DesiredFeetConfig:
    """Hold the stance (optionally lifted), optionally swaying the trunk."""

    # Trunk height oscillation amplitude (m); 0 holds the stance.
    sway_amplitude: float = 0.0
    # Sway frequency (Hz).
    sway_frequency: float = 0.5
    # Lift every foot by this much above the stance (m), e.g. to swing the
    # legs in free space on the welded-trunk rig.
    lift: float = 0.0


def stance_feet_H(hip_link_length=0.4) -> np.ndarray:
    """Foot centres of the stance in the hip frames (m), (4, 3): straight
    below the hip-link end, the trunk CoM at ``STANCE_HEIGHT``."""
    return np.column_stack([np.zeros(4), LEG_SIDES * hip_link_length,
                            np.full(4, -(STANCE_HEIGHT - FOOT_RADIUS))])


class DesiredFeet(LeafSystem):
    """x_d, ẋ_d, ẍ_d of every foot in its hip frame.

    A trunk sway z_B(t) = A sin(2π f t) moves the feet by −z_B relative to
    the hips.

    Output ports:
      x_des: [x_d (m, 12); ẋ_d (m/s, 12); ẍ_d (m/s², 12)], leg-major.
    """

    def __init__(self, config: DesiredFeetConfig):
        super().__init__()
        if config.sway_amplitude < 0 or not config.sway_frequency > 0:
            raise ValueError("sway_amplitude must be >= 0 and sway_frequency > 0")
        self._x0 = stance_feet_H().ravel()
        self._x0[2::3] += config.lift
        self._amplitude = config.sway_amplitude
        self._omega = 2 * np.pi * config.sway_frequency
        self._z = np.zeros(NUM_JOINTS)
        self._z[2::3] = 1.0
        # Without sway the feet hold still: x_des depends on nothing, so it is
        # computed once instead of at every time step.
        self.x_des_output = self.DeclareVectorOutputPort(
            "x_des", 3 * NUM_JOINTS, self._calc,
            prerequisites_of_calc={self.time_ticket() if self._amplitude > 0
                                   else self.nothing_ticket()})

    def evaluate(self, t):
        """(x_d, ẋ_d, ẍ_d) at time t (s)."""
        w, A = self._omega, self._amplitude
        return (self._x0 - A * np.sin(w * t) * self._z,
                -A * w * np.cos(w * t) * self._z,
                A * w * w * np.sin(w * t) * self._z)

    def _calc(self, context, output):
        output.SetFromVector(np.concatenate(self.evaluate(context.get_time())))
