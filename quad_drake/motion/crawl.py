"""The statically stable crawl (paper Sec. III: three- and four-leg support).

Belief side: planned once, from the ``NominalModel``, in the plan frame P
(the world frame with the trunk's starting point below its origin; for a
trunk parallel to a slope, ``trunk_attitude`` "terrain", the frame turned
by the trunk's designed attitude, in which the slope is the plane z = 0 and
gravity leans: the plan is the flat crawl's but for its CoM constraints,
which take the CoM's projection along gravity).

* Legs swing one at a time in McGhee–Frank's lateral sequence RL → FL → RR
  → FR (towr's walk, OCS2's static walk). The cycle T = step_length /
  forward_speed holds four swings of (1 − duty_factor) T, each after a
  four-leg phase: a short one (two load ramps) between the swings of one
  side, a long one where the trunk shifts across to the other side.
* Footholds: each foot lands where it will be centred under its hip in the
  middle of its next stance, from the nominal forward progress
  x_nom(t) = forward_speed (t − start_time), clipped at the walk's distance;
  the last step of every leg lands in the four-leg stance at that distance.
  On terrain (the belief's, ``NominalModel.terrain``) each foothold is on
  its surface, moved to the nearer side of any step edge it would land
  within a foot radius plus ``edge_margin`` of; the trunk's height follows
  the mean rise of the four footholds (a smoothing program like the
  path's), and a swing's rise clears the higher of its footholds and the
  ground between them by ``step_height``.
* The trunk's horizontal path is a quadratic program on a 20 ms grid: least
  acceleration and least lag behind x_nom, subject to the whole robot's
  (nominal) CoM and its ZMP lying inside the support triangle of the three
  other feet by ``stability_margin`` from ``load_ramp`` before each
  lift-off until touchdown — the trunk shifts in the four-leg phase before
  each swing, as free_gait's ``supportMargin`` asks. The legs are included
  (each is 12 % of the paper robot's mass and swings 0.5 m; the ZMP with
  their planned motion and their links' spin), by fixed-point iteration
  through the legs' inverse kinematics; the force problem's wrench adds
  their planned momentum rate (``MotionSample.w_legs``).
* A swing foot moves from lift-off to touchdown along a quintic (zero
  velocity and acceleration at both ends) and rises by
  step_height · 64 τ³(1 − τ)³.
* Each foot's load weight ramps (smoothstep) from 1 to 0 over ``load_ramp``
  before lift-off and back after touchdown; the force optimizer weights the
  foot's cost by its inverse (``quad_drake.forces.contact_load``,
  ``NeuralForceOptimizer``).
* ``CrawlMotion`` adds a touchdown search: a foot planned down but not
  measured down keeps moving down.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.solvers import ClarabelSolver, MathematicalProgram
from pydrake.trajectories import PiecewisePolynomial

from quad_drake.control.kinematics import foot_jacobian, foot_position, leg_lengths, link_vectors
from quad_drake.control.nominal_model import NominalModel
from quad_drake.conventions import GRAVITY, LEG_NAMES, LEG_SIDES, NUM_LEGS
from quad_drake.forces.wrench import NominalCom
from quad_drake.leg_chain import foot_turn
from quad_drake.motion.base import MotionSample, MotionSource
from quad_drake.robot.similarity import Similarity, scaled
from quad_drake.terrain import foot_centre_heights, is_level_plane

# The lateral sequence, leg indices in LEG_NAMES order.
LEG_ORDER = tuple(LEG_NAMES.index(name) for name in ("RL", "FL", "RR", "FR"))
# The trunk path's grid (s) and the margin the program keeps beyond
# ``stability_margin`` (m), for the spline between grid points and the
# fixed point of the legs' CoM not iterated to the end.
GRID_STEP = 0.02
MARGIN_BUFFER = 0.005
# The legs' momentum rate's grid (s): a swing's quintic changes its
# acceleration over a tenth of the swing, 50 ms at the fastest crawls.
LEGS_GRID_STEP = 0.01
# The path program's weights on the lag behind x_nom and the lateral
# excursion, (m/s²)² per m², relative to the squared acceleration.
# Chosen among five pairs (docs/results.md): a heavier lag weight sways the
# trunk wider (33 cm at 100, 1), a heavier lateral one makes it surge.
LAG_WEIGHT = 10.0
LATERAL_WEIGHT = 10.0
# The touchdown search's recentring time constant off the plane z = 0 on
# the paper robot (s; ``Crawl.search_recentre_time``).
RECENTRE_TIME = 0.3


@dataclass
class Crawl:
    """Walk forward in a statically stable crawl (``motion: !Crawl {...}``).

    A field left unset is the paper robot's value scaled to the robot by
    dynamic similarity (``quad_drake.robot.similarity``: lengths by the leg
    length ratio ℓ, speeds by √ℓ, times by √ℓ); the values below are the
    paper robot's."""

    # The paper robot's values and units (kg, m, s exponents).
    SCALED = {"forward_speed": (0.1, (0, 1, -1)), "step_length": (0.5, (0, 1, 0)),
              "step_height": (0.1, (0, 1, 0)), "stability_margin": (0.08, (0, 1, 0)),
              "load_ramp": (0.15, (0, 0, 1)), "search_speed": (0.05, (0, 1, -1)),
              "search_depth": (0.02, (0, 1, 0)), "edge_margin": (0.05, (0, 1, 0)),
              "min_swing_time": (0.5, (0, 0, 1)), "min_crossing_time": (0.35, (0, 0, 1))}

    # Average forward speed of the trunk while walking (m/s); 0.1.
    forward_speed: float | None = None
    # Fraction of the cycle each foot is on the ground; > 0.75 so that
    # four-leg phases exist between the swings.
    duty_factor: float = 0.85
    # How far each foot moves per cycle (m); the cycle is step_length /
    # forward_speed; 0.5.
    step_length: float | None = None
    # Swing foot's rise above the ground (m); 0.1.
    step_height: float | None = None
    # The least distance of the CoM and of the ZMP inside the support
    # triangle (m); 0.08.
    stability_margin: float | None = None
    # Cycles of walking (the trunk advances step_length per cycle).
    cycles: int = 3
    # Standing time before the trunk starts to move (s).
    start_time: float = 1.0
    # Time over which a foot's load ramps to zero before lift-off and back
    # after touchdown (s); four times this must fit in the four-leg phases
    # of half a cycle; 0.15.
    load_ramp: float | None = None
    # Touchdown search: a foot planned on the ground but not measured down
    # keeps moving down at this speed (m/s; 0.05), at most this far (m;
    # 0.02) below its foothold. Its swing ended at the ground with zero
    # velocity: a trunk rocking by a millimetre leaves it just above the ground.
    search_speed: float | None = None
    search_depth: float | None = None
    # On steps, a foothold's least distance from a step edge beyond the foot
    # radius (m); 0.05.
    edge_margin: float | None = None
    # The trunk keeps its planned height over the feet the search found:
    # the common part of their offsets is taken out of the feet found down
    # with this time constant (s; .inf: never; ``CrawlMotion``). Held as
    # they are, a late touchdown's offset lifts the trunk for good, and a
    # lifted trunk makes the next touchdown late (measured: 1.4 cm up three
    # steps).
    search_recentre_time: float | None = None
    # A stance foot's sphere rolls on the ground as its shank turns: its
    # centre moves by r ∫ ω × n dt (ω the foot's angular velocity, n the
    # ground's normal). True: the plan moves each stance foot's centre so,
    # and the trunk keeps to its path; false: the plan holds the centres
    # still, and the trunk runs ahead of its path by the rolling (≈ 3 % of
    # the distance for the paper robot, 6 cm up three steps).
    # Unset, both corrections are on off the plane z = 0 (recentring over
    # 0.3 s) and off on it, where the crawl's results stay as they were.
    foot_rolling: bool | None = None
    # The gait's measured envelope (docs/results.md, "The crawl's own
    # fields"): the shortest swing, (1 − duty_factor) · cycle, and the
    # shortest four-leg phase the trunk crosses between the sides in,
    # ``CrawlPlan.phases``' long one, that the crawl is held to (s); 0.5 and
    # 0.35. Faster, a foot touching down early or late with the trunk
    # moving fast tips the robot off its three feet; validation refuses a
    # crawl outside them with the values that would fit (0: unchecked).
    min_swing_time: float | None = None
    min_crossing_time: float | None = None
    # The steepest slope the crawl is held to (°): the steepest it was
    # measured to keep its support on at the rule's margin, uphill ahead
    # with the trunk level, on both the paper robot (17.5°: +6.2 cm; at 20°
    # it lost 18 ms) and the A1 (20°: +1.9 cm); docs/results.md, "The
    # crawl's own fields". Validation refuses a steeper slope (0:
    # unchecked).
    max_slope_deg: float = 17.5

    def validate(self):
        """Raises ValueError naming the first unusable field (unset fields
        are checked once scaled, ``for_robot``)."""
        for name in ("forward_speed", "step_length", "step_height", "load_ramp",
                     "search_speed", "search_depth", "edge_margin"):
            value = getattr(self, name)
            if value is not None and not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name}: must be a finite number > 0, got {value}")
        for name in ("min_swing_time", "min_crossing_time"):
            value = getattr(self, name)
            if value is not None and not (np.isfinite(value) and value >= 0):
                raise ValueError(f"{name}: must be a finite number >= 0 (0: unchecked), "
                                 f"got {value}")
        if self.search_recentre_time is not None and not self.search_recentre_time > 0:
            raise ValueError(f"search_recentre_time: must be > 0 (.inf: never), got "
                             f"{self.search_recentre_time}")
        if not self.max_slope_deg >= 0:
            raise ValueError(f"max_slope_deg: must be >= 0 (0: unchecked), got "
                             f"{self.max_slope_deg}")
        if not 0.75 < self.duty_factor < 1.0:
            raise ValueError(f"duty_factor: must lie in (0.75, 1) so that four-leg "
                             f"phases exist, got {self.duty_factor}")
        if self.stability_margin is not None and not (
                np.isfinite(self.stability_margin) and self.stability_margin >= 0):
            raise ValueError(f"stability_margin: must be >= 0, got {self.stability_margin}")
        if not (isinstance(self.cycles, int) and self.cycles >= 1):
            raise ValueError(f"cycles: must be an integer >= 1, got {self.cycles}")
        if not (np.isfinite(self.start_time) and self.start_time >= 0):
            raise ValueError(f"start_time: must be >= 0, got {self.start_time}")
        if None not in (self.load_ramp, self.step_length, self.forward_speed):
            four_leg = (self.duty_factor - 0.75) * 2 * self.cycle_time()
            if 4 * self.load_ramp > four_leg:
                raise ValueError(
                    f"load_ramp: four times it ({4 * self.load_ramp:g} s) must fit in the "
                    f"four-leg phases of a half cycle, (duty_factor − 0.75) · 2 · cycle = "
                    f"{four_leg:g} s")
            self._check_envelope()
        return self

    def _check_envelope(self):
        """The swing (1 − duty_factor) T and the crossing phase (4 duty_factor
        − 3) T / 2 − 2 load_ramp (T = step_length / forward_speed,
        ``CrawlPlan.phases``) against ``min_swing_time`` and
        ``min_crossing_time`` (unset: unchecked): a one-line ValueError
        naming the fields, with each field's values that fit both, the
        others as they are."""
        v, L, D, r = self.forward_speed, self.step_length, self.duty_factor, self.load_ramp
        swing_min, crossing_min = self.min_swing_time or 0.0, self.min_crossing_time or 0.0
        T = self.cycle_time()
        swing, crossing = (1 - D) * T, (4 * D - 3) * T / 2 - 2 * r
        # A bound met to rounding fits (the values offered below are on it).
        swing_fits = swing >= swing_min * (1 - 1e-9)
        crossing_fits = crossing >= crossing_min * (1 - 1e-9)
        if swing_fits and crossing_fits:
            return
        short = []
        if not swing_fits:
            short.append(f"the swing (1 − duty_factor) · step_length / forward_speed = "
                         f"{swing:.3g} s is shorter than min_swing_time = {swing_min:.3g} s")
        if not crossing_fits:
            short.append(f"the four-leg phase the trunk crosses in, (4 duty_factor − 3) · "
                         f"step_length / forward_speed / 2 − 2 load_ramp = {crossing:.3g} s, "
                         f"is shorter than min_crossing_time = {crossing_min:.3g} s")
        # Both phases grow with the cycle; the duty factor trades the swing
        # for the crossing; the ramps take from the crossing alone.
        crossing_cycles = 2 * (crossing_min + 2 * r) / (4 * D - 3)
        fits = [f"forward_speed <= {_fit(L / max(swing_min / (1 - D), crossing_cycles), -1)}",
                f"step_length >= {_fit(v * max(swing_min / (1 - D), crossing_cycles), 1)}"]
        low, high = _fit((3 + 2 * v * (crossing_min + 2 * r) / L) / 4, 1), _fit(
            1 - swing_min * v / L, -1)
        if 0.75 < float(low) <= float(high) < 1:
            fits.append(f"duty_factor in [{low}, {high}]")
        ramp = (crossing + 2 * r - crossing_min) / 2
        if swing_fits and ramp > 0:
            fits.append(f"load_ramp <= {_fit(ramp, -1)}")
        raise ValueError(
            f"forward_speed, step_length, duty_factor, load_ramp: {' and '.join(short)}, "
            f"faster than the crawl keeps its support; {', '.join(fits[:-1])} or {fits[-1]} "
            f"fits")

    def check_slope(self, angle_deg):
        """Raises ValueError where a slope of ``angle_deg`` (°) is steeper
        than ``max_slope_deg``."""
        if 0 < self.max_slope_deg < angle_deg:
            raise ValueError(f"a {angle_deg:g}° slope is steeper than the crawl is held to, "
                             f"max_slope_deg = {self.max_slope_deg:g}° (the steepest "
                             f"measured to keep its support); angle_deg <= "
                             f"{self.max_slope_deg:g} fits")

    def for_robot(self, description) -> "Crawl":
        """This crawl with its unset fields scaled to ``description``'s robot, checked."""
        return scaled(self, Similarity.of(description)).validate()

    def cycle_time(self) -> float:
        return self.step_length / self.forward_speed

    def make_motion(self, nominal, period):
        return CrawlMotion(CrawlPlan(self, nominal), period)


def _fit(value, direction) -> str:
    """``value`` to four significant digits, rounded down (``direction``
    −1, a bound from above) or up (+1), so that the number shown fits too."""
    if value <= 0:
        return "0"
    scale = 10.0 ** (np.floor(np.log10(value)) - 3)
    rounded = (np.floor if direction < 0 else np.ceil)(value / scale - direction * 1e-9)
    return f"{rounded * scale:.4g}"


@dataclass(frozen=True)
class Step:
    """One leg's swing in the plan frame."""

    leg: int
    lift_off: float
    touchdown: float
    # Foot centre at lift-off and at touchdown (m).
    p_from: np.ndarray
    p_to: np.ndarray
    # The swing's rise (m): step_height above the higher foothold and the
    # ground between.
    rise: float


def smoothstep(s):
    """3 s² − 2 s³ on [0, 1], 0 below and 1 above."""
    s = np.clip(s, 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def _inertia_matrix(six):
    """The 3 × 3 inertia of (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) (kg·m²)."""
    xx, yy, zz, xy, xz, yz = six
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def _second_difference(x, dt):
    """(x[i-1] − 2 x[i] + x[i+1]) / dt² along the first axis, zero at both ends."""
    out = np.zeros_like(x)
    out[1:-1] = (x[:-2] - 2.0 * x[1:-1] + x[2:]) / dt**2
    return out


def _quintic(tau):
    """(s, ds/dτ, d²s/dτ²) of 10τ³ − 15τ⁴ + 6τ⁵."""
    return (tau**3 * (10 - 15 * tau + 6 * tau**2), 30 * tau**2 * (1 - tau)**2,
            60 * tau * (1 - tau) * (1 - 2 * tau))


def _bump(tau):
    """(b, db/dτ, d²b/dτ²) of 64 τ³ (1 − τ)³: 0 with zero slope and
    curvature at both ends, 1 at τ = ½."""
    u = 1 - tau
    return (64 * tau**3 * u**3, 192 * tau**2 * u**2 * (u - tau),
            384 * tau * u * (u * u - 3 * tau * u + tau * tau))


class CrawlPlan:
    """The footholds, the swing schedule and the trunk path of a ``Crawl``.

    Attributes: ``steps`` (every swing, in time order), ``walk_time`` (s, the
    trunk's commanded motion from ``start_time``), ``distance`` (m),
    ``end_time`` (s, a long four-leg phase after the last touchdown; the four-leg
    stance from then on).
    """

    def __init__(self, config: Crawl, nominal: NominalModel):
        config = config.for_robot(nominal.description)
        self.config = config
        self._nominal = nominal
        # The path program's weights are rates⁴: they scale by 1/ℓ² (ℓ the
        # leg length ratio to the paper robot) with the walk's times.
        self._weight_scale = Similarity.of(nominal.description).length ** -2
        T = config.cycle_time()
        self.walk_time = config.cycles * T
        self.distance = config.forward_speed * self.walk_time
        self._p_BH = nominal.p_BH()
        self._height = nominal.stance_height
        # The plan frame's attitude in the world: the trunk's designed one
        # (None: level). A trunk parallel to a slope plans in the slope's
        # frame, where the slope is the plane z = 0 and gravity leans: the
        # CoM's support constraints take its projection along gravity,
        # p_xy − p_z g_xy / g_z (``_slant`` = g_xy / g_z in P).
        self._R_WP = R_WP = nominal.designed_tilt()
        self._slant = None if R_WP is None else (R_WP[2, :2] / R_WP[2, 2])
        # The believed ground, where it is more than the plane z = 0 (in P).
        self._terrain = (None if is_level_plane(nominal.terrain) or self._R_WP is not None
                         else nominal.terrain)
        self._foot_radius = nominal.foot_radius
        # Foot centres of the stance in the plan frame: the trunk at the origin
        # at the stance height.
        self._stance_P = self._p_BH + nominal.stance_feet_H() + [0.0, 0.0, self._height]
        self._com = NominalCom(nominal)
        self._link_inertias = np.array([[_inertia_matrix(i) for i in leg]
                                        for leg in nominal.leg_inertias()])
        self._plan(T)
        # Off the world's plane z = 0 (a slope planned in its own frame too)
        # the feet's rolling and the search's recentring are on by default.
        on_terrain = not is_level_plane(nominal.terrain)
        if on_terrain if config.foot_rolling is None else config.foot_rolling:
            # Each foot rolls forward over its stance: a foothold behind a
            # step edge is placed back by its roll (from a first plan) so
            # that it keeps its clearance until it lifts, and each swing
            # starts where its foot rolled to.
            self._rolling = self._plan_rolling()
            if getattr(self._terrain, "edges", None) is not None:
                self._plan(T, self._stance_rolls())
                self._rolling = self._plan_rolling()
            self.steps = self._rolled_steps()
            # Where each stance's roll starts: the plan's start, each step's
            # touchdown.
            self._start_rolls = self._rolled(-np.inf)[0]
            self._touchdown_rolls = [self._rolled(step.touchdown)[0][step.leg]
                                     for step in self.steps]
        # The touchdown search's recentring time constant (s; inf: never).
        self.recentre_time = (config.search_recentre_time
                              if config.search_recentre_time is not None
                              else RECENTRE_TIME * Similarity.of(
                                  nominal.description).factor((0, 0, 1))
                              if on_terrain else np.inf)
        self._legs_wrench = self._plan_legs_wrench()

    # -- the schedule --------------------------------------------------------

    def x_nominal(self, t):
        """The trunk's nominal forward progress (m) at t (s)."""
        c = self.config
        return c.forward_speed * np.clip(np.asarray(t, float) - c.start_time,
                                         0.0, self.walk_time)

    def phases(self):
        """(long, short, swing) durations (s): the four-leg phase before a
        swing that changes side (RL after FR, RR after FL), the one between
        two swings of the same side, and a swing. The short phase is the two
        load ramps; the long ones, where the trunk shifts across, take the
        rest of the (4 duty_factor − 3) T of four-leg support per cycle."""
        c = self.config
        T = c.cycle_time()
        short = 2 * c.load_ramp
        return (4 * c.duty_factor - 3) * T / 2 - short, short, (1 - c.duty_factor) * T

    def _plan(self, T, rolls=None):
        """The steps, the trunk's height and path (``rolls``: each step's
        roll over the stance after it, ``_stance_rolls``)."""
        self._rolling = None
        self.steps = self._schedule(T, rolls)
        self.end_time = self.steps[-1].touchdown + T / 2
        self._trunk_z = self._plan_height()
        self._trunk = self._plan_trunk()

    def _stance_rolls(self):
        """Each step's roll (m, 3 per step) over the stance after its
        touchdown, to the leg's next lift-off (or the plan's end)."""
        rolls = []
        for j, step in enumerate(self.steps):
            after = next((s.lift_off for s in self.steps[j + 1:] if s.leg == step.leg),
                         self.end_time)
            rolls.append(self._rolled(after)[0][step.leg]
                         - self._rolled(step.touchdown)[0][step.leg])
        return rolls

    def _rolled_steps(self):
        """The steps with each swing from where its foot rolled to, its
        rise planned from there."""
        steps, since = [], {}
        for step in self.steps:
            start = since.get(step.leg, self.config.start_time)
            p_from = step.p_from + (self._rolled(step.lift_off)[0][step.leg]
                                    - self._rolled(start)[0][step.leg])
            rise = step.rise if self._terrain is None else self._on_ground(p_from, step.p_to)[1]
            steps.append(Step(step.leg, step.lift_off, step.touchdown, p_from, step.p_to, rise))
            since[step.leg] = step.touchdown
        return steps

    def _schedule(self, T, rolls=None):
        c = self.config
        long, short, swing = self.phases()
        # Lift-off of each slot of a cycle after the cycle's start.
        lift_offs = np.cumsum([long, swing + short, swing + long, swing + short])
        # A long four-leg phase first: the trunk's first lateral shift then
        # has time.
        first = c.start_time + long
        feet = self._stance_P.copy()
        steps, done, j = [], set(), 0
        while len(done) < NUM_LEGS:
            leg = LEG_ORDER[j % NUM_LEGS]
            lift_off = first + (j // NUM_LEGS) * T + lift_offs[j % NUM_LEGS]
            j += 1
            if leg in done:
                continue
            # Centred under the hip in the middle of the next stance.
            ahead = float(self.x_nominal(lift_off + swing + c.duty_factor * T / 2))
            if ahead >= self.distance - 1e-9:
                ahead = self.distance
                done.add(leg)
            p_to = self._stance_P[leg] + [ahead, 0.0, 0.0]
            rise = c.step_height
            if self._terrain is not None:
                p_to, rise = self._on_ground(
                    feet[leg], p_to, 0.0 if rolls is None else rolls[len(steps)][0])
            steps.append(Step(leg, lift_off, lift_off + swing, feet[leg].copy(), p_to, rise))
            feet[leg] = p_to
        return steps

    def _ground(self, p_xy) -> float:
        """The height (m) of a foot centre resting on the believed terrain
        above ``p_xy``."""
        return float(foot_centre_heights(self._terrain, [p_xy], self._foot_radius)[0])

    def _on_ground(self, p_from, p_to, roll=0.0):
        """(the foothold ``p_to`` moved off the step edges and onto the
        believed surface, the swing's rise from ``p_from``); ``roll`` (m)
        the foot's roll along x over its coming stance, kept too."""
        c = self.config
        p_to = p_to.copy()
        edges = getattr(self._terrain, "edges", lambda: ())()
        clearance = self._foot_radius + c.edge_margin
        behind, ahead = clearance + max(roll, 0.0), clearance + max(-roll, 0.0)
        for edge in edges:
            if edge - behind < p_to[0] < edge + ahead:
                # The nearer tread; ahead on a tie.
                p_to[0] = edge - behind if p_to[0] < edge else edge + ahead
        p_to[2] = self._ground(p_to[:2])
        # The rise that keeps the foot at least as high above the ground,
        # all along the swing, as a swing over flat ground is (b(τ)
        # step_height): the ground above the chord from p_from to p_to
        # (on steps within a foot radius ahead or behind, the sphere's reach
        # over an edge), over the bump's b(τ).
        r = self._foot_radius
        reach = (-r, 0.0, r) if len(edges) else (0.0,)
        # The grid of the swing, and where the sphere's reach meets an edge
        # (on either side of it: the ground jumps there).
        grid = np.linspace(0.05, 0.95, 91)
        table = np.linspace(0.0, 1.0, 2001)
        dx = p_to[0] - p_from[0]
        crossings = [(e + d - p_from[0]) / dx for e in edges for d in (-r, r)] if dx else []
        s_at = np.array([s for s in crossings if 0.0 < s < 1.0])
        tau = np.concatenate([grid, np.interp(s_at, _quintic(table)[0], table)])
        tau = np.concatenate([tau, tau + 1e-6, tau - 1e-6])
        tau = tau[(tau > 0.0) & (tau < 1.0)]
        s, _, _ = _quintic(tau)
        b, _, _ = _bump(tau)
        excess = [max(self._ground(p_from[:2] + si * (p_to[:2] - p_from[:2]) + [d, 0.0])
                      for d in reach) - (p_from[2] + si * (p_to[2] - p_from[2]))
                  for si in s]
        return p_to, c.step_height + max(0.0, float(np.max(np.array(excess) / b)))

    def footholds_at(self, t):
        """(feet (4, 3), contact (4)): each foot's current foothold (its
        last touchdown point, the lift-off point while it swings) and
        whether it is planned on the ground at t."""
        feet = self._stance_P.copy()
        contact = np.ones(NUM_LEGS)
        for step in self.steps:
            if step.lift_off > t:
                break
            if t < step.touchdown:
                contact[step.leg] = 0.0
            else:
                feet[step.leg] = step.p_to
        return feet, contact

    # -- the trunk's path ----------------------------------------------------

    def _leg_joint_angles(self, x_H, q0):
        """Joint angles (n, 12) placing the feet at x_H (n, 4, 3) in the hip
        frames with the nominal lengths: Newton from q0 (n, 12)."""
        n = len(x_H)
        theta = np.tile(self._nominal.theta(), (n, 1))
        sides = np.tile(LEG_SIDES, n)
        q = q0.reshape(-1, 3).copy()
        target = x_H.reshape(-1, 3)
        for _ in range(8):
            error = target - foot_position(q, theta, sides)
            q += np.linalg.solve(foot_jacobian(q, theta, sides), error[:, :, None])[:, :, 0]
        return q.reshape(n, 12)

    def _check_reach(self, x_H):
        """Raises ValueError unless every planned foot (x_H: (n, 4, 3) in
        the hip frames) is below its hip and within 20–95 % of its leg's
        length L2 + L3 from the hip link's end."""
        theta = self._nominal.theta()
        end = link_vectors(theta)[:, 0]
        reach = np.linalg.norm(x_H - end, axis=2) / leg_lengths(theta).sum(axis=1)
        if x_H[..., 2].max() >= 0 or not 0.2 <= reach.min() <= reach.max() <= 0.95:
            raise ValueError(
                f"crawl: a planned foot leaves its leg's reach (from the hip link's end "
                f"{reach.min():.2f}–{reach.max():.2f} of L2 + L3, at most "
                f"{x_H[..., 2].max():+.2f} m from the hip height); shorten step_length "
                f"or step_height")

    def _planned_joint_angles(self, times, p_PB3):
        """The leg joint angles (n, 12) that put the feet where planned at
        ``times`` with the trunk origin at p_PB3 (n, 3) in P, by the nominal
        lengths; raises ValueError for a foot out of reach."""
        feet = np.array([self.feet_P(t)[0] for t in times])
        x_H = feet - p_PB3[:, None, :] - self._p_BH[None]
        self._check_reach(x_H)
        q0 = np.tile(self._nominal.stance_joint_positions(), (len(times), 1))
        return self._leg_joint_angles(x_H, q0)

    def _com_offsets(self, times, p_PB):
        """The offset from the trunk origin (n, 2) of the nominal CoM's
        projection along gravity onto the plane z = 0 of P (its horizontal
        offset where P is level), with the trunk at p_PB (n, 2) and the feet
        as planned."""
        p_PB3 = np.column_stack([p_PB, [self._z(t)[0] for t in times]])
        coms = np.array([self._com(q_i) for q_i in self._planned_joint_angles(times, p_PB3)])
        if self._slant is None:
            return coms[:, :2]
        return coms[:, :2] - (p_PB3[:, 2] + coms[:, 2])[:, None] * self._slant

    def _bodies(self, times, p_PB3):
        """The trunk and the twelve leg links as point masses at their
        nominal CoMs: the masses (13,) (kg), the positions relative to the
        trunk origin (n, 13, 3) (m), and the links' spin angular momentum
        about their own CoMs summed (n, 3) (kg·m²/s, by differences on the
        grid), with the trunk origin at p_PB3 (n, 3) in P and the feet as
        planned (``_planned_joint_angles``)."""
        q = self._planned_joint_angles(times, p_PB3)
        links = self._com.link_positions(q).reshape(len(times), -1, 3)
        trunk = np.broadcast_to(np.asarray(self._nominal.trunk_com_B, float), (len(times), 1, 3))
        return (np.append(self._nominal.trunk_mass, self._com.link_masses.ravel()),
                np.concatenate([trunk, links], axis=1), self._spin(times, q))

    def _spin(self, times, q):
        """Σ I_k ω_k over every leg link (n, 3) (kg·m²/s): the ab/ad link
        turns by q1 about x, the thigh and the shank then by q2 and q2 + q3
        about the turned y, each link's nominal inertia turned with it."""
        q = q.reshape(len(times), NUM_LEGS, 3)
        q_dot = np.gradient(q, times, axis=0)
        inertias = self._link_inertias
        total = np.zeros((len(times), 3))
        for leg in range(NUM_LEGS):
            q1, q2, q3 = q[:, leg, 0], q[:, leg, 1], q[:, leg, 2]
            c1, s1 = np.cos(q1), np.sin(q1)
            R_x = np.zeros((len(times), 3, 3))
            R_x[:, 0, 0], R_x[:, 1, 1], R_x[:, 1, 2], R_x[:, 2, 1], R_x[:, 2, 2] = 1, c1, -s1, s1, c1
            for k, (angle, rate) in enumerate(((0.0 * q1, 0.0 * q1),
                                               (q2, q_dot[:, leg, 1]),
                                               (q2 + q3, q_dot[:, leg, 1] + q_dot[:, leg, 2]))):
                c, s_ = np.cos(angle), np.sin(angle)
                R_y = np.zeros((len(times), 3, 3))
                R_y[:, 0, 0], R_y[:, 0, 2], R_y[:, 1, 1], R_y[:, 2, 0], R_y[:, 2, 2] = c, s_, 1, -s_, c
                R = R_x @ R_y
                omega = foot_turn(q1, q_dot[:, leg, 0], rate)
                total += np.einsum("nij,jk,nlk,nl->ni", R, inertias[leg, k], R, omega)
        return total

    def _zmp_terms(self, times, p_PB):
        """(o (n, 2), s (n, 2), k (n,)): the CoM's projection along gravity
        onto the plane z = 0 of P at p + o (``_com_offsets``), and the ZMP on it at
        p + s − k p̈ for the trunk origin's horizontal path p (n, 2) on the
        grid ``times``: the ZMP of the point masses (``_bodies``),
        (Σ m (x (z̈ + g) − z ẍ) ∓ L̇_spin) / Σ m (z̈ + g) (L̇_y for x, L̇_x for
        y), with the legs' motion and the trunk's height as planned around
        ``p_PB`` and the static part taken along gravity where P leans
        (``_slant``)."""
        p_PB3 = np.column_stack([p_PB, [self._z(t)[0] for t in times]])
        masses, r, spin = self._bodies(times, p_PB3)
        spin_rate = np.gradient(spin, times, axis=0)
        z = p_PB3[:, 2, None] + r[:, :, 2]
        z_ddot = _second_difference(z, GRID_STEP) + GRAVITY
        total = z_ddot @ masses
        s = (np.einsum("b,nbi,nb->ni", masses, r[:, :, :2], z_ddot)
             - np.einsum("b,nb,nbi->ni", masses, z, _second_difference(r[:, :, :2], GRID_STEP))
             + np.column_stack([-spin_rate[:, 1], spin_rate[:, 0]]))
        s /= total[:, None]
        offsets = np.einsum("b,nbi->ni", masses, r[:, :, :2]) / masses.sum()
        if self._slant is not None:
            lean = (z @ masses / masses.sum())[:, None] * self._slant
            offsets, s = offsets - lean, s - lean
        return offsets, s, (z @ masses) / total

    def _grid(self):
        t0, t1 = self.config.start_time, self.end_time
        return np.linspace(t0, t1, int(np.ceil((t1 - t0) / GRID_STEP)) + 1)

    def _plan_height(self):
        """The trunk's height as a trajectory (None on the plane z = 0):
        least vertical acceleration and least distance from the stance
        height plus the mean rise of the four current footholds, at rest at
        both ends."""
        if self._terrain is None:
            return None
        times = self._grid()
        n = len(times)
        start = self._stance_P[:, 2]
        target = self._height + np.array(
            [np.mean(self.footholds_at(t)[0][:, 2] - start) for t in times])
        D2 = (np.eye(n)[:-2] - 2 * np.eye(n, k=1)[:-2] + np.eye(n, k=2)[:-2]) / GRID_STEP**2
        weight = LAG_WEIGHT * self._weight_scale
        prog = MathematicalProgram()
        z = prog.NewContinuousVariables(n, "z")
        prog.AddQuadraticCost(2 * (D2.T @ D2 + weight * np.eye(n)), -2 * weight * target, z,
                              is_convex=True)
        for rows, value in ((slice(0, 3), target[0]), (slice(n - 3, n), target[-1])):
            prog.AddBoundingBoxConstraint(value, value, z[rows])
        heights = ClarabelSolver().Solve(prog).GetSolution(z)
        return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
            times, heights.reshape(1, -1), np.zeros(1), np.zeros(1))

    def _z(self, t):
        """(z, ż, z̈) of the trunk origin in P at t."""
        traj = self._trunk_z
        if traj is None:
            return self._height, 0.0, 0.0
        t = float(np.clip(t, traj.start_time(), traj.end_time()))
        inside = self.config.start_time < t < self.end_time
        return (float(traj.value(t)[0, 0]),
                float(traj.EvalDerivative(t, 1)[0, 0]) if inside else 0.0,
                float(traj.EvalDerivative(t, 2)[0, 0]) if inside else 0.0)

    def _plan_trunk(self):
        c = self.config
        times = self._grid()
        count = len(times)
        x_nom = self.x_nominal(times)
        # Support triangles: for each grid time in a constraint window, the
        # three other feet's contact points.
        windows = []
        for step in self.steps:
            inside = (times >= step.lift_off - c.load_ramp) & (times <= step.touchdown)
            for i in np.flatnonzero(inside):
                feet, _ = self.footholds_at(times[i])
                others = [leg for leg in range(NUM_LEGS) if leg != step.leg]
                windows.append((i, feet[others, :2]))
        # The ZMP's offset from the trunk origin depends on the path through
        # the legs' joint angles: a fixed point, from none.
        offsets, shift, k = np.zeros((count, 2)), np.zeros((count, 2)), np.zeros(count)
        for _ in range(3):
            path = self._solve_path(times, x_nom, windows, offsets, shift, k)
            offsets, shift, k = self._zmp_terms(times, path)
        return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
            times, path.T, np.zeros(2), np.zeros(2))

    def _solve_path(self, times, x_nom, windows, offsets, shift, k):
        n = len(times)
        prog = MathematicalProgram()
        p = prog.NewContinuousVariables(n, 2, "p")
        # Least acceleration (m/s²)², least lag behind x_nom and least
        # lateral excursion (m²), per grid point; D2 takes second differences.
        D2 = (np.eye(n)[:-2] - 2 * np.eye(n, k=1)[:-2] + np.eye(n, k=2)[:-2]) / GRID_STEP**2
        for axis in range(2):
            target = x_nom if axis == 0 else np.zeros(n)
            weight = (LAG_WEIGHT if axis == 0 else LATERAL_WEIGHT) * self._weight_scale
            Q = D2.T @ D2 + weight * np.eye(n)
            prog.AddQuadraticCost(2 * Q, -2 * weight * target, p[:, axis], is_convex=True)
        # At rest at both ends (three equal points: zero velocity and
        # acceleration).
        for rows, value in ((slice(0, 3), (0.0, 0.0)), (slice(n - 3, n), (self.distance, 0.0))):
            for axis in range(2):
                prog.AddBoundingBoxConstraint(value[axis], value[axis], p[rows, axis])
        margin = self.config.stability_margin + MARGIN_BUFFER
        # The CoM p + o inside (the crawl stays statically stable), and the
        # ZMP p + s − k p̈ (``_zmp_terms``) too: a CoM inside by the margin
        # tips the robot over the edge when the trunk accelerates toward it
        # or a swinging leg's momentum changes.
        for i, triangle in windows:
            if 0 < i < n - 1:
                c = k[i] / GRID_STEP**2
                rows, weights = p[i - 1:i + 2], np.array([-c, 1.0 + 2.0 * c, -c])
            else:
                rows, weights = p[i:i + 1], np.ones(1)
            for a, normal in _inward_edges(triangle):
                # normal · (p_i + o_i − a) ≥ margin
                prog.AddLinearConstraint(
                    normal.reshape(1, 2), [margin + normal @ (a - offsets[i])], [np.inf],
                    p[i])
                # normal · (p_i − k_i p̈_i + s_i − a) ≥ margin
                prog.AddLinearConstraint(
                    np.outer(weights, normal).reshape(1, -1),
                    [margin + normal @ (a - shift[i])], [np.inf], rows.ravel())
        result = ClarabelSolver().Solve(prog)
        if not result.is_success():
            raise ValueError(
                "crawl: no trunk path keeps the CoM and the ZMP inside the support "
                f"triangles by stability_margin = {self.config.stability_margin} m; lower it, or "
                "lengthen the cycle (step_length / forward_speed)")
        return result.GetSolution(p)

    def _plan_rolling(self):
        """Each foot's rolled centre displacement r ∫ ω × n dt accumulated
        over its planned stances (held through its swings), on the grid:
        ω of the foot body (R_x(q1) R_y(q2 + q3) on a level trunk) from the
        believed lengths' joint angles along the plan, n the believed
        ground's normal at the foothold (a first-order hold, (4, 3) per
        time)."""
        times = self._grid()
        feet = np.array([self.feet_P(t)[0] for t in times])
        contact = np.array([self.footholds_at(t)[1] for t in times])
        p_B = np.array([self.trunk_P(t)[0] for t in times])
        q = self._leg_joint_angles(feet - p_B[:, None, :] - self._p_BH[None],
                                   np.tile(self._nominal.stance_joint_positions(),
                                           (len(times), 1))).reshape(-1, NUM_LEGS, 3)
        roll, pitch = q[:, :, 0], q[:, :, 1] + q[:, :, 2]
        turn = foot_turn(0.5 * (roll[1:] + roll[:-1]), np.diff(roll, axis=0),
                         np.diff(pitch, axis=0))
        normal = np.array([[self._normal(f) for f in row] for row in feet[:-1]])
        steps = self._foot_radius * np.cross(turn, normal) * (
            contact[1:] * contact[:-1])[..., None]
        total = np.concatenate([np.zeros((1, NUM_LEGS, 3)), np.cumsum(steps, axis=0)])
        return PiecewisePolynomial.FirstOrderHold(times, total.reshape(len(times), -1).T)

    def _normal(self, p):
        return (np.array([0.0, 0.0, 1.0]) if self._terrain is None
                else np.asarray(self._terrain.normal_at(p[:2]), float))

    def _rolled(self, t):
        """(C(t) (4, 3), Ċ(t)) of the rolling table, held at its ends."""
        traj = self._rolling
        t = float(np.clip(t, traj.start_time(), traj.end_time()))
        rate = (traj.EvalDerivative(t, 1)[:, 0].reshape(NUM_LEGS, 3)
                if traj.start_time() < t < traj.end_time() else np.zeros((NUM_LEGS, 3)))
        return traj.value(t)[:, 0].reshape(NUM_LEGS, 3), rate

    def _plan_legs_wrench(self):
        """The rate of the legs' planned momentum beyond the trunk's
        acceleration, [force; moment about the CoM] (N, N·m) in P, as a
        trajectory: the trunk and each leg a point mass at its nominal CoM
        (with the links' spin, ``_spin``),
        the joint angles from the planned feet by the nominal lengths, the
        accelerations by second differences on a ``LEGS_GRID_STEP`` grid.
        A swing's start lifts its leg and its end stops it: the stance
        feet must supply both, and a force problem that does not plan for
        them rocks the trunk about the support triangle's edge."""
        c, dt = self.config, LEGS_GRID_STEP
        times = np.arange(c.start_time - dt, self.end_time + 1.5 * dt, dt)
        p_B = np.array([self.trunk_P(t)[0] for t in times])
        masses, r, spin = self._bodies(times, p_B)
        bodies = p_B[:, None, :] + r
        force = np.einsum("l,nli->ni", masses[1:], _second_difference(r[:, 1:], dt))
        com = np.einsum("b,nbi->ni", masses, bodies) / masses.sum()
        moment = (np.einsum("b,nbi->ni", masses,
                            np.cross(bodies - com[:, None, :], _second_difference(bodies, dt)))
                  + np.gradient(spin, times, axis=0))
        return PiecewisePolynomial.FirstOrderHold(times, np.hstack([force, moment]).T)

    def legs_wrench(self, t) -> np.ndarray:
        """``_plan_legs_wrench`` at t, in the world (6); zero outside the walk."""
        traj = self._legs_wrench
        if not traj.start_time() <= t <= traj.end_time():
            return np.zeros(6)
        w = traj.value(t)[:, 0]
        if self._R_WP is not None:
            w = np.concatenate([self._R_WP @ w[:3], self._R_WP @ w[3:]])
        return w

    # -- evaluation ----------------------------------------------------------

    def trunk_P(self, t):
        """(p, v, a) of the trunk origin in P (3 each; m, m/s, m/s²)."""
        c = self.config
        z, zdot, zddot = self._z(t)
        if t <= c.start_time:
            return np.array([0.0, 0.0, z]), np.zeros(3), np.zeros(3)
        if t >= self.end_time:
            return np.array([self.distance, 0.0, z]), np.zeros(3), np.zeros(3)
        traj = self._trunk
        return (np.append(traj.value(t)[:, 0], z),
                np.append(traj.EvalDerivative(t, 1)[:, 0], zdot),
                np.append(traj.EvalDerivative(t, 2)[:, 0], zddot))

    def com_P(self, t):
        """The nominal whole-robot CoM's projection along gravity onto the
        plane z = 0 of P (m, 2): its horizontal position where P is level."""
        p, _, _ = self.trunk_P(t)
        return p[:2] + self._com_offsets([t], p[None, :2])[0]

    def feet_P(self, t):
        """(p, v, a) of the foot centres in P (4, 3 each) and the planned
        contact (4) at t."""
        feet, contact = self.footholds_at(t)
        v, a = np.zeros((NUM_LEGS, 3)), np.zeros((NUM_LEGS, 3))
        if self._rolling is not None:
            # A stance foot's centre has rolled since its touchdown (its
            # next swing starts there: ``_rolled_steps``).
            rolled, rate = self._rolled(t)
            base = self._start_rolls.copy()
            for step, roll in zip(self.steps, self._touchdown_rolls):
                if step.touchdown <= t:
                    base[step.leg] = roll
            feet += (rolled - base) * contact[:, None]
            v += rate * contact[:, None]
        for step, tau, duration in self.swings_at(t):
            h = np.array([0.0, 0.0, step.rise])
            s, ds, dds = _quintic(tau)
            b, db, ddb = _bump(tau)
            delta = step.p_to - step.p_from
            feet[step.leg] = step.p_from + s * delta + b * h
            v[step.leg] = (ds * delta + db * h) / duration
            a[step.leg] = (dds * delta + ddb * h) / duration**2
        return feet, v, a, contact

    def swings_at(self, t):
        """(step, progress τ in [0, 1), duration (s)) of each swing under way
        at t."""
        return [(step, (t - step.lift_off) / (step.touchdown - step.lift_off),
                 step.touchdown - step.lift_off)
                for step in self.steps if step.lift_off <= t < step.touchdown]

    def load(self, t):
        """Each foot's planned load weight in [0, 1] at t (4)."""
        load = np.ones(NUM_LEGS)
        ramp = self.config.load_ramp
        for step in self.steps:
            if step.lift_off - ramp <= t < step.touchdown + ramp:
                load[step.leg] = (smoothstep((step.lift_off - t) / ramp)
                                  if t < step.lift_off else
                                  smoothstep((t - step.touchdown) / ramp))
        return load

    def sample(self, t) -> MotionSample:
        p_B, v_B, a_B = self.trunk_P(t)
        feet, v, a, contact = self.feet_P(t)
        # Feet relative to the hips, which move with the trunk, level in P.
        x, xdot, xddot = (feet - p_B - self._p_BH).ravel(), (v - v_B).ravel(), (a - a_B).ravel()
        if self._R_WP is not None:
            # The trunk's path in the world (P's origin is the world's).
            p_B, v_B, a_B = self._R_WP @ p_B, self._R_WP @ v_B, self._R_WP @ a_B
        return MotionSample(x=x, xdot=xdot, xddot=xddot, contact=contact, load=self.load(t),
                            a_WB=a_B, p_WB=p_B, v_WB=v_B, w_legs=self.legs_wrench(t))


def _inward_edges(triangle):
    """(a point on it, its unit inward normal) of each edge of a triangle (3, 2)."""
    centre = triangle.mean(axis=0)
    edges = []
    for k in range(3):
        a, b = triangle[k], triangle[(k + 1) % 3]
        normal = np.array([a[1] - b[1], b[0] - a[0]])
        normal /= np.linalg.norm(normal)
        if normal @ (centre - a) < 0:
            normal = -normal
        edges.append((a, normal))
    return edges


class CrawlMotion(MotionSource):
    """The ``CrawlPlan``'s desired feet, contact, load and trunk
    acceleration through ``MotionSource``'s ports, with a touchdown search.

    A foot planned on the ground but not measured down is searched for the
    ground: its target moves down at ``search_speed`` up to
    ``search_depth`` below the foothold, and stays where the foot touched;
    the next swing starts from there and fades the offset out. The offset
    resets at each planned touchdown. With the plan's ``recentre_time`` τ
    finite, the offsets' common part is taken out of the feet that hold
    them: each foot's weight w (1 while it is planned and found down, 0
    otherwise) is followed at rate 1/τ, and m, with ṁ = (Σ δ w / Σ w − m)/τ
    (δ the offsets), is added back to each foot's target as m w, so that
    the trunk keeps its planned height over the feet found and a swing's
    end keeps its foothold.

    Input port:
      contact (4): 1 for a foot measured on the ground.
    Discrete state: [δ (4): each foot's search offset below its foothold
    (m); searching (4): 1 while it is moving down; w (4); ẇ (4, 1/s); m
    (m); ṁ (m/s)], updated every ``period`` s.
    """

    def __init__(self, plan: CrawlPlan, period):
        self.plan = plan
        self._period = float(period)
        super().__init__(time_varying=True)

    def _declare_feedback(self):
        self.contact_input = self.DeclareVectorInputPort("contact", NUM_LEGS)
        self._search = self.DeclareDiscreteState(4 * NUM_LEGS + 2)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)
        return {self.discrete_state_ticket(self._search)}

    def evaluate(self, t) -> MotionSample:
        return self.plan.sample(t)

    def _update(self, context, discrete_state):
        c = self.plan.config
        t = context.get_time()
        state = context.get_discrete_state(self._search).value()
        depth, searching = state[:NUM_LEGS].copy(), np.zeros(NUM_LEGS)
        planned = self.sample(context).contact > 0.5
        _, before = self.plan.footholds_at(t - self._period)
        down = self.contact_input.Eval(context) > 0.5
        for leg in np.flatnonzero(planned):
            if before[leg] < 0.5:
                depth[leg] = 0.0  # a planned touchdown since the last update
            if not down[leg] and depth[leg] < c.search_depth:
                depth[leg] = min(c.search_depth, depth[leg] + c.search_speed * self._period)
                searching[leg] = 1.0
        weight, weight_rate = state[2 * NUM_LEGS:3 * NUM_LEGS].copy(), np.zeros(NUM_LEGS)
        common, rate = state[4 * NUM_LEGS:]
        tau = self.plan.recentre_time
        if np.isfinite(tau):
            # Explicit Euler of both first-order lags, at most the whole
            # gap per update.
            gain = min(1.0, self._period / tau) / self._period
            held = planned & down & (searching < 0.5)
            weight_rate = (held - weight) * gain
            weight += weight_rate * self._period
            total = weight.sum()
            rate = ((depth @ weight / total if total > 1e-9 else 0.0) - common) * gain
            common += rate * self._period
        discrete_state.get_mutable_vector(self._search).SetFromVector(
            np.concatenate([depth, searching, weight, weight_rate, [common, rate]]))

    def _x_des(self, context):
        sample = self.sample(context)
        state = context.get_discrete_state(self._search).value()
        depth, searching = state[:NUM_LEGS], state[NUM_LEGS:2 * NUM_LEGS]
        weight, weight_rate = state[2 * NUM_LEGS:3 * NUM_LEGS], state[3 * NUM_LEGS:4 * NUM_LEGS]
        common, common_rate = state[4 * NUM_LEGS:]
        x, xdot, xddot = sample.x.copy(), sample.xdot.copy(), sample.xddot.copy()
        z = 3 * np.arange(NUM_LEGS) + 2
        t = context.get_time()
        # In stance the offset holds (moving down while searching); in a
        # swing it fades out along the swing's quintic.
        fade, rate, curvature = np.ones(NUM_LEGS), np.zeros(NUM_LEGS), np.zeros(NUM_LEGS)
        for step, tau, duration in self.plan.swings_at(t):
            s, ds, dds = _quintic(tau)
            fade[step.leg], rate[step.leg] = 1 - s, -ds / duration
            curvature[step.leg] = -dds / duration**2
        x[z] -= depth * fade - common * weight
        xdot[z] -= (depth * rate + searching * self.plan.config.search_speed
                    - common_rate * weight - common * weight_rate)
        xddot[z] -= depth * curvature
        return x, xdot, xddot
