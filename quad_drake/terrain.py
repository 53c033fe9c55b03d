"""The ground as scenario data: flat, a slope or stairs.

A terrain is a tagged union (``terrain: !Slope {angle_deg: 15.0}``). The
scenario's ``terrain`` is the truth (the plant's boxes, the robot's starting
stance); its ``believed_terrain`` is what the controller plans on and takes
its feet's contact frames from. Each terrain gives its height and normal at
a point of the horizontal plane and the contact frame there, R_WC = [o t n]:
n the surface's upward unit normal, o the world x projected onto the tangent
plane, t = n × o (the paper's [f_o, f_t, f_n] of each foot force).

Every terrain here has a piecewise-constant normal (a plane, or horizontal
treads), so a foot's contact frame is that of its foothold's tread.
"""

import math
import typing
from dataclasses import dataclass

import numpy as np

from quad_drake.conventions import tilt_rotation

# Side (m) of the ground's boxes and their thickness below the surface.
GROUND_SIZE = 20.0
GROUND_THICKNESS = 1.0


def _frame_from_normal(n) -> np.ndarray:
    """[o t n] (3 × 3) for the unit normal n: o the world x on the tangent
    plane (the world y where n is along x), t = n × o."""
    x = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    o = x - np.dot(x, n) * n
    o /= np.linalg.norm(o)
    return np.column_stack([o, np.cross(n, o), n])


@dataclass
class Flat:
    """Level ground, its surface the plane z = 0 (``terrain: !Flat {}``)."""

    def validate(self):
        return self

    def height_at(self, p_xy) -> float:
        """The surface's height (m) at the horizontal point ``p_xy`` (2, m)."""
        return 0.0

    def normal_at(self, p_xy) -> np.ndarray:
        """The surface's upward unit normal (3) at ``p_xy``."""
        return np.array([0.0, 0.0, 1.0])

    def boxes(self):
        """The terrain as (pose X_WG as rotation (3 × 3) and translation (3),
        box size (3)) pieces for the plant."""
        return [(np.eye(3), np.array([0.0, 0.0, -0.5 * GROUND_THICKNESS]),
                 np.array([GROUND_SIZE, GROUND_SIZE, GROUND_THICKNESS]))]

    @property
    def is_flat(self) -> bool:
        """True where every contact frame is the world frame."""
        return True


@dataclass
class Slope:
    """A plane through the world origin rising at ``angle_deg`` toward
    ``heading_deg`` (``terrain: !Slope {angle_deg: 15.0, heading_deg: 0.0}``)."""

    # Inclination (degrees) from the horizontal, in [0, 60).
    angle_deg: float = 10.0
    # The horizontal direction of steepest ascent (degrees): 0 = +x, 90 = +y.
    heading_deg: float = 0.0

    def validate(self):
        if not 0.0 <= self.angle_deg < 60.0:
            raise ValueError(f"angle_deg: must be in [0, 60), got {self.angle_deg}")
        if not math.isfinite(self.heading_deg):
            raise ValueError(f"heading_deg: must be finite, got {self.heading_deg}")
        return self

    def _uphill(self) -> np.ndarray:
        h = math.radians(self.heading_deg)
        return np.array([math.cos(h), math.sin(h)])

    def height_at(self, p_xy) -> float:
        return float(math.tan(math.radians(self.angle_deg))
                     * np.dot(self._uphill(), np.asarray(p_xy, dtype=float)[:2]))

    def normal_at(self, p_xy) -> np.ndarray:
        a = math.radians(self.angle_deg)
        return np.concatenate([-math.sin(a) * self._uphill(), [math.cos(a)]])

    def boxes(self):
        n = self.normal_at(np.zeros(2))
        # The box's z along n and its x along the fall line's uphill.
        uphill = np.concatenate([math.cos(math.radians(self.angle_deg)) * self._uphill(),
                                 [math.sin(math.radians(self.angle_deg))]])
        R_WG = np.column_stack([uphill, np.cross(n, uphill), n])
        return [(R_WG, -0.5 * GROUND_THICKNESS * n,
                 np.array([GROUND_SIZE, GROUND_SIZE, GROUND_THICKNESS]))]

    @property
    def is_flat(self) -> bool:
        return self.angle_deg == 0.0


@dataclass
class Steps:
    """Stairs rising toward +x: flat ground to the first riser at x =
    ``start_x``, ``count`` treads of ``run`` each ``rise`` higher than the
    last, then flat at the top (``terrain: !Steps {rise: 0.1, run: 0.6,
    count: 3, start_x: 0.5}``)."""

    # Height (m) of each riser (> 0).
    rise: float = 0.1
    # Depth (m) of each tread but the top one, which runs on (> 0).
    run: float = 0.6
    # Number of risers (≥ 1).
    count: int = 3
    # x (m) of the first riser.
    start_x: float = 0.5

    def validate(self):
        for name in ("rise", "run"):
            value = getattr(self, name)
            if not 0.0 < value < math.inf:
                raise ValueError(f"{name}: must be a finite number > 0, got {value}")
        if isinstance(self.count, bool) or not 1 <= self.count <= 100:
            raise ValueError(f"count: must be an integer in [1, 100], got {self.count}")
        if not -0.5 * GROUND_SIZE < self.start_x < 0.5 * GROUND_SIZE - self.count * self.run:
            raise ValueError(f"start_x: the stairs must fit on the {GROUND_SIZE} m ground, "
                             f"got {self.start_x}")
        return self

    def edges(self) -> np.ndarray:
        """The risers' x (m), where a foot must not land."""
        return self.start_x + self.run * np.arange(self.count)

    def tread_at(self, x) -> int:
        """The tread (0 the ground before the first riser, ``count`` the top)
        under the world x (m)."""
        return int(np.clip(math.floor((x - self.start_x) / self.run) + 1, 0, self.count))

    def height_at(self, p_xy) -> float:
        return self.rise * self.tread_at(float(p_xy[0]))

    def normal_at(self, p_xy) -> np.ndarray:
        return np.array([0.0, 0.0, 1.0])

    def boxes(self):
        pieces = Flat().boxes()
        end = 0.5 * GROUND_SIZE
        for k in range(self.count):
            start = self.start_x + k * self.run
            pieces.append((np.eye(3), np.array([0.5 * (start + end), 0.0, (k + 0.5) * self.rise]),
                           np.array([end - start, GROUND_SIZE, self.rise])))
        return pieces

    @property
    def is_flat(self) -> bool:
        return True


# The first type is the default: YAML written without a tag means it.
TerrainConfig = typing.Union[Flat, Slope, Steps]


def is_level_plane(terrain) -> bool:
    """True for the plane z = 0 however it is written."""
    return isinstance(terrain, Flat) or (isinstance(terrain, Slope) and terrain.angle_deg == 0)


def contact_frame(terrain, p_xy) -> np.ndarray:
    """R_WC (3 × 3) = [o t n] of a foot at the horizontal point ``p_xy`` on
    ``terrain``."""
    return _frame_from_normal(terrain.normal_at(p_xy))


def contact_frames(terrain, p_xy) -> np.ndarray | None:
    """R_WC (k × 3 × 3) of feet at the horizontal points ``p_xy`` (k × 2),
    or None where the terrain is flat (every frame the world's)."""
    if terrain.is_flat:
        return None
    return np.stack([contact_frame(terrain, p) for p in np.asarray(p_xy, dtype=float)])


def stance_trunk_position(terrain, stance_height, R_WB) -> np.ndarray:
    """p_WB (m) of the stance's trunk frame: ``stance_height`` above the
    ground at the world origin along the trunk's z (``R_WB``'s third
    column: the vertical for a level trunk, the normal for one parallel to
    a plane)."""
    return np.array([0.0, 0.0, terrain.height_at(np.zeros(2))]) + stance_height * np.asarray(
        R_WB, dtype=float)[:, 2]


def foot_centre_heights(terrain, p_xy, foot_radius) -> np.ndarray:
    """The height (m) of a sphere foot's centre resting on ``terrain``
    above each horizontal point ``p_xy`` (k × 2): the surface's height plus
    the radius (one, or one per point) over the normal's vertical part."""
    p_xy = np.asarray(p_xy, dtype=float)
    radii = np.broadcast_to(np.asarray(foot_radius, dtype=float), (len(p_xy),))
    return np.array([terrain.height_at(p) + r / terrain.normal_at(p)[2]
                     for p, r in zip(p_xy, radii)])


TRUNK_ATTITUDES = ("level", "terrain")


def designed_attitude(terrain, trunk_attitude) -> np.ndarray:
    """R_WB (3 × 3) of the stance designed as ``trunk_attitude`` ("level",
    or "terrain": parallel to the ground under the stance) on ``terrain``:
    the identity where it is level or the ground flat, else the rotation of
    yaw 0 (Drake's roll-pitch-yaw, as the belief's IMU attitude takes it:
    ``conventions.tilt_rotation``) whose z is the terrain's normal at the
    world origin."""
    if trunk_attitude not in TRUNK_ATTITUDES:
        raise ValueError(f"trunk_attitude: expected one of {', '.join(TRUNK_ATTITUDES)}, "
                         f"got {trunk_attitude!r}")
    if trunk_attitude == "level" or terrain.is_flat:
        return np.eye(3)
    n = terrain.normal_at(np.zeros(2))
    return tilt_rotation((-math.asin(n[1]), math.atan2(n[0], n[2])))


def stance_footholds_xy(p_BH, hip_link_lengths, sides) -> np.ndarray:
    """The stance's foot centres (k × 2, m) in the horizontal plane, the
    level trunk over the world origin: each below its hip (``p_BH``, k × 3)
    at its lateral offset (``hip_link_lengths``, k) toward ``sides`` (k)."""
    p_BH = np.asarray(p_BH, dtype=float)
    return p_BH[:, :2] + np.column_stack(
        [np.zeros(len(p_BH)), np.asarray(sides) * hip_link_lengths])


def stance_heights(terrain, p_BH, hip_link_lengths, sides, foot_radius,
                   stance_height, trunk_attitude="level") -> np.ndarray:
    """Each leg's (4) trunk height over its own foot, as
    ``conventions.stance_joint_positions`` takes it: the level trunk frame's
    origin at ``stance_height`` (m) above the world origin's ground, each
    foot below its hip's lateral offset (hips ``p_BH`` (4, 3), lateral
    offsets ``hip_link_lengths`` (4) toward ``sides`` (4)), resting on
    ``terrain``: ``stance_height`` less the foot's rise above flat ground
    (exactly ``stance_height`` where the ground under it is at z = 0).

    With ``trunk_attitude`` "terrain" on ground that is not flat (a plane:
    every such terrain here is one) the trunk is parallel to the plane, its
    origin ``stance_height`` along the normal above the ground at the world
    origin: in the trunk frame the plane is flat ground, so every leg's
    height is ``stance_height``."""
    if trunk_attitude == "terrain" and not terrain.is_flat:
        return np.full(len(p_BH), float(stance_height))
    radius = np.broadcast_to(np.asarray(foot_radius, dtype=float), (len(p_BH),))
    p_xy = stance_footholds_xy(p_BH, hip_link_lengths, sides)
    ground = terrain.height_at(np.zeros(2))
    rise = foot_centre_heights(terrain, p_xy, radius) - radius - ground
    return stance_height - rise
