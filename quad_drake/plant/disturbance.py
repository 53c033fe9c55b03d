"""The external push f_ext(t) on the trunk (paper Sec. V)."""

import math
from dataclasses import dataclass, field

import numpy as np

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.conventions import P_B_REAR_MIDDLE
from quad_drake.plant.leg_kinematics import BodyState, trunk_rotation


def _push(t, amplitude, omega, phase, direction_W):
    """A sin(ω t + φ) d̂ (N)."""
    return amplitude * math.sin(omega * t + phase) * direction_W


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

    def force_W(self, t):
        """f_ext at time t (s), in the world frame (N)."""
        direction = np.asarray(self.direction_W, dtype=float)
        return _push(t, self.amplitude, 2.0 * math.pi * self.frequency, self.phase,
                     direction / np.linalg.norm(direction))

    def make_source(self, plant, body):
        """The ``DisturbanceSource`` of this push on ``body`` of ``plant``."""
        return DisturbanceSource(
            plant, body, amplitude=self.amplitude, frequency=self.frequency,
            phase=self.phase, direction_W=self.direction_W, p_BQ=self.p_BQ)


class DisturbanceSource(WitnessFreeLeafSystem):
    """f_ext(t) = A sin(2π f t + φ) d̂ (N), applied at a point Q of a body B,
    the plant's free floating base (or one welded to the world, which the
    push then cannot move).

    The paper's push is 15 sin(2πt) N forward at the trunk's rear-middle
    point, 1 m above the ground in the stance.

    The push reaches the plant as generalized forces: on a free body the
    force f at Q is the wrench [p_BoQ × f; f] on its floating joint's
    velocities [ω_WB; v_WBo] (world frame), exactly what Drake makes of an
    ``ExternallyAppliedSpatialForce`` at Q; a vector port costs a fraction
    of a list of spatial forces through the bindings, at every plant step.

    Input ports:
      plant_state: the plant's state [q; v].
    Output ports:
      generalized_forces: (nv) for the plant's ``applied_generalized_force``
        input (N, N·m); depends on time and the state (on nothing with a
        zero amplitude).
      f_ext_W (N): the force in the world frame, what a force sensor at the
        push would measure; depends on time only (likewise).
      p_WQ (m): the application point in the world; depends on the state
        only (kept apart so the force's samplers never pull the state).
    """

    def __init__(self, plant, body, amplitude=15.0, frequency=1.0, phase=0.0,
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
        self._amplitude = float(amplitude)
        self._omega = 2.0 * np.pi * float(frequency)
        self._phase = float(phase)
        self._direction_W = direction_W / norm
        self._p_BQ = np.asarray(p_BQ, dtype=float).reshape(3)
        self._num_velocities = plant.num_velocities()
        # Where the body's pose and its wrench are in the plant's state and
        # velocities (ValueError unless free or welded).
        try:
            self._body = BodyState.of(plant, body)
        except ValueError as e:
            raise ValueError(f"DisturbanceSource: {e}") from e
        self.plant_state_input = self.DeclareVectorInputPort(
            "plant_state", plant.num_multibody_states())
        # Without a push the force is zero at every time: computed once,
        # not at every plant step.
        pushed = self._amplitude != 0.0
        force_ticket = self.time_ticket() if pushed else self.nothing_ticket()
        self.generalized_forces_output = self.DeclareVectorOutputPort(
            "generalized_forces", self._num_velocities, self._calc_generalized_forces,
            prerequisites_of_calc=({self.time_ticket(), self.plant_state_input.ticket()}
                                   if pushed else {self.nothing_ticket()}))
        self.f_ext_output = self.DeclareVectorOutputPort(
            "f_ext_W", 3, self._calc_f_ext,
            prerequisites_of_calc={force_ticket})
        self.p_WQ_output = self.DeclareVectorOutputPort(
            "p_WQ", 3, self._calc_p_WQ,
            prerequisites_of_calc={self.plant_state_input.ticket()})

    def force_W(self, t):
        """f_ext at time t (s), in the world frame (N)."""
        return _push(t, self._amplitude, self._omega, self._phase, self._direction_W)

    def _p_BoQ_W(self, state):
        """The lever arm R_WB p_BQ (m) and the body's origin p_WBo (m)."""
        return (trunk_rotation(self._body.quaternion(state)) @ self._p_BQ,
                self._body.position(state))

    def _calc_generalized_forces(self, context, output):
        tau = np.zeros(self._num_velocities)
        start = self._body.velocity_start
        if start is not None and self._amplitude != 0.0:
            f = self.force_W(context.get_time())
            r, _ = self._p_BoQ_W(self.plant_state_input.Eval(context))
            tau[start:start + 3] = (r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2],
                                    r[0] * f[1] - r[1] * f[0])
            tau[start + 3:start + 6] = f
        output.SetFromVector(tau)

    def _calc_f_ext(self, context, output):
        output.SetFromVector(self.force_W(context.get_time()))

    def _calc_p_WQ(self, context, output):
        r, p_WBo = self._p_BoQ_W(self.plant_state_input.Eval(context))
        output.SetFromVector(p_WBo + r)
