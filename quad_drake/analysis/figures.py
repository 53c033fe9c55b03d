"""The paper's Figs. 2–9 (and two more) from a run's log.npz, as PNG files.

``write_figures(log, out_dir)`` writes, in ``out_dir``:

* fig2_forces_legs12.png, fig3_forces_legs34.png: decomposed foot forces
  f_o, f_t, f_n per leg, optimized (F_des, solid) and measured (dotted);
* fig4_joint_angles_legs12.png, fig5_joint_angles_legs34.png: joint angles
  with the desired (the angles that put the feet at x_d with the true
  link lengths) and the tracking errors;
* fig6_joint_velocities_legs12.png, fig7_joint_velocities_legs34.png;
* fig8_torques_legs12.png, fig9_torques_legs34.png, with the actuators'
  effort limits (dashed, or named in the axis label where off scale);
* fig10_theta_hat.png: θ̂(t) against the robot's true link lengths;
* fig11_network_vs_qp.png: |F_des − F_qp| per leg;
* for a walk, the gait figures of ``quad_drake.analysis.gait``.
"""

from pathlib import Path

import numpy as np

from quad_drake.analysis.gait import write_gait_figures
from quad_drake.analysis.plotting import LEG_TITLES, plt, save_figure
from quad_drake.conventions import JOINT_SUFFIXES, LEG_NAMES, THETA_COLUMNS
from quad_drake.robot.config import Robot
from quad_drake.robot.description import RobotDescription, described

COMPONENTS = ("f_o", "f_t", "f_n")
# An effort limit beyond this multiple of a joint's largest torque is named
# in the axis label instead of drawn (it would flatten the curve).
_LIMIT_SHOWN_WITHIN = 1.5


def _leg_grid(legs, rows, title):
    fig, axes = plt.subplots(rows, len(legs), figsize=(6 * len(legs), 2.4 * rows),
                             sharex=True, squeeze=False)
    fig.suptitle(title)
    for column, leg in enumerate(legs):
        axes[0, column].set_title(LEG_TITLES[LEG_NAMES[leg]])
        axes[-1, column].set_xlabel("time (s)")
    return fig, axes


def forces_figure(log, legs, path, number):
    t = log["t"]
    fig, axes = _leg_grid(legs, 3, f"Fig. {number}: decomposed foot forces")
    for column, leg in enumerate(legs):
        for k, name in enumerate(COMPONENTS):
            ax = axes[k, column]
            ax.plot(t, log["F_des"][:, 3 * leg + k], "-", label="optimized F_des")
            ax.plot(t, log["F_meas"][:, 3 * leg + k], ":", label="measured")
            ax.set_ylabel(f"{name} (N)")
            ax.legend(loc="best", fontsize="small")
    return save_figure(fig, path)


def _joint_figure(log, legs, path, title, key, unit, desired=None, limits=None):
    t = log["t"]
    rows = 6 if desired is not None else 3
    fig, axes = _leg_grid(legs, rows, title)
    for column, leg in enumerate(legs):
        for k, joint in enumerate(JOINT_SUFFIXES):
            j = 3 * leg + k
            ax = axes[k, column]
            ax.plot(t, log[key][:, j], label="actual")
            if desired is not None:
                ax.plot(t, desired[:, j], "--", label="desired")
                error_ax = axes[3 + k, column]
                error_ax.plot(t, 1e3 * (log[key][:, j] - desired[:, j]), color="C3")
                error_ax.set_ylabel(f"{joint} error (m{unit})")
            ax.set_ylabel(f"{joint} ({unit})")
            if limits is not None:
                limit = limits[j]
                if limit <= _LIMIT_SHOWN_WITHIN * np.abs(log[key][:, j]).max():
                    for sign in (1.0, -1.0):
                        ax.axhline(sign * limit, color="k", ls="--", lw=0.8,
                                   label="effort limit" if sign > 0 else None)
                else:
                    ax.set_ylabel(f"{joint} ({unit}; limit ±{limit:g})")
            ax.legend(loc="best", fontsize="small")
    return save_figure(fig, path)


def desired_joint_angles(log, robot: RobotDescription) -> np.ndarray:
    """Joint angles that put each foot at x_des with the robot's true
    lengths, by Newton's method from the measured angles (rad, n × 12)."""
    from quad_drake.control.kinematics import foot_jacobian, foot_position

    n = len(log["t"])
    theta = np.tile(robot.theta, (n, 1))
    sides = np.tile(robot.sides, n)
    q = log["q"].reshape(-1, 3).copy()
    x_des = log["x_des"].reshape(-1, 3)
    for _ in range(8):
        residual = foot_position(q, theta, sides) - x_des
        q -= np.linalg.solve(foot_jacobian(q, theta, sides), residual[..., None])[..., 0]
    return q.reshape(n, 12)


def theta_figure(log, path, robot: RobotDescription):
    t = log["t"]
    width = robot.theta.shape[1]
    # The paper's names for its θ; a widened leg's columns by THETA_COLUMNS.
    titles = ("L1", "L2", "L3") if width == 3 else THETA_COLUMNS
    fig, axes = plt.subplots(1, width, figsize=(5 * width, 3.5))
    fig.suptitle("Link-length estimates θ̂(t) against the robot's true lengths")
    for k, ax in enumerate(axes):
        for leg, name in enumerate(LEG_NAMES):
            ax.plot(t, log["theta_hat"][:, width * leg + k], f"C{leg}", label=name)
            ax.axhline(robot.theta[leg, k], color=f"C{leg}", ls="--", lw=0.8)
        ax.plot([], [], "k--", lw=0.8, label="true")
        ax.set_title(titles[k])
        ax.set_xlabel("time (s)")
        ax.set_ylabel("length (m)")
        ax.legend(fontsize="small")
    return save_figure(fig, path)


def network_error_figure(log, path):
    t = log["t"]
    error = np.linalg.norm((log["F_des"] - log["F_qp"]).reshape(-1, 4, 3), axis=2)
    fig, ax = plt.subplots(figsize=(9, 3.5))
    for leg, name in enumerate(LEG_NAMES):
        ax.semilogy(t, np.maximum(error[:, leg], 1e-9), label=name)
    ax.set_title("Force network vs reference QP: |F_des − F_qp| per foot")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("error (N)")
    ax.legend()
    return save_figure(fig, path)


def write_figures(log, out_dir, robot: RobotDescription | None = None) -> list:
    """All figures of this module for a run of ``robot`` (default: the
    paper's) into ``out_dir``; returns their paths."""
    robot = robot or described(Robot())
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    q_des = desired_joint_angles(log, robot)
    written = []
    for legs, suffix, first in (((0, 1), "legs12", 0), ((2, 3), "legs34", 1)):
        written += [
            forces_figure(log, legs, out_dir / f"fig{2 + first}_forces_{suffix}.png", 2 + first),
            _joint_figure(log, legs, out_dir / f"fig{4 + first}_joint_angles_{suffix}.png",
                          f"Fig. {4 + first}: joint angles and tracking errors",
                          "q", "rad", q_des),
            _joint_figure(log, legs, out_dir / f"fig{6 + first}_joint_velocities_{suffix}.png",
                          f"Fig. {6 + first}: joint velocities", "v", "rad/s"),
            _joint_figure(log, legs, out_dir / f"fig{8 + first}_torques_{suffix}.png",
                          f"Fig. {8 + first}: joint torques", "tau", "N·m",
                          limits=robot.effort_limits),
        ]
    written.append(theta_figure(log, out_dir / "fig10_theta_hat.png", robot))
    written.append(network_error_figure(log, out_dir / "fig11_network_vs_qp.png"))
    return written + write_gait_figures(log, out_dir)
