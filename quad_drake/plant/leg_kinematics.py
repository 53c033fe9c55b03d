"""The plant's own leg and trunk kinematics in closed form (truth side).

The sensors need, every plant step, each foot's position p_HF in its hip
frame H and the leg's 3 × 3 Jacobian, and the trunk's rotation and angular
velocity; the ground truth, at every logged sample, also the robot's
centre of mass. Asking the plant costs a plant-context update, a kinematics pass
over every body, and ten queries through the bindings; the legs' geometry
is simple enough to evaluate directly: in H, a foot is

    p_HF = p₀ + R_x(q1) [p₁ + R_y(q2) (p₂ + R_y(q3) p₃)]

with p₀ the hip ab/ad joint, p₁ … p₃ the offsets from joint to joint to
the foot, all read from the plant itself at q = 0 (``LegGeometry.from_plant``,
which refuses a plant of any other structure). Its Jacobian's columns are
each joint's axis crossed with the foot's offset from that joint. The
trunk's rotation is that of the floating base's quaternion (normalized,
as Drake does) and its angular velocity the first three of its
velocities (in the world frame). ``tests/test_sensors.py`` holds every
quantity to the plant's own to 1e-12.

These are the plant's true lengths: only the sensors (truth) use them; the
controller's kinematics with its estimate is ``quad_drake.control.kinematics``.
"""

from dataclasses import dataclass

import numba
import numpy as np

from quad_drake.conventions import LEG_NAMES, NUM_LEGS
from quad_drake.plant.model import TRUNK_BODY

_AXES = (np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]), np.array([0.0, 1.0, 0.0]))
_JOINTS = ("hip_abad", "hip_pitch", "knee")
_ZERO = np.zeros(3)
# The links' centres of mass where only the joints and feet are wanted.
_NO_COMS = np.zeros((NUM_LEGS, 3, 3))


@dataclass
class LegGeometry:
    """What the closed form needs of a plant: its legs' geometry and mass
    distribution (the plant's default parameters) and where the trunk's
    pose and velocity are in its state."""

    # (4, 4, 3) per leg: p₀ (the ab/ad joint in H), p₁, p₂, p₃ (m).
    offsets: np.ndarray
    # (4, 3) the hip frames' origins in the trunk frame B (m), H ∥ B.
    p_BH: np.ndarray
    # (4, 3) the masses of each leg's hip, thigh and shank links (kg), and
    # (4, 3, 3) their centres of mass in their own frames (m).
    link_masses: np.ndarray
    link_coms: np.ndarray
    # The trunk's mass (kg) and centre of mass in B (m).
    trunk_mass: float
    trunk_com: np.ndarray
    # Indices in the plant's state [q; v] of the trunk's position p_WB, its
    # quaternion (w, x, y, z) and its angular velocity ω_WB (world frame);
    # None for a trunk welded to the world (the test rig), whose pose is
    # then ``welded_pose`` ([quaternion; p_WB]) and ω_WB zero.
    position_index: np.ndarray | None
    quaternion_index: np.ndarray | None
    omega_index: np.ndarray | None
    welded_pose: np.ndarray | None = None

    def trunk_state(self, state):
        """The trunk's quaternion (w, x, y, z) and ω_WB (rad/s) in a plant
        state [q; v]."""
        if self.quaternion_index is None:
            return self.welded_pose[:4], _ZERO
        return state[self.quaternion_index], state[self.omega_index]

    def trunk_position(self, state):
        """p_WB (m) in a plant state [q; v]."""
        if self.position_index is None:
            return self.welded_pose[4:]
        return state[self.position_index]

    @classmethod
    def from_plant(cls, handles) -> "LegGeometry":
        """Reads the geometry from ``handles.plant`` at q = 0; ValueError
        if a leg is not an x, y, y chain of revolute joints whose frames are
        the links' own and aligned with its hip frame, a hip frame is not
        aligned with the trunk, or the trunk is neither free nor welded."""
        plant = handles.plant
        context = plant.CreateDefaultContext()
        q = plant.GetPositions(context)
        q[handles.q_index] = 0.0
        plant.SetPositions(context, q)
        trunk = plant.GetBodyByName(TRUNK_BODY, handles.instance)
        if not (handles.weld_trunk
                or (trunk.is_floating_base_body() and trunk.has_quaternion_dofs())):
            raise ValueError("closed-form kinematics need a free trunk with a quaternion "
                             "or one welded to the world")
        offsets = np.empty((NUM_LEGS, 4, 3))
        p_BH = np.empty((NUM_LEGS, 3))
        masses = np.empty((NUM_LEGS, 3))
        coms = np.empty((NUM_LEGS, 3, 3))
        for leg, name in enumerate(LEG_NAMES):
            H = plant.GetFrameByName(f"{name}_hip_frame", handles.instance)
            X_BH = H.GetFixedPoseInBodyFrame()
            if H.body() is not trunk or not _is_identity(X_BH.rotation().matrix()):
                raise ValueError(f"closed-form kinematics: {H.name()} is not a frame of "
                                 f"the trunk aligned with it")
            p_BH[leg] = X_BH.translation()
            points = []
            for index, (joint_name, axis) in enumerate(zip(_JOINTS, _AXES)):
                joint = plant.GetJointByName(f"{name}_{joint_name}", handles.instance)
                frame = joint.frame_on_child()
                X_HJ = frame.CalcPose(context, H)
                if (joint.type_name() != "revolute"
                        or not _is_identity(X_HJ.rotation().matrix())
                        or not _is_identity(frame.GetFixedPoseInBodyFrame().GetAsMatrix4())
                        or not np.allclose(joint.revolute_axis(), axis, rtol=0, atol=1e-12)):
                    raise ValueError(f"closed-form kinematics: {joint.name()} is not a "
                                     f"revolute joint about {axis} aligned with {H.name()} "
                                     f"and its link's frame")
                points.append(X_HJ.translation())
                masses[leg, index] = frame.body().default_mass()
                coms[leg, index] = frame.body().default_com()
            points.append(plant.GetFrameByName(f"{name}_foot", handles.instance)
                          .CalcPose(context, H).translation())
            offsets[leg] = np.vstack([points[0], np.diff(points, axis=0)])
        geometry = dict(offsets=offsets, p_BH=p_BH, link_masses=masses, link_coms=coms,
                        trunk_mass=trunk.default_mass(), trunk_com=trunk.default_com())
        if handles.weld_trunk:
            X_WB = plant.EvalBodyPoseInWorld(context, trunk)
            return cls(**geometry, position_index=None, quaternion_index=None,
                       omega_index=None, welded_pose=np.concatenate(
                           [X_WB.rotation().ToQuaternion().wxyz(), X_WB.translation()]))
        start = trunk.floating_positions_start()
        return cls(**geometry, position_index=start + 4 + np.arange(3),
                   quaternion_index=start + np.arange(4),
                   omega_index=(plant.num_positions() + trunk.floating_velocities_start_in_v()
                                + np.arange(3)))


def _is_identity(matrix) -> bool:
    return np.allclose(matrix, np.eye(len(matrix)), rtol=0, atol=1e-12)


@numba.njit(cache=True)
def _cross(a, b, out):
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@numba.njit(cache=True)
def _rotate_y(c, s, v):
    """R_y v for the angle with cosine c and sine s."""
    return np.array([c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2]])


@numba.njit(cache=True)
def _rotate_x(c, s, v):
    """R_x v for the angle with cosine c and sine s."""
    return np.array([v[0], c * v[1] - s * v[2], s * v[1] + c * v[2]])


@numba.njit(cache=True)
def _leg_points(q, leg, offsets, link_coms):
    """Relative to p₀, in H: the pitch joint, the knee, the foot, and the
    three links' centres of mass (rows of a (6, 3) array) of ``leg``."""
    p1, p2, p3 = offsets[leg, 1], offsets[leg, 2], offsets[leg, 3]
    c1, s1 = np.cos(q[3 * leg]), np.sin(q[3 * leg])
    c2, s2 = np.cos(q[3 * leg + 1]), np.sin(q[3 * leg + 1])
    c3, s3 = np.cos(q[3 * leg + 2]), np.sin(q[3 * leg + 2])
    # In the pitch joint's frame: the knee, the foot and the thigh's and
    # shank's centres of mass.
    foot = p2 + _rotate_y(c3, s3, p3)
    shank_com = p2 + _rotate_y(c3, s3, link_coms[leg, 2])
    points = np.empty((6, 3))
    points[0] = _rotate_x(c1, s1, p1)
    points[1] = _rotate_x(c1, s1, p1 + _rotate_y(c2, s2, p2))
    points[2] = _rotate_x(c1, s1, p1 + _rotate_y(c2, s2, foot))
    points[3] = _rotate_x(c1, s1, link_coms[leg, 0].copy())
    points[4] = _rotate_x(c1, s1, p1 + _rotate_y(c2, s2, link_coms[leg, 1]))
    points[5] = _rotate_x(c1, s1, p1 + _rotate_y(c2, s2, shank_com))
    return points


@numba.njit(cache=True)
def leg_kinematics(q, offsets):
    """p_HF (4, 3) (m) and each leg's Jacobian ∂p_HF/∂q_leg (4, 3, 3)
    (m/rad) at the leg joint angles ``q`` (12, leg-major) for
    ``LegGeometry.offsets``; compiled."""
    x = np.empty((4, 3))
    J = np.empty((4, 3, 3))
    column = np.empty(3)
    axis_1 = np.array([1.0, 0.0, 0.0])
    for leg in range(4):
        points = _leg_points(q, leg, offsets, _NO_COMS)
        x[leg] = offsets[leg, 0] + points[2]
        # R_x(q1) e_y, the pitch and knee axis.
        axis_2 = np.array([0.0, np.cos(q[3 * leg]), np.sin(q[3 * leg])])
        _cross(axis_1, points[2], column)
        J[leg, :, 0] = column
        _cross(axis_2, points[2] - points[0], column)
        J[leg, :, 1] = column
        _cross(axis_2, points[2] - points[1], column)
        J[leg, :, 2] = column
    return x, J


@numba.njit(cache=True)
def robot_com_B(q, offsets, p_BH, link_masses, link_coms, trunk_mass, trunk_com):
    """The whole robot's centre of mass in the trunk frame B (m), for the
    fields of ``LegGeometry``; compiled."""
    moment = trunk_mass * trunk_com
    total = trunk_mass
    for leg in range(4):
        points = _leg_points(q, leg, offsets, link_coms)
        for link in range(3):
            mass = link_masses[leg, link]
            moment = moment + mass * (p_BH[leg] + offsets[leg, 0] + points[3 + link])
            total += mass
    return moment / total


@numba.njit(cache=True)
def trunk_rotation(quaternion):
    """R_WB of a quaternion (w, x, y, z), normalized first (3, 3);
    compiled."""
    w, a, b, c = quaternion[0], quaternion[1], quaternion[2], quaternion[3]
    s = 2.0 / (w * w + a * a + b * b + c * c)
    R = np.empty((3, 3))
    R[0, 0] = 1.0 - s * (b * b + c * c)
    R[0, 1] = s * (a * b - w * c)
    R[0, 2] = s * (a * c + w * b)
    R[1, 0] = s * (a * b + w * c)
    R[1, 1] = 1.0 - s * (a * a + c * c)
    R[1, 2] = s * (b * c - w * a)
    R[2, 0] = s * (a * c - w * b)
    R[2, 1] = s * (b * c + w * a)
    R[2, 2] = 1.0 - s * (a * a + b * b)
    return R
