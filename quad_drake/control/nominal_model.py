"""The controller's belief about the robot: nominal parameters, never the plant's.

Every controller and the force optimizer receive a ``NominalModel`` from the
scenario. Its defaults equal the paper's values, as a designer's datasheet
would; scenarios perturb them to model uncertainty.
"""

from dataclasses import dataclass, field

import numpy as np

from quad_drake.conventions import FOOT_RADIUS, GRAVITY, NUM_LEGS


@dataclass
class NominalModel:
    """Nominal robot parameters known to the controller."""

    # Link lengths (L1 hip, L2 thigh, L3 shank) of every leg (m).
    link_lengths: list[float] = field(default_factory=lambda: [0.4, 1.0, 1.0])
    # Link masses (m1, m2, m3) of every leg (kg). Each link's CoM is
    # believed at its midpoint.
    link_masses: list[float] = field(default_factory=lambda: [0.45, 1.74, 1.3])
    # Each link's principal moments of inertia about its CoM in its link
    # frame (kg·m²): Ixx, Iyy, Izz of the hip, then the thigh, then the
    # shank (thigh and shank along −z, pitch axis y; the paper's values
    # as models/README.md maps them).
    link_inertias: list[float] = field(default_factory=lambda: [
        0.018, 0.018, 0.018, 0.735, 0.735, 0.435, 0.549, 0.549, 0.325])
    # Trunk mass (kg).
    trunk_mass: float = 16.0
    # Trunk box size, x y z (m), for its inertia.
    trunk_size: list[float] = field(default_factory=lambda: [1.5, 0.5, 0.2])
    # Trunk CoM in the trunk frame (m): the trunk frame's origin on paper.
    trunk_com_B: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    # Gravitational acceleration (m/s²).
    gravity: float = GRAVITY
    # Foot sphere radius (m): the contact point is this far below the foot centre.
    foot_radius: float = FOOT_RADIUS

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("link_lengths", "link_masses"):
            if len(getattr(self, name)) != 3:
                raise ValueError(f"{name}: must have 3 entries")
        if not min(self.link_lengths) > 0:
            raise ValueError(f"link_lengths: must be > 0, got {self.link_lengths}")
        if not min(self.link_masses) > 0:
            raise ValueError(f"link_masses: must be > 0, got {self.link_masses}")
        inertias = np.asarray(self.link_inertias, dtype=float)
        if inertias.shape != (9,) or not np.all((inertias > 0) & np.isfinite(inertias)):
            raise ValueError(f"link_inertias: must be 9 finite numbers > 0 (Ixx, Iyy, Izz "
                             f"per link), got {self.link_inertias}")
        for k, (a, b, c) in enumerate(inertias.reshape(3, 3)):
            if not (a + b >= c and b + c >= a and c + a >= b):
                raise ValueError(f"link_inertias: link {k + 1}'s moments {[a, b, c]} "
                                 f"violate the triangle inequality")
        for name in ("trunk_mass", "gravity", "foot_radius"):
            if not 0 < getattr(self, name) < np.inf:
                raise ValueError(f"{name}: must be a finite number > 0, got {getattr(self, name)}")
        size = np.asarray(self.trunk_size, dtype=float)
        if size.shape != (3,) or not np.all((size > 0) & np.isfinite(size)):
            raise ValueError(f"trunk_size: must be 3 finite numbers > 0, got {self.trunk_size}")
        com = np.asarray(self.trunk_com_B, dtype=float)
        if com.shape != (3,) or not np.all(np.isfinite(com)):
            raise ValueError(f"trunk_com_B: must be 3 finite numbers, got {self.trunk_com_B}")
        return self

    def believed_lengths(self, kinematic_error) -> np.ndarray:
        """The link lengths (4, 3) (m) a controller with this kinematic
        uncertainty believes: each leg's (L1, L2, L3) × (1 + error), the
        error (relative, per link) given for all legs (3) or per leg and
        link, leg-major (12)."""
        return self.theta() * (1.0 + check_kinematic_error(kinematic_error))

    def total_mass(self) -> float:
        """Whole-robot mass (kg)."""
        return self.trunk_mass + NUM_LEGS * float(np.sum(self.link_masses))

    def theta(self) -> np.ndarray:
        """Link lengths of all legs, shape (4, 3) (m)."""
        return np.tile(np.asarray(self.link_lengths, dtype=float), (NUM_LEGS, 1))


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

