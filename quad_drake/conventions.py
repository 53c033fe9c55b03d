"""Conventions and design values that truth and belief share.

Orderings used everywhere in quad_drake:

* legs: ``LEG_NAMES`` = front-left, front-right, rear-left, rear-right;
* joints within a leg: hip ab/adduction (about the trunk x axis), hip pitch,
  knee (both about the leg's y axis);
* a 12-vector of joint quantities is leg-major (``FL_hip_abad, FL_hip_pitch,
  FL_knee, FR_hip_abad, ...``), which is also the plant's actuator order;
* a 12-vector of foot forces is leg-major ``[f_o, f_t, f_n]`` per foot, on
  flat ground ``[f_x, f_y, f_z]`` in the world frame (docs/design.md).

A robot's numbers are its description's (``quad_drake.robot``): the
truth's plant and the belief (``quad_drake.control.nominal_model``) take
them from there. The paper robot's constants below are what its description
reproduces exactly (``tests/test_robot_description.py``), kept as the
defaults of functions that the tests call on it; the stance functions take
every robot quantity as an argument.
"""

import numpy as np

LEG_NAMES = ("FL", "FR", "RL", "RR")
JOINT_SUFFIXES = ("hip_abad", "hip_pitch", "knee")
JOINT_NAMES = tuple(f"{leg}_{j}" for leg in LEG_NAMES for j in JOINT_SUFFIXES)
NUM_LEGS = 4
NUM_JOINTS = 12

# +1 for left legs (the lateral offset points along +y), -1 for right legs:
# a convention every robot keeps (its description checks it).
LEG_SIDES = np.array([1.0, -1.0, 1.0, -1.0])
# The paper robot's numbers.
# Stance bend of each leg: front knees point forward (-1), rear knees
# backward (+1). Bent toward each other, the 1 m thighs at ≈ 60° would put
# both knees of a side past the trunk's middle and the legs would cross;
# bent outward they stay > 1 m apart. The legs' masses balance about the
# trunk CoM either way, so the whole robot's CoM is the trunk's.
KNEE_DIRECTIONS = np.array([-1.0, -1.0, 1.0, 1.0])
# Hip joint positions p_BH in the trunk frame B (m).
P_BH = np.array([[0.75, 0.25, 0.0], [0.75, -0.25, 0.0],
                 [-0.75, 0.25, 0.0], [-0.75, -0.25, 0.0]])
# The trunk's rear-middle point, where the paper's push acts (m, frame B).
P_B_REAR_MIDDLE = np.array([-0.75, 0.0, 0.0])
FOOT_RADIUS = 0.03  # m, the foot sphere.
STANCE_HEIGHT = 1.0  # m, trunk CoM above the ground in the nominal stance.
GRAVITY = 9.8  # m/s², the paper's g (Sec. V).
# The paper's link lengths L1, L2, L3 (m, Sec. V): the plant's, and the
# nominal model's by default.
PAPER_LINK_LENGTHS = (0.4, 1.0, 1.0)


# θ's columns, the widened leg class's six (``THETA_COLUMNS``): w, the
# lateral offsets' sum, turning with q1 alone; p1z, the pitch joint's
# height below the ab/ad axis; p2x and L2 = −p2z, the knee's offset from
# the pitch joint turning with q2; p3x and L3 = −p3z, the foot's from the
# knee turning with q23. A robot whose p1z, p2x and p3x are all zero has
# the paper's θ = (w, L2, L3), its columns ``REDUCED_COLUMNS`` of these.
THETA_COLUMNS = ("w", "p1z", "p2x", "L2", "p3x", "L3")
REDUCED_COLUMNS = (0, 3, 5)
# The columns that are lengths (> 0), per θ width: the paper's θ all; a
# widened one's L2 and L3 (its w may be 0, its offsets any sign).
LENGTH_COLUMNS = {3: (0, 1, 2), 6: (3, 5)}
# Each link's first column (the ab/ad link's, the thigh's, the shank's).
LINK_COLUMNS = {3: (0, 1, 2), 6: (0, 2, 4)}


def stance_joint_positions(link_lengths=PAPER_LINK_LENGTHS,
                           foot_radius=FOOT_RADIUS, stance_height=STANCE_HEIGHT,
                           knees=KNEE_DIRECTIONS, hip_height=0.0) -> np.ndarray:
    """Joint angles (rad, 12) of the stance for these link lengths:
    (w, L2, L3) of every leg, or (4, 3), a row per leg.

    The knee bends by ``knees`` (4). Each foot centre lies straight below
    its hip's lateral offset w at ``foot_radius`` above the ground with the
    level trunk frame's origin at ``stance_height`` and the hips
    ``hip_height`` above it (m): ``L2 sin q2 + L3 sin(q2 + q3) = 0`` and
    ``L2 cos q2 + L3 cos(q2 + q3) = stance_height + hip_height - foot_radius``;
    ValueError if that is out of the legs' reach.
    """
    lengths = np.broadcast_to(np.asarray(link_lengths, dtype=float), (NUM_LEGS, 3))
    L2, L3 = lengths[:, 1], lengths[:, 2]
    h = stance_height - foot_radius
    if np.any(hip_height):
        h = h + hip_height
    # Law of cosines for the knee, then the thigh so that the foot is below.
    cos_knee = (h**2 - L2**2 - L3**2) / (2.0 * L2 * L3)
    if np.any(np.abs(cos_knee) > 1.0):
        raise ValueError(f"stance_height: {stance_height} m is out of the legs' reach "
                         f"(hips {np.round(h, 4).tolist()} m above the feet, legs "
                         f"{np.round(L2 + L3, 4).tolist()} m long)")
    q3 = -np.arccos(cos_knee)
    q2 = np.arctan2(-L3 * np.sin(q3), L2 + L3 * np.cos(q3))
    knees = np.asarray(knees, dtype=float)
    leg = np.stack([np.zeros(NUM_LEGS), q2 * knees, q3 * knees], axis=1)
    return leg.ravel()


def stance_feet_H(hip_link_length, foot_radius=FOOT_RADIUS,
                  stance_height=STANCE_HEIGHT, hip_height=0.0) -> np.ndarray:
    """Foot centres of the stance in the hip frames (m), (4, 3): straight
    below the hip's lateral offset (``hip_link_length`` = w, one or per
    leg), the level trunk frame's origin at ``stance_height``, the hips
    ``hip_height`` above it."""
    return np.column_stack([np.zeros(NUM_LEGS), LEG_SIDES * hip_link_length,
                            np.broadcast_to(-(stance_height + hip_height - foot_radius),
                                            (NUM_LEGS,))])


def tilt_rotation(rpy) -> np.ndarray:
    """R_WB (3 × 3) of roll and pitch (rad) with yaw 0: R_y(pitch) R_x(roll),
    as Drake's ``RollPitchYaw`` composes them."""
    roll, pitch = float(rpy[0]), float(rpy[1])
    cr, sr, cp, sp = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch)
    return np.array([[cp, sp * sr, sp * cr],
                     [0.0, cr, -sr],
                     [-sp, cp * sr, cp * cr]])


def yaw_rotation(yaw) -> np.ndarray:
    """R_z(yaw) (3 × 3), yaw in rad: a heading frame's rotation."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_of_rotation(R) -> np.ndarray:
    """Roll, pitch, yaw (rad) of R_WB, as Drake's ``RollPitchYaw`` reads them."""
    R = np.asarray(R, dtype=float)
    return np.array([np.arctan2(R[2, 1], R[2, 2]),
                     np.arctan2(-R[2, 0], np.hypot(R[2, 1], R[2, 2])),
                     np.arctan2(R[1, 0], R[0, 0])])
