"""The controller's belief about the robot: nominal parameters, never the plant's.

Every controller and the force optimizer receive a ``NominalModel`` from the
scenario. Its defaults equal the paper's values, as a designer's datasheet
would; scenarios perturb them to model uncertainty.
"""

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from quad_drake.conventions import FOOT_RADIUS, GRAVITY, NUM_LEGS


@dataclass
class NominalModel:
    """Nominal robot parameters known to the controller."""

    # Link lengths (L1 hip, L2 thigh, L3 shank) of every leg (m).
    link_lengths: list[float] = field(default_factory=lambda: [0.4, 1.0, 1.0])
    # Link masses (m1, m2, m3) of every leg (kg).
    link_masses: list[float] = field(default_factory=lambda: [0.45, 1.74, 1.3])
    # Trunk mass (kg).
    trunk_mass: float = 16.0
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
        if not min(self.link_masses) >= 0:
            raise ValueError(f"link_masses: must be >= 0, got {self.link_masses}")
        for name in ("trunk_mass", "gravity", "foot_radius"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name}: must be > 0, got {getattr(self, name)}")
        return self

    def with_length_error(self, kinematic_error) -> "NominalModel":
        """This model with every link length × (1 + kinematic_error): what a
        controller with that kinematic uncertainty believes."""
        return dataclasses.replace(self, link_lengths=[
            (1.0 + kinematic_error) * L for L in self.link_lengths])

    def total_mass(self) -> float:
        """Whole-robot mass (kg)."""
        return self.trunk_mass + NUM_LEGS * float(np.sum(self.link_masses))

    def theta(self) -> np.ndarray:
        """Link lengths of all legs, shape (4, 3) (m)."""
        return np.tile(np.asarray(self.link_lengths, dtype=float), (NUM_LEGS, 1))
