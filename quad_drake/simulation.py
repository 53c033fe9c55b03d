"""Runs a scenario and writes its outputs: log.npz, summary.json, recording.html.

Outputs of a run in ``out_dir`` (documented in the README):

* ``log.npz``: the signals of ``quad_drake.signals``, written even when the
  run stops early, so nothing simulated is lost;
* ``summary.json``: scenario name, resolved scenario, simulated and wall
  time, real-time factor, status, the ``metrics`` of
  ``quad_drake.analysis.metrics`` and the ``controller``'s diagnostics
  (``controller_diagnostics``);
* ``recording.html``: self-contained Meshcat recording (unless disabled);
* ``figures/``: the paper's Figs. 2–9 and more (``quad_drake.analysis.figures``).
"""

import json
import math
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.math import RollPitchYaw
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from threadpoolctl import threadpool_limits

from quad_drake.analysis.figures import write_figures
from quad_drake.analysis.metrics import run_metrics
from quad_drake.control.kinematics import foot_jacobian
from quad_drake.conventions import LEG_SIDES
from quad_drake.files import atomic_path, write_atomically
from quad_drake.forces.convex_mpc import ConvexMpc
from quad_drake.forces.network import reference_forces
from quad_drake.forces.optimizer import contact_frame_rotation
from quad_drake.forces.wrench import NominalCom
from quad_drake.scenario import Scenario, scenario_to_yaml
from quad_drake.signals import SIGNALS_BY_KEY
from quad_drake.statics import support_margin
from quad_drake.station import build_diagram
from quad_drake.terrain import designed_attitude
from quad_drake.conventions import rpy_of_rotation
from quad_drake.visualization import robot_size, start_meshcat, walk_camera


STATUS_INTERRUPTED = "stopped: interrupted by the user (SIGINT)"
STATUS_TERMINATED = "stopped: terminated (SIGTERM)"


class RunMonitor:
    """The checks a run makes between the simulator's advances, every
    ``check_period`` of simulated time (the log's samples, so that the time
    of a fall or a divergence does not depend on the machine's speed; no
    Python call per plant step): percent done and real-time factor, at most
    a few times a second; a NaN or ±inf in a continuous state or a logged
    signal (``diverged``); the trunk's fall (``fell_at``: its origin below
    ``fall_height`` over the true ``terrain`` under it; ``turned_over_at``:
    its z axis below the horizontal, at any height); SIGINT or SIGTERM
    (``signalled``)."""

    def __init__(self, built, name, duration, stream, fall_height, check_period,
                 infeasible_after=math.inf, terrain=None):
        self._built = built
        self._station = built.station
        self._name = name
        self._duration = duration
        self._stream = stream
        self._fall_height = fall_height
        self._terrain = terrain
        self.check_period = check_period
        self._start = time.perf_counter()
        self._next_print = self._start
        self.fell_at = None
        self.turned_over_at = None
        # The desired wrench unresistible since (s), and the run's stop for
        # it: (since, at, why).
        self._infeasible_after = infeasible_after
        self._infeasible_since = None
        self.infeasible = None
        self._resistible = built.diagram.GetSubsystemByName("resistible_wrench")
        # STATUS_INTERRUPTED or STATUS_TERMINATED once a signal came.
        self.stop_status = None
        # "<system>: <what>" of the first non-finite value, and its time.
        self.diverged = None
        self._logged = built.diagram.GetSubsystemByName("logged_signals")
        self._stateful = [system for system in built.diagram.GetSystems()
                          if system.num_continuous_states()]

    def signalled(self, signum, frame):
        """A signal handler: the run stops at the next check. Raising from
        the handler instead would surface inside whatever callback runs
        (a compiled kernel turns it into a SystemError)."""
        self.stop_status = (STATUS_INTERRUPTED if signum == signal.SIGINT
                            else STATUS_TERMINATED)

    def _check_feasible(self, root_context, t) -> bool:
        """True once the sampled desired wrench has been unresistible for
        longer than ``infeasible_after``, with ``infeasible`` set."""
        context = self._resistible.GetMyContextFromRoot(root_context)
        if self._resistible.feasible_output.Eval(context)[0] > 0.5:
            self._infeasible_since = None
            return False
        if self._infeasible_since is None:
            self._infeasible_since = t
        if t - self._infeasible_since <= self._infeasible_after:
            return False
        self.infeasible = (self._infeasible_since, t, self._resistible.reason(context))
        return True

    def __call__(self, root_context) -> bool:
        """The checks at ``root_context``; True if the run must end (why:
        ``stop_status``, ``diverged`` or ``fell_at``)."""
        t = root_context.get_time()
        if self.stop_status is not None:
            return True
        for system in self._stateful:
            x = system.GetMyContextFromRoot(root_context).get_continuous_state_vector()
            values = x.CopyToVector()
            # One product instead of a NaN mask: a NaN or ±inf entry makes
            # x·x non-finite (so may an entry above 1e154; the search then
            # finds no entry and the run goes on).
            if not math.isfinite(values.dot(values)):
                bad = np.flatnonzero(~np.isfinite(values))
                if len(bad):
                    self.diverged = (f"{system.get_name()}: state entry {bad[0]} of "
                                     f"{x.size()} is {values[bad[0]]}", t)
                    return True
        logged = self._logged.get_output_port().Eval(
            self._logged.GetMyContextFromRoot(root_context))
        bad = ([] if math.isfinite(logged.dot(logged))
               else np.flatnonzero(~np.isfinite(logged)))
        if len(bad):
            column = int(bad[0])
            key = next(k for k, c in self._built.log_columns.items()
                       if (c.start <= column < c.stop if isinstance(c, slice) else c == column))
            self.diverged = (f"logged signal {key} ({SIGNALS_BY_KEY[key].source}) is "
                             f"{logged[column]}", t)
            return True
        station = self._station
        p_WB = station.GetOutputPort("p_WB").Eval(
            station.GetMyContextFromRoot(root_context))
        if trunk_fell(p_WB, self._terrain, self._fall_height):
            self.fell_at = t
            return True
        roll, pitch, _ = station.GetOutputPort("rpy_WB").Eval(
            station.GetMyContextFromRoot(root_context))
        if math.cos(roll) * math.cos(pitch) < 0.0:
            # The trunk's z axis below the horizontal: on its back or side,
            # whatever its height (a stance the model's joints cannot hold
            # flips it at the start without lowering it).
            self.turned_over_at = t
            return True
        if self._infeasible_after < math.inf and self._check_feasible(root_context, t):
            return True
        if self._stream is not None:
            now = time.perf_counter()
            if now >= self._next_print:
                self._next_print = now + 0.5
                rtf = t / max(now - self._start, 1e-9)
                self._stream.write(
                    f"\r[{self._name}] {100 * t / self._duration:5.1f}%  "
                    f"t = {t:6.2f} / {self._duration:.2f} s  "
                    f"real-time factor {rtf:5.2f}")
                self._stream.flush()
        return False


def trunk_fell(p_WB, terrain, fall_height) -> bool:
    """Whether the trunk frame's origin p_WB (m) is below ``fall_height``
    (m) over the true ``terrain`` under it (None: the plane z = 0)."""
    ground = 0.0 if terrain is None else terrain.height_at(p_WB[:2])
    return p_WB[2] - ground < fall_height


def advance_checked(simulator, monitor: RunMonitor, duration):
    """``simulator.AdvanceTo(duration)`` in steps of ``monitor.check_period``
    (at k · period, the log's own sample times, so that no plant step is
    split), running ``monitor`` after each until it asks to stop."""
    context = simulator.get_context()
    period = monitor.check_period
    k = math.floor(context.get_time() / period) + 1
    while context.get_time() < duration:
        simulator.AdvanceTo(min(k * period, duration))
        k += 1
        if monitor(context):
            return


def _one_line(error, limit=300) -> str:
    """An exception's message as one line of at most ``limit`` characters
    (a solver's message can spell out a whole problem)."""
    text = " ".join(str(error).split())
    return text if len(text) <= limit else text[:limit - 1] + "…"


def force_projection_error(q, theta_hat, F, tau_contact) -> np.ndarray:
    """e_J = Ĵᵀ F − Jᵀ F of eq. (31) for logged samples (n × 12, N·m)."""
    n = len(q)
    J_hat = foot_jacobian(q.reshape(-1, 3), theta_hat.reshape(-1, theta_hat.shape[-1] // 4),
                          np.tile(LEG_SIDES, n))
    projected = np.einsum("kji,kj->ki", J_hat, F.reshape(-1, 3))
    return projected.reshape(n, 12) - tau_contact


def true_push_wrench(logs, nominal) -> np.ndarray:
    """The true push's wrench about the nominal CoM C (n × 6: force (N) and
    moment (N·m), world frame), from the logged push and the trunk's true
    pose, to compare with the wrench the force optimizer assumed."""
    com = NominalCom(nominal)
    p_WC = np.array([p_WB + RollPitchYaw(rpy).ToRotationMatrix().matrix() @ com(q)
                     for p_WB, rpy, q in zip(logs["p_WB"], logs["rpy_WB"], logs["q"])])
    f = logs["f_ext"]
    return np.hstack([f, np.cross(logs["p_WQ"] - p_WC.reshape(-1, 3), f)])


def friction_ratios(logs, F_meas_W, terrain) -> np.ndarray:
    """``friction_ratio_measured`` (n × 4): |f_tangent| / f_n of the
    world-frame measured forces ``F_meas_W`` about the true ``terrain``'s
    normal under each foot's true centre, where the foot is truly down, the
    plan loads it fully and it carries at least a tenth of those feet's mean
    normal force; NaN elsewhere."""
    F = F_meas_W.reshape(-1, 4, 3)
    n = np.array([[terrain.normal_at(p[:2]) for p in feet]
                  for feet in logs["p_WF"].reshape(-1, 4, 3)]).reshape(F.shape)
    f_n = np.einsum("ijk,ijk->ij", F, n)
    tangent = np.linalg.norm(F - f_n[..., None] * n, axis=2)
    counted = (logs["contact"] > 0.5) & (logs["load_planned"] >= 1.0) & (f_n > 0)
    # A foot carrying under a tenth of the counted feet's mean normal force
    # (the light diagonal of a three-leg phase) states its friction
    # within its force noise, not what the stance needs.
    mean = np.where(counted, f_n, 0.0).sum(axis=1) / np.maximum(counted.sum(axis=1), 1)
    counted &= f_n >= 0.1 * mean[:, None]
    return np.where(counted, tangent / np.where(counted, f_n, 1.0), np.nan)


def stability_margins(logs) -> np.ndarray:
    """The ``stability_margin`` of every sample (n, m)."""
    feet = logs["p_WF"].reshape(-1, 4, 3)[:, :, :2]
    return np.array([support_margin(f[c > 0.5], p[:2]) for f, c, p in
                     zip(feet, logs["contact"], logs["p_WCoM"])])


def collect_log(built, context, scenario: Scenario, diverged=False) -> dict:
    """The logger's samples, and the derived signals, keyed as
    ``quad_drake.signals.SIGNALS``; for a ``diverged`` run, the samples
    before the first with a non-finite value (the divergence is found at
    a sample, after the logger took it)."""
    log = built.logger.FindLog(context)
    data = log.data().T
    times = log.sample_times()
    if diverged:
        finite = np.isfinite(data).all(axis=1)
        end = len(data) if finite.all() else int(np.argmin(finite))
        data, times = data[:end], times[:end]
    logs = {"t": times.copy()}
    for key, columns in built.log_columns.items():
        logs[key] = data[:, columns].copy()
    belief = scenario.belief()
    R_WC = belief.contact_frames()
    F_meas_W = logs["F_meas"] if R_WC is None else logs["F_meas"] @ contact_frame_rotation(
        R_WC).T
    logs["e_J"] = force_projection_error(
        logs["q"], logs["theta_hat"], F_meas_W, logs["tau_contact"])
    # The network's reference; the MPC's forces answer a horizon, not the
    # sample's wrench (and with two feet down that wrench has no solution).
    force_problem = scenario.force_problem()
    logs["F_qp"] = (np.full_like(logs["F_des"], np.nan)
                    if isinstance(force_problem, ConvexMpc) else reference_forces(
        force_problem, logs["W"], logs["p_CF"], logs["stance"],
        force_problem.torque_rows(belief), logs["leg_statics"], R_WC))
    logs["friction_ratio_measured"] = friction_ratios(logs, F_meas_W, scenario.terrain)
    logs["w_ext_error"] = logs["w_ext"] - true_push_wrench(logs, belief)
    logs["stability_margin"] = stability_margins(logs)
    logs["rpy_DB"] = attitude_from_design(logs["rpy_WB"], designed_attitude(
        scenario.terrain, scenario.trunk_attitude))
    return logs


def attitude_from_design(rpy_WB, R_WD) -> np.ndarray:
    """Roll, pitch, yaw (n × 3, rad) of R_DB = R_WDᵀ R_WB for each sample of
    ``rpy_WB`` (n × 3): the trunk from its designed attitude ``R_WD``
    (a copy where that is the identity)."""
    if np.array_equal(R_WD, np.eye(3)):
        return rpy_WB.copy()
    return np.array([rpy_of_rotation(R_WD.T @ RollPitchYaw(rpy).ToRotationMatrix().matrix())
                     for rpy in rpy_WB]).reshape(-1, 3)


@dataclass
class SimulationResult:
    """What one simulated scenario produced."""

    # The built diagram (quad_drake.station.QuadrupedDiagram).
    built: object
    context: object
    # log.npz content, keyed as quad_drake.signals.SIGNALS.
    logs: dict
    # "completed", or "stopped: <why>".
    status: str
    simulated_time: float
    wall_time: float
    # The simulator's event dispatches: {"steps", "discrete_updates",
    # "publishes", "unrestricted_updates"} (each dispatch serves every
    # system with an event due then).
    simulator_counts: dict = field(default_factory=dict)


def simulate(scenario: Scenario, meshcat=None, scenario_name="scenario",
             progress_stream=None) -> SimulationResult:
    """Builds and simulates ``scenario``; never raises for a failed run:
    the failure is in ``status`` and the logs hold what was simulated."""
    built = build_diagram(scenario, meshcat)
    simulator = Simulator(built.diagram)
    ApplySimulatorConfig(scenario.simulator_config, simulator)
    context = simulator.get_mutable_context()
    built.diagram.SetRandomContext(context, RandomGenerator(scenario.random_seed))
    # The fall is checked at the log's samples, when the truth is computed
    # for the logger anyway.
    monitor = RunMonitor(built, scenario_name, scenario.duration,
                        progress_stream, scenario.fall_height_m(),
                        check_period=scenario.period_of(scenario.log_rate),
                        infeasible_after=(math.inf if scenario.infeasible_after is None
                                          else scenario.infeasible_after),
                        terrain=scenario.terrain)
    status = "completed"
    wall_start = time.perf_counter()
    # Ctrl-C (also for a run started in the background, where the shell
    # ignores SIGINT) and SIGTERM end the run with what was simulated; only
    # the main thread takes signals (a Dask worker runs tasks in another).
    in_main_thread = threading.current_thread() is threading.main_thread()
    if in_main_thread:
        handlers = (signal.signal(signal.SIGINT, monitor.signalled),
                    signal.signal(signal.SIGTERM, monitor.signalled))
    try:
        # One BLAS thread: every product of the diagram is small (the MPC's
        # at most 130 × 120), and OpenBLAS's threads cost more than they
        # save there (docs/design.md, "Speed").
        with threadpool_limits(limits=1, user_api="blas"):
            simulator.Initialize()
            advance_checked(simulator, monitor, scenario.duration)
        if monitor.stop_status is not None:
            status = monitor.stop_status
        elif monitor.fell_at is not None:
            status = (f"stopped: trunk fell below {scenario.fall_height_m()} m over the "
                      f"ground at t = {monitor.fell_at:.3f} s")
        elif monitor.turned_over_at is not None:
            status = (f"stopped: trunk turned over (its z axis below the horizontal) at "
                      f"t = {monitor.turned_over_at:.3f} s")
        elif monitor.diverged is not None:
            message, t = monitor.diverged
            status = f"diverged: {message} at t = {t:.4f} s"
        elif monitor.infeasible is not None:
            since, t, why = monitor.infeasible
            status = (f"infeasible: the desired wrench was not resistible by the stance feet "
                      f"from t = {since:.3f} s to {t:.3f} s: {why}")
    except RuntimeError as e:
        status = f"stopped: {_one_line(e)} at t = {context.get_time():.4f} s"
        # A non-finite state that reached the plant before the next check
        # (Drake refuses a NaN actuation): name the system it came from.
        # The checks evaluate the logged signals, which may raise the same.
        try:
            monitor(context)
        except Exception:
            pass
        if monitor.diverged is not None:
            message, t = monitor.diverged
            status = f"diverged: {message} at t = {t:.4f} s ({_one_line(e)})"
    except Exception as e:
        # An error raised inside a Python system reaches here with its own
        # type; the run still ends with its log saved.
        status = f"stopped: {type(e).__name__}: {_one_line(e)} at t = {context.get_time():.4f} s"
    finally:
        if in_main_thread:
            signal.signal(signal.SIGINT, handlers[0])
            signal.signal(signal.SIGTERM, handlers[1])
    wall_time = time.perf_counter() - wall_start
    if progress_stream is not None:
        progress_stream.write("\n")
    return SimulationResult(
        built=built, context=context,
        logs=collect_log(built, context, scenario, diverged=monitor.diverged is not None),
        status=status, simulated_time=context.get_time(), wall_time=wall_time,
        simulator_counts={"steps": simulator.get_num_steps_taken(),
                          "discrete_updates": simulator.get_num_discrete_updates(),
                          "publishes": simulator.get_num_publishes(),
                          "unrestricted_updates": simulator.get_num_unrestricted_updates()})


def controller_diagnostics(result: SimulationResult) -> dict:
    """What a controller reports of its own work, for summary.json: a QP
    controller's solves, their wall times (s) and failures; {} for others."""
    controller = result.built.controller
    if not hasattr(controller, "solve_times"):
        return {}
    times = controller.solve_times()
    failures = controller.GetOutputPort("qp_failures").Eval(
        controller.GetMyContextFromRoot(result.context))[0]
    return {"qp_solves": int(len(times)),
            "qp_solve_time_median_s": float(np.median(times)) if len(times) else None,
            "qp_solve_time_max_s": float(np.max(times)) if len(times) else None,
            "qp_failures": int(failures)}


def force_problem_diagnostics(result: SimulationResult) -> dict:
    """The convex MPC's solves for summary.json: their count, wall times
    (s: median, 99th percentile, largest) and failures; {} for the network."""
    mpc = result.built.diagram.GetSubsystemByName("force_optimizer")
    if not hasattr(mpc, "solve_times"):
        return {}
    times = mpc.solve_times()
    failures = mpc.GetOutputPort("mpc_failures").Eval(
        mpc.GetMyContextFromRoot(result.context))[0]
    stats = ({"mpc_solve_time_median_s": float(np.median(times)),
              "mpc_solve_time_p99_s": float(np.percentile(times, 99)),
              "mpc_solve_time_max_s": float(np.max(times))} if len(times) else {})
    return {"mpc_solves": int(len(times)), **stats, "mpc_failures": int(failures)}


def run_scenario(scenario: Scenario, out_dir, scenario_name="scenario",
                 recording=True, progress=True, figures=True) -> dict:
    """Simulates ``scenario`` and writes its outputs to ``out_dir``.

    Returns the summary (also written as summary.json). A run that fails or
    is interrupted still writes what it simulated, with the reason in
    ``status``. With ``progress``, a progress line goes to standard error.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    meshcat = start_meshcat() if recording else None
    if meshcat is not None:
        meshcat.StartRecording(frames_per_second=1.0 / scenario.period_of(
                                   scenario.recording_rate),
                               set_visualizations_while_recording=False)
    result = simulate(scenario, meshcat, scenario_name,
                      sys.stderr if progress else None)
    # Again: the folder may have been removed while the run went on.
    out_dir.mkdir(parents=True, exist_ok=True)
    with atomic_path(out_dir / "log.npz") as tmp, open(tmp, "wb") as stream:
        np.savez_compressed(stream, **result.logs)
    if figures and len(result.logs["t"]) > 1:
        write_figures(result.logs, out_dir / "figures", scenario.description())
    if meshcat is not None:
        meshcat.StopRecording()
        if len(result.logs["t"]):
            meshcat.SetCameraPose(*walk_camera(result.logs["p_WB"],
                                               robot_size(scenario.description())))
        meshcat.PublishRecording()
        write_atomically(out_dir / "recording.html", meshcat.StaticHtml())
    real_time_factor = (result.simulated_time / result.wall_time
                        if result.wall_time > 0 else None)
    summary = {
        "scenario_name": scenario_name,
        "scenario": scenario_to_yaml(scenario),
        "filled_in": scenario.filled_in(),
        "simulated_time": result.simulated_time,
        "wall_time": result.wall_time,
        "real_time_factor": real_time_factor,
        "status": result.status,
        # JSON has no NaN: a metric the log cannot tell is null.
        "metrics": {key: value if math.isfinite(value) else None for key, value in
                    run_metrics(result.logs, real_time_factor or math.nan,
                                scenario.description().effort_limits,
                                scenario.true_mass()).items()},
        "controller": controller_diagnostics(result),
        "force_problem": force_problem_diagnostics(result),
    }
    write_atomically(out_dir / "summary.json", json.dumps(summary, indent=2) + "\n")
    return summary
