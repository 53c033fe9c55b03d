"""The plant's own leg and trunk kinematics in closed form (truth side).

The sensors need, every plant step, each foot's position p_HF in its hip
frame H and the leg's 3 × 3 Jacobian, and the trunk's rotation and angular
velocity. Asking the plant costs a plant-context update, a kinematics pass
over every body, and ten queries through the bindings; the legs' geometry
is simple enough to evaluate directly: in H, a foot is

    p_HF = p₀ + R_x(q1) [p₁ + R_y(q2) (p₂ + R_y(q3) p₃)]

with p₀ the hip ab/ad joint, p₁ … p₃ the offsets from joint to joint to
the foot, in the canonical joint angles: the simulated model's own
description (``quad_drake.robot.description``, read from the same file as
the plant; ``LegGeometry.from_plant``). Its Jacobian's columns are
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

_ZERO = np.zeros(3)


@dataclass
class BodyState:
    """Where a body's pose and angular velocity are in its plant's state
    [q; v]: a free body's quaternion (w, x, y, z), origin p_WBo and ω_WB
    (world frame), and the start of its [ω; v] in the velocities; a body
    welded to the world (the test rig) has its fixed pose and ω_WB = 0."""

    quaternion_index: np.ndarray | None
    position_index: np.ndarray | None
    omega_index: np.ndarray | None
    # Index in v of the free body's ω_WB, where its wrench [τ; f] enters
    # the generalized forces; None if welded.
    velocity_start: int | None
    # [quaternion; p_WBo] of a welded body, else None.
    welded_pose: np.ndarray | None

    @classmethod
    def of(cls, plant, body) -> "BodyState":
        """ValueError unless ``body`` is a free body with a quaternion or
        welded to the world."""
        if body.is_floating_base_body() and body.has_quaternion_dofs():
            start = body.floating_positions_start()
            velocity_start = body.floating_velocities_start_in_v()
            return cls(quaternion_index=start + np.arange(4),
                       position_index=start + 4 + np.arange(3),
                       omega_index=plant.num_positions() + velocity_start + np.arange(3),
                       velocity_start=velocity_start, welded_pose=None)
        if body.index() in [b.index() for b in plant.GetBodiesWeldedTo(plant.world_body())]:
            X_WB = plant.EvalBodyPoseInWorld(plant.CreateDefaultContext(), body)
            return cls(quaternion_index=None, position_index=None, omega_index=None,
                       velocity_start=None, welded_pose=np.concatenate(
                           [X_WB.rotation().ToQuaternion().wxyz(), X_WB.translation()]))
        raise ValueError(f"{body.name()} is neither a free body with a quaternion nor "
                         f"welded to the world")

    def quaternion(self, state):
        """The body's quaternion (w, x, y, z) in the state."""
        return self.welded_pose[:4] if self.welded_pose is not None else state[
            self.quaternion_index]

    def position(self, state):
        """p_WBo (m) in the state."""
        return self.welded_pose[4:] if self.welded_pose is not None else state[
            self.position_index]

    def omega(self, state):
        """ω_WB (rad/s) in the state."""
        return _ZERO if self.welded_pose is not None else state[self.omega_index]


@dataclass
class LegGeometry:
    """What the closed form needs of a plant."""

    # (4, 4, 3) per leg: p₀ (the ab/ad joint in H), p₁, p₂, p₃ (m).
    offsets: np.ndarray
    # Where the trunk's pose and angular velocity are in the plant's state
    # (those of the floating root, which shares the trunk's frame).
    trunk: BodyState
    # The model's sign of each leg-major joint (12): canonical q = sign q_model.
    joint_signs: np.ndarray

    @classmethod
    def from_plant(cls, handles) -> "LegGeometry":
        """The geometry of ``handles``' robot; ValueError if its trunk is
        neither free nor welded (``BodyState.of``)."""
        description = handles.description
        root = handles.plant.GetBodyByName(description.floating_body, handles.instance)
        return cls(offsets=np.array(description.offsets), trunk=BodyState.of(handles.plant, root),
                   joint_signs=np.array(description.joint_signs))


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
