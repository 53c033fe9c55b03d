"""The external push f_ext(t) on the trunk (paper Sec. V)."""

import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import LeafSystem

from quad_drake.conventions import P_B_REAR_MIDDLE

_ZERO_TORQUE = np.zeros(3)


@dataclass
class DisturbanceConfig:
    """The push f_ext(t) = amplitude · sin(2π frequency t + phase) · direction."""

    # Peak force (N); 0 disables the push.
    amplitude: float = 15.0
    # Frequency (Hz).
    frequency: float = 1.0
    # Phase (rad).
    phase: float = 0.0
    # Direction in the world frame (unit-normalized; +x is forward).
    direction_W: list[float] = field(default_factory=lambda: [1.0, 0.0, 0.0])
    # Application point in the trunk frame (m); default the rear-middle point.
    p_BQ: list[float] = field(default_factory=lambda: list(P_B_REAR_MIDDLE))

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("amplitude", "frequency", "phase"):
            if not np.isfinite(getattr(self, name)):
                raise ValueError(f"{name}: must be finite, got {getattr(self, name)}")
        if not self.amplitude >= 0:
            raise ValueError(f"amplitude: must be >= 0, got {self.amplitude}")
        if not self.frequency > 0:
            raise ValueError(f"frequency: must be > 0, got {self.frequency}")
        for name in ("direction_W", "p_BQ"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (3,) or not np.all(np.isfinite(value)):
                raise ValueError(f"{name}: must be 3 finite numbers, got {list(value)}")
        if not np.linalg.norm(self.direction_W) > 0:
            raise ValueError("direction_W: must not be the zero vector")
        return self

    def make_source(self, body_index):
        """The ``DisturbanceSource`` of this push on the body ``body_index``."""
        return DisturbanceSource(
            body_index, amplitude=self.amplitude, frequency=self.frequency,
            phase=self.phase, direction_W=self.direction_W, p_BQ=self.p_BQ)


class DisturbanceSource(LeafSystem):
    """f_ext(t) = A sin(2π f t + φ) d̂ (N), applied at a point Q of a body B.

    The paper's push is 15 sin(2πt) N forward at the trunk's rear-middle
    point, 1 m above the ground in the stance.

    Input ports:
      body_poses: the plant's ``body_poses`` output (X_WB of every body).
    Output ports:
      spatial_forces: list of one ``ExternallyAppliedSpatialForce`` for the
        plant's ``applied_spatial_force`` input; depends on time only (on
        nothing with a zero amplitude).
      f_ext_W (N): the force in the world frame, what a force sensor at the
        push would measure; depends on time only (likewise).
      p_WQ (m): the application point in the world; depends on the body
        poses only (kept apart so the force's samplers never pull poses).
    """

    def __init__(self, body_index, amplitude=15.0, frequency=1.0, phase=0.0,
                 direction_W=(1.0, 0.0, 0.0), p_BQ=(-0.75, 0.0, 0.0)):
        super().__init__()
        direction_W = np.asarray(direction_W, dtype=float)
        norm = np.linalg.norm(direction_W)
        if direction_W.shape != (3,) or not np.isfinite(norm) or norm == 0:
            raise ValueError(
                f"direction_W must be a nonzero 3-vector, got {direction_W}")
        if not (np.isfinite(amplitude) and np.isfinite(frequency)
                and np.isfinite(phase)):
            raise ValueError("amplitude, frequency and phase must be finite")
        self._body_index = body_index
        self._amplitude = float(amplitude)
        self._omega = 2.0 * np.pi * float(frequency)
        self._phase = float(phase)
        self._direction_W = direction_W / norm
        self._p_BQ = np.asarray(p_BQ, dtype=float).reshape(3)
        self._applied_force = ExternallyAppliedSpatialForce()
        self._applied_force.body_index = body_index
        self._applied_force.p_BoBq_B = self._p_BQ

        self.body_poses_input = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        # Without a push the force is zero at every time: computed once,
        # not at every plant step.
        force_ticket = (self.time_ticket() if self._amplitude != 0.0
                        else self.nothing_ticket())
        self.spatial_forces_output = self.DeclareAbstractOutputPort(
            "spatial_forces",
            lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc_spatial_forces,
            prerequisites_of_calc={force_ticket})
        self.f_ext_output = self.DeclareVectorOutputPort(
            "f_ext_W", 3, self._calc_f_ext,
            prerequisites_of_calc={force_ticket})
        self.p_WQ_output = self.DeclareVectorOutputPort(
            "p_WQ", 3, self._calc_p_WQ,
            prerequisites_of_calc={self.body_poses_input.ticket()})

    def force_W(self, t):
        """f_ext at time t (s), in the world frame (N)."""
        return (self._amplitude * math.sin(self._omega * t + self._phase)
                * self._direction_W)

    def _calc_spatial_forces(self, context, output):
        # set_value copies the template, so its force can be overwritten.
        force = self._applied_force
        force.F_Bq_W = SpatialForce(_ZERO_TORQUE, self.force_W(context.get_time()))
        output.set_value([force])

    def _calc_f_ext(self, context, output):
        output.SetFromVector(self.force_W(context.get_time()))

    def _calc_p_WQ(self, context, output):
        X_WB = self.body_poses_input.Eval(context)[int(self._body_index)]
        output.SetFromVector(X_WB @ self._p_BQ)
