"""The quad-drake command's outputs: log.npz, summary.json, recording.html."""

import base64
import json
import re

import msgpack
import numpy as np
import pytest

from conftest import named_scenario
from quad_drake.cli import main
from quad_drake.analysis.metrics import ESTIMATE_METRICS, METRICS
from quad_drake.control.fuzzy_adaptive import FuzzyAdaptiveController
from quad_drake.signals import SIGNALS
from quad_drake.simulation import simulate
from quad_drake.visualization import robot_size, walk_camera

FIGURES = ["fig2_forces_legs12.png", "fig3_forces_legs34.png",
           "fig4_joint_angles_legs12.png", "fig5_joint_angles_legs34.png",
           "fig6_joint_velocities_legs12.png", "fig7_joint_velocities_legs34.png",
           "fig8_torques_legs12.png", "fig9_torques_legs34.png",
           "fig10_theta_hat.png", "fig11_network_vs_qp.png"]


def test_simulate_writes_documented_outputs(tmp_path, capsys):
    code = main(["simulate", "--scenario_name", "stand_push",
                 "--scenario_text", "{duration: 0.3, log_rate: 100.0}",
                 "--out", str(tmp_path)])
    assert code == 0
    out_dir = tmp_path / "stand_push"
    captured = capsys.readouterr()
    assert str(out_dir) in captured.out
    assert "real-time factor" in captured.err  # the progress line

    logs = np.load(out_dir / "log.npz")
    assert sorted(logs.files) == sorted(signal.key for signal in SIGNALS)
    n = len(logs["t"])
    assert n == 31  # 0.3 s at 100 Hz, both ends included
    np.testing.assert_allclose(np.diff(logs["t"]), 0.01)
    for signal in SIGNALS:
        shape = (n, signal.width) if signal.width else (n,)
        assert logs[signal.key].shape == shape, signal.key

    assert sorted(p.name for p in (out_dir / "figures").iterdir()) == sorted(FIGURES)
    for name in FIGURES:  # real PNGs with content
        data = (out_dir / "figures" / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000

    summary = json.loads((out_dir / "summary.json").read_text())
    assert summary["scenario_name"] == "stand_push"
    assert summary["status"] == "completed"
    assert summary["simulated_time"] == 0.3
    assert summary["real_time_factor"] > 0
    assert "duration: 0.3" in summary["scenario"]
    # The metrics of the run, every one a number: the robot stood.
    assert list(summary["metrics"]) == list(METRICS) + list(ESTIMATE_METRICS)
    assert summary["metrics"]["foot_rms_m"] < 0.01
    assert summary["metrics"]["max_tilt_deg"] < 2.0

    html = (out_dir / "recording.html").read_text()
    assert "<html" in html.lower()
    # Self-contained: no script or style sheet is fetched from anywhere.
    assert not re.search(r"<script[^>]*\bsrc=", html)
    assert not re.search(r"<link[^>]*\bhref=", html)
    # Its scene travels as base64 data URIs; it holds the robot, the contact
    # forces, the push arrow, and an animation of them.
    assert not re.search(r"fetch\(\"(?!data:)", html)
    scene = b"".join(base64.b64decode(blob) for blob in
                     re.findall(r'base64,([A-Za-z0-9+/=]+)"', html))
    for path in (b"/drake/visualizer/quadruped/trunk",
                 b"/drake/contact_forces/point/FL_shank", b"/push/shaft",
                 b"set_animation"):
        assert path in scene, path
    # The camera frames the run: it looks at the centre of the trunk's path
    # (in three.js's y-up coordinates: Drake's (x, y, z) is (x, z, -y)).
    targets = [msgpack.unpackb(base64.b64decode(blob))["value"] for blob in
               re.findall(r'base64,([A-Za-z0-9+/=]+)"', html)
               if b"set_target" in base64.b64decode(blob)]
    p_WB = logs["p_WB"]
    centre = 0.5 * (p_WB.min(axis=0) + p_WB.max(axis=0))
    np.testing.assert_allclose(targets[-1], [centre[0], centre[2], -centre[1]], atol=1e-12)


def test_the_recordings_camera_holds_the_whole_walk_and_the_robot():
    # Every point of the trunk's path, and a robot-sized sphere about it,
    # lies inside the camera's 75° cone around its view line.
    t = np.linspace(0.0, 10.0, 101)
    for p_WB, size in ((np.c_[0.5 * t, 0.1 * np.sin(t), 0.3 + 0 * t], 0.35),
                       (np.c_[0 * t, 0 * t, 0.25 + 0 * t], 0.1),
                       (np.c_[-0.2 * t, 0.3 * t, 1.0 + 0.01 * t], 1.2)):
        camera, target = walk_camera(p_WB, size)
        view = (target - camera) / np.linalg.norm(target - camera)
        for p in p_WB:
            for offset in size * np.vstack([np.eye(3), -np.eye(3)]):
                ray = p + offset - camera
                angle = np.arccos(ray @ view / np.linalg.norm(ray))
                assert angle < np.radians(37.5), (p, offset)
        # And no farther than the margin needs: a standing robot fills it.
        if np.ptp(p_WB, axis=0).max() == 0.0:
            np.testing.assert_allclose(np.linalg.norm(camera - target),
                                       1.15 * size / np.sin(np.radians(37.5)))
    # The A1 is seen from closer than the paper robot.
    a1 = named_scenario("a1_stand_push").description()
    paper = named_scenario("stand_push").description()
    assert robot_size(a1) < 0.5 * robot_size(paper)
    for path, size in (([[0.0, 0.0, np.nan]], 0.3), ([[0.0, 0.0, 0.3]], 0.0)):
        with pytest.raises(ValueError, match="finite path and a positive robot size"):
            walk_camera(path, size)


def test_a_failed_run_keeps_its_log_and_says_why(tmp_path):
    # With no feedback and a controller that believes the robot weighs
    # 1 kg, the legs buckle: the run stops early.
    code = main(["simulate", "--scenario_name", "stand", "--no-recording",
                 "--no-figures", "--scenario_text",
                 "{duration: 3.0, controller: !PdGravity {kp: 0.0, kd: 0.0},"
                 " nominal_model: {link_masses: [1.0e-3, 1.0e-3, 1.0e-3], trunk_mass: 1.0}}",
                 "--out", str(tmp_path)])
    assert code == 1
    out_dir = tmp_path / "stand"
    summary = json.loads((out_dir / "summary.json").read_text())
    assert summary["status"].startswith("stopped: trunk fell")
    assert summary["simulated_time"] < 3.0
    logs = np.load(out_dir / "log.npz")
    assert logs["t"][-1] > 0.1 and logs["p_WB"][-1, 2] < 0.6
    # The fall is checked at every log sample: the run stops at the first
    # sample below fall_height (0.5 m), whatever the machine's speed.
    first_below = logs["t"][np.argmax(logs["p_WB"][:, 2] < 0.5)]
    assert f"at t = {first_below:.3f} s" in summary["status"]
    assert not (out_dir / "recording.html").exists()


def test_an_error_inside_a_system_keeps_the_log_and_says_why(monkeypatch):
    # A Python system that raises mid-run (here numpy's singular-matrix
    # error from the controller's derivatives at t ≥ 0.05 s) ends the run
    # like a fall: with its reason and what was simulated up to then.
    calc = FuzzyAdaptiveController.DoCalcTimeDerivatives

    def singular_after(self, context, derivatives):
        if context.get_time() >= 0.05:
            raise np.linalg.LinAlgError("Singular matrix")
        calc(self, context, derivatives)

    monkeypatch.setattr(FuzzyAdaptiveController, "DoCalcTimeDerivatives",
                        singular_after)
    result = simulate(named_scenario("paper", "{duration: 0.2}"))
    assert re.fullmatch(r"stopped: LinAlgError: Singular matrix at t = 0\.0[45]\d+ s",
                        result.status), result.status

    # A message that spells out a whole problem is cut to one short line.
    def verbose_after(self, context, derivatives):
        if context.get_time() >= 0.05:
            raise ValueError("the cost\n" + "x " * 5000 + "is non-convex")
        calc(self, context, derivatives)

    monkeypatch.setattr(FuzzyAdaptiveController, "DoCalcTimeDerivatives", verbose_after)
    status = simulate(named_scenario("paper", "{duration: 0.2}")).status
    assert status.startswith("stopped: ValueError: the cost x x") and "\n" not in status
    assert len(status) < 400
    assert 0.04 < result.simulated_time < 0.06
    assert 0.04 < result.logs["t"][-1] <= result.simulated_time


def test_scenario_errors_exit_2_with_the_key(tmp_path, capsys):
    code = main(["simulate", "--scenario_text", "{durationn: 1}",
                 "--out", str(tmp_path)])
    assert code == 2
    assert "durationn" in capsys.readouterr().err


def test_plot_rewrites_figures_from_a_saved_log(tmp_path, capsys):
    assert main(["simulate", "--scenario_name", "stand", "--no-recording",
                 "--no-figures", "--scenario_text", "{duration: 0.1}",
                 "--out", str(tmp_path)]) == 0
    out_dir = tmp_path / "stand"
    assert not (out_dir / "figures").exists()
    assert main(["plot", str(out_dir)]) == 0
    assert sorted(p.name for p in (out_dir / "figures").iterdir()) == sorted(FIGURES)
    assert main(["plot", str(tmp_path / "nothing")]) == 2
    # A log without a key the figures need (an older version's): one line, exit 2.
    with np.load(out_dir / "log.npz") as data:
        log = {key: data[key] for key in data.files if key != "F_des"}
    np.savez(out_dir / "log.npz", **log)
    capsys.readouterr()
    assert main(["plot", str(out_dir)]) == 2
    assert "has no 'F_des'" in capsys.readouterr().err


def test_graphviz_writes_the_built_diagram(tmp_path):
    dot = tmp_path / "diagram.dot"
    assert main(["simulate", "--scenario_name", "stand", "--no-recording",
                 "--no-figures", "--scenario_text", "{duration: 0.01}",
                 "--graphviz", str(dot), "--out", str(tmp_path)]) == 0
    text = dot.read_text()
    assert text.startswith("digraph")
    for system in ("station", "motion", "force_optimizer", "controller", "plant"):
        assert system in text, system


def test_docs_outputs_shows_the_signal_table_of_the_code():
    from pathlib import Path

    from quad_drake.signals import markdown_table

    outputs = (Path(__file__).resolve().parents[1] / "docs" / "outputs.md").read_text()
    assert markdown_table() in outputs


def test_a_recorded_run_logs_the_same_as_an_unrecorded_one(tmp_path):
    # The recording publishes at 32 Hz, which is no whole number of the
    # 1.5 ms steps: unaligned, its events split the integrator's fixed steps
    # (q then differed by 3e-6 rad and F_d by 0.35 N after 5 s of `crawl`).
    text = "{duration: 0.2}"
    assert main(["simulate", "--scenario_name", "paper", "--scenario_text", text,
                 "--no-figures", "--out", str(tmp_path)]) == 0
    recorded = np.load(tmp_path / "paper" / "log.npz")
    unrecorded = simulate(named_scenario("paper", text)).logs
    for key in ("q", "F_des", "tau", "theta_hat"):
        np.testing.assert_array_equal(recorded[key], unrecorded[key], err_msg=key)


def test_the_checks_between_advances_leave_the_run_as_one_advance_would(tmp_path):
    # simulate() advances a log period at a time and checks in between; the
    # same diagram advanced in one call must log the very same numbers, for
    # the paper's step and a 1 ms one (log periods of 4 and 5 steps).
    from pydrake.common import RandomGenerator
    from pydrake.systems.analysis import ApplySimulatorConfig, Simulator

    from quad_drake.simulation import collect_log
    from quad_drake.station import build_diagram

    for text in ("{duration: 0.2}", "{duration: 0.2, plant_config: {time_step: 1.0e-3}, "
                 "simulator_config: {max_step_size: 1.0e-3}, log_rate: 200.0}"):
        scenario = named_scenario("paper", text)
        checked = simulate(scenario).logs
        built = build_diagram(scenario)
        simulator = Simulator(built.diagram)
        ApplySimulatorConfig(scenario.simulator_config, simulator)
        context = simulator.get_mutable_context()
        built.diagram.SetRandomContext(context, RandomGenerator(scenario.random_seed))
        simulator.Initialize()
        simulator.AdvanceTo(scenario.duration)
        whole = collect_log(built, context, scenario)
        for key in ("t", "q", "F_des", "tau", "theta_hat", "F_meas"):
            np.testing.assert_array_equal(checked[key], whole[key], err_msg=f"{text}: {key}")


def test_outputs_follow_the_user_s_umask(tmp_path):
    import os
    import stat

    old = os.umask(0o022)
    try:
        assert main(["simulate", "--scenario_name", "paper", "--scenario_text",
                     "{duration: 0.05}", "--out", str(tmp_path)]) == 0
    finally:
        os.umask(old)
    written = [p for p in (tmp_path / "paper").rglob("*") if p.is_file()]
    assert {"log.npz", "summary.json", "recording.html", "fig2_forces_legs12.png"} <= {
        p.name for p in written}
    for path in written:
        assert stat.S_IMODE(path.stat().st_mode) == 0o644, path


def test_a_seed_pydrake_cannot_take_is_a_one_line_error(tmp_path, capsys):
    for seed in ("-1", "4294967296"):
        code = main(["simulate", "--scenario_text", f"{{random_seed: {seed}}}",
                     "--out", str(tmp_path)])
        assert code == 2
        err = capsys.readouterr().err
        assert "random_seed" in err and len(err.strip().splitlines()) == 1


def test_docs_outputs_defines_every_metric_as_the_code_does():
    from pathlib import Path

    from quad_drake.analysis.metrics import markdown_table

    outputs = (Path(__file__).resolve().parents[1] / "docs" / "outputs.md").read_text()
    assert markdown_table() in outputs
