"""A quadruped of the paper's leg class, read from its model file.

``describe(robot)`` parses the model into a ``MultibodyPlant`` of its own
(never the simulation's) and reads, at q = 0 with the trunk at the
identity, everything the project needs of the robot: the truth's plant and
the belief's nominal model both start from the ``RobotDescription`` it
returns.

The leg class (docs/design.md, "Robots"): per leg three revolute joints,
ab/ad about the trunk's x axis, then hip pitch and knee about its y axis
(each up to sign), the foot a sphere on the last link. With the hip frame
H trunk-aligned at the ab/ad joint, the foot centre is

    p_HF = R_x(q1) [p1 + R_y(q2) (p2 + R_y(q3) p3)]

in the *canonical* joint angles q_k = sign_k q_k(model), p_k the offsets
(m, trunk frame, q = 0) from the ab/ad joint to the pitch joint, to the
knee, to the foot centre. R_y leaves the lateral components alone, so with
p1 = (0, s w, 0), p2 = (0, 0, -L2), p3 = (0, 0, -L3) up to lateral parts
the foot is A(q) θ with θ = (w, L2, L3) and s the leg's side
(``quad_drake.control.kinematics``): w is the leg's total lateral offset.
A forward or vertical offset outside θ (a knee ahead of its thigh's axis)
is refused with the joint it belongs to.

The gravity torque of a leg is that of its links' mass-weighted offsets:
Σ_k m_k p_Ck = R_x(q1) [w1 + R_y(q2) (w2 + R_y(q3) w3)] with
w_j = (Σ_{k>j} m_k) p_j + m_j c_j, c_j link j's CoM from its joint, so
τ_g = J(q; w)ᵀ m g with ``quad_drake.leg_chain.leg_kinematics``.
"""

from dataclasses import dataclass, replace

import numpy as np
from pydrake.geometry import Sphere
from pydrake.multibody.parsing import PackageMap, Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import JacobianWrtVariable, JointActuatorIndex
from pydrake.systems.framework import DiagramBuilder

from quad_drake.conventions import (KNEE_DIRECTIONS, LEG_NAMES, LEG_SIDES, NUM_LEGS,
                                    stance_feet_H, stance_joint_positions)
from quad_drake.leg_chain import inverse_kinematics, knee_phase
from quad_drake.robot.config import Robot
from quad_drake.robot.model_file import add_robot_model, configure_packages, standing_pose
from quad_drake.terrain import stance_heights

# Offsets outside θ below this are taken as zero (m): a model file's
# printed decimals, not a design.
_OFFSET_TOLERANCE = 1e-9
# An axis is the canonical one if its direction cosine is within this of ±1.
_AXIS_TOLERANCE = 1e-9
_CANONICAL_AXES = (("x", 0), ("y", 1), ("y", 1))
_JOINT_ROLES = ("ab/ad", "hip pitch", "knee")
# Each leg's bend (FL, FR, RL, RR): +1 the knee behind the hip-foot line.
_KNEE_DIRECTIONS = {"backward": np.ones(NUM_LEGS), "outward": KNEE_DIRECTIONS,
                    "inward": -KNEE_DIRECTIONS, "forward": -np.ones(NUM_LEGS)}


@dataclass(frozen=True)
class RobotDescription:
    """What the project knows of a robot from its model file. Leg-major,
    legs in ``LEG_NAMES`` order, joints (ab/ad, hip pitch, knee); every
    vector in the trunk frame B at q = 0; joint quantities in the canonical
    angles (module docstring)."""

    # The resolved scenario field it was read from.
    robot: Robot
    # The body whose frame is B, and the root of its welded group (the one
    # the plant floats).
    trunk_body: str
    floating_body: str
    # The model's joint, actuator and foot-frame names, leg-major (12, 12, 4).
    joint_names: tuple
    actuator_names: tuple
    foot_frames: tuple
    # The body carrying each foot sphere and the sphere's centre in it (4, 3) (m).
    foot_bodies: tuple
    p_foot_in_body: np.ndarray
    # The bodies of every leg's links (4, 3) and the welded groups lumped into them.
    link_bodies: tuple
    # +1 where the model's joint axis is the canonical one, -1 where it is
    # negated (12): q = sign q_model, τ = sign τ_model.
    joint_signs: np.ndarray
    # Each ab/ad joint's position in B (4, 3) (m): the hip frames' origins.
    p_BH: np.ndarray
    # (4, 4, 3) per leg: p0 = 0 (H is at the ab/ad joint), p1, p2, p3 (m).
    offsets: np.ndarray
    # θ = (w, L2, L3) per leg (4, 3) (m) and each leg's side s (4,).
    theta: np.ndarray
    sides: np.ndarray
    # Link masses (4, 3) (kg), CoMs from their joints c_k (4, 3, 3) (m),
    # rotational inertias about the CoMs in B (4, 3, 3, 3) (kg·m²), each
    # with the bodies welded to the link.
    link_masses: np.ndarray
    link_coms: np.ndarray
    link_inertias: np.ndarray
    # The trunk's welded group: mass (kg), CoM in B (m), inertia about it (kg·m²).
    trunk_mass: float
    trunk_com_B: np.ndarray
    trunk_inertia_B: np.ndarray
    # Foot sphere radii (4,) (m).
    foot_radii: np.ndarray
    # Actuator effort limits (N·m), joint velocity limits (rad/s), position
    # limits (rad, canonical; ±inf where the model has none), each (12,).
    effort_limits: np.ndarray
    velocity_limits: np.ndarray
    position_lower: np.ndarray
    position_upper: np.ndarray
    # The truth's actuator physics (12): reflected rotor inertia ρ²I_r
    # (kg·m²) and viscous joint damping (N·m·s/rad).
    reflected_inertias: np.ndarray
    joint_damping: np.ndarray
    # The trunk's height in the stance (m) and each leg's knee bend (+1
    # behind the hip-foot line, -1 ahead) (4,).
    stance_height: float
    knee_directions: np.ndarray
    # Each leg's lightest task-space inertia at the stance (4,) (kg): the
    # smallest eigenvalue of (J M⁻¹ Jᵀ)⁻¹ for the foot centre with the trunk
    # held, M the leg's joint-space inertia (with its reflected rotor
    # inertia); and the smallest eigenvalue of M (4,) (kg·m²). The fastest
    # mode a task-space damping K_x (a joint damping K_d) acts on decays at
    # K_x (K_d) over these.
    leg_task_masses: np.ndarray
    leg_joint_inertias: np.ndarray

    def __post_init__(self):
        # Shared by every system of a process (``described``): read-only.
        for value in vars(self).values():
            if isinstance(value, np.ndarray):
                value.setflags(write=False)

    @property
    def total_mass(self) -> float:
        """Whole-robot mass (kg)."""
        return self.trunk_mass + float(self.link_masses.sum())

    def stance_joint_positions(self, terrain=None, trunk_attitude="level") -> np.ndarray:
        """Canonical joint angles (rad, 12) of the stance
        (``conventions.stance_joint_positions``: each foot below its hip's
        lateral offset, a foot radius above flat ground, the level trunk at
        ``stance_height``, the knees bent by ``knee_directions``); on
        ``terrain`` (``quad_drake.terrain``), each foot resting on it, the
        trunk at ``stance_height`` above the ground at the world origin,
        level or (``trunk_attitude`` "terrain") parallel to it
        (``terrain.stance_heights``)."""
        height = self.stance_height if terrain is None else stance_heights(
            terrain, self.p_BH, self.theta[:, 0], self.sides, self.foot_radii,
            self.stance_height, trunk_attitude)
        try:
            return _stance(self.theta, self.offsets, self.foot_radii, height,
                           self.knee_directions, self.p_BH[:, 2])
        except ValueError as e:
            raise ValueError(f"robot.{e}") from None

    def to_model(self, q) -> np.ndarray:
        """Canonical joint quantities (12,) as the model's (q, v or τ): each
        times its joint's sign (its own inverse)."""
        return self.joint_signs * np.asarray(q, dtype=float)

    def leg_lengths(self) -> np.ndarray:
        """Each leg's thigh and calf lengths (4, 2) (m): the pitch joint to
        the knee, the knee to the foot centre, in the leg's plane (L2, L3
        of the paper's θ)."""
        return _leg_lengths(self.offsets)

    @property
    def gravity_offsets(self) -> np.ndarray:
        """(4, 4, 3) mass-weighted offsets (kg·m): 0, w1, w2, w3 (module
        docstring), for ``leg_chain.leg_kinematics``."""
        m, c, p = self.link_masses, self.link_coms, self.offsets[:, 1:]
        outboard = np.cumsum(m[:, ::-1], axis=1)[:, ::-1]  # Σ_{k≥j} m_k
        beyond = np.concatenate([outboard[:, 1:], np.zeros((NUM_LEGS, 1))], axis=1)
        w = beyond[:, :, None] * p + m[:, :, None] * c
        return np.concatenate([np.zeros((NUM_LEGS, 1, 3)), w], axis=1)


_DESCRIPTIONS = {}
# The description's numbers are the model file's decimals: the arithmetic
# of reading them (frame compositions, inertia shifts) leaves noise below
# this many significant digits, rounded away so that a file's 0.2 is 0.2.
_SIGNIFICANT_DIGITS = 14


def _decimals(values) -> np.ndarray:
    """``values`` (one quantity: a vector, a matrix) rounded to
    ``_SIGNIFICANT_DIGITS`` significant digits of its largest entry."""
    values = np.asarray(values, dtype=float)
    scale = np.max(np.abs(values))
    if scale == 0.0:
        return values
    return np.round(values, _SIGNIFICANT_DIGITS - 1 - int(np.floor(np.log10(scale)))) + 0.0


def described(robot: Robot) -> RobotDescription:
    """``describe(robot)``, read once per process for equal fields (a
    description is immutable)."""
    key = repr(robot.resolved())
    if key not in _DESCRIPTIONS:
        _DESCRIPTIONS[key] = describe(robot)
    return _DESCRIPTIONS[key]


def _leg_lengths(offsets) -> np.ndarray:
    """|p2|, |p3| (n, 2) (m) of the offsets (n, 4, 3): in the leg's
    plane (x, z), where the pitch and knee joints turn them."""
    return np.hypot(offsets[:, 2:, 0], offsets[:, 2:, 2])


def _theta(offsets, sides) -> np.ndarray:
    """θ per leg (4, 3) = (w, L2, L3), or (4, 6) = (w, p1z, p2x, L2, p3x,
    L3) (``conventions.THETA_COLUMNS``) where some p1z, p2x or p3x
    is not zero, of the offsets (4, 4, 3) (p1x moved into H): w = s Σ p_ky,
    L2 = −p2z, L3 = −p3z."""
    w = sides * offsets[:, 1:, 1].sum(axis=1)
    full = np.column_stack([w, offsets[:, 1, 2], offsets[:, 2, 0], -offsets[:, 2, 2],
                            offsets[:, 3, 0], -offsets[:, 3, 2]])
    widened = np.abs(full[:, [1, 2, 4]]).max() > _OFFSET_TOLERANCE
    return full if widened else full[:, [0, 3, 5]]


def _stance(theta, offsets, foot_radii, stance_height, knees, hip_heights) -> np.ndarray:
    """The stance's joint angles (12): each foot centre below its hip's
    lateral offset a radius above flat ground, the level trunk at
    ``stance_height`` (``conventions.stance_joint_positions`` for the
    paper's θ; the leg chain's inverse kinematics for a widened one)."""
    if theta.shape[1] == 3:
        return stance_joint_positions(theta, foot_radii, stance_height, knees, hip_heights)
    feet = stance_feet_H(theta[:, 0], foot_radii, stance_height, hip_heights)
    reach = np.linalg.norm(feet[:, ::2] - offsets[:, 1, ::2], axis=1)
    longest = _leg_lengths(offsets).sum(axis=1)
    if np.any(reach > longest):
        raise ValueError(f"stance_height: {stance_height} m is out of the legs' reach "
                         f"(the feet {np.round(reach, 4).tolist()} m from the pitch joints, "
                         f"legs {np.round(longest, 4).tolist()} m long)")
    return inverse_kinematics(feet, offsets[:, 1:], knees).ravel()


def _srdf_knees(plant, robot, signs, offsets) -> str:
    """The ``knees`` bend of the SRDF's standing pose: each knee on the side
    of the line from its pitch joint to its foot that the pose puts it,
    behind (+1) where the canonical knee angle is below φ, p3's angle from
    p2 in the leg's plane (0 for the paper's θ)."""
    package_map = PackageMap()
    configure_packages(package_map, robot)
    pose = standing_pose(package_map, robot.srdf)
    phi = knee_phase(offsets[:, 2, ::2], offsets[:, 3, ::2])
    bends = np.empty(NUM_LEGS)
    for leg_index, leg in enumerate(LEG_NAMES):
        knee = robot.legs[leg][2]
        if knee not in pose:
            raise ValueError(f"robot.srdf: its standing pose does not set {knee}")
        q3 = signs[leg_index, 2] * pose[knee]
        bends[leg_index] = 1.0 if q3 < phi[leg_index] else -1.0
    for name, directions in _KNEE_DIRECTIONS.items():
        if np.array_equal(directions, bends):
            return name
    raise ValueError(f"robot.srdf: its standing pose bends the knees {bends.tolist()} "
                     f"(+1 behind; FL, FR, RL, RR), which no robot.knees names")


def _model_error(leg, message):
    return ValueError(f"robot.legs.{leg}: {message}")


def describe(robot: Robot) -> RobotDescription:
    """The description of ``robot`` (a ``Robot``, resolved here); a
    ValueError of one line naming the field, leg and joint if the model
    does not fit the leg class."""
    robot = robot.resolved()
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    add_robot_model(Parser(plant), robot)
    if not plant.HasBodyNamed(robot.trunk):
        raise ValueError(f"robot.trunk: no body {robot.trunk!r} in {robot.model}")
    plant.Finalize()
    context = plant.CreateDefaultContext()
    trunk = plant.GetBodyByName(robot.trunk)
    trunk_group = plant.GetBodiesWeldedTo(trunk)
    floating = [b for b in trunk_group if b.is_floating_base_body()]
    if not floating:
        raise ValueError(f"robot.trunk: {robot.trunk} is not free to move (welded to the "
                         f"world or jointed to another body)")
    X_RootB = plant.CalcRelativeTransform(context, floating[0].body_frame(), trunk.body_frame())
    if not X_RootB.IsNearlyIdentity(_OFFSET_TOLERANCE):
        raise ValueError(f"robot.trunk: {floating[0].name()}, the root {robot.trunk} is welded "
                         f"to, must share its frame (the plant floats the root)")
    joints = _leg_joints(plant, robot)
    for joint in (j for leg in joints for j in leg):
        joint.set_angle(context, 0.0)
    B = trunk.body_frame()

    def in_B(frame, point=np.zeros(3)):
        return plant.CalcPointsPositions(context, frame, point, B)[:, 0]

    signs = np.empty((NUM_LEGS, 3))
    origins = np.empty((NUM_LEGS, 3, 3))
    for leg_index, (leg, leg_joints) in enumerate(zip(LEG_NAMES, joints)):
        for k, (joint, (axis_name, axis_index), role) in enumerate(
                zip(leg_joints, _CANONICAL_AXES, _JOINT_ROLES)):
            R_BF = plant.CalcRelativeTransform(context, B, joint.frame_on_parent()).rotation()
            axis_B = R_BF.multiply(joint.revolute_axis())
            if abs(abs(axis_B[axis_index]) - 1.0) > _AXIS_TOLERANCE:
                raise _model_error(leg, f"{joint.name()} ({role}) turns about "
                                        f"{np.round(axis_B, 6).tolist()} in the trunk frame, "
                                        f"not ±{axis_name}")
            signs[leg_index, k] = np.sign(axis_B[axis_index])
            origins[leg_index, k] = in_B(joint.frame_on_child())
    feet = [_foot(plant, scene_graph, robot, leg, leg_joints[2])
            for leg, leg_joints in zip(LEG_NAMES, joints)]
    p_BF = np.array([in_B(plant.GetBodyByName(body).body_frame(), p_BodyF)
                     for body, p_BodyF, _ in feet])

    offsets = np.zeros((NUM_LEGS, 4, 3))
    offsets[:, 1] = origins[:, 1] - origins[:, 0]
    offsets[:, 2] = origins[:, 2] - origins[:, 1]
    offsets[:, 3] = p_BF - origins[:, 2]
    offsets = np.array([_decimals(leg) for leg in offsets])
    # The pitch joint's forward offset p1x lies along the ab/ad axis, which
    # R_x(q1) leaves alone: H's origin moves to it (still on the axis), and
    # p1 keeps its lateral and vertical parts.
    p1x = offsets[:, 1, 0].copy()
    offsets[:, 1, 0] = 0.0
    p_BH = origins[:, 0] + p1x[:, None] * [1.0, 0.0, 0.0]
    sides = LEG_SIDES.astype(float)
    theta = _theta(offsets, sides)
    for leg_index, leg in enumerate(LEG_NAMES):
        lengths = -offsets[leg_index, 2:, 2]
        if not np.all(lengths > 0):
            raise _model_error(leg, f"at q = 0 its thigh and calf must hang below their joints "
                                    f"(−p2z, −p3z > 0), got p2 = "
                                    f"{np.round(offsets[leg_index, 2], 6).tolist()}, p3 = "
                                    f"{np.round(offsets[leg_index, 3], 6).tolist()}")

    link_bodies = tuple(tuple(j.child_body().name() for j in leg_joints) for leg_joints in joints)
    masses, coms, inertias = (np.empty((NUM_LEGS, 3)), np.empty((NUM_LEGS, 3, 3)),
                              np.empty((NUM_LEGS, 3, 3, 3)))
    for leg_index, leg_joints in enumerate(joints):
        for k, joint in enumerate(leg_joints):
            masses[leg_index, k], coms[leg_index, k], inertias[leg_index, k] = _lumped(
                plant, context, B, joint.child_body(), joint.frame_on_child())
    # The ab/ad link's CoM from H, which sits p1x ahead of its joint.
    coms[:, 0, 0] -= p1x
    trunk_mass, trunk_com, trunk_inertia = _lumped(plant, context, B, trunk, B)

    actuators = _actuators(plant, robot, joints)
    flat_joints = [j for leg in joints for j in leg]
    flat_signs = signs.ravel()
    lower = np.array([j.position_lower_limits()[0] for j in flat_joints])
    upper = np.array([j.position_upper_limits()[0] for j in flat_joints])
    position_lower = np.where(flat_signs > 0, lower, -upper)
    position_upper = np.where(flat_signs > 0, upper, -lower)
    foot_radii = np.array([radius for _, _, radius in feet])
    if robot.knees is None:
        robot = replace(robot, knees=_srdf_knees(plant, robot, signs, offsets))
    knee_directions = _KNEE_DIRECTIONS[robot.knees]
    stance_height = robot.stance_height
    if stance_height is None:
        thigh, calf = _leg_lengths(offsets).T
        stance_height = float(np.max(foot_radii - offsets[:, 1, 2] + np.hypot(thigh, calf)))
    try:
        q_stance = _stance(theta, offsets, foot_radii, stance_height, knee_directions,
                           p_BH[:, 2]).reshape(NUM_LEGS, 3)
    except ValueError as e:
        raise ValueError(f"robot.{e}") from None
    outside = (q_stance.ravel() < position_lower) | (q_stance.ravel() > position_upper)
    if outside.any():
        i = int(np.flatnonzero(outside)[0])
        raise ValueError(
            f"robot.knees: {robot.knees} puts {flat_joints[i].name()} at "
            f"{flat_signs[i] * q_stance.ravel()[i]:+.3f} rad in the stance, outside its limits "
            f"[{lower[i]:+.3f}, {upper[i]:+.3f}] rad (the model's own sign): choose the bend "
            f"its knees are built for")
    leg_task_masses, leg_joint_inertias = _leg_inertias(plant, context, B, joints, signs,
                                                        q_stance, feet)
    return RobotDescription(
        robot=robot, trunk_body=trunk.name(), floating_body=floating[0].name(),
        joint_names=tuple(j.name() for j in flat_joints),
        actuator_names=tuple(a.name() for a in actuators),
        foot_frames=tuple(robot.legs[leg][3] for leg in LEG_NAMES),
        foot_bodies=tuple(body for body, _, _ in feet),
        p_foot_in_body=np.array([centre for _, centre, _ in feet]),
        link_bodies=link_bodies, joint_signs=flat_signs, p_BH=p_BH,
        offsets=offsets, theta=theta, sides=sides,
        link_masses=masses, link_coms=coms, link_inertias=inertias,
        trunk_mass=trunk_mass, trunk_com_B=trunk_com, trunk_inertia_B=trunk_inertia,
        foot_radii=foot_radii,
        effort_limits=np.array([a.effort_limit() for a in actuators]),
        velocity_limits=np.array([j.velocity_upper_limits()[0] for j in flat_joints]),
        position_lower=position_lower, position_upper=position_upper,
        reflected_inertias=np.array([a.default_reflected_inertia() for a in actuators]),
        joint_damping=np.array([j.default_damping() for j in flat_joints]),
        stance_height=float(stance_height), knee_directions=knee_directions,
        leg_task_masses=_decimals(leg_task_masses),
        leg_joint_inertias=_decimals(leg_joint_inertias))


def _leg_inertias(plant, context, B, joints, signs, q_stance, feet):
    """``RobotDescription.leg_task_masses`` (4,) (kg) and
    ``leg_joint_inertias`` (4,) (kg·m²) from the model's plant."""
    for leg, leg_joints in enumerate(joints):
        for joint, sign, angle in zip(leg_joints, signs[leg], q_stance[leg]):
            joint.set_angle(context, sign * angle)
    M = plant.CalcMassMatrix(context)
    masses, inertias = np.empty(NUM_LEGS), np.empty(NUM_LEGS)
    for leg, (leg_joints, (body, centre, _)) in enumerate(zip(joints, feet)):
        columns = [joint.velocity_start() for joint in leg_joints]
        J = plant.CalcJacobianTranslationalVelocity(
            context, JacobianWrtVariable.kV, plant.GetBodyByName(body).body_frame(),
            np.asarray(centre, dtype=float), B, B)[:, columns]
        M_leg = M[np.ix_(columns, columns)]
        masses[leg] = 1.0 / np.linalg.eigvalsh(J @ np.linalg.solve(M_leg, J.T)).max()
        inertias[leg] = np.linalg.eigvalsh(M_leg).min()
    return masses, inertias


def _leg_joints(plant, robot):
    """Per leg its three joints, checked: revolute, each the child of the
    one before (or of the trunk's welded group)."""
    trunk_group = {b.index() for b in plant.GetBodiesWeldedTo(plant.GetBodyByName(robot.trunk))}
    legs = []
    for leg in LEG_NAMES:
        parent_group, leg_joints = trunk_group, []
        for name, role in zip(robot.legs[leg][:3], _JOINT_ROLES):
            if not plant.HasJointNamed(name):
                raise _model_error(leg, f"no joint {name!r} ({role}) in {robot.model}")
            joint = plant.GetJointByName(name)
            if joint.type_name() != "revolute":
                raise _model_error(leg, f"{name} ({role}) is a {joint.type_name()} joint, "
                                        f"not revolute")
            if joint.parent_body().index() not in parent_group:
                raise _model_error(leg, f"{name} ({role}) does not follow "
                                        f"{leg_joints[-1].name() if leg_joints else robot.trunk}"
                                        f" (its parent is {joint.parent_body().name()})")
            leg_joints.append(joint)
            parent_group = {b.index() for b in plant.GetBodiesWeldedTo(joint.child_body())}
        legs.append(leg_joints)
    return legs


def _foot(plant, scene_graph, robot, leg, knee):
    """(body, centre in the body frame, radius) of the foot sphere on the
    knee's child or a body welded to it, the nearest to the named foot."""
    name = robot.legs[leg][3]
    if not plant.HasFrameNamed(name):
        raise _model_error(leg, f"no foot body or frame {name!r} in {robot.model}")
    frame = plant.GetFrameByName(name)
    group = plant.GetBodiesWeldedTo(knee.child_body())
    if frame.body().index() not in {b.index() for b in group}:
        raise _model_error(leg, f"the foot {name} is not on {knee.child_body().name()}, "
                                f"the child of {knee.name()}, or a body welded to it")
    inspector = scene_graph.model_inspector()
    context = plant.CreateDefaultContext()
    spheres = []
    for body in group:
        for geometry in plant.GetCollisionGeometriesForBody(body):
            shape = inspector.GetShape(geometry)
            if isinstance(shape, Sphere):
                centre = inspector.GetPoseInFrame(geometry).translation()
                distance = np.linalg.norm(plant.CalcPointsPositions(
                    context, body.body_frame(), centre, frame)[:, 0])
                spheres.append((distance, body.name(), centre, shape.radius()))
    if not spheres:
        raise _model_error(leg, f"no sphere collision geometry on {knee.child_body().name()} "
                                f"or the bodies welded to it: the foot must be a sphere")
    _, body, centre, radius = min(spheres, key=lambda s: s[0])
    return body, centre, radius


def _lumped(plant, context, B, body, frame):
    """Mass (kg), CoM from ``frame``'s origin expressed in B (m), and
    rotational inertia about the CoM in B (kg·m²) of ``body`` and the
    bodies welded to it, to the model's decimals."""
    group = [b.index() for b in plant.GetBodiesWeldedTo(body)]
    M_BFo_B = plant.CalcSpatialInertia(context, B, group)
    mass = M_BFo_B.get_mass()
    p_BFo = plant.CalcRelativeTransform(context, B, frame).translation()
    com = M_BFo_B.get_com() - p_BFo
    inertia = M_BFo_B.Shift(M_BFo_B.get_com()).CalcRotationalInertia().CopyToFullMatrix3()
    return float(_decimals(mass)), _decimals(com), _decimals(inertia)


def _actuators(plant, robot, joints):
    """Each joint's actuator, leg-major, whatever the model's declaration order."""
    by_joint = {}
    for k in plant.GetJointActuatorIndices():
        actuator = plant.get_joint_actuator(JointActuatorIndex(int(k)))
        by_joint[actuator.joint().index()] = actuator
    actuators = []
    for leg, leg_joints in zip(LEG_NAMES, joints):
        for joint in leg_joints:
            if joint.index() not in by_joint:
                raise _model_error(leg, f"{joint.name()} has no actuator (a URDF declares one "
                                        f"with a <transmission>)")
            actuators.append(by_joint[joint.index()])
    return actuators
