"""Desired foot positions about the four-leg stance (the task of Sec. IV)."""

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import LeafSystem

from quad_drake.conventions import NUM_JOINTS, stance_feet_H


@dataclass
class Stance:
    """Hold the stance (``motion: !Stance {...}``)."""

    # Lift every foot by this much above the stance (m), e.g. to hold the
    # legs in free space on the welded-trunk rig.
    lift: float = 0.0

    def validate(self):
        if not np.isfinite(self.lift):
            raise ValueError(f"lift: must be finite, got {self.lift}")
        return self

    def make_motion(self, nominal):
        return DesiredFeet(nominal, lift=self.lift)


@dataclass
class Sway:
    """Sway the trunk up and down over the still feet (``motion: !Sway {...}``)."""

    # Trunk height oscillation amplitude (m).
    amplitude: float = 0.05
    # Sway frequency (Hz).
    frequency: float = 0.5
    # Lift every foot by this much above the stance (m), as in Stance.
    lift: float = 0.0

    def validate(self):
        Stance(self.lift).validate()
        if not self.amplitude >= 0:
            raise ValueError(f"amplitude: must be >= 0, got {self.amplitude}")
        if not (self.frequency > 0 and np.isfinite(self.frequency)):
            raise ValueError(f"frequency: must be > 0, got {self.frequency}")
        return self

    def make_motion(self, nominal):
        return DesiredFeet(nominal, lift=self.lift, sway_amplitude=self.amplitude,
                           sway_frequency=self.frequency)


class DesiredFeet(LeafSystem):
    """x_d, ẋ_d, ẍ_d of every foot in its hip frame, about the stance of the
    nominal model (belief): each foot straight below its hip-link end.

    A trunk sway z_B(t) = A sin(2π f t) moves the feet by −z_B relative to
    the hips.

    Output ports:
      x_des: [x_d (m, 12); ẋ_d (m/s, 12); ẍ_d (m/s², 12)], leg-major.
    """

    def __init__(self, nominal, lift=0.0, sway_amplitude=0.0, sway_frequency=0.5):
        super().__init__()
        if sway_amplitude < 0 or not sway_frequency > 0:
            raise ValueError("sway_amplitude must be >= 0 and sway_frequency > 0")
        self._x0 = stance_feet_H(nominal.link_lengths[0], nominal.foot_radius).ravel()
        self._x0[2::3] += lift
        self._amplitude = sway_amplitude
        self._omega = 2 * np.pi * sway_frequency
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
