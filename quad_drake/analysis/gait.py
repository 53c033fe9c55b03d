"""The walk's figures from a run's log.npz, as PNG files.

``write_gait_figures(log, out_dir)`` writes, in ``out_dir``, for a log
whose motion plans a swing:

* gait_diagram.png: per leg, the planned stance (light bars) and the
  measured contact (dark bars) over time;
* gait_support_polygons.png: top view of the feet, the support polygon in
  the middle of every swing and the whole robot's CoM track (truth);
* gait_stability_margin.png: the static stability margin (signed distance
  of the true CoM projection inside the measured support polygon) vs time;
* gait_progress.png: forward position and speed of the trunk, measured
  (truth) and planned;
* gait_velocity.png (a planned velocity, a dynamic gait's command): the
  true trunk's forward and lateral velocity in its heading frame and its
  yaw rate against the plan's.
"""

import numpy as np

from quad_drake.analysis.metrics import heading_velocity, is_walk
from quad_drake.analysis.plotting import LEG_TITLES, plt, save_figure
from quad_drake.conventions import LEG_NAMES
from quad_drake.statics import convex_hull


def _intervals(t, flags):
    """(start, duration) of each run of flags > 0.5."""
    on = np.concatenate([[False], flags > 0.5, [False]])
    edges = np.flatnonzero(np.diff(on.astype(int)))
    t_end = np.append(t, t[-1])
    return [(t_end[a], t_end[b] - t_end[a]) for a, b in zip(edges[::2], edges[1::2])]


def gait_diagram(log, path):
    t = log["t"]
    fig, ax = plt.subplots(figsize=(11, 3.2))
    for row, leg in enumerate(LEG_NAMES):
        y = len(LEG_NAMES) - 1 - row
        ax.broken_barh(_intervals(t, log["contact_planned"][:, row]), (y - 0.35, 0.7),
                       facecolors="#bcd4ee", label="planned stance" if row == 0 else None)
        ax.broken_barh(_intervals(t, log["contact"][:, row]), (y - 0.15, 0.3),
                       facecolors="#1f4e79", label="measured contact" if row == 0 else None)
    ax.set_yticks(range(len(LEG_NAMES)), [LEG_TITLES[name] for name in reversed(LEG_NAMES)])
    ax.set_xlabel("time (s)")
    ax.set_title("Gait diagram: planned stance and measured contact")
    ax.legend(loc="upper right", fontsize=8)
    return save_figure(fig, path)


def support_polygons(log, path):
    t = log["t"]
    feet = log["p_WF"].reshape(-1, 4, 3)[:, :, :2]
    fig, ax = plt.subplots(figsize=(11, 4.5))
    swinging = (log["contact_planned"] < 0.5).any(axis=1)
    # The middle sample of every planned swing.
    for start, duration in _intervals(t, swinging):
        i = int(np.searchsorted(t, start + duration / 2))
        down = log["contact"][i] > 0.5
        if down.sum() >= 3:
            hull = convex_hull(feet[i, down])
            ax.fill(hull[:, 0], hull[:, 1], alpha=0.05, color="tab:blue")
            closed = np.vstack([hull, hull[:1]])
            ax.plot(closed[:, 0], closed[:, 1], "-", color="tab:blue", lw=0.5, alpha=0.6)
            ax.plot(*log["p_WCoM"][i, :2], "o", color="tab:red", markersize=4)
    for leg, name in enumerate(LEG_NAMES):
        on = log["contact"][:, leg] > 0.5
        ax.plot(feet[on, leg, 0], feet[on, leg, 1], ".", markersize=2, label=f"{name} foot")
    ax.plot(log["p_WCoM"][:, 0], log["p_WCoM"][:, 1], "-", color="tab:red", lw=1,
            label="CoM (truth); dots: mid-swing")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Top view: support polygons in the middle of each swing, CoM track")
    ax.legend(fontsize=7, loc="upper left", ncol=3)
    return save_figure(fig, path)


def stability_margin(log, path):
    t = log["t"]
    margin = log["stability_margin"]
    fig, ax = plt.subplots(figsize=(11, 3.2))
    ax.plot(t, margin, lw=1)
    ax.axhline(0.0, color="k", lw=0.8)
    late = np.isfinite(margin) & (t > 0.05)
    if late.any():
        i = np.flatnonzero(late)[np.argmin(margin[late])]
        ax.plot(t[i], margin[i], "v", color="tab:red",
                label=f"least: {margin[i] * 100:.1f} cm at {t[i]:.2f} s")
        ax.legend(fontsize=8)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("margin (m)")
    ax.set_title("Static stability margin: true CoM inside the measured support polygon")
    return save_figure(fig, path)


def progress(log, path):
    t = log["t"]
    x = log["p_WB"][:, 0] - log["p_WB"][0, 0]
    x_des = log["p_WB_des"][:, 0]
    fig, axes = plt.subplots(2, 1, figsize=(11, 5), sharex=True)
    axes[0].plot(t, x, label="measured (truth)")
    axes[0].plot(t, x_des, "--", label="planned")
    axes[0].set_ylabel("forward position (m)")
    axes[0].legend(fontsize=8)
    # Speeds over 0.5 s windows: the planned trunk surges within a cycle.
    window = max(1, int(round(0.5 / np.median(np.diff(t)))))
    kernel = np.ones(window) / window
    for values, style, label in ((x, "-", "measured"), (x_des, "--", "planned")):
        speed = np.gradient(values, t)
        axes[1].plot(t, np.convolve(speed, kernel, mode="same"), style,
                     label=f"{label} (0.5 s mean)")
    axes[1].set_ylabel("forward speed (m/s)")
    axes[1].set_xlabel("time (s)")
    axes[1].legend(fontsize=8)
    fig.suptitle("Forward progress of the trunk")
    return save_figure(fig, path)


def velocity(log, path):
    t = log["t"]
    yaw = log["rpy_WB"][:, 2]
    fig, axes = plt.subplots(3, 1, figsize=(11, 6.5), sharex=True)
    for row, label in enumerate(("forward", "lateral")):
        for key, style, name in (("v_WB", "-", "truth"), ("v_WB_des", "--", "planned")):
            axes[row].plot(t, heading_velocity(log[key], yaw)[:, row], style, lw=1, label=name)
        axes[row].set_ylabel(f"{label} (m/s)")
        axes[row].legend(fontsize=8, loc="upper right")
    axes[2].plot(t, np.gradient(np.unwrap(yaw), t), "-", lw=1, label="truth")
    axes[2].plot(t, log["yaw_WB_des"][:, 1], "--", label="planned")
    axes[2].set_ylabel("yaw rate (rad/s)")
    axes[2].set_xlabel("time (s)")
    axes[2].legend(fontsize=8, loc="upper right")
    fig.suptitle("Trunk velocity in its heading frame against the command")
    return save_figure(fig, path)


def write_gait_figures(log, out_dir) -> list:
    """The figures of this module into ``out_dir`` (none for a log without a
    planned swing); returns their paths."""
    if not is_walk(log):
        return []
    paths = [gait_diagram(log, out_dir / "gait_diagram.png"),
             support_polygons(log, out_dir / "gait_support_polygons.png"),
             stability_margin(log, out_dir / "gait_stability_margin.png"),
             progress(log, out_dir / "gait_progress.png")]
    if "yaw_WB_des" in log and np.abs(log["v_WB_des"]).max() > 0:
        paths.append(velocity(log, out_dir / "gait_velocity.png"))
    return paths
