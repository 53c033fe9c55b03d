"""How the belief turns world-frame quantities into the trunk frame.

The controllers work in the hip frames, parallel to the trunk frame B, while
gravity, the push, the feet's contact frames and the sensors' forces are
world-frame quantities. Two scenario fields say how one reaches the other:

* ``trunk_attitude``: the attitude the stance is designed for, R_WB_design
  (``terrain.designed_attitude``): ``level`` (the paper's), or ``terrain``:
  parallel to the ground under the stance, its z the normal at the world
  origin and its yaw 0 (on a slope the trunk's x runs up, down or across
  it; on flat ground and on stairs the trunk stays level).
* ``attitude_source``: where a belief-side system takes R_WB from when it
  rotates: ``design`` (the trunk taken at its designed attitude; with a level
  design this is the paper's premise and no rotation is computed at all), or
  ``imu``: the IMU's estimate, the roll and pitch of ``rpy_WB_est`` with yaw 0
  (yaw is the gyro's integral, unobservable, and the motions keep heading 0).

``BeliefAttitude`` is the one piece of code every such system shares: it
declares the ``rpy_WB_est`` input where it is needed and returns R_WB.
"""

import numpy as np

from quad_drake.conventions import tilt_rotation

ATTITUDE_SOURCES = ("design", "imu")


def is_level_belief(nominal) -> bool:
    """Whether the belief ``nominal`` takes its trunk as level by design
    (the paper's premise): then no system rotates anything."""
    return nominal.attitude_source == "design" and nominal.designed_tilt() is None


class BeliefAttitude:
    """R_WB as a belief-side ``system`` takes it (module docstring).

    Built in the system's constructor with the belief ``nominal``
    (``NominalModel.trunk_attitude``, ``attitude_source``): with the
    ``imu`` source it declares the vector input "rpy_WB_est" (rad, 3).
    ``level`` is True where R_WB is the identity by design, so that a
    system skips every rotation (flat results bit for bit)."""

    def __init__(self, system, nominal):
        self._R_design = nominal.R_WB_design()
        self.source = nominal.attitude_source
        self.level = is_level_belief(nominal)
        self.input = (system.DeclareVectorInputPort("rpy_WB_est", 3)
                      if self.source == "imu" else None)
        # What R_WB depends on, for a system's prerequisites_of_calc.
        self.tickets = {self.input.ticket()} if self.input is not None else set()

    def R_WB(self, context) -> np.ndarray:
        """The trunk's attitude (3 × 3) the belief takes at ``context``."""
        if self.input is None:
            return self._R_design
        return tilt_rotation(self.input.Eval(context))

    def gravity_B(self, context, g_W) -> np.ndarray:
        """The gravity vector ``g_W`` (world frame, m/s²) in the trunk frame."""
        if self.level:
            return g_W
        return self.R_WB(context).T @ g_W
