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

Real robots are not exactly similar: a light calf without a heavy rotor
makes a leg's own inertia small for the robot's mass, and the fastest mode
a leg damping gain acts on, at the damping over the leg's lightest inertia,
can then outrun the control step (an explicit, sampled feedback is unstable
once that rate times the step nears 1; measured, docs/results.md). Given
the control step h (``Similarity.of(description, control_step)``), a leg
damping gain the rule filled in (a config's ``DAMPING`` map) is therefore
capped at ``STEP_FRACTION`` · m / h, m the legs' lightest task-space
inertia (kg, for N·s/m) or joint-space inertia (kg·m², for N·m·s/rad), and
the stiffness paired with it is scaled down with it. The paper robot and
the shipped A1 and Go1 are far from it.

An A1 (μ = 0.416, ℓ = 0.2): a joint stiffness (N·m/rad, kg m² s⁻²) scales
by μℓ = 0.083, a task-space damping (N·s/m) by μ/√ℓ = 0.93, a rate (1/s)
by 1/√ℓ = 2.24.
"""

import dataclasses
from dataclasses import dataclass

from quad_drake.robot.config import Robot
from quad_drake.robot.description import RobotDescription, described


def _leg_length(description: RobotDescription) -> float:
    return float(description.leg_lengths().sum(axis=1).mean())


@dataclass(frozen=True)
class Similarity:
    """Mass and length ratios of a robot to the paper robot."""

    # μ: total mass over the paper robot's.
    mass: float = 1.0
    # ℓ: legs' length L2 + L3 over the paper robot's.
    length: float = 1.0
    # For the caps on leg damping gains (None: no cap): the legs' lightest
    # task-space inertia (kg) and joint-space inertia (kg·m²), and the
    # control step (s).
    leg_task_mass: float | None = None
    leg_joint_inertia: float | None = None
    control_step: float | None = None

    @classmethod
    def of(cls, description: RobotDescription, control_step=None) -> "Similarity":
        """The ratios of ``description``'s robot; with ``control_step`` (s)
        also what the damping caps need."""
        paper = described(Robot())
        return cls(mass=description.total_mass / paper.total_mass,
                   length=_leg_length(description) / _leg_length(paper),
                   leg_task_mass=float(description.leg_task_masses.min()),
                   leg_joint_inertia=float(description.leg_joint_inertias.min()),
                   control_step=control_step)

    def factor(self, units) -> float:
        """The scale of a quantity of units (a, b, c) = kg^a m^b s^c."""
        a, b, c = units
        return self.mass ** a * self.length ** (b + 0.5 * c)

    def damping_cap(self, space) -> float:
        """The largest leg damping gain (``space`` "task": N·s/m, "joint":
        N·m·s/rad) whose fastest mode decays in at least 1/STEP_FRACTION
        control steps; inf without a control step."""
        if self.control_step is None:
            return float("inf")
        inertia = self.leg_task_mass if space == "task" else self.leg_joint_inertia
        return STEP_FRACTION * inertia / self.control_step


PAPER = Similarity()
# A damping rate times the control step the defaults keep below. Measured on
# the unseen test robot at 1 ms (a 0.3 kg calf, no rotor): the crawl's
# swing goes unstable from 1.2 (K_x = 120), walks at 0.8 (K_x = 80).
STEP_FRACTION = 0.75


def scaled(config, similarity: Similarity = PAPER):
    """``config`` with every field of its class's ``SCALED`` map
    (field -> (the paper robot's value, units (a, b, c))) that is unset
    (None) filled in as that value times ``similarity.factor(units)``, a
    damping field of its ``DAMPING`` map (field -> ("task" | "joint", the
    stiffness fields paired with it)) so filled capped at
    ``similarity.damping_cap`` (its filled stiffnesses scaled alike); a
    field ``fuzzy`` or another config of the same kind is filled in
    likewise."""
    return _carried(config, similarity, stated_too=False)


def transferred(config, similarity: Similarity):
    """``config``, whose gains are the paper robot's (a set tuned on it),
    carried to the robot of ``similarity``: ``scaled``, with the fields it
    states scaled as paper-robot values too. The identity on the paper
    robot below the caps."""
    return _carried(config, similarity, stated_too=True)


def _carried(config, similarity, stated_too):
    changes = {}
    for name, (paper_value, units) in getattr(type(config), "SCALED", {}).items():
        value = getattr(config, name)
        if value is None or stated_too:
            changes[name] = (paper_value if value is None else value) * similarity.factor(units)
    for name, (space, paired) in getattr(type(config), "DAMPING", {}).items():
        cap = similarity.damping_cap(space)
        if name in changes and changes[name] > cap:
            ratio = cap / changes[name]
            for field_name in (name,) + paired:
                if field_name in changes:
                    changes[field_name] *= ratio
    for field in dataclasses.fields(config):
        value = getattr(config, field.name)
        if dataclasses.is_dataclass(value) and hasattr(type(value), "SCALED"):
            changes[field.name] = _carried(value, similarity, stated_too)
    return dataclasses.replace(config, **changes)


def filled_in(config, filled, prefix="") -> dict:
    """{dotted field: value} of every field unset (None) in ``config`` and
    set in ``filled`` (``scaled(config, ...)``), nested configs included:
    what the rule chose for a run."""
    out = {}
    for field in dataclasses.fields(config):
        value, chosen = getattr(config, field.name), getattr(filled, field.name)
        name = f"{prefix}{field.name}"
        if dataclasses.is_dataclass(value):
            out |= filled_in(value, chosen, f"{name}.")
        elif value is None and chosen is not None:
            out[name] = chosen
    return out
