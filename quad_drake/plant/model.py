"""The quadruped as a MultibodyPlant: the truth of every diagram.

The robot is a ``RobotDescription`` (``quad_drake.robot``): its model file
(the shipped ones in ``models/``, installed as the package
``quad_drake.models`` and resolved through its ``package.xml`` with Drake's
``PackageMap``), its names, its joints' signs and its stance. The paper's
robot, ``package://quad_drake/quadruped.urdf``, is the default. Parameters
and their provenance: ``models/README.md``.

The orderings of legs, joints and forces are ``quad_drake.conventions``':
``QuadrupedHandles`` maps them onto the plant's.
"""

from dataclasses import dataclass, field

import numpy as np
from pydrake.geometry import (
    AddContactMaterial,
    Box,
    CollisionFilterDeclaration,
    ProximityProperties,
    SceneGraph,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.tree import JointActuatorIndex, PdControllerGains, SpatialInertia
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    MultibodyPlant,
    MultibodyPlantConfig,
)

from quad_drake.conventions import GRAVITY
from quad_drake.robot.config import Robot
from quad_drake.robot.description import RobotDescription, described
from quad_drake.robot.model_file import add_robot_model
from quad_drake.terrain import Flat, designed_attitude, stance_trunk_position

@dataclass
class Payload:
    """A load the robot carries that its belief knows nothing of
    (``payload: {mass: 6.0, p_BP: [0.0, 0.0, 0.05]}``): a point mass welded
    to the trunk (truth only)."""

    # Mass (kg); 0 is no payload.
    mass: float = 0.0
    # Where it sits in the trunk frame (m).
    p_BP: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        if not 0 <= self.mass < np.inf:
            raise ValueError(f"mass: must be a finite number >= 0, got {self.mass}")
        point = np.asarray(self.p_BP, dtype=float)
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise ValueError(f"p_BP: must be 3 finite numbers, got {self.p_BP}")
        return self


# The paper's ground friction coefficient (static = dynamic), the default.
GROUND_FRICTION = 0.6


def add_terrain(plant, terrain, friction=GROUND_FRICTION):
    """Registers ``terrain``'s boxes (``quad_drake.terrain``) with the
    world body, for contact (Coulomb ``friction``) and the recording: thick
    boxes rather than a HalfSpace, which SceneGraph warns about (no
    deformable contact)."""
    ground = ProximityProperties()
    AddContactMaterial(
        dissipation=20.0, point_stiffness=1.0e6,
        friction=CoulombFriction(friction, friction), properties=ground)
    for k, (R_WG, p_WG, size) in enumerate(terrain.boxes()):
        name = "ground" if k == 0 else f"ground_{k}"
        X_WG = RigidTransform(RotationMatrix(R_WG), p_WG)
        box = Box(*size)
        plant.RegisterCollisionGeometry(plant.world_body(), X_WG, box, name, ground)
        plant.RegisterVisualGeometry(plant.world_body(), X_WG, box, f"{name}_visual",
                                     np.array([0.75, 0.75, 0.7, 1.0]))


@dataclass
class QuadrupedHandles:
    """What a diagram needs to address the quadruped in the plant."""

    plant: MultibodyPlant
    scene_graph: SceneGraph
    # The robot's model instance.
    instance: object
    # Indices of the 12 leg joints in q and in v, leg-major joint order.
    q_index: np.ndarray
    v_index: np.ndarray
    # True if the trunk is welded to the world at the stance (test rig).
    weld_trunk: bool
    # The robot (truth: the simulated model's own description).
    description: RobotDescription
    # Each leg-major joint's index in the plant's actuation vector (12).
    actuator_index: np.ndarray

    @property
    def trunk(self):
        """The trunk body (its frame is B)."""
        return self.plant.GetBodyByName(self.description.trunk_body, self.instance)

    @property
    def root(self):
        """The body the plant floats: the trunk or a body welded to it at
        the trunk's frame (a pushed trunk's wrench enters through it)."""
        return self.plant.GetBodyByName(self.description.floating_body, self.instance)

    def actuation_map(self) -> np.ndarray | None:
        """The 12 × 12 matrix from leg-major canonical joint torques to the
        plant's actuation vector (the actuators' order, the model's joint
        signs), or None where it is the identity (the paper's robot)."""
        signs = self.description.joint_signs
        if np.array_equal(self.actuator_index, np.arange(12)) and np.all(signs == 1.0):
            return None
        D = np.zeros((12, 12))
        D[self.actuator_index, np.arange(12)] = signs
        return D


def add_quadruped(builder, plant_config: MultibodyPlantConfig | None = None,
                  weld_trunk: bool = False,
                  ground_friction: float = GROUND_FRICTION,
                  joint_pd_gains=None, robot: Robot | None = None,
                  payload: Payload | None = None, terrain=None,
                  trunk_attitude="level") -> QuadrupedHandles:
    """Adds the quadruped ``robot`` (default the paper's), the ``terrain``
    (``quad_drake.terrain``; default flat) with friction, and its stance on
    that terrain as the default state, the trunk designed ``trunk_attitude``
    (``quad_drake.trunk_attitude``: level, or parallel to the terrain).

    With ``weld_trunk`` the trunk is welded to the world at the stance pose
    (its frame's origin at the robot's stance height), a rig for single-leg
    tests; the feet then stand on the ground unless the joints move them
    off it. With ``joint_pd_gains`` (Kp N·m/rad, Kd N·m·s/rad) every
    actuator gets Drake's built-in PD, driven by the plant's desired-state
    input (in the model's joint signs). A ``payload`` of nonzero mass is a
    point mass welded to the trunk.
    """
    description = described(robot or Robot())
    plant_config = plant_config or MultibodyPlantConfig(
        time_step=1e-3, discrete_contact_approximation="sap",
        contact_model="point")
    plant, scene_graph = AddMultibodyPlant(plant_config, builder)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -GRAVITY])
    instance = add_robot_model(Parser(plant), description.robot)
    if description.robot.collision == "all":
        # The robot against the world only: its own links' meshes overlap
        # where the file draws them (a thigh in the trunk), which would
        # press its joints against their limits from the first step.
        bodies = [plant.get_body(index) for index in plant.GetBodyIndices(instance)]
        scene_graph.collision_filter_manager().Apply(CollisionFilterDeclaration().ExcludeWithin(
            plant.CollectRegisteredGeometries(bodies)))

    add_terrain(plant, terrain or Flat(), ground_friction)

    if payload is not None and payload.validate().mass > 0:
        # A point mass to the dynamics: a solid sphere of 1 mm radius.
        body = plant.AddRigidBody("payload", instance, SpatialInertia.SolidSphereWithMass(
            payload.mass, 1e-3))
        plant.WeldFrames(plant.GetBodyByName(description.trunk_body, instance).body_frame(),
                         body.body_frame(), RigidTransform(np.asarray(payload.p_BP, float)))

    # The floating root shares the trunk's frame (``describe`` checks it).
    terrain = terrain or Flat()
    R_WB = designed_attitude(terrain, trunk_attitude)
    X_WB = RigidTransform(RotationMatrix(R_WB), stance_trunk_position(
        terrain, description.stance_height, R_WB))
    root = plant.GetBodyByName(description.floating_body, instance)
    if weld_trunk:
        plant.WeldFrames(plant.world_frame(), root.body_frame(), X_WB)
    if joint_pd_gains is not None:
        # Drake's own joint PD in the plant (the benchmark's plant alone):
        # τ = Kp (q_d − q) + Kd (v_d − v) + actuation input.
        # (GetJointActuatorIndices lists none before Finalize: every
        # actuator of the plant is the robot's.)
        for k in range(plant.num_actuators()):
            plant.get_mutable_joint_actuator(JointActuatorIndex(k)).set_controller_gains(
                PdControllerGains(p=joint_pd_gains[0], d=joint_pd_gains[1]))
    plant.Finalize()
    if not weld_trunk:
        plant.SetDefaultFloatingBaseBodyPose(root, X_WB)

    joints = [plant.GetJointByName(name, instance) for name in description.joint_names]
    for joint, q0 in zip(joints, description.to_model(
            description.stance_joint_positions(terrain, trunk_attitude))):
        joint.set_default_angle(q0)
    actuator_start = {plant.get_joint_actuator(k).name(): plant.get_joint_actuator(k).input_start()
                      for k in plant.GetJointActuatorIndices(instance)}
    return QuadrupedHandles(
        plant=plant, scene_graph=scene_graph, instance=instance,
        q_index=np.array([j.position_start() for j in joints]),
        v_index=np.array([j.velocity_start() for j in joints]),
        weld_trunk=weld_trunk, description=description,
        actuator_index=np.array([actuator_start[n] for n in description.actuator_names]))
