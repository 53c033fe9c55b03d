"""The logged signals: one table from which ``log.npz``, its documentation
and the tests' array widths all come.

Each signal is sampled at the scenario's ``log_rate`` from an output port of
the closed-loop diagram (``source`` = "system.port", the first ``width``
entries of that port), or derived from other signals after the run
(``source`` None; ``quad_drake.simulation.collect_log``). Arrays in
``log.npz`` are time-major: (n,) for ``t``, (n, width) for every other key.
"""

from dataclasses import dataclass

from pydrake.systems.primitives import LogVectorOutput, Multiplexer


@dataclass(frozen=True)
class Signal:
    """One key of log.npz."""

    key: str
    # Columns per sample; 0 for a 1-D array of one number per sample.
    width: int
    unit: str
    meaning: str
    # "system.port" of the diagram, or None for a signal derived after the run.
    source: str | None
    # The port's whole width where it depends on the robot (θ̂: 4 K,
    # ``conventions.THETA_COLUMNS``); ``width`` is the paper robot's.
    per_robot: bool = False


SIGNALS = (
    Signal("t", 0, "s", "sample times", None),
    Signal("q", 12, "rad", "measured joint positions, leg-major", "station.q"),
    Signal("v", 12, "rad/s", "measured joint velocities", "station.v"),
    Signal("p_WB", 3, "m", "trunk frame origin in the world (the paper robot's trunk CoM) (truth)",
           "station.p_WB"),
    Signal("rpy_WB", 3, "rad", "trunk roll, pitch, yaw (truth)", "station.rpy_WB"),
    Signal("rpy_DB", 3, "rad", "the trunk's roll, pitch, yaw from its designed attitude D on "
           "the true terrain (trunk_attitude; rpy_WB for a level design) (truth)", None),
    Signal("v_WB", 3, "m/s", "trunk frame origin's velocity in the world (truth)",
           "station.v_WB"),
    Signal("p_WB_est", 3, "m", "the belief's trunk position (trunk_estimator: the legs' "
           "Kalman filter; starts at the truth)", "trunk_estimator.p_WB_est"),
    Signal("v_WB_est", 3, "m/s", "the belief's trunk velocity in the world",
           "trunk_estimator.v_WB_est"),
    Signal("rpy_WB_est", 3, "rad", "the belief's trunk roll, pitch (the IMU's attitude "
           "filter) and yaw (the gyro's integral: unobservable)", "trunk_estimator.rpy_WB_est"),
    Signal("F_meas", 12, "N", "measured ground force on each foot, [f_o, f_t, f_n] per foot "
           "in its believed contact frame (the sensors measure in the world frame, the "
           "world's on flat ground)", "station.F_meas"),
    Signal("x_foot", 12, "m", "the belief's foot positions in the hip frames, as foot_sensing "
           "gives them (exact: the foot sensor; encoders, adapted: A(q) θ)", "foot_estimator.x_foot"),
    Signal("x_foot_true", 12, "m", "true foot positions in the hip frames (truth)",
           "station.x_foot_true"),
    Signal("tau", 12, "N·m", "commanded joint torques", "controller.tau"),
    Signal("tau_applied", 12, "N·m", "joint torques the plant applied: the commanded ones "
           "within the actuators' effort limits, as of the last plant step",
           "station.tau_applied"),
    Signal("f_ext", 3, "N", "push force in the world frame", "station.f_ext_W"),
    Signal("p_WQ", 3, "m", "push application point in the world", "station.p_WQ"),
    Signal("p_WF", 12, "m", "foot centres in the world (truth)", "station.p_WF"),
    Signal("p_WCoM", 3, "m", "the whole robot's centre of mass in the world (truth)",
           "station.p_WCoM"),
    Signal("contact", 4, "1", "1 if the foot touches the ground (truth)", "station.contact_true"),
    Signal("contact_meas", 4, "1", "the belief's contact flags: the measured normal force "
           "with hysteresis (contact_detection)", "contact_estimator.contact"),
    Signal("v_slip", 4, "m/s", "each foot's slip speed at its ground contact (truth; a rolling "
           "sphere foot does not slip)", "station.v_slip"),
    Signal("stability_margin", 0, "m", "static stability margin: the signed distance of the "
           "true CoM's ground projection inside the support polygon of the feet on the ground "
           "(negative outside; minus the distance to a segment with two feet; NaN with none)",
           None),
    Signal("F_des", 12, "N", "the desired foot forces the controller applies, [f_o, f_t, f_n] "
           "per foot in its believed contact frame (the world's on flat ground): the force "
           "optimizer's F_g^d, or a controller's own (!BalanceQp's QP)",
           "force_optimizer.F_des"),
    Signal("friction_ratio_measured", 4, "1", "each foot's |f_tangent| / f_n of F_meas about "
           "the true ground normal under the foot (truth), where the foot is truly down, "
           "fully loaded by the plan and carries at least a tenth of those feet's mean normal "
           "force; NaN elsewhere", None),
    Signal("F_qp", 12, "N", "the reference QP solved for the network's W, p_CF and stance at "
           "each sample, in F_des's frames; NaN where it has no solution, and throughout "
           "with the convex MPC", None),
    Signal("W", 6, "N, N·m", "wrench the network balances, about the nominal CoM: the desired "
           "one as sampled, or where no admissible force supplies it the closest one that can",
           "resistible_wrench.W"),
    Signal("feasible", 0, "1", "1 where the sampled desired wrench was resistible by the "
           "stance feet", "resistible_wrench.feasible"),
    Signal("leg_statics", 48, "m/rad, N·m", "per leg the believed foot Jacobian Ĵ(q; θ̂) "
           "(3 × 3, row-major) and gravity torque τ_g (3) as sampled for the force problem's "
           "torque-limit rows; zero where the robot has none that can bind",
           "sampled_leg_statics.y"),
    Signal("p_CF", 12, "m", "foot contact points relative to the nominal CoM, as sampled for "
           "the network", "sampled_p_CF.y"),
    Signal("stance", 4, "1", "each foot's load weight in the network's problem: 0 out of it, 1 "
           "in full stance, ramping between (its cost weighted by 1 / the weight)",
           "stance_load.load"),
    Signal("contact_planned", 4, "1", "1 for a foot the motion plans on the ground",
           "motion.contact_planned"),
    Signal("load_planned", 4, "1", "each foot's planned load weight: 1 in full stance, ramping "
           "to 0 before a lift-off and back after a touchdown", "motion.load_planned"),
    Signal("w_ext", 6, "N, N·m", "the push wrench the force optimizer assumes, [force; moment "
           "about the nominal CoM]: measured, estimated or zero (push_knowledge), as "
           "sampled for the network", "sampled_w_ext_C.y"),
    Signal("w_ext_error", 6, "N, N·m", "w_ext minus the true push's wrench about the same "
           "point (with an estimated push, also the weight the nominal model misses)", None),
    Signal("x_des", 12, "m", "desired foot positions in the hip frames", "motion.x_des"),
    Signal("p_WB_des", 3, "m", "the motion's planned trunk position (the world frame with the "
           "trunk's start below its origin)", "motion.p_WB_des"),
    Signal("v_WB_des", 3, "m/s", "the motion's planned trunk velocity (a gait's: its velocity "
           "command within its acceleration bound)", "motion.v_WB_des"),
    Signal("yaw_WB_des", 2, "rad, rad/s", "the motion's planned trunk yaw and yaw rate (a "
           "gait's turn; zero otherwise)", "motion.yaw_WB_des"),
    Signal("theta_hat", 12, "m", "the controller's link lengths θ̂, leg-major (w, L2, L3; "
           "a widened leg's (w, p1z, p2x, L2, p3x, L3): n × 24)", "controller.theta_hat",
           per_robot=True),
    Signal("tau_contact", 12, "N·m", "joint-torque-sensor reading Jᵀ F_meas",
           "station.tau_contact"),
    Signal("e_J", 12, "N·m", "force projection error Ĵ(q; θ̂)ᵀ F_meas − Jᵀ F_meas, eq. (31)",
           None),
)
SIGNALS_BY_KEY = {signal.key: signal for signal in SIGNALS}


def add_logger(builder, period, sources=None):
    """One ``VectorLogSink`` of every port-sourced signal stacked by a
    ``Multiplexer`` (one periodic event instead of one per signal), sampled
    every ``period`` s; ``sources`` (key -> OutputPort) replaces a signal's
    source. Returns (logger, {key: its columns in the log's data}). The
    diagram's systems must already be in ``builder``."""
    ports, log_columns, start = [], {}, 0
    sources = sources or {}
    for signal in SIGNALS:
        if signal.source is None:
            continue
        system_name, port_name = signal.source.split(".")
        port = sources.get(signal.key) or builder.GetSubsystemByName(
            system_name).GetOutputPort(port_name)
        if port.size() < max(signal.width, 1):
            raise ValueError(f"signal {signal.key}: {signal.source} has {port.size()} "
                             f"entries, fewer than its width {signal.width}")
        ports.append(port)
        width = port.size() if signal.per_robot else signal.width
        log_columns[signal.key] = slice(start, start + width) if width else start
        start += port.size()
    stack = builder.AddNamedSystem(
        "logged_signals", Multiplexer([port.size() for port in ports]))
    for i, port in enumerate(ports):
        builder.Connect(port, stack.get_input_port(i))
    return LogVectorOutput(stack.get_output_port(), builder, period), log_columns


def markdown_table() -> str:
    """The table of log.npz keys, as docs/outputs.md shows it."""
    lines = ["| key | shape | unit | meaning |", "|---|---|---|---|"]
    for s in SIGNALS:
        shape = "n" if s.width == 0 else f"n × {s.width}"
        source = f" (`{s.source}`)" if s.source else " (derived after the run)"
        lines.append(f"| `{s.key}` | {shape} | {s.unit} | {s.meaning}{source} |")
    return "\n".join(lines)
