"""The controller's belief about the robot: nominal parameters, never the plant's.

Every controller, estimator and the force optimizer receive a resolved
``NominalModel``. A scenario's ``nominal_model`` sets only what the belief
gets wrong; every field it leaves unset is the robot description's value,
the datasheet a designer works from (``quad_drake.robot``), so that
``robot: {model: a1}`` believes it is an A1. ``Scenario.belief()`` (or
``NominalModel.resolve``) fills them in.

Per-leg quantities take 3 entries (every leg the same: one leg's
(L1 or w, L2, L3), masses (m1, m2, m3), …) or 12 (per leg and link,
leg-major); resolved, values that are equal for every leg keep the 3-entry
form.
"""

from dataclasses import dataclass, replace

import numpy as np

from quad_drake.control.kinematics import inverse_kinematics, link_vectors
from quad_drake.conventions import (GRAVITY, LENGTH_COLUMNS, NUM_LEGS, stance_feet_H,
                                    stance_joint_positions)
from quad_drake.robot.config import Robot
from quad_drake.robot.description import RobotDescription, described
from quad_drake.terrain import (
    Flat, contact_frames, designed_attitude, stance_footholds_xy, stance_heights,
    stance_trunk_position)
from quad_drake.trunk_attitude import ATTITUDE_SOURCES

# What a shipped robot's datasheet says beyond its model file: the paper
# robot's trunk is a uniform box (its URDF's inertia is that box's, printed
# to six decimals).
# Each leg's hip from the front-left one's: x mirrored for the rear legs, y
# for the right ones.
_HIP_MIRROR = np.array([[1.0, 1.0, 1.0], [1.0, -1.0, 1.0], [-1.0, 1.0, 1.0], [-1.0, -1.0, 1.0]])
# A link CoM's (x, y, z) for every leg from the front-left one's: y mirrored
# for the right legs.
_COM_MIRROR = np.ones((NUM_LEGS, 3, 3))
_COM_MIRROR[:, :, 1] = np.array([1.0, -1.0, 1.0, -1.0])[:, None]
# A link inertia's (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) likewise: Ixy and Iyz
# change sign for the right legs.
_INERTIA_MIRROR = np.ones((NUM_LEGS, 3, 6))
_INERTIA_MIRROR[1::2, :, [3, 5]] = -1.0

# Each θ column's link (0: ab/ad, 1: thigh, 2: calf), per θ width
# (``conventions.THETA_COLUMNS``).
_LINK_OF_COLUMN = {3: (0, 1, 2), 6: (0, 0, 1, 1, 2, 2)}

DATASHEETS = {"package://quad_drake/quadruped.urdf": {"trunk_size": [1.5, 0.5, 0.2]}}


@dataclass
class NominalModel:
    """Nominal robot parameters known to the controller; None: the
    description's."""

    # Link lengths θ = (w, L2, L3) (m): the ab/ad-to-foot lateral offset,
    # thigh and calf; 3 or 12 entries. A robot of the widened class
    # (``conventions.THETA_COLUMNS``): θ = (w, p1z, p2x, L2, p3x,
    # L3), 6 or 24.
    link_lengths: list[float] | None = None
    # Link masses (m1, m2, m3) (kg), each with what is welded to it; 3 or 12.
    link_masses: list[float] | None = None
    # Each link's CoM in the trunk frame at q = 0 (m), the hip's from the
    # ab/ad joint, the thigh's from (0, ±w, 0) and the calf's from
    # (0, ±w, −L2) (where A(q) θ puts the pitch joint and the knee: the
    # joints themselves unless a lateral offset sits below the hip): (x, y,
    # z) of each; 9 (every leg, the y mirrored for right legs) or 36.
    link_coms: list[float] | None = None
    # Each link's inertia about its CoM in the trunk frame at q = 0
    # (kg·m²), the hip's, then the thigh's, then the calf's: 9 (Ixx, Iyy,
    # Izz of each, every leg), 18 (Ixx, Iyy, Izz, Ixy, Ixz, Iyz of each,
    # every leg, mirrored in y for right legs) or 72 (per leg).
    link_inertias: list[float] | None = None
    # Trunk mass (kg), with what is welded to it.
    trunk_mass: float | None = None
    # The trunk believed a uniform box of this size, x y z (m), for its
    # inertia; unset: ``trunk_inertia``.
    trunk_size: list[float] | None = None
    # The trunk's inertia about its CoM in the trunk frame (kg·m²): Ixx,
    # Iyy, Izz, Ixy, Ixz, Iyz; used when ``trunk_size`` is unset.
    trunk_inertia: list[float] | None = None
    # Trunk CoM in the trunk frame (m).
    trunk_com_B: list[float] | None = None
    # The ab/ad joints (hip frames' origins) in the trunk frame (m): 3 (the
    # front-left one, mirrored to the others) or 12.
    hip_positions: list[float] | None = None
    # Gravitational acceleration (m/s²).
    gravity: float = GRAVITY
    # Foot sphere radius (m): the contact point is this far below the foot centre.
    foot_radius: float | None = None
    # The actuators' effort limits (N·m), ab/ad, hip pitch, knee: 3 (every
    # leg) or 12; the force problem's torque-limit rows use them.
    effort_limits: list[float] | None = None

    def resolve(self, description: RobotDescription | None = None) -> "NominalModel":
        """This belief with every unset field the ``description``'s
        (default: the paper's robot), checked; a resolved model resolves to
        itself."""
        description = description or described(Robot())
        if getattr(self, "_description", None) is description:
            return self
        d = description
        datasheet = DATASHEETS.get(d.robot.model, {})
        values = dict(
            link_lengths=_per_leg(d.theta), link_masses=_per_leg(d.link_masses),
            link_coms=_per_leg_coms(_coms_from_link_starts(d)),
            link_inertias=_per_leg_inertias(d.link_inertias),
            trunk_mass=d.trunk_mass, trunk_com_B=np.array(d.trunk_com_B),
            trunk_inertia=_six(d.trunk_inertia_B), hip_positions=_hips(d.p_BH),
            foot_radius=float(d.foot_radii[0]), trunk_size=None,
            effort_limits=_per_leg(d.effort_limits.reshape(NUM_LEGS, 3)))
        if self.trunk_inertia is None:
            values.update(datasheet)
        resolved = replace(self, **{name: _listed(value) for name, value in values.items()
                                    if getattr(self, name) is None})
        resolved.validate()
        object.__setattr__(resolved, "_description", description)
        return resolved

    @property
    def description(self) -> RobotDescription:
        """The description this belief was resolved against (its legs'
        sides, knees and stance height)."""
        description = getattr(self, "_description", None)
        if description is None:
            raise ValueError("nominal_model: not resolved against a robot "
                             "(NominalModel.resolve or Scenario.belief; dataclasses.replace "
                             "returns an unresolved copy)")
        return description

    def validate(self):
        """Raises ValueError naming the first unusable field (of a resolved model)."""
        for name, size in (("link_lengths", self.theta_width()), ("link_masses", 3),
                           ("link_coms", 9), ("hip_positions", 3), ("effort_limits", 3)):
            n = len(getattr(self, name))
            if n not in (size, NUM_LEGS * size):
                raise ValueError(f"{name}: must have {size} entries (every leg) or "
                                 f"{NUM_LEGS * size} (per leg), got {n}")
        if not self.theta()[:, list(LENGTH_COLUMNS[self.theta_width()])].min() > 0:
            raise ValueError(f"link_lengths: must be > 0, got {self.link_lengths}")
        if not min(self.link_masses) > 0:
            raise ValueError(f"link_masses: must be > 0, got {self.link_masses}")
        if not min(self.effort_limits) > 0:
            raise ValueError(f"effort_limits: must be > 0, got {self.effort_limits}")
        if len(self.link_inertias) not in (9, 18, 72) or not np.all(np.isfinite(
                np.asarray(self.link_inertias, dtype=float))):
            raise ValueError(f"link_inertias: must be 9, 18 or 72 finite numbers, got "
                             f"{len(self.link_inertias)}")
        for leg, links in enumerate(self.leg_inertias()):
            for k, six in enumerate(links):
                moments = np.linalg.eigvalsh(_matrix(six))
                a, b, c = moments
                if not (a > 0 and a + b >= c - 1e-12 * c):
                    raise ValueError(f"link_inertias: link {k + 1} of leg {leg + 1} is not a "
                                     f"physical inertia (principal moments {moments.tolist()})")
        for name in ("trunk_mass", "gravity", "foot_radius"):
            if not 0 < getattr(self, name) < np.inf:
                raise ValueError(f"{name}: must be a finite number > 0, got {getattr(self, name)}")
        if self.trunk_size is not None:
            size = np.asarray(self.trunk_size, dtype=float)
            if size.shape != (3,) or not np.all((size > 0) & np.isfinite(size)):
                raise ValueError(f"trunk_size: must be 3 finite numbers > 0, got "
                                 f"{self.trunk_size}")
        else:
            inertia = np.asarray(self.trunk_inertia, dtype=float)
            if inertia.shape != (6,) or not np.all(np.isfinite(inertia)) or not np.all(
                    np.linalg.eigvalsh(self.trunk_inertia_matrix()) > 0):
                raise ValueError(f"trunk_inertia: must be 6 finite numbers (Ixx, Iyy, Izz, "
                                 f"Ixy, Ixz, Iyz) of a positive-definite inertia, got "
                                 f"{self.trunk_inertia}")
        for name in ("trunk_com_B", "link_coms", "hip_positions"):
            if not np.all(np.isfinite(np.asarray(getattr(self, name), dtype=float))):
                raise ValueError(f"{name}: must be finite, got {getattr(self, name)}")
        if len(self.trunk_com_B) != 3:
            raise ValueError(f"trunk_com_B: must be 3 finite numbers, got {self.trunk_com_B}")
        return self

    def believed_lengths(self, kinematic_error) -> np.ndarray:
        """The link lengths (4, K) (m) a controller with this kinematic
        uncertainty believes: each leg's (w, L2, L3) × (1 + error), the
        error (relative, per link) given for all legs (3) or per leg and
        link, leg-major (12); a widened θ's columns of link k (w and p1z,
        p2x and L2, p3x and L3) × (1 + error_k), each link's vector scaled."""
        error = check_kinematic_error(kinematic_error)
        if self.theta_width() != 3:
            error = error[:, list(_LINK_OF_COLUMN[6])]
        return self.theta() * (1.0 + error)

    def total_mass(self) -> float:
        """Whole-robot mass (kg)."""
        masses = np.asarray(self.link_masses, dtype=float)
        legs = NUM_LEGS * float(np.sum(masses)) if masses.size == 3 else float(np.sum(masses))
        return self.trunk_mass + legs

    def theta_width(self) -> int:
        """θ's columns per leg K: 3 (w, L2, L3) or 6 (the widened class)."""
        return 6 if len(self.link_lengths) in (6, 6 * NUM_LEGS) else 3

    def theta(self) -> np.ndarray:
        """Link lengths of all legs, shape (4, K) (m)."""
        width = self.theta_width()
        return np.broadcast_to(np.asarray(self.link_lengths, dtype=float).reshape(-1, width),
                               (NUM_LEGS, width)).copy()

    def leg_effort_limits(self) -> np.ndarray:
        """The believed effort limits of all joints, (4, 3) (N·m)."""
        return np.broadcast_to(np.asarray(self.effort_limits, dtype=float).reshape(-1, 3),
                               (NUM_LEGS, 3)).copy()

    def leg_masses(self) -> np.ndarray:
        """Link masses of all legs, (4, 3) (kg)."""
        return np.broadcast_to(np.asarray(self.link_masses, dtype=float).reshape(-1, 3),
                               (NUM_LEGS, 3)).copy()

    def p_BH(self) -> np.ndarray:
        """The hip frames' origins in the trunk frame (4, 3) (m)."""
        hips = np.asarray(self.hip_positions, dtype=float)
        if hips.size == 3:
            return hips * _HIP_MIRROR
        return hips.reshape(NUM_LEGS, 3)

    def leg_inertias(self) -> np.ndarray:
        """Each link's inertia about its CoM in the trunk frame at q = 0,
        (4, 3, 6) (kg·m²): Ixx, Iyy, Izz, Ixy, Ixz, Iyz."""
        inertias = np.asarray(self.link_inertias, dtype=float)
        if inertias.size == 9:
            return np.broadcast_to(np.concatenate([inertias.reshape(3, 3), np.zeros((3, 3))],
                                                  axis=1), (NUM_LEGS, 3, 6)).copy()
        if inertias.size == 18:
            return inertias.reshape(1, 3, 6) * _INERTIA_MIRROR
        return inertias.reshape(NUM_LEGS, 3, 6)

    def leg_coms(self) -> np.ndarray:
        """Each link's CoM from its joint, trunk frame at q = 0 (4, 3, 3) (m)."""
        coms = np.asarray(self.link_coms, dtype=float)
        if coms.size == 9:
            return coms.reshape(1, 3, 3) * _COM_MIRROR
        return coms.reshape(NUM_LEGS, 3, 3)

    def com_scales(self) -> tuple[np.ndarray, np.ndarray]:
        """The links' CoMs as the foot kinematics sees them: S (4, 3, 3)
        with link k's CoM at A(q) (θ ∘ S[:, k]) plus its off-axis part r
        (4, 3, 3) (m, in the trunk frame at q = 0): S[k] has 1 for each
        link before k and the CoM's fraction c_k · ê_k / L_k of link k's
        canonical direction ê_k (lateral for the hip, −z below it), so
        that a link's CoM follows its believed length."""
        coms, theta = self.leg_coms(), self.theta()
        vectors = link_vectors(theta, self.description.sides)
        lengths = np.linalg.norm(vectors, axis=2)
        directions = vectors / lengths[:, :, None]
        along = np.einsum("lki,lki->lk", coms, directions)
        fractions = along / lengths
        # S[:, k, j]: 1 for the columns of the links before k, the fraction
        # for link k's own.
        link = np.array(_LINK_OF_COLUMN[theta.shape[1]])
        S = ((link[None, :] < np.arange(3)[:, None]).astype(float)[None]
             + fractions[:, :, None] * (link[None, :] == np.arange(3)[:, None]))
        residual = coms - along[:, :, None] * directions
        return S, residual

    @property
    def stance_height(self) -> float:
        """The trunk frame's origin above flat ground in the stance (m)."""
        return self.description.stance_height

    @property
    def knee_directions(self) -> np.ndarray:
        """Each leg's knee bend (4): +1 behind its hip-foot line, -1 ahead."""
        return self.description.knee_directions

    @property
    def terrain(self):
        """The ground the belief stands on (``quad_drake.terrain``; the
        scenario's ``believed_terrain``, set by ``Scenario.belief``): its
        stance has every foot on it."""
        return getattr(self, "_terrain", None) or Flat()

    def on_terrain(self, terrain) -> "NominalModel":
        """This resolved belief, standing on ``terrain``."""
        object.__setattr__(self, "_terrain", terrain)
        return self

    def with_trunk(self, trunk_attitude="level", attitude_source="design") -> "NominalModel":
        """This resolved belief with its trunk designed ``trunk_attitude``
        and its rotations taken from ``attitude_source``
        (``quad_drake.trunk_attitude``; set by ``Scenario.belief``)."""
        designed_attitude(self.terrain, trunk_attitude)
        if attitude_source not in ATTITUDE_SOURCES:
            raise ValueError(f"attitude_source: expected one of {', '.join(ATTITUDE_SOURCES)}, "
                             f"got {attitude_source!r}")
        object.__setattr__(self, "_trunk_attitude", trunk_attitude)
        object.__setattr__(self, "_attitude_source", attitude_source)
        return self

    @property
    def trunk_attitude(self) -> str:
        """The stance's designed trunk attitude: "level" or "terrain"."""
        return getattr(self, "_trunk_attitude", "level")

    @property
    def attitude_source(self) -> str:
        """Where the belief's systems take R_WB from: "design" or "imu"."""
        return getattr(self, "_attitude_source", "design")

    def R_WB_design(self) -> np.ndarray:
        """The stance's trunk attitude R_WB (3 × 3) on the believed terrain
        (``trunk_attitude.designed_attitude``)."""
        return designed_attitude(self.terrain, self.trunk_attitude)

    def designed_tilt(self) -> np.ndarray | None:
        """``R_WB_design()``, or None where it is the identity (a level
        trunk: nothing to rotate)."""
        R = self.R_WB_design()
        return None if np.array_equal(R, np.eye(3)) else R

    def stance_p_WB(self) -> np.ndarray:
        """The stance's trunk frame origin p_WB (m) on the believed terrain
        (``terrain.stance_trunk_position``)."""
        return stance_trunk_position(self.terrain, self.stance_height, self.R_WB_design())

    def contact_frames(self) -> np.ndarray | None:
        """R_WC (4 × 3 × 3) = [o t n] of each foot's believed contact frame
        at its stance foothold on the believed terrain
        (``terrain.contact_frames``), or None on flat ground (the world
        frame): the frame of the foot's forces [f_o, f_t, f_n]."""
        return contact_frames(self.terrain, stance_footholds_xy(
            self.p_BH(), self.theta()[:, 0], self.description.sides))

    def _stance_heights(self, theta):
        """The trunk's height over each foot (4) in the stance on the
        believed terrain (``terrain.stance_heights``)."""
        return stance_heights(self.terrain, self.p_BH(), theta[:, 0], self.description.sides,
                              self.foot_radius, self.stance_height, self.trunk_attitude)

    def _lengths(self, link_lengths):
        width = self.theta_width()
        return self.theta() if link_lengths is None else np.broadcast_to(
            np.asarray(link_lengths, dtype=float).reshape(-1, width), (NUM_LEGS, width))

    def stance_joint_positions(self, link_lengths=None) -> np.ndarray:
        """The stance's joint angles (rad, 12) for the believed lengths (or
        ``link_lengths``, K or (4, K)), every foot on the believed terrain."""
        theta = self._lengths(link_lengths)
        if theta.shape[1] != 3:
            return inverse_kinematics(self.stance_feet_H(link_lengths), theta,
                                      self.description.sides, self.knee_directions).ravel()
        return stance_joint_positions(
            self.link_lengths if link_lengths is None else link_lengths, self.foot_radius,
            self._stance_heights(theta), self.knee_directions, self.p_BH()[:, 2])

    def stance_feet_H(self, link_lengths=None) -> np.ndarray:
        """The stance's foot centres in the hip frames (4, 3) (m), every
        foot on the believed terrain."""
        theta = self._lengths(link_lengths)
        return stance_feet_H(theta[:, 0] if not np.all(theta[:, 0] == theta[0, 0])
                             else theta[0, 0], self.foot_radius, self._stance_heights(theta),
                             self.p_BH()[:, 2])

    def gravity_weights(self) -> tuple[np.ndarray, np.ndarray | None]:
        """The legs' mass-weighted geometry for their gravity torques and
        first moments: ω (4, 3) (kg) with Σ_k m_k p_Ck = A(q) (θ ∘ ω) + the
        off-axis part, and that part's offsets (4, 4, 3) (kg·m) for
        ``leg_chain.leg_kinematics`` (0, m1 r1, m2 r2, m3 r3), or None where
        every CoM is on its link's axis (the paper's midpoints)."""
        S, residual = self.com_scales()
        masses = self.leg_masses()
        omega = np.array([masses[leg] @ S[leg] for leg in range(NUM_LEGS)])
        if not np.any(residual):
            return omega, None
        offsets = np.zeros((NUM_LEGS, 4, 3))
        offsets[:, 1:] = masses[:, :, None] * residual
        return omega, offsets

    def trunk_inertia_matrix(self) -> np.ndarray:
        """The believed trunk inertia about its CoM, trunk frame (3, 3) (kg·m²)."""
        if self.trunk_size is not None:
            a, b, c = np.asarray(self.trunk_size, dtype=float)
            return self.trunk_mass / 12.0 * np.diag([b**2 + c**2, a**2 + c**2, a**2 + b**2])
        return _matrix(np.asarray(self.trunk_inertia, dtype=float))


def check_kinematic_error(kinematic_error) -> np.ndarray:
    """A relative link-length error as (1, 3) (every leg) or (4, 3) (per leg);
    raises ValueError unless it has 3 or 12 finite entries > -1."""
    error = np.asarray(kinematic_error, dtype=float).ravel()
    if error.shape not in ((3,), (3 * NUM_LEGS,)):
        raise ValueError(f"must have 3 entries (L1, L2, L3 of every leg) or "
                         f"{3 * NUM_LEGS} (per leg and link, leg-major), got {len(error)}")
    if not np.all(np.isfinite(error) & (error > -1.0)):
        raise ValueError(f"every entry must be a finite number > -1, got {list(error)}")
    return error.reshape(-1, 3)


def _listed(value):
    """A field's value as the YAML form (a float or a list of floats)."""
    if isinstance(value, np.ndarray):
        return [float(v) for v in value.ravel()]
    if isinstance(value, (list, tuple)):
        return [float(v) for v in np.ravel(value)]
    return value if value is None else float(value)


def _per_leg(values) -> np.ndarray:
    """(4, 3) as one leg's 3 if every leg's are equal, else 12."""
    values = np.asarray(values, dtype=float)
    return values[0] if np.all(values == values[0]) else values.ravel()


def _per_leg_coms(coms) -> np.ndarray:
    """(4, 3, 3) as the front-left leg's 9 if the right legs mirror it in
    y and the rear legs equal the front ones, else 36."""
    return coms[0].ravel() if np.all(coms[0][None] * _COM_MIRROR == coms) else coms.ravel()


def _coms_from_link_starts(d: RobotDescription) -> np.ndarray:
    """The description's link CoMs (from each link's joint) from where
    A(q) θ starts each link instead (``NominalModel.link_coms``)."""
    joints = np.cumsum(d.offsets[:, :3], axis=1)  # ab/ad, pitch, knee from the ab/ad joint
    vectors = link_vectors(d.theta, d.sides)
    starts = np.zeros((NUM_LEGS, 3, 3))
    starts[:, 1] = vectors[:, 0]
    starts[:, 2] = vectors[:, 0] + vectors[:, 1]
    return d.link_coms + joints - starts


def _hips(p_BH) -> np.ndarray:
    """(4, 3) as the front-left hip's 3 if the others mirror it, else 12."""
    return p_BH[0] if np.all(p_BH[0] * _HIP_MIRROR == p_BH) else np.asarray(p_BH).ravel()


def _per_leg_inertias(inertias) -> np.ndarray:
    """(4, 3, 3, 3) as 9 principal moments if every leg's are the same and
    diagonal, 18 if the right legs mirror the left in y and the rear equal
    the front, else 72."""
    six = np.array([[_six(I) for I in links] for links in inertias])
    if np.all(six[:, :, 3:] == 0.0) and np.all(six == six[0]):
        return six[0, :, :3].ravel()
    if np.all(six[0][None] * _INERTIA_MIRROR == six):
        return six[0].ravel()
    return six.ravel()


def _matrix(six) -> np.ndarray:
    """The 3 × 3 inertia of Ixx, Iyy, Izz, Ixy, Ixz, Iyz."""
    xx, yy, zz, xy, xz, yz = six
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def _six(inertia) -> np.ndarray:
    """Ixx, Iyy, Izz, Ixy, Ixz, Iyz of a 3 × 3 inertia."""
    return np.array([inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1],
                     inertia[0, 2], inertia[1, 2]])

