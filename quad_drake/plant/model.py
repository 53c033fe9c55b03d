"""The quadruped as a MultibodyPlant: the truth of every diagram.

The robot description is ``models/quadruped.urdf`` (installed as the package
``quad_drake.models``), resolved through its ``package.xml`` with Drake's
``PackageMap`` as ``package://quad_drake/quadruped.urdf``. Its parameters and
their provenance are listed in ``models/README.md``.

The orderings of legs, joints and forces are ``quad_drake.conventions``'.
"""

from dataclasses import dataclass
from importlib.resources import files

import numpy as np
from pydrake.geometry import (
    AddContactMaterial,
    Box,
    ProximityProperties,
    SceneGraph,
)
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.tree import JointActuatorIndex, PdControllerGains
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    MultibodyPlant,
    MultibodyPlantConfig,
)

from quad_drake.conventions import (
    GRAVITY, JOINT_NAMES, STANCE_HEIGHT, stance_joint_positions)

TRUNK_BODY = "trunk"
# The paper's ground friction coefficient (static = dynamic), the default.
GROUND_FRICTION = 0.6
GROUND_SIZE = 20.0  # m, side of the flat ground.
GROUND_THICKNESS = 1.0  # m.

PACKAGE_NAME = "quad_drake"
MODEL_URL = f"package://{PACKAGE_NAME}/quadruped.urdf"


def package_xml_path() -> str:
    """The installed ``package.xml`` of the robot description."""
    return str(files("quad_drake.models").joinpath("package.xml"))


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


def add_quadruped(builder, plant_config: MultibodyPlantConfig | None = None,
                  weld_trunk: bool = False,
                  ground_friction: float = GROUND_FRICTION,
                  joint_pd_gains=None, model_url=None) -> QuadrupedHandles:
    """Adds the quadruped, flat ground with friction, and the stance default.

    With ``weld_trunk`` the trunk is welded to the world at the stance pose
    (CoM at ``STANCE_HEIGHT``), a rig for single-leg tests; the feet then
    stand on the ground unless the joints move them off it. With
    ``joint_pd_gains`` (Kp N·m/rad, Kd N·m·s/rad) every actuator gets Drake's
    built-in PD, driven by the plant's desired-state input. ``model_url``
    (a package URL or file path) replaces the project's description with
    one of the same bodies and joints (e.g. other masses, in the tests).
    """
    plant_config = plant_config or MultibodyPlantConfig(
        time_step=1e-3, discrete_contact_approximation="sap",
        contact_model="point")
    plant, scene_graph = AddMultibodyPlant(plant_config, builder)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -GRAVITY])
    parser = Parser(plant)
    parser.package_map().AddPackageXml(package_xml_path())
    model_url = model_url or MODEL_URL
    (instance,) = (parser.AddModels(url=model_url) if "://" in str(model_url)
                   else parser.AddModels(str(model_url)))

    ground = ProximityProperties()
    AddContactMaterial(
        dissipation=20.0, point_stiffness=1.0e6,
        friction=CoulombFriction(ground_friction, ground_friction),
        properties=ground)
    # A thick box rather than a HalfSpace, which SceneGraph warns about
    # (no deformable contact); its top face is the plane z = 0.
    X_WG = RigidTransform([0.0, 0.0, -0.5 * GROUND_THICKNESS])
    ground_box = Box(GROUND_SIZE, GROUND_SIZE, GROUND_THICKNESS)
    plant.RegisterCollisionGeometry(
        plant.world_body(), X_WG, ground_box, "ground", ground)
    plant.RegisterVisualGeometry(
        plant.world_body(), X_WG, ground_box, "ground_visual",
        np.array([0.75, 0.75, 0.7, 1.0]))

    X_WB = RigidTransform([0.0, 0.0, STANCE_HEIGHT])
    trunk = plant.GetBodyByName(TRUNK_BODY, instance)
    if weld_trunk:
        plant.WeldFrames(plant.world_frame(), trunk.body_frame(), X_WB)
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
        plant.SetDefaultFloatingBaseBodyPose(trunk, X_WB)

    joints = [plant.GetJointByName(name, instance) for name in JOINT_NAMES]
    for joint, q0 in zip(joints, stance_joint_positions()):
        joint.set_default_angle(q0)
    return QuadrupedHandles(
        plant=plant, scene_graph=scene_graph, instance=instance,
        q_index=np.array([j.position_start() for j in joints]),
        v_index=np.array([j.velocity_start() for j in joints]),
        weld_trunk=weld_trunk)
