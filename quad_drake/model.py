"""The quadruped as a MultibodyPlant: the truth of every diagram.

The robot description is ``models/quadruped.urdf`` (installed as the package
``quad_drake.models``), resolved through its ``package.xml`` with Drake's
``PackageMap`` as ``package://quad_drake/quadruped.urdf``. Its parameters and
their provenance are listed in ``models/README.md``.

Ordering conventions used everywhere in quad_drake:

* legs: ``LEG_NAMES`` = front-left, front-right, rear-left, rear-right;
* joints within a leg: hip ab/adduction (about the trunk x axis), hip pitch,
  knee (both about the leg's y axis);
* a 12-vector of joint quantities is leg-major (``FL_hip_abad, FL_hip_pitch,
  FL_knee, FR_hip_abad, ...``), which is also the plant's actuator order;
* a 12-vector of foot forces is leg-major ``[f_o, f_t, f_n]`` per foot
  (DESIGN.md §4), on flat ground ``[f_x, f_y, f_z]`` in the world frame.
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
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    MultibodyPlant,
    MultibodyPlantConfig,
)

LEG_NAMES = ("FL", "FR", "RL", "RR")
JOINT_SUFFIXES = ("hip_abad", "hip_pitch", "knee")
JOINT_NAMES = tuple(f"{leg}_{j}" for leg in LEG_NAMES for j in JOINT_SUFFIXES)
NUM_LEGS = 4
NUM_JOINTS = 12

# +1 for left legs (link 1 points along +y), -1 for right legs.
LEG_SIDES = np.array([1.0, -1.0, 1.0, -1.0])
# Stance bend of each leg: front knees point backward (+1), rear knees
# forward (-1), so that the legs' masses balance about the trunk CoM and the
# whole robot's CoM is the trunk's.
KNEE_DIRECTIONS = np.array([1.0, 1.0, -1.0, -1.0])
# Hip joint positions p_BH in the trunk frame B (m), DESIGN.md §3.
P_BH = np.array([[0.75, 0.25, 0.0], [0.75, -0.25, 0.0],
                 [-0.75, 0.25, 0.0], [-0.75, -0.25, 0.0]])
# The trunk's rear-middle point, where the paper's push acts (m, frame B).
P_B_REAR_MIDDLE = np.array([-0.75, 0.0, 0.0])

TRUNK_BODY = "trunk"
FOOT_RADIUS = 0.03  # m, the foot sphere of the URDF.
GROUND_FRICTION = 0.6
STANCE_HEIGHT = 1.0  # m, trunk CoM above the ground in the nominal stance.
GRAVITY = 9.8  # m/s², the paper's g (Sec. V).
GROUND_SIZE = 20.0  # m, side of the flat ground.
GROUND_THICKNESS = 1.0  # m.

PACKAGE_NAME = "quad_drake"
MODEL_URL = f"package://{PACKAGE_NAME}/quadruped.urdf"


def package_xml_path() -> str:
    """The installed ``package.xml`` of the robot description."""
    return str(files("quad_drake.models").joinpath("package.xml"))


def stance_joint_positions(link_lengths=(0.4, 1.0, 1.0)) -> np.ndarray:
    """Joint angles (rad, 12) of the nominal stance.

    The knee bends by ``KNEE_DIRECTIONS``.
    Each foot centre lies straight below its hip-link end at
    ``FOOT_RADIUS`` above the ground with the trunk CoM at ``STANCE_HEIGHT``:
    ``L2 sin q2 + L3 sin(q2 + q3) = 0`` and
    ``L2 cos q2 + L3 cos(q2 + q3) = STANCE_HEIGHT - FOOT_RADIUS``.
    """
    _, L2, L3 = link_lengths
    h = STANCE_HEIGHT - FOOT_RADIUS
    # Law of cosines for the knee, then the thigh so that the foot is below.
    cos_knee = (h**2 - L2**2 - L3**2) / (2.0 * L2 * L3)
    q3 = -np.arccos(np.clip(cos_knee, -1.0, 1.0))
    q2 = np.arctan2(-L3 * np.sin(q3), L2 + L3 * np.cos(q3))
    leg = np.stack([np.zeros(NUM_LEGS), q2 * KNEE_DIRECTIONS,
                    q3 * KNEE_DIRECTIONS], axis=1)
    return leg.ravel()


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
                  weld_trunk: bool = False) -> QuadrupedHandles:
    """Adds the quadruped, flat ground with friction, and the stance default.

    With ``weld_trunk`` the trunk is welded to the world at the stance pose
    (CoM at ``STANCE_HEIGHT``), a rig for single-leg tests; the feet then
    stand on the ground unless the joints move them off it.
    """
    plant_config = plant_config or MultibodyPlantConfig(
        time_step=1e-3, discrete_contact_approximation="sap",
        contact_model="point")
    plant, scene_graph = AddMultibodyPlant(plant_config, builder)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -GRAVITY])
    parser = Parser(plant)
    parser.package_map().AddPackageXml(package_xml_path())
    (instance,) = parser.AddModels(url=MODEL_URL)

    ground = ProximityProperties()
    AddContactMaterial(
        dissipation=20.0, point_stiffness=1.0e6,
        friction=CoulombFriction(GROUND_FRICTION, GROUND_FRICTION),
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
