"""The scenario's ``robot``: which model file, and how its names map onto
this project's legs, joints and trunk.

A shipped robot is named by ``model`` alone (``paper``, ``a1``, ``go1``);
any other model is a URDF (or SDFormat) file path or package URL, with its
trunk, legs and stance given here. ``Robot.resolved()`` fills every unset
field from the shipped robot's entry, or from the documented defaults.
"""

from dataclasses import dataclass, replace

from quad_drake.conventions import LEG_NAMES

KNEE_BENDS = ("backward", "outward")


@dataclass
class Robot:
    """A quadruped of this project's leg class (docs/design.md, "Robots")."""

    # A shipped robot by name (paper, a1, go1), or a model's file path or
    # package URL (package://quad_drake/... for the shipped files).
    model: str = "paper"
    # The body whose frame is the trunk frame B (x forward, z up).
    trunk: str | None = None
    # Per leg (FL, FR, RL, RR): the ab/ad, hip pitch and knee joints, then
    # the foot: a body or frame on (or welded to) the body that carries the
    # foot's collision sphere.
    legs: dict[str, list[str]] | None = None
    # The trunk frame's origin above flat ground in the stance (m); unset
    # for a user's model: the foot radius plus the legs' √(L2² + L3²), the
    # height at which each knee is bent 90° with the feet below the hips.
    stance_height: float | None = None
    # backward: every knee behind its hip-foot line (as Unitree robots
    # stand, the default); outward: the front knees ahead, the rear behind
    # (the paper robot's).
    knees: str | None = None

    def resolved(self) -> "Robot":
        """This robot with the shipped entry's (or the defaults') values in
        every unset field but ``stance_height``, which a description
        computes; ValueError naming the first unusable field."""
        base = SHIPPED.get(self.model)
        robot = self if base is None else replace(
            base, **{name: value for name, value in vars(self).items()
                     if value is not None and name != "model"})
        if robot.trunk is None:
            robot = replace(robot, trunk="trunk")
        if robot.knees is None:
            robot = replace(robot, knees="backward")
        if robot.knees not in KNEE_BENDS:
            raise ValueError(f"robot.knees: must be one of {', '.join(KNEE_BENDS)}, "
                             f"got {robot.knees!r}")
        if robot.legs is None:
            raise ValueError(f"robot.legs: required for a model that is not shipped "
                             f"({', '.join(SHIPPED)}), got model {robot.model!r}")
        if sorted(robot.legs) != sorted(LEG_NAMES):
            raise ValueError(f"robot.legs: must name the legs {', '.join(LEG_NAMES)}, "
                             f"got {', '.join(robot.legs)}")
        for leg in LEG_NAMES:
            names = robot.legs[leg]
            if len(names) != 4 or not all(isinstance(n, str) and n for n in names):
                raise ValueError(f"robot.legs.{leg}: must list the ab/ad, hip pitch and "
                                 f"knee joints and the foot, got {names}")
        if robot.stance_height is not None and not 0 < robot.stance_height < float("inf"):
            raise ValueError(f"robot.stance_height: must be a finite number > 0, "
                             f"got {robot.stance_height}")
        return robot


def _unitree_legs():
    return {leg: [f"{leg}_hip_joint", f"{leg}_thigh_joint", f"{leg}_calf_joint",
                  f"{leg}_foot"] for leg in LEG_NAMES}


SHIPPED = {
    # The paper's robot (models/quadruped.urdf).
    "paper": Robot(
        model="package://quad_drake/quadruped.urdf", trunk="trunk",
        legs={leg: [f"{leg}_hip_abad", f"{leg}_hip_pitch", f"{leg}_knee", f"{leg}_foot"]
              for leg in LEG_NAMES},
        stance_height=1.0, knees="outward"),
    # Unitree A1-class (models/a1/, mujoco_menagerie's numbers).
    "a1": Robot(model="package://quad_drake/a1/a1.urdf", trunk="trunk",
                legs=_unitree_legs(), stance_height=0.28, knees="backward"),
    # Unitree Go1-class (models/go1/, mujoco_menagerie's numbers).
    "go1": Robot(model="package://quad_drake/go1/go1.urdf", trunk="trunk",
                 legs=_unitree_legs(), stance_height=0.30, knees="backward"),
}
