"""The scenario's ``robot``: which model file, and how its names map onto
this project's legs, joints and trunk.

A shipped robot is named by ``model`` alone (``paper``, ``a1``, ``go1``);
any other model is a URDF (or SDFormat) file path or package URL, with its
trunk, legs and stance given here. ``Robot.resolved()`` fills every unset
field from the shipped robot's entry, or from the documented defaults.
"""

from dataclasses import dataclass, replace

from quad_drake.conventions import LEG_NAMES

KNEE_BENDS = ("backward", "outward", "inward", "forward")
# robot.collision: which of a model's collision geometry the plant keeps
# (quad_drake.robot.model_file).
COLLISION_POLICIES = ("feet", "all")


@dataclass
class Robot:
    """A quadruped of this project's leg class (docs/design.md, "Robots")."""

    # A shipped robot by name (paper, a1, go1), a published one (erd_a1,
    # erd_go1, erd_go2, erd_b1, erd_laikago, erd_solo12, erd_anymal_b,
    # erd_anymal_c, erd_hyq: example-robot-data's, by name
    # or by its package URL), or a model's file path or package URL
    # (package://quad_drake/... for the shipped files).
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
    # (the paper robot's); inward: the front knees behind, the rear ahead
    # (as ANYmal, HyQ and Solo-12 stand); forward: every knee ahead. Unset
    # with ``srdf``: as its standing pose bends them.
    knees: str | None = None
    # An SRDF (path or package URL) whose group_state "standing" (else its
    # first) gives the knees' bend where ``knees`` is unset.
    srdf: str | None = None
    # Packages the model's package:// URLs name: {name: folder}, beside the
    # shipped models, ROS_PACKAGE_PATH and installed robot data
    # (example-robot-data).
    packages: dict[str, str] | None = None
    # The collision geometry the plant keeps: feet (the default: the spheres
    # of each foot's links, the only contact the project models) or all (the
    # rest too, meshes Drake cannot read converted; the feet spheres either
    # way; quad_drake/robot/model_file.py).
    collision: str | None = None
    # A foot sphere's radius (m) for a foot link without a sphere (a
    # published foot may be a mesh): at the foot link's origin.
    foot_radius: float | None = None
    # Actuator effort limits (N·m, 12, leg-major: ab/ad, hip pitch, knee) in
    # place of the file's (a placeholder, or a joint without one).
    effort_limits: list[float] | None = None

    def resolved(self) -> "Robot":
        """This robot with the shipped entry's (or the defaults') values in
        every unset field but ``stance_height``, which a description
        computes; ValueError naming the first unusable field."""
        base = SHIPPED.get(self.model) or PUBLISHED.get(self.model) or next(
            (entry for entry in PUBLISHED.values() if entry.model == self.model), None)
        robot = self if base is None else replace(
            base, **{name: value for name, value in vars(self).items()
                     if value is not None and name != "model"})
        if robot.trunk is None:
            robot = replace(robot, trunk="trunk")
        if robot.knees is None and robot.srdf is None:
            robot = replace(robot, knees="backward")
        if robot.collision is None:
            robot = replace(robot, collision="feet")
        if robot.collision not in COLLISION_POLICIES:
            raise ValueError(f"robot.collision: must be one of {', '.join(COLLISION_POLICIES)}, "
                             f"got {robot.collision!r}")
        if robot.foot_radius is not None and not 0 < robot.foot_radius < float("inf"):
            raise ValueError(f"robot.foot_radius: must be a finite number > 0, "
                             f"got {robot.foot_radius}")
        if robot.effort_limits is not None and (
                len(robot.effort_limits) != 12
                or not all(0 < e < float("inf") for e in robot.effort_limits)):
            raise ValueError(f"robot.effort_limits: must be 12 finite numbers > 0 (N·m, "
                             f"leg-major), got {robot.effort_limits}")
        if robot.knees not in KNEE_BENDS and not (robot.knees is None and robot.srdf):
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


def _anybotics_legs():
    return {leg: [f"{hip}_HAA", f"{hip}_HFE", f"{hip}_KFE", f"{hip}_FOOT"]
            for leg, hip in zip(LEG_NAMES, ("LF", "RF", "LH", "RH"))}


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


# The quadrupeds of example-robot-data (``pip install quad_drake[robots]``)
# read from their makers' published files as the package installs them
# (quad_drake/robot/model_file.py): robot.model "erd_<name>", or the
# file's package URL alone. Names, trunks and feet are the files', knees
# as their SRDFs' standing poses bend them (Laikago ships none: backward);
# Go2's feet are meshes, given the sphere of mujoco_menagerie's go2 (0.022 m).
_ERD = "package://example-robot-data/robots/"
PUBLISHED = {
    "erd_a1": Robot(model=_ERD + "a1_description/urdf/a1.urdf", trunk="trunk",
                    legs=_unitree_legs(), srdf=_ERD + "a1_description/srdf/a1.srdf"),
    "erd_go1": Robot(model=_ERD + "go1_description/urdf/go1.urdf", trunk="trunk",
                     legs=_unitree_legs(), srdf=_ERD + "go1_description/srdf/go1.srdf"),
    "erd_go2": Robot(model=_ERD + "go2_description/urdf/go2.urdf", trunk="base",
                     legs=_unitree_legs(), srdf=_ERD + "go2_description/srdf/go2.srdf",
                     foot_radius=0.022),
    "erd_b1": Robot(model=_ERD + "b1_description/urdf/b1.urdf", trunk="trunk",
                    legs=_unitree_legs(), srdf=_ERD + "b1_description/srdf/b1.srdf"),
    "erd_laikago": Robot(model=_ERD + "laikago_description/urdf/laikago.urdf",
                         trunk="trunk", legs=_unitree_legs(), knees="backward"),
    # Solo-12: hind legs H*, its feet meshes (a 0.016 m wheel about the
    # foot frame), its limits
    # placeholders (1000 N·m): the actuator's 2.7 N·m peak (Grimminger et
    # al., IEEE RA-L 2020).
    "erd_solo12": Robot(
        model=_ERD + "solo_description/robots/solo12.urdf", trunk="base_link",
        legs={leg: [f"{hip}_HAA", f"{hip}_HFE", f"{hip}_KFE", f"{hip}_FOOT"]
              for leg, hip in zip(LEG_NAMES, ("FL", "FR", "HL", "HR"))},
        srdf=_ERD + "solo_description/srdf/solo.srdf", foot_radius=0.016,
        effort_limits=[2.7] * 12),
    # ANYbotics' ANYmal B and C, IIT's HyQ: legs of the widened class (the
    # pitch joint ahead of or below the ab/ad axis, the foot ahead of or
    # behind the knee).
    "erd_anymal_b": Robot(model=_ERD + "anymal_b_simple_description/robots/anymal.urdf",
                          trunk="base", legs=_anybotics_legs(),
                          srdf=_ERD + "anymal_b_simple_description/srdf/anymal.srdf"),
    "erd_anymal_c": Robot(model=_ERD + "anymal_c_simple_description/urdf/anymal.urdf",
                          trunk="base", legs=_anybotics_legs(),
                          srdf=_ERD + "anymal_c_simple_description/srdf/anymal.srdf"),
    "erd_hyq": Robot(
        model=_ERD + "hyq_description/robots/hyq_no_sensors.urdf", trunk="base_link",
        legs={leg: [f"{hip}_haa_joint", f"{hip}_hfe_joint", f"{hip}_kfe_joint", f"{hip}_foot"]
              for leg, hip in zip(LEG_NAMES, ("lf", "rf", "lh", "rh"))},
        srdf=_ERD + "hyq_description/srdf/hyq.srdf"),
}
