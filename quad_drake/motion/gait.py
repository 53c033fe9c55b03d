"""Dynamic gaits (trot, pace, bound, pronk, walk): a periodic contact
schedule, Raibert footholds from the estimated trunk state and swing
trajectories to them, as MIT's Cheetah-Software plans them for its convex
MPC (``quad_drake.forces.convex_mpc``).

Timing is Cheetah-Software's gait table: each leg has a phase offset o_i
and the gait a duty factor β, both fractions of the period T. At the gait's
phase φ = ((t − t_start)/T) mod 1 leg i is in stance while
(φ − o_i) mod 1 < β and swings otherwise. Before ``start_time`` every foot
stands. The table's leg order FR, FL, HR, HL is mapped once to ours
(FL, FR, RL, RR) in ``PATTERNS``.

Footholds (world frame, on the believed terrain; Cheetah-Software's
``ConvexMPCLocomotion``): for a swinging leg, from the estimated trunk
position p̂, yaw ψ̂ and velocity v̂,

    p_f = p̂ + R_z(ψ̂) p_BF0 + v_cmd t_rem + v̂ β T / 2 + k (v̂ − v_cmd)
          + ½ (h / g) (v̂ × ω_cmd),

p_BF0 the stance foot in the trunk frame, t_rem the swing's remaining time
(so that p̂ + v_cmd t_rem is the hip where the foot lands), h the stance
height and k ``raibert_gain``; the offset from the hip clamped to
``max_foothold_offset``. It is recomputed every update of a swing (the
target moves with the estimate) and frozen at touchdown.

The swing goes from its lift-off point (the estimated foot at lift-off) to
the foothold: horizontally by the smoothstep b(s) = 3s² − 2s³ of the swing
phase s, vertically the same blend plus ``step_height`` · 64 s³ (1 − s)³, so
its velocity is zero at both ends. A stance foot's target is where it
landed (its estimated position at the planned touchdown, at the believed
ground's height).

x_des is Cheetah-Software's leg controller's target: the planned foot
in the hip frames of the trunk as estimated, x_d = R̂ᵀ (p_WF,d − p̂) − p_BH
(ẋ_d = R̂ᵀ (ṗ_WF,d − v̂ − ω̂ × (p_WF,d − p̂))), not relative to the trunk's
planned path as the crawl's x_des is. A swing foot then lands at its
foothold however far the trunk is from its plan, and a stance foot's
target is where it stands, so that the force problem (the MPC) alone
steers the trunk. The planned trunk path (p_WB_des, v_WB_des, a_WB_des)
integrates the velocity command (``velocity``, or ``velocity_schedule``,
interpolated), limited to ``acceleration``; its yaw is the integrated
ω_z. The balance QP, which reads x_des relative to the planned trunk, is
therefore not a gait's controller (``Scenario.validate`` says so).
"""

from dataclasses import dataclass, field

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RollPitchYaw

from quad_drake.conventions import NUM_LEGS, yaw_rotation
from quad_drake.motion.base import MotionSample, MotionSource
from quad_drake.robot.similarity import Similarity, scaled

# pattern -> (phase offsets of FL, FR, RL, RR, default duty factor), from
# Cheetah-Software's gait table (offsets and durations in tenths of the
# cycle, legs FR, FL, HR, HL): trotting (0, 5, 5, 0)/(5, ...), pacing
# (5, 0, 5, 0)/(5, ...), bounding (5, 5, 0, 0)/(4, ...), pronking
# (0, 0, 0, 0)/(4, ...), walking (0, 3, 5, 8)/(5, ...).
PATTERNS = {
    "trot": ((0.5, 0.0, 0.0, 0.5), 0.5),
    "pace": ((0.0, 0.5, 0.0, 0.5), 0.5),
    "bound": ((0.5, 0.5, 0.0, 0.0), 0.4),
    "pronk": ((0.0, 0.0, 0.0, 0.0), 0.4),
    "walk": ((0.3, 0.0, 0.8, 0.5), 0.5),
}


@dataclass
class Gait:
    """A dynamic gait (``motion: !Gait {...}``; module docstring). A field
    left unset is the paper robot's value scaled to the robot by dynamic
    similarity (``quad_drake.robot.similarity``); the values below are the
    paper robot's (an A1: times × 0.45, lengths × 0.2)."""

    # The paper robot's values and units (kg, m, s exponents).
    SCALED = {"period": (0.8, (0, 0, 1)), "step_height": (0.3, (0, 1, 0)),
              "raibert_gain": (0.067, (0, 0, 1)), "max_foothold_offset": (0.75, (0, 1, 0))}

    # The legs' timing: one of PATTERNS' names.
    pattern: str = "trot"
    # Each leg's phase offset (FL, FR, RL, RR; fractions of the period in
    # [0, 1)) in place of the pattern's; unset: the pattern's.
    offsets: list[float] | None = None
    # The gait's period (s); 0.8 (an A1: 0.36).
    period: float | None = None
    # Fraction of the period each foot is on the ground, in (0, 1); unset:
    # the pattern's (trot, pace, walk 0.5; bound, pronk 0.4).
    duty_factor: float | None = None
    # The swing foot's rise above the straight line between lift-off and
    # foothold (m); 0.3 (an A1: 6 cm).
    step_height: float | None = None
    # The velocity command [v_x (m/s), v_y (m/s), ω_z (rad/s)] in the
    # heading frame (the trunk's yaw only), held from ``start_time``.
    velocity: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    # Or a schedule [[t (s), v_x, v_y, ω_z], ...] in increasing t,
    # interpolated linearly and held past its ends; unset: ``velocity``.
    velocity_schedule: list[list[float]] | None = None
    # The planned trunk's largest acceleration toward the command (m/s²).
    acceleration: float = 1.0
    # Standing time before the gait starts (s).
    start_time: float = 0.5
    # The footholds' velocity feedback k (s): Cheetah-Software's 0.03 on
    # robots of the A1's size; 0.067.
    raibert_gain: float | None = None
    # The largest horizontal distance of a foothold from its stance
    # position under the hip (m); 0.75 (an A1: 0.15).
    max_foothold_offset: float | None = None

    def validate(self):
        """Raises ValueError naming the first unusable field (unset fields
        are checked once scaled, ``for_robot``)."""
        if self.pattern not in PATTERNS:
            raise ValueError(f"pattern: expected one of {', '.join(PATTERNS)}, "
                             f"got {self.pattern!r}")
        if self.offsets is not None and not (
                len(self.offsets) == NUM_LEGS
                and all(0.0 <= o < 1.0 for o in self.offsets)):
            raise ValueError(f"offsets: expected 4 phase offsets in [0, 1) (FL, FR, RL, RR), "
                             f"got {self.offsets}")
        if self.duty_factor is not None and not 0.0 < self.duty_factor < 1.0:
            raise ValueError(f"duty_factor: must lie in (0, 1), got {self.duty_factor}")
        for name in ("period", "step_height", "raibert_gain", "max_foothold_offset"):
            value = getattr(self, name)
            if value is not None and not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name}: must be a finite number > 0, got {value}")
        if len(self.velocity) != 3:
            raise ValueError(f"velocity: expected [v_x, v_y, omega_z], got {self.velocity}")
        if self.velocity_schedule is not None:
            rows = self.velocity_schedule
            if not rows or any(len(row) != 4 for row in rows):
                raise ValueError("velocity_schedule: expected rows [t, v_x, v_y, omega_z], "
                                 f"got {rows}")
            times = [row[0] for row in rows]
            if any(b <= a for a, b in zip(times, times[1:])):
                raise ValueError(f"velocity_schedule: times must increase, got {times}")
        if not (np.isfinite(self.acceleration) and self.acceleration > 0):
            raise ValueError(f"acceleration: must be a finite number > 0, "
                             f"got {self.acceleration}")
        if not (np.isfinite(self.start_time) and self.start_time >= 0):
            raise ValueError(f"start_time: must be >= 0, got {self.start_time}")
        return self

    def for_robot(self, description) -> "Gait":
        """This gait with its unset fields scaled to ``description``'s robot, checked."""
        return scaled(self, Similarity.of(description)).validate()

    def timing(self) -> "GaitTiming":
        offsets, duty = PATTERNS[self.pattern]
        return GaitTiming(
            offsets=np.array(offsets if self.offsets is None else self.offsets, dtype=float),
            duty_factor=duty if self.duty_factor is None else self.duty_factor,
            period=self.period, start_time=self.start_time)

    def make_motion(self, nominal, period):
        return GaitMotion(self.for_robot(nominal.description), nominal, period)


@dataclass(frozen=True)
class GaitTiming:
    """The planned contact schedule (module docstring): a function of time
    only, so that the MPC can read it over its horizon."""

    # Phase offsets of FL, FR, RL, RR (fractions of the period).
    offsets: np.ndarray
    # Fraction of the period in stance.
    duty_factor: float
    # Period (s) and the time the gait starts (s).
    period: float
    start_time: float

    def phases(self, t) -> np.ndarray:
        """Each leg's phase in its own cycle, in [0, 1) (4), 0 at its
        planned touchdown; before the start, 0 (standing)."""
        if t < self.start_time:
            return np.zeros(NUM_LEGS)
        return np.mod((t - self.start_time) / self.period - self.offsets, 1.0)

    def contact(self, t) -> np.ndarray:
        """1.0 for a foot planned on the ground at t (s) (4)."""
        if t < self.start_time:
            return np.ones(NUM_LEGS)
        return (self.phases(t) < self.duty_factor).astype(float)

    def contacts(self, times) -> np.ndarray:
        """``contact`` at each of ``times`` (len × 4)."""
        return np.array([self.contact(t) for t in times])

    def swing_phase(self, t) -> np.ndarray:
        """Each leg's progress through its swing, s in [0, 1) (4); NaN in stance."""
        s = (self.phases(t) - self.duty_factor) / (1.0 - self.duty_factor)
        return np.where(self.contact(t) > 0.5, np.nan, s)

    @property
    def stance_time(self) -> float:
        return self.duty_factor * self.period

    @property
    def swing_time(self) -> float:
        return (1.0 - self.duty_factor) * self.period


class VelocityCommand:
    """The commanded planar velocity [v_x, v_y, ω_z] (heading frame) at a
    time, and the planned trunk's path that follows it within an
    acceleration bound, integrated on a grid of ``grid_step`` s."""

    def __init__(self, gait: Gait, grid_step):
        rows = (np.array(gait.velocity_schedule, dtype=float) if gait.velocity_schedule
                else np.array([[0.0, *gait.velocity]]))
        self._times, self._values = rows[:, 0], rows[:, 1:]
        self._start = gait.start_time
        self._step = grid_step
        self._limit = gait.acceleration
        # At each grid point: the planned velocity in the heading frame
        # [v_x, v_y, ω_z] and the pose [x, y, yaw] in the world, from rest
        # at the origin.
        self._v = [np.zeros(3)]
        self._p = [np.zeros(3)]

    def command(self, t) -> np.ndarray:
        """[v_x, v_y, ω_z] commanded at t (zero before the gait starts)."""
        if t < self._start:
            return np.zeros(3)
        return np.array([np.interp(t, self._times, self._values[:, i]) for i in range(3)])

    def planned(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(p, v, a) of the planned trunk at t (s) in the world: p = [x (m),
        y (m), yaw (rad)], v and a its rates (a with the centripetal term)."""
        k = max(0, int(np.floor(t / self._step + 1e-9)))
        h = self._step
        while len(self._v) <= k + 1:
            i = len(self._v) - 1
            v = self._v[i]
            dv = np.clip(self.command(i * h) - v, -self._limit * h, self._limit * h)
            mean = v + 0.5 * dv
            yaw = self._p[i][2] + 0.5 * h * mean[2]
            self._v.append(v + dv)
            self._p.append(self._p[i] + h * np.append(_planar(yaw) @ mean[:2], mean[2]))
        s = t / h - k
        v0, v1 = self._v[k], self._v[k + 1]
        v = v0 + s * (v1 - v0)
        p = self._p[k] + s * (self._p[k + 1] - self._p[k])
        R = _planar(p[2])
        v_dot = (v1 - v0) / h
        # d/dt (R v) = R (v̇ + ω × v).
        a_xy = R @ (v_dot[:2] + v[2] * np.array([-v[1], v[0]]))
        return p, np.append(R @ v[:2], v[2]), np.append(a_xy, v_dot[2])


def _planar(yaw) -> np.ndarray:
    """R_z(yaw)'s horizontal block (2 × 2)."""
    return yaw_rotation(yaw)[:2, :2]


class GaitPlan:
    """What the gait plans as a function of time alone: the contact
    schedule and the trunk's path (the MPC reads both over its horizon
    through the motion's ``gait`` port)."""

    def __init__(self, timing: GaitTiming, command: VelocityCommand, p_WB0, terrain):
        self.timing = timing
        self.command = command
        self._p_WB0 = np.asarray(p_WB0, dtype=float)
        self._terrain = terrain
        self._ground0 = terrain.height_at(self._p_WB0[:2])

    def contact(self, t) -> np.ndarray:
        return self.timing.contact(t)

    def trunk(self, t):
        """(p_WB (m, 3), yaw (rad), v_WB (m/s, 3), yaw rate (rad/s),
        a_WB (m/s², 3)) of the planned trunk at t (s); its height the
        stance's over the believed ground under it (its rate along the
        ground's local gradient)."""
        p, v, a = self.command.planned(t)
        xy = self._p_WB0[:2] + p[:2]
        n = self._terrain.normal_at(xy)
        slope = -n[:2] / n[2]
        z = self._p_WB0[2] + self._terrain.height_at(xy) - self._ground0
        return (np.array([xy[0], xy[1], z]), p[2], np.array([v[0], v[1], slope @ v[:2]]), v[2],
                np.array([a[0], a[1], slope @ a[:2]]))


def _smoothstep(s):
    return 3 * s * s - 2 * s**3, 6 * s * (1 - s), 6 - 12 * s


def _bump(s):
    """64 s³ (1 − s)³ and its first two derivatives: 1 at s = ½, flat at the ends."""
    return (64 * s**3 * (1 - s)**3, 192 * s**2 * (1 - s)**2 * (1 - 2 * s),
            384 * s * (1 - s) * (1 - 5 * s + 5 * s * s))


def swing_point(p_lift, p_land, height, s, duration):
    """(p, ṗ, p̈) of the swing (module docstring) at phase s of a swing of
    ``duration`` (s), from ``p_lift`` to ``p_land`` (m, 3 each)."""
    b, db, ddb = _smoothstep(s)
    h, dh, ddh = _bump(s)
    delta = p_land - p_lift
    up = np.array([0.0, 0.0, height])
    return (p_lift + b * delta + h * up, (db * delta + dh * up) / duration,
            (ddb * delta + ddh * up) / duration**2)


def raibert_foothold(p_hip_W, v_est, v_cmd, omega_cmd_z, t_remaining, stance_time, gain,
                     height, gravity, max_offset) -> np.ndarray:
    """The foothold's horizontal position (m, 2) of module docstring's rule
    from the leg's stance position under the hip ``p_hip_W`` (2), the
    estimated and commanded velocities (2 each, m/s), the commanded yaw rate
    (rad/s), the swing's remaining time and the stance time (s)."""
    v_est, v_cmd = np.asarray(v_est, float), np.asarray(v_cmd, float)
    # v × ω for ω along z: (v_y ω, −v_x ω).
    centrifugal = 0.5 * height / gravity * omega_cmd_z * np.array([v_est[1], -v_est[0]])
    offset = (v_est * stance_time / 2 + gain * (v_est - v_cmd) + centrifugal)
    offset = np.clip(offset, -max_offset, max_offset)
    return p_hip_W + v_cmd * t_remaining + offset


class GaitMotion(MotionSource):
    """A ``Gait``'s desired feet, contact and trunk path through
    ``MotionSource``'s ports (module docstring), plus:

    Input ports:
      p_WB_est (m), v_WB_est (m/s), rpy_WB_est (rad), omega_B_est (rad/s):
        the estimated trunk state (the footholds', the lift-off points' and
        x_des's frame).
      x_foot (m): the believed feet in the hip frames (12).
    Output ports:
      footholds (m, 12): each foot's current target in the world: a
        swing's foothold, a stance foot's landing point.
      gait: the ``GaitPlan`` (abstract; for the MPC's horizon).
    Discrete state: [lift-off points (12); targets (12); swinging (4)],
    updated every ``period`` s.
    """

    def __init__(self, gait: Gait, nominal, period):
        self.gait = gait
        self.timing = gait.timing()
        self._period = float(period)
        self._command = VelocityCommand(gait, self._period)
        self.plan = GaitPlan(self.timing, self._command, nominal.stance_p_WB(), nominal.terrain)
        self._R_d = nominal.R_WB_design()
        self._p_BH = nominal.p_BH()
        self._p_WB0 = nominal.stance_p_WB()
        # The stance feet in the trunk frame and in the world at the start.
        self._p_BF0 = self._p_BH + nominal.stance_feet_H()
        self._feet_W0 = self._p_WB0 + self._p_BF0 @ self._R_d.T
        self._terrain = nominal.terrain
        self._radius = nominal.foot_radius
        self._height = nominal.stance_height
        self._gravity = nominal.gravity
        super().__init__(time_varying=True)
        self.DeclareVectorOutputPort(
            "footholds", 3 * NUM_LEGS, lambda context, output: output.SetFromVector(
                context.get_discrete_state(self._state).value()[12:24]),
            prerequisites_of_calc={self.discrete_state_ticket(self._state)})
        self.DeclareAbstractOutputPort(
            "gait", lambda: Value[object](self.plan),
            lambda context, output: output.set_value(self.plan),
            prerequisites_of_calc={self.nothing_ticket()})

    def _declare_feedback(self):
        inputs = {self.DeclareVectorInputPort(name, size).ticket() for name, size in (
            ("p_WB_est", 3), ("v_WB_est", 3), ("rpy_WB_est", 3), ("omega_B_est", 3),
            ("x_foot", 3 * NUM_LEGS))}
        initial = np.concatenate([self._feet_W0.ravel(), self._feet_W0.ravel(),
                                  np.zeros(NUM_LEGS)])
        self._state = self.DeclareDiscreteState(initial)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)
        return {self.discrete_state_ticket(self._state)} | inputs

    def _ground_centre(self, p_xy) -> float:
        """The believed ground's height under p_xy plus the foot's radius
        along its normal (m): a foot centre resting there."""
        n = self._terrain.normal_at(p_xy)
        return self._terrain.height_at(p_xy) + self._radius / n[2]

    def evaluate(self, t) -> MotionSample:
        p_WB, yaw, v_WB, yaw_rate, a_WB = self.plan.trunk(t)
        contact = self.timing.contact(t)
        zero = np.zeros(3 * NUM_LEGS)
        return MotionSample(x=zero, xdot=zero, xddot=zero, contact=contact, load=contact,
                            a_WB=a_WB, p_WB=p_WB, v_WB=v_WB, yaw_WB=np.array([yaw, yaw_rate]))

    def _update(self, context, discrete_state):
        t = context.get_time()
        state = context.get_discrete_state(self._state).value()
        lift, target = state[:12].reshape(4, 3).copy(), state[12:24].reshape(4, 3).copy()
        was_swinging = state[24:] > 0.5
        swinging = self.timing.contact(t) < 0.5
        p_hat = self.GetInputPort("p_WB_est").Eval(context)
        R_hat = RollPitchYaw(self.GetInputPort("rpy_WB_est").Eval(context)).ToRotationMatrix() \
            .matrix()
        feet_W = p_hat + (self._p_BH + self.GetInputPort("x_foot").Eval(context).reshape(4, 3)) \
            @ R_hat.T
        v_hat = self.GetInputPort("v_WB_est").Eval(context)[:2]
        yaw = np.arctan2(R_hat[1, 0], R_hat[0, 0])
        R_z = _planar(yaw)
        command = self._command.command(t)
        v_cmd = R_z @ command[:2]
        s = self.timing.swing_phase(t)
        for leg in range(NUM_LEGS):
            if swinging[leg] and not was_swinging[leg]:
                lift[leg] = feet_W[leg]
            if swinging[leg]:
                t_remaining = (1.0 - s[leg]) * self.timing.swing_time
                xy = raibert_foothold(
                    p_hat[:2] + R_z @ self._p_BF0[leg, :2], v_hat, v_cmd, command[2],
                    t_remaining, self.timing.stance_time, self.gait.raibert_gain,
                    self._height, self._gravity, self.gait.max_foothold_offset)
                target[leg] = [xy[0], xy[1], self._ground_centre(xy)]
            elif was_swinging[leg]:
                # Landed (as planned): the stance holds the foot where it is,
                # at the ground's height.
                xy = feet_W[leg, :2]
                target[leg] = [xy[0], xy[1], self._ground_centre(xy)]
        discrete_state.get_mutable_vector(self._state).SetFromVector(np.concatenate(
            [lift.ravel(), target.ravel(), swinging.astype(float)]))

    def _x_des(self, context):
        t = context.get_time()
        state = context.get_discrete_state(self._state).value()
        lift, target = state[:12].reshape(4, 3), state[12:24].reshape(4, 3)
        swinging = state[24:] > 0.5
        s = self.timing.swing_phase(t)
        p, v, a = target.copy(), np.zeros((4, 3)), np.zeros((4, 3))
        for leg in np.flatnonzero(swinging & ~np.isnan(s)):
            p[leg], v[leg], a[leg] = swing_point(
                lift[leg], target[leg], self.gait.step_height, s[leg], self.timing.swing_time)
        # In the estimated trunk's hip frames: d/dt (Rᵀ r) = Rᵀ (ṙ − ω × r).
        R = RollPitchYaw(self.GetInputPort("rpy_WB_est").Eval(context)).ToRotationMatrix() \
            .matrix()
        r = p - self.GetInputPort("p_WB_est").Eval(context)
        omega = R @ self.GetInputPort("omega_B_est").Eval(context)
        x = r @ R - self._p_BH
        xdot = (v - self.GetInputPort("v_WB_est").Eval(context) - np.cross(omega, r)) @ R
        xddot = a @ R
        return x.ravel(), xdot.ravel(), xddot.ravel()
