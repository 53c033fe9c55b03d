"""The external push f_ext(t) on the trunk: the paper's sinusoid (Sec. V),
or a rectangular impulse, as the field reports push recovery."""

import math
import typing
from dataclasses import dataclass, field

import numpy as np

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.plant.leg_kinematics import BodyState, trunk_rotation


def _check_point(p_BQ):
    if p_BQ is None:
        return
    value = np.asarray(p_BQ, dtype=float)
    if value.shape != (3,) or not np.all(np.isfinite(value)):
        raise ValueError(f"p_BQ: must be 3 finite numbers, got {list(np.ravel(value))}")


@dataclass
class Sinusoid:
    """The push f_ext(t) = amplitude · sin(2π frequency t + phase) · direction
    (``disturbance: !Sinusoid {...}``; an untagged map means it)."""

    # Peak force (N); 0 disables the push.
    amplitude: float = 15.0
    # Frequency (Hz).
    frequency: float = 1.0
    # Phase (rad).
    phase: float = 0.0
    # Direction in the world frame (unit-normalized; +x is forward).
    direction_W: list[float] = field(default_factory=lambda: [1.0, 0.0, 0.0])
    # Application point in the trunk frame (m); unset: the trunk's
    # rear-middle point, between the rear hips (``Scenario.push``).
    p_BQ: list[float] | None = None

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("amplitude", "frequency", "phase"):
            if not np.isfinite(getattr(self, name)):
                raise ValueError(f"{name}: must be finite, got {getattr(self, name)}")
        if not self.amplitude >= 0:
            raise ValueError(f"amplitude: must be >= 0, got {self.amplitude}")
        if not self.frequency > 0:
            raise ValueError(f"frequency: must be > 0, got {self.frequency}")
        direction = np.asarray(self.direction_W, dtype=float)
        if direction.shape != (3,) or not np.all(np.isfinite(direction)):
            raise ValueError(f"direction_W: must be 3 finite numbers, got {list(direction)}")
        if not np.linalg.norm(direction) > 0:
            raise ValueError("direction_W: must not be the zero vector")
        _check_point(self.p_BQ)
        return self

    def pushes(self) -> bool:
        """False when the force is zero at every time."""
        return self.amplitude != 0.0

    def force_W(self, t):
        """f_ext at time t (s), in the world frame (N)."""
        return self.force_function()(t)

    def force_function(self):
        """t (s) -> f_ext (N), with its constants computed once (the source
        calls it at every plant step)."""
        amplitude, omega, phase = self.amplitude, 2.0 * math.pi * self.frequency, self.phase
        direction = np.asarray(self.direction_W, dtype=float)
        direction = direction / np.linalg.norm(direction)
        return lambda t: amplitude * math.sin(omega * t + phase) * direction

    def make_source(self, plant, body):
        """The ``DisturbanceSource`` of this push on ``body`` of ``plant``."""
        return DisturbanceSource(plant, body, self)


@dataclass
class Impulse:
    """A rectangular horizontal force pulse (``disturbance: !Impulse {...}``):
    impulse_Ns / pulse_s newtons from start_time for pulse_s seconds, toward
    heading_deg in the world frame, at p_BQ of the trunk. The plant samples
    it at its steps, so the delivered impulse is exact to a step's force
    times the step (a 1.5 ms step: ±1.5 % of a 0.1 s pulse)."""

    # The impulse ∫ f dt (N·s); its Δv on the whole robot is impulse / mass.
    impulse_Ns: float = 6.0
    # Duration of the pulse (s).
    pulse_s: float = 0.1
    # When the pulse starts (s).
    start_time: float = 2.0
    # Direction in the horizontal plane, degrees from the world +x toward +y.
    heading_deg: float = 0.0
    # Application point in the trunk frame (m); unset: the trunk's
    # rear-middle point, between the rear hips (``Scenario.push``).
    p_BQ: list[float] | None = None

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("impulse_Ns", "pulse_s", "start_time", "heading_deg"):
            if not np.isfinite(getattr(self, name)):
                raise ValueError(f"{name}: must be finite, got {getattr(self, name)}")
        for name in ("impulse_Ns", "start_time"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name}: must be >= 0, got {getattr(self, name)}")
        if not self.pulse_s > 0:
            raise ValueError(f"pulse_s: must be > 0, got {self.pulse_s}")
        _check_point(self.p_BQ)
        return self

    def pushes(self) -> bool:
        return self.impulse_Ns != 0.0

    def peak_force_W(self) -> np.ndarray:
        """The pulse's force (N), world frame."""
        heading = math.radians(self.heading_deg)
        return (self.impulse_Ns / self.pulse_s) * np.array(
            [math.cos(heading), math.sin(heading), 0.0])

    def force_W(self, t):
        """f_ext at time t (s), in the world frame (N): the pulse on
        [start_time, start_time + pulse_s)."""
        return self.force_function()(t)

    def force_function(self):
        """t (s) -> f_ext (N), with its constants computed once."""
        start, end, peak = self.start_time, self.start_time + self.pulse_s, self.peak_force_W()
        zero = np.zeros(3)
        return lambda t: (peak if start <= t < end else zero).copy()

    def make_source(self, plant, body):
        return DisturbanceSource(plant, body, self)


# The first type is the default: an untagged map means a Sinusoid.
DisturbanceConfig = typing.Union[Sinusoid, Impulse]


class DisturbanceSource(WitnessFreeLeafSystem):
    """A push f_ext(t) (``Sinusoid`` or ``Impulse``, N) applied at a point Q
    of a body B, the plant's free floating base (or one welded to the
    world, which the push then cannot move).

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
        input (N, N·m); depends on time and the state (on nothing without
        a push).
      f_ext_W (N): the force in the world frame, what a force sensor at the
        push would measure; depends on time only (likewise).
      p_WQ (m): the application point in the world; depends on the state
        only (kept apart so the force's samplers never pull the state).
    """

    def __init__(self, plant, body, push: DisturbanceConfig = None):
        super().__init__()
        push = Sinusoid() if push is None else push
        try:
            push.validate()
        except ValueError as e:
            raise ValueError(f"DisturbanceSource: {e}") from e
        if push.p_BQ is None:
            raise ValueError("DisturbanceSource: p_BQ unset (Scenario.push resolves it)")
        self._force_W = push.force_function()
        self._p_BQ = np.asarray(push.p_BQ, dtype=float).reshape(3)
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
        self._pushed = push.pushes()
        force_ticket = self.time_ticket() if self._pushed else self.nothing_ticket()
        self.generalized_forces_output = self.DeclareVectorOutputPort(
            "generalized_forces", self._num_velocities, self._calc_generalized_forces,
            prerequisites_of_calc=({self.time_ticket(), self.plant_state_input.ticket()}
                                   if self._pushed else {self.nothing_ticket()}))
        self.f_ext_output = self.DeclareVectorOutputPort(
            "f_ext_W", 3, self._calc_f_ext,
            prerequisites_of_calc={force_ticket})
        self.p_WQ_output = self.DeclareVectorOutputPort(
            "p_WQ", 3, self._calc_p_WQ,
            prerequisites_of_calc={self.plant_state_input.ticket()})

    def force_W(self, t):
        """f_ext at time t (s), in the world frame (N)."""
        return self._force_W(t)

    def _p_BoQ_W(self, state):
        """The lever arm R_WB p_BQ (m) and the body's origin p_WBo (m)."""
        return (trunk_rotation(self._body.quaternion(state)) @ self._p_BQ,
                self._body.position(state))

    def _calc_generalized_forces(self, context, output):
        tau = np.zeros(self._num_velocities)
        start = self._body.velocity_start
        if start is not None and self._pushed:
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
