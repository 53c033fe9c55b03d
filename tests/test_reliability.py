"""Reliability: bad input is a one-line error, faults stop cleanly, signals
keep the log, reruns are bit-identical, Meshcat listens on localhost only."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import SCENARIO_FILE, named_scenario
from quad_drake.cli import main
from quad_drake.scenario import Scenario, ScenarioError, load_scenario
from quad_drake.simulation import simulate

# (what is wrong, --scenario_text or None, words the error must contain);
# docs/results.md lists them with their messages.
BAD_TEXTS = [
    ("NaN duration", "{duration: .nan}", "duration: must be finite"),
    ("infinite push", "{disturbance: {amplitude: .inf}}", "disturbance.amplitude: must be finite"),
    ("zero duration", "{duration: 0.0}", "duration: must be a finite number > 0"),
    ("negative log rate", "{log_rate: -5.0}", "log_rate"),
    ("zero plant step", "{plant_config: {time_step: 0.0}}", "plant_config.time_step"),
    ("negative integrator step", "{simulator_config: {max_step_size: -1.0e-3}}",
     "simulator_config.max_step_size"),
    ("negative sample period", "{force_optimizer: {sample_period: -1.0e-3}}", "sample_period"),
    ("K_x below 1/2", "{controller: {K_x: 0.1}}", "controller.K_x"),
    ("zero adaptation gain", "{controller: {gamma1: 0.0}}", "controller.gamma1"),
    ("zero ground friction", "{ground_friction: 0.0}", "ground_friction"),
    ("negative believed friction", "{force_optimizer: {mu: -0.6}}", "force_optimizer.mu"),
    ("zero trunk mass", "{nominal_model: {trunk_mass: 0.0}}", "nominal_model.trunk_mass"),
    ("massless link", "{nominal_model: {link_masses: [0.45, 0.0, 1.3]}}", "link_masses"),
    ("negative link length", "{nominal_model: {link_lengths: [0.4, -1.0, 1.0]}}", "link_lengths"),
    ("link lengths of the wrong length", "{nominal_model: {link_lengths: [0.4, 1.0]}}",
     "link_lengths"),
    ("kinematic error of −100 %", "{kinematic_error: [-1.0, 0.0, 0.0]}", "kinematic_error"),
    ("kinematic error list of 5", "{kinematic_error: [0.1, 0.1, 0.1, 0.1, 0.1]}",
     "kinematic_error"),
    ("zero push direction", "{disturbance: {direction_W: [0.0, 0.0, 0.0]}}", "direction_W"),
    ("fall height above the stance", "{fall_height: 1.5}", "fall_height"),
    ("a fall height above the A1's stance", "{robot: {model: a1}, fall_height: 0.5}",
     "fall_height: must be below the stance height 0.28"),
    ("unknown knee bend", "{robot: {model: a1, knees: sideways}}", "robot.knees"),
    ("a user's model without its names", "{robot: {model: my_robot.urdf}}", "robot.legs: required"),
    ("a stance the legs cannot reach", "{robot: {model: a1, stance_height: 0.5}}",
     "robot.stance_height: 0.5 m is out of the legs' reach"),
    ("a negative payload", "{payload: {mass: -1.0}}", "payload.mass"),
    ("unknown controller tag", "{controller: !Magic {}}", "controller: unknown type !Magic"),
    ("unknown motion tag", "{motion: !Walk {}}", "motion: unknown type !Walk"),
    ("unknown key, deep", "{controller: {fuzzy: {widht: 1.0}}}", "controller.fuzzy.widht"),
    ("string for a float", "{duration: fast}", "duration: expected float"),
    ("map for a list", "{kinematic_error: {a: 1}}", "kinematic_error: expected a list"),
    ("unbalanced braces", "{duration: 1.0", "--scenario_text"),
    ("unknown push knowledge", "{push_knowledge: guessed}", "push_knowledge"),
    ("a wrench no force balances at t = 0", "{nominal_model: {trunk_mass: 100.0}}",
     "too heavy for the bounds"),
    ("a push beyond friction at t = 0",
     "{disturbance: {amplitude: 150.0, phase: 1.5707963}}", "too much shear"),
]


def run_cli(args, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(args + ["--out", str(out), "--no-recording", "--no-figures"])
    err = capsys.readouterr().err
    return code, err, out


@pytest.mark.parametrize("what, text, words", BAD_TEXTS, ids=[b[0] for b in BAD_TEXTS])
def test_bad_scenario_text_is_one_line_naming_the_key(what, text, words, tmp_path, capsys):
    code, err, out = run_cli(["simulate", "--scenario_text", text], tmp_path, capsys)
    assert code == 2
    assert words in err, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not out.exists()  # nothing written


@pytest.mark.parametrize("what, content, words", [
    ("tabs in a scenario file", "mine:\n\tduration: 1.0\n", "cannot read scenario file"),
    ("an empty scenario file", "", "expected a map of named scenarios"),
    ("a scenario file that is a list", "- 1\n- 2\n", "expected a map of named scenarios"),
], ids=["tabs", "empty", "list"])
def test_bad_scenario_files_are_one_line_errors(what, content, words, tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text(content)
    code, err, out = run_cli(["simulate", "--scenario_file", str(path), "--scenario_name",
                              "mine"], tmp_path, capsys)
    assert code == 2 and words in err and "Traceback" not in err
    assert not out.exists()


@pytest.mark.parametrize("args, words", [
    (["--scenario_file", "/nonexistent/s.yaml"], "cannot read scenario file"),
    (["--scenario_name", "no_such"], "unknown scenario name 'no_such'"),
], ids=["missing file", "missing name"])
def test_missing_files_and_names(args, words, tmp_path, capsys):
    code, err, out = run_cli(["simulate"] + args, tmp_path, capsys)
    assert code == 2 and words in err and not out.exists()


def test_an_output_path_that_is_a_file_or_cannot_be_created(tmp_path, capsys):
    occupied = tmp_path / "file"
    occupied.write_text("keep me")
    for out, words in ((occupied, "exists and is not a folder"),
                       (occupied / "below", "exists and is not a folder"),
                       ("/proc/quad_drake_out", "cannot create")):
        code = main(["simulate", "--scenario_text", "{duration: 0.01}", "--no-recording",
                     "--no-figures", "--out", str(out)])
        err = capsys.readouterr().err
        assert code == 2 and words in err and "Traceback" not in err
    assert occupied.read_text() == "keep me"


# Keys of the scenario and values of every kind YAML can give them.
KEYS = ["duration", "log_rate", "fall_height", "kinematic_error", "ground_friction",
        "push_knowledge", "random_seed", "weld_trunk", "controller", "motion", "disturbance",
        "nominal_model", "sensor_noise", "force_optimizer", "plant_config", "no_such_key"]
VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-10, 10) | st.floats(allow_nan=True)
    | st.text(max_size=5) | st.sampled_from([0.0, 1.0, -1.0, 1e9, 0.5]),
    lambda children: st.lists(children, max_size=4)
    | st.dictionaries(st.sampled_from(["amplitude", "K_x", "time_step", "mu", "x"]),
                      children, max_size=3),
    max_leaves=6)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.dictionaries(st.sampled_from(KEYS), VALUES, max_size=4))
def test_the_loader_returns_a_scenario_or_raises_a_scenario_error(overrides):
    from pydrake.common.yaml import yaml_dump

    try:
        text = yaml_dump(overrides)
    except Exception:  # noqa: BLE001 -- not every generated map is YAML
        return
    try:
        scenario = load_scenario(SCENARIO_FILE, "stand", text)
    except ScenarioError:
        return
    assert isinstance(scenario, Scenario)


def test_a_diverging_network_stops_the_run_naming_the_system():
    # A network gain of 1e7 with one Euler step per 1.5 ms (h Λ = 1.5e4).
    with np.errstate(over="ignore", invalid="ignore"):
        result = simulate(named_scenario("paper", "{duration: 0.5, force_optimizer: "
                                                  "{gain: 1.0e7}}"))
    assert result.status.startswith("diverged: force_optimizer: state entry")
    assert result.simulated_time < 0.5
    assert len(result.logs["t"]) > 1
    assert np.all(np.isfinite(result.logs["F_des"]))  # the log ends before the NaN


QUAD_DRAKE = [sys.executable, "-m", "quad_drake.cli"]


def test_a_trunk_thrown_onto_its_back_stops_the_run_at_any_height():
    """3 kN up at the rear flips the paper robot over its front feet while
    the trunk is still 1 m up or higher: the run stops as turned over (its
    z axis below the horizontal), not as a completed stand."""
    result = simulate(named_scenario("stand_push", "{duration: 1.5, disturbance: "
                                     "{amplitude: 3000.0, direction_W: [0.0, 0.0, 1.0], "
                                     "frequency: 0.3}}"))
    assert result.status.startswith("stopped: trunk turned over (its z axis below the "
                                    "horizontal) at t = 0.4")
    tilt = np.arccos(np.cos(result.logs["rpy_WB"][:, 0]) * np.cos(result.logs["rpy_WB"][:, 1]))
    assert np.degrees(tilt[-1]) > 85.0
    assert result.logs["p_WB"][:, 2].min() > 0.9


@pytest.mark.parametrize("signum, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)],
                         ids=["SIGINT", "SIGTERM"])
def test_a_signalled_run_keeps_its_log_and_exits_with_the_signals_code(signum, code, tmp_path):
    process = subprocess.Popen(
        QUAD_DRAKE + ["simulate", "--scenario_name", "paper", "--no-recording",
                      "--no-figures", "--out", str(tmp_path)],
        stderr=subprocess.PIPE, text=True, start_new_session=True)
    # Wait until it simulates: the progress line shows simulated time.
    deadline = time.monotonic() + 60
    seen = ""
    while "t =   0.0" not in seen and time.monotonic() < deadline:
        seen += process.stderr.read(1)
    time.sleep(1.0)
    process.send_signal(signum)
    process.communicate(timeout=60)
    assert process.returncode == code
    summary = json.loads((tmp_path / "paper" / "summary.json").read_text())
    assert summary["status"] == ("stopped: interrupted by the user (SIGINT)"
                                 if signum == signal.SIGINT else "stopped: terminated (SIGTERM)")
    with np.load(tmp_path / "paper" / "log.npz") as log:
        assert 0.0 < log["t"][-1] < 10.0
        assert log["q"].shape == (len(log["t"]), 12)
    assert not [p for p in (tmp_path / "paper").iterdir() if p.name.startswith(".")]


def test_a_closed_pipe_ends_a_command_quietly():
    # `quad-drake signals | head`: the reader has gone before the table is out.
    read, write = os.pipe()
    os.close(read)
    process = subprocess.run(QUAD_DRAKE + ["signals"], stdout=write, stderr=subprocess.PIPE,
                             text=True, timeout=120)
    os.close(write)
    assert process.returncode == 141
    assert process.stderr == ""


NOISY = "{duration: 0.3, sensor_noise: {q_std: 1.0e-3, v_std: 0.05, force_std: 2.0}}"


def test_the_same_scenario_and_seed_give_bit_identical_logs_in_and_across_processes(tmp_path):
    first = simulate(named_scenario("paper_realistic", NOISY)).logs
    second = simulate(named_scenario("paper_realistic", NOISY)).logs
    subprocess.run(QUAD_DRAKE + ["simulate", "--scenario_name", "paper_realistic",
                                 "--scenario_text", NOISY, "--no-recording", "--no-figures",
                                 "--out", str(tmp_path)], check=True, capture_output=True)
    with np.load(tmp_path / "paper_realistic" / "log.npz") as other:
        other = dict(other)
    for key in first:
        np.testing.assert_array_equal(first[key], second[key], err_msg=key)
        np.testing.assert_array_equal(first[key], other[key], err_msg=key)
    reseeded = simulate(named_scenario("paper_realistic", NOISY[:-1] + ", random_seed: 1}")).logs
    assert not np.array_equal(first["q"], reseeded["q"])


def test_meshcat_listens_on_localhost_only():
    from quad_drake.visualization import start_meshcat

    meshcat = start_meshcat()
    addresses = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        if not os.path.exists(table):
            continue
        for line in open(table).read().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            address, port = local.split(":")
            if int(port, 16) == meshcat.port() and state == "0A":  # LISTEN
                addresses.append(address)
    assert addresses, "Meshcat's port is not listening"
    # 127.0.0.1 (little-endian hex) or ::1; never 0.0.0.0 or ::.
    assert set(addresses) <= {"0100007F", "00000000000000000000000001000000"}
