"""A quadruped URDF this project never shipped, for the tests of robots as
data: the leg class at another size, its own names (ANYmal's style),
joints declared out of order, rotated joint frames, negated axes, a
massless root and extra welded links. ``unseen_urdf`` writes it, with
``edits`` applied to its text to make models that do not fit."""

import importlib.metadata

import numpy as np
import pytest

LEGS = {"FL": "lf", "FR": "rf", "RL": "lh", "RR": "rh"}
# Hip positions (m), lateral offset, thigh and calf (m), foot radius (m).
HIP_X, HIP_Y, OFFSET, THIGH, CALF, FOOT = 0.24, 0.07, 0.1, 0.3, 0.28, 0.025
# The pitch joint's frame is turned about its own y by this (rad); the knee's
# offset is written in it.
PITCH_FRAME_TURN = 0.3


def unseen_robot_field(path):
    """The scenario's ``robot`` mapping for the model at ``path``."""
    return {"model": str(path), "trunk": "torso",
            "legs": {leg: [f"{p}_haa", f"{p}_hfe", f"{p}_kfe", f"{p}_foot"]
                     for leg, p in LEGS.items()},
            "knees": "backward"}


def _inertial(mass, xyz, diag, rpy="0 0 0"):
    return (f'<inertial><origin xyz="{xyz}" rpy="{rpy}"/><mass value="{mass}"/>'
            f'<inertia ixx="{diag[0]}" ixy="0" ixz="0" iyy="{diag[1]}" iyz="0" '
            f'izz="{diag[2]}"/></inertial>')


def _sphere_collision(radius, xyz="0 0 0"):
    return (f'<collision><origin xyz="{xyz}"/><geometry><sphere radius="{radius}"/>'
            f'</geometry></collision>')


def unseen_urdf_text():
    """The model's URDF text."""
    links, joints, transmissions = [], [], []
    links.append('<link name="root"/>')  # massless root welded to the torso
    links.append(f'<link name="torso">{_inertial(8.0, "0.01 0 0.005", (0.05, 0.15, 0.17))}'
                 f'<visual><geometry><box size="0.6 0.2 0.12"/></geometry></visual></link>')
    links.append(f'<link name="battery">{_inertial(1.5, "0 0 0", (0.004, 0.01, 0.012))}</link>')
    joints.append('<joint name="root_weld" type="fixed"><parent link="root"/>'
                  '<child link="torso"/><origin xyz="0 0 0"/></joint>')
    joints.append('<joint name="battery_weld" type="fixed"><parent link="torso"/>'
                  '<child link="battery"/><origin xyz="-0.05 0 0.03"/></joint>')
    c, s = np.cos(PITCH_FRAME_TURN), np.sin(PITCH_FRAME_TURN)
    for leg, p in LEGS.items():
        sx = 1.0 if leg[0] == "F" else -1.0
        sy = 1.0 if leg[1] == "L" else -1.0
        links.append(f'<link name="{p}_hip">{_inertial(0.9, f"0 {sy * 0.04} 0", (1e-3, 8e-4, 8e-4))}</link>')
        # The thigh frame is turned about y by PITCH_FRAME_TURN: its CoM and the
        # knee's origin are written in the turned frame.
        com = (0.01, sy * 0.02, -0.06)
        com_t = (c * com[0] - s * com[2], com[1], s * com[0] + c * com[2])
        links.append(f'<link name="{p}_thigh">'
                     f'{_inertial(1.2, " ".join(f"{v:.12g}" for v in com_t), (6e-3, 6e-3, 1e-3))}</link>')
        links.append(f'<link name="{p}_shank">{_inertial(0.25, "0.005 0 -0.12", (3e-3, 3e-3, 4e-5))}</link>')
        links.append(f'<link name="{p}_shank_cover">{_inertial(0.05, "0 0 -0.05", (1e-5, 1e-5, 1e-5))}</link>')
        links.append(f'<link name="{p}_foot">{_sphere_collision(FOOT)}</link>')
        # Right legs' ab/ad axes negated; every knee's frame yawed by π (and
        # untilted: rpy's R_z R_y order) with its axis negated to match.
        abad_axis = "1 0 0" if sy > 0 else "-1 0 0"
        knee = (0.0, 0.0, -THIGH)
        knee_t = (c * knee[0] - s * knee[2], knee[1], s * knee[0] + c * knee[2])
        joints.append(
            f'<joint name="{p}_kfe" type="revolute"><parent link="{p}_thigh"/>'
            f'<child link="{p}_shank"/><origin xyz="{" ".join(f"{v:.12g}" for v in knee_t)}" '
            f'rpy="0 {PITCH_FRAME_TURN} 3.141592653589793"/>'
            f'<axis xyz="0 -1 0"/><limit effort="40" velocity="20" lower="-2.7" upper="-0.5"/></joint>')
        joints.append(
            f'<joint name="{p}_haa" type="revolute"><parent link="torso"/>'
            f'<child link="{p}_hip"/><origin xyz="{sx * HIP_X} {sy * HIP_Y} 0"/>'
            f'<axis xyz="{abad_axis}"/><limit effort="40" velocity="20" lower="-0.8" upper="0.8"/></joint>')
        joints.append(
            f'<joint name="{p}_hfe" type="revolute"><parent link="{p}_hip"/>'
            f'<child link="{p}_thigh"/><origin xyz="0 {sy * OFFSET} 0" rpy="0 {PITCH_FRAME_TURN} 0"/>'
            f'<axis xyz="0 1 0"/><limit effort="40" velocity="20" lower="-1.5" upper="3.5"/></joint>')
        joints.append(f'<joint name="{p}_cover_weld" type="fixed"><parent link="{p}_shank"/>'
                      f'<child link="{p}_shank_cover"/><origin xyz="0 0 -0.1"/></joint>')
        joints.append(f'<joint name="{p}_foot_weld" type="fixed"><parent link="{p}_shank"/>'
                      f'<child link="{p}_foot"/><origin xyz="0 0 {-CALF}"/></joint>')
    for leg, p in reversed(list(LEGS.items())):
        for j in ("kfe", "haa", "hfe"):
            transmissions.append(
                f'<transmission name="{p}_{j}_tr"><type>transmission_interface/'
                f'SimpleTransmission</type><joint name="{p}_{j}"/>'
                f'<actuator name="{p}_{j}_drive"/></transmission>')
    return ('<?xml version="1.0"?>\n<robot name="unseen">\n  '
            + "\n  ".join(links + joints + transmissions) + "\n</robot>\n")


def unseen_urdf(path, edits=()):
    """Writes the model (with each (old, new) of ``edits`` replaced once) to
    ``path``; returns ``path``."""
    text = unseen_urdf_text()
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new, 1)
    path.write_text(text)
    return path


# example-robot-data (the `robots` extra), if installed.
try:
    ROBOT_DATA = importlib.metadata.version("example-robot-data")
except importlib.metadata.PackageNotFoundError:
    ROBOT_DATA = None


def published_robot_params():
    """pytest params of every robot of ``PUBLISHED``, skipped without
    example-robot-data."""
    from quad_drake.robot.config import PUBLISHED

    mark = pytest.mark.skipif(ROBOT_DATA is None, reason="example-robot-data is not "
                              "installed (pip install quad_drake[robots])")
    return [pytest.param(name, marks=mark) for name in PUBLISHED]
