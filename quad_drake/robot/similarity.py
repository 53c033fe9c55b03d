"""Gains for a robot nobody tuned: the paper robot's, scaled by dynamic
similarity.

Two robots of one leg class under the same gravity are dynamically similar
when lengths scale by ℓ and masses by μ: times then scale by √ℓ (a
pendulum's period, √(L/g)), so a quantity of units kg^a m^b s^c scales by
μ^a ℓ^(b + c/2). A gain field a config leaves unset (None) is the paper
robot's value times that factor for its units, μ the robot's mass over the
paper robot's (29.96 kg) and ℓ its legs' length L2 + L3 over the paper
robot's (2 m), both from the robot's description (its datasheet, not the
simulated truth). For the paper robot μ = ℓ = 1 and every factor is exactly
1. A gain set in the scenario is used as given.

An A1 (μ = 0.416, ℓ = 0.2): a joint stiffness (N·m/rad, kg m² s⁻²) scales
by μℓ = 0.083, a task-space damping (N·s/m) by μ/√ℓ = 0.93, a rate (1/s)
by 1/√ℓ = 2.24.
"""

import dataclasses
from dataclasses import dataclass

from quad_drake.robot.config import Robot
from quad_drake.robot.description import RobotDescription, described


def _leg_length(description: RobotDescription) -> float:
    return float((description.theta[:, 1] + description.theta[:, 2]).mean())


@dataclass(frozen=True)
class Similarity:
    """Mass and length ratios of a robot to the paper robot."""

    # μ: total mass over the paper robot's.
    mass: float = 1.0
    # ℓ: legs' length L2 + L3 over the paper robot's.
    length: float = 1.0

    @classmethod
    def of(cls, description: RobotDescription) -> "Similarity":
        """The ratios of ``description``'s robot."""
        paper = described(Robot())
        return cls(mass=description.total_mass / paper.total_mass,
                   length=_leg_length(description) / _leg_length(paper))

    def factor(self, units) -> float:
        """The scale of a quantity of units (a, b, c) = kg^a m^b s^c."""
        a, b, c = units
        return self.mass ** a * self.length ** (b + 0.5 * c)


PAPER = Similarity()


def scaled(config, similarity: Similarity = PAPER):
    """``config`` with every field of its class's ``SCALED`` map
    (field -> (the paper robot's value, units (a, b, c))) that is unset
    (None) filled in as that value times ``similarity.factor(units)``; a
    field ``fuzzy`` or another config of the same kind is filled in
    likewise."""
    changes = {}
    for name, (paper_value, units) in getattr(type(config), "SCALED", {}).items():
        if getattr(config, name) is None:
            changes[name] = paper_value * similarity.factor(units)
    for field in dataclasses.fields(config):
        value = getattr(config, field.name)
        if dataclasses.is_dataclass(value) and hasattr(type(value), "SCALED"):
            changes[field.name] = scaled(value, similarity)
    return dataclasses.replace(config, **changes)
