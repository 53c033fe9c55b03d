"""Desired foot positions about the four-leg stance (the task of Sec. IV)."""

from dataclasses import dataclass

import numpy as np
from quad_drake.conventions import NUM_JOINTS, NUM_LEGS
from quad_drake.motion.base import MotionSample, MotionSource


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

    def make_motion(self, nominal, period=None):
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

    def make_motion(self, nominal, period=None):
        return DesiredFeet(nominal, lift=self.lift, sway_amplitude=self.amplitude,
                           sway_frequency=self.frequency)


class DesiredFeet(MotionSource):
    """x_d, ẋ_d, ẍ_d of every foot in its hip frame, about the stance of the
    nominal model (belief): each foot straight below its hip-link end, all
    four planned on the ground with their full load.

    A trunk sway z_B(t) = A sin(2π f t) along the trunk's z (the designed
    attitude's: ``NominalModel.R_WB_design``) moves the feet by −z_B
    relative to the hips and is the trunk's planned acceleration. Ports as
    ``MotionSource``'s.
    """

    def __init__(self, nominal, lift=0.0, sway_amplitude=0.0, sway_frequency=0.5):
        if sway_amplitude < 0 or not sway_frequency > 0:
            raise ValueError("sway_amplitude must be >= 0 and sway_frequency > 0")
        self._x0 = nominal.stance_feet_H().ravel()
        # The trunk's stance position and the sway's direction, its z.
        self._p_WB0 = nominal.stance_p_WB()
        self._z_W = nominal.R_WB_design()[:, 2]
        self._x0[2::3] += lift
        self._amplitude = sway_amplitude
        self._omega = 2 * np.pi * sway_frequency
        self._z = np.zeros(NUM_JOINTS)
        self._z[2::3] = 1.0
        # Without sway the feet hold still and the sample is computed once.
        super().__init__(time_varying=self._amplitude > 0)

    def evaluate(self, t) -> MotionSample:
        w, A = self._omega, self._amplitude
        z_ddot = -A * w * w * np.sin(w * t)
        return MotionSample(
            x=self._x0 - A * np.sin(w * t) * self._z,
            xdot=-A * w * np.cos(w * t) * self._z,
            xddot=-z_ddot * self._z,
            contact=np.ones(NUM_LEGS), load=np.ones(NUM_LEGS),
            a_WB=z_ddot * self._z_W,
            p_WB=self._p_WB0 + A * np.sin(w * t) * self._z_W,
            v_WB=A * w * np.cos(w * t) * self._z_W)
