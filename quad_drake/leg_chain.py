"""The leg class's kinematics in closed form, for any offsets.

A leg of this project's class (ab/ad about the hip frame's x, hip pitch and
knee about the rotated y) puts its foot, in its hip frame H, at

    p_HF = p₀ + R_x(q1) [p₁ + R_y(q2) (p₂ + R_y(q3) p₃)]

with p₀ the ab/ad joint in H and p₁ … p₃ the offsets from joint to joint to
the foot. The truth evaluates it with the plant's offsets
(``quad_drake.plant.leg_kinematics``), the belief with the lengths it
believes (``quad_drake.estimation.feet``): the same function, so that the
two differ by their numbers only.
"""

import numba
import numpy as np


@numba.njit(cache=True)
def _cross(a, b, out):
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@numba.njit(cache=True)
def leg_kinematics(q, offsets):
    """p_HF (4, 3) (m) and each leg's Jacobian ∂p_HF/∂q_leg (4, 3, 3)
    (m/rad) at the leg joint angles ``q`` (12, leg-major) for
    ``LegGeometry.offsets``; compiled."""
    x = np.empty((4, 3))
    J = np.empty((4, 3, 3))
    column = np.empty(3)
    for leg in range(4):
        p0, p1, p2, p3 = offsets[leg, 0], offsets[leg, 1], offsets[leg, 2], offsets[leg, 3]
        s1, c1 = np.sin(q[3 * leg]), np.cos(q[3 * leg])
        s2, c2 = np.sin(q[3 * leg + 1]), np.cos(q[3 * leg + 1])
        s3, c3 = np.sin(q[3 * leg + 2]), np.cos(q[3 * leg + 2])
        # In the pitch joint's frame: the knee's and the foot's offsets.
        knee = np.array([p2[0], p2[1], p2[2]])
        shank = np.array([c3 * p3[0] + s3 * p3[2], p3[1], -s3 * p3[0] + c3 * p3[2]])
        foot = knee + shank
        # R_y(q2) of both, then + p₁, then R_x(q1).
        knee_2 = np.array([c2 * knee[0] + s2 * knee[2], knee[1], -s2 * knee[0] + c2 * knee[2]])
        foot_2 = np.array([c2 * foot[0] + s2 * foot[2], foot[1], -s2 * foot[0] + c2 * foot[2]])
        points = np.empty((3, 3))  # pitch joint, knee, foot relative to p₀, in H
        for row, v in enumerate((p1, p1 + knee_2, p1 + foot_2)):
            points[row, 0] = v[0]
            points[row, 1] = c1 * v[1] - s1 * v[2]
            points[row, 2] = s1 * v[1] + c1 * v[2]
        for i in range(3):
            x[leg, i] = p0[i] + points[2, i]
        axis_1 = np.array([1.0, 0.0, 0.0])
        axis_2 = np.array([0.0, c1, s1])  # R_x(q1) e_y, the pitch and knee axis
        _cross(axis_1, points[2], column)
        J[leg, :, 0] = column
        _cross(axis_2, points[2] - points[0], column)
        J[leg, :, 1] = column
        _cross(axis_2, points[2] - points[1], column)
        J[leg, :, 2] = column
    return x, J


def foot_turn(q1, roll, pitch) -> np.ndarray:
    """A foot body's turn in its hip frame (…, 3) for ab/ad angles ``q1``
    (rad): ``roll`` about x (the ab/ad joint) plus ``pitch`` (the pitch and
    knee joints' together) about R_x(q1) e_y, the axis both turn about —
    joint rates in, the foot's angular velocity relative to the trunk out
    (rad/s); small angle increments in, its rotation vector out (rad)."""
    q1 = np.asarray(q1, dtype=float)
    return (np.asarray(roll)[..., None] * [1.0, 0.0, 0.0] + np.asarray(pitch)[..., None]
            * np.stack([np.zeros_like(q1), np.cos(q1), np.sin(q1)], axis=-1))


def knee_phase(p2, p3) -> np.ndarray:
    """φ (n,) (rad): p₃'s angle from p₂ in the leg's plane, for their (x, z)
    parts (n, 2) (m); the knee angle at which the leg is straight, 0 for
    the paper's θ."""
    return np.arctan2(p2[:, 0] * p3[:, 1] - p2[:, 1] * p3[:, 0],
                      p2[:, 0] * p3[:, 0] + p2[:, 1] * p3[:, 1])


def inverse_kinematics(x, offsets, knees) -> np.ndarray:
    """Joint angles q (n, 3) (rad) that put each foot at ``x`` (n, 3) (m, in
    its hip frame) for ``offsets`` (n, 3, 3) = p₁, p₂, p₃ (p₀ = 0), each
    knee on the side ``knees`` (n,) says: +1 behind the line from the
    pitch joint to the foot. With u = R_y(q2) v, v = p₂ + R_y(q3) p₃ in the
    sagittal plane, the foot is R_x(q1) (u_x, w, p1z + u_z), w the lateral
    parts' sum; |v|² = |p₂|² + |p₃|² + 2 |p₂| |p₃| cos(q3 − φ) gives the
    knee, the angles of u and v the pitch. A foot out of reach gets the
    nearest reachable posture."""
    x, offsets = np.asarray(x, dtype=float), np.asarray(offsets, dtype=float)
    lateral, p1z = offsets[:, :, 1].sum(axis=1), offsets[:, 0, 2]
    p2, p3 = offsets[:, 1][:, [0, 2]], offsets[:, 2][:, [0, 2]]
    c = -np.sqrt(np.maximum(x[:, 1] ** 2 + x[:, 2] ** 2 - lateral ** 2, 0.0))
    q1 = np.arctan2(x[:, 2], x[:, 1]) - np.arctan2(c, lateral)
    q1 = np.arctan2(np.sin(q1), np.cos(q1))
    u = np.stack([x[:, 0], c - p1z], axis=1)
    n2, n3 = np.linalg.norm(p2, axis=1), np.linalg.norm(p3, axis=1)
    phi = knee_phase(p2, p3)
    cos_knee = ((u ** 2).sum(axis=1) - n2 ** 2 - n3 ** 2) / (2.0 * n2 * n3)
    q3 = phi - np.arccos(np.clip(cos_knee, -1.0, 1.0)) * np.asarray(knees, dtype=float)
    q3 = np.arctan2(np.sin(q3), np.cos(q3))
    s3, c3 = np.sin(q3), np.cos(q3)
    v = p2 + np.stack([c3 * p3[:, 0] + s3 * p3[:, 1], -s3 * p3[:, 0] + c3 * p3[:, 1]], axis=1)
    q2 = np.arctan2(u[:, 0], u[:, 1]) - np.arctan2(v[:, 0], v[:, 1])
    q2 = np.arctan2(np.sin(q2), np.cos(q2))
    return np.stack([q1, q2, q3], axis=1)
