"""quad-drake sweep: Dask runs, resume, atomic files, failures as rows."""

import csv
import json
import os

import pytest

from conftest import SCENARIO_FILE
from quad_drake.cli import main
from quad_drake.control.nominal_model import NominalModel
from quad_drake.files import write_atomically
from quad_drake.scenario import ScenarioError, scenario_from_yaml
from quad_drake.sweep import runner
from quad_drake.sweep.report import wilson_interval
from quad_drake.sweep.spec import load_sweep

SWEEP = """
base:
  scenario_name: paper
  scenario_text: "{duration: 0.2}"
controllers: [!FuzzyAdaptive {K_f: 1.0, omega: 0.003}, !PdGravity {}]
grid:
  disturbance.amplitude: [15.0, 60.0]
"""


@pytest.fixture
def sweep_file(tmp_path):
    path = tmp_path / "mini.yaml"
    path.write_text(SWEEP)
    return path


def test_a_4_run_sweep_on_a_2_worker_cluster_writes_4_rows_and_resumes(
        sweep_file, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["sweep", str(sweep_file), "--out", str(out), "--workers", "2"]) == 0
    with open(out / "results.csv") as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == 4
    assert {(r["disturbance.amplitude"], r["controller"]) for r in rows} == {
        ("15", "FuzzyAdaptive"), ("60", "FuzzyAdaptive"), ("15", "PdGravity"),
        ("60", "PdGravity")}
    assert all(r["status"] == "completed" for r in rows)
    assert "4 run now, 0 already done" in capsys.readouterr().out
    assert (out / "report.md").read_text().startswith("# Sweep `mini`")
    # Resume: with two runs gone, only those two run again; the others stay.
    runs = sorted((out / "runs").glob("*.json"))
    kept = {p: p.stat().st_mtime_ns for p in runs[2:]}
    for p in runs[:2]:
        p.unlink()
    assert main(["sweep", str(sweep_file), "--out", str(out), "--workers", "2"]) == 0
    assert "2 run now, 2 already done" in capsys.readouterr().out
    assert all(p.stat().st_mtime_ns == t for p, t in kept.items())
    assert len(list((out / "runs").glob("*.json"))) == 4


def test_run_ids_hash_the_resolved_scenario(sweep_file):
    spec = load_sweep(sweep_file, SCENARIO_FILE)
    assert len({run.id for run in spec.runs}) == 4
    assert [r.id for r in load_sweep(sweep_file, SCENARIO_FILE).runs] == [r.id for r in spec.runs]
    assert all("amplitude: " in r.scenario_yaml for r in spec.runs)


def test_a_crashed_write_leaves_no_partial_file(tmp_path, monkeypatch):
    target = tmp_path / "run.json"
    target.write_text("old")

    def crash(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(OSError, match="disk full"):
        write_atomically(target, '{"new": true}')
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["run.json"]


def test_a_run_that_raises_is_recorded_as_failed(tmp_path, monkeypatch, sweep_file):
    def explode(scenario):
        raise RuntimeError("SAP did not converge")

    monkeypatch.setattr(runner, "simulate", explode)
    run = load_sweep(sweep_file, SCENARIO_FILE).runs[0]
    record = runner.run_one(run.id, run.scenario_yaml, run.point, run.controller, run.seed,
                            str(tmp_path))
    assert record["status"] == "failed: RuntimeError: SAP did not converge"
    saved = json.loads((tmp_path / f"{run.id}.json").read_text())
    assert saved["status"] == record["status"] and saved["metrics"] == {}


@pytest.mark.parametrize("text, key", [
    ("base: {scenario_name: paper}\ngrid: {disturbance.amplitud: [1.0]}\n", "amplitud"),
    ("base: {scenario_name: paper}\ngird: {duration: [1.0]}\n", "gird"),
    ("base: {scenario_name: nope}\ngrid: {duration: [1.0]}\n", "nope"),
    ("base: {scenario_name: paper}\nrandom: {samples: 0, paths: {duration: {uniform: [1, 2]}}}\n",
     "random.samples"),
    ("base: {scenario_name: paper}\ngrid: {duration: [-1.0]}\n", "duration"),
])
def test_sweep_file_errors_name_the_key_and_exit_2(text, key, tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    assert main(["sweep", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert key in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_wilson_interval_against_known_values():
    # 8 of 10: the textbook interval (0.490, 0.943); 0 of 5: (0, 0.434).
    assert wilson_interval(8, 10) == pytest.approx((0.4902, 0.9433), abs=1e-4)
    assert wilson_interval(0, 5) == pytest.approx((0.0, 0.4345), abs=1e-4)


@pytest.mark.parametrize("name", sorted(
    path.stem for path in (SCENARIO_FILE.parent / "sweeps").glob("*.yaml")))
def test_every_shipped_sweep_resolves_into_valid_runs(name):
    path = SCENARIO_FILE.parent / "sweeps" / f"{name}.yaml"
    spec = load_sweep(path, SCENARIO_FILE)
    assert len(spec.runs) == len({run.id for run in spec.runs}) >= 8
    # The compared oracle believes the truth; every other row the base's belief.
    for run in spec.runs:
        scenario = scenario_from_yaml(run.scenario_yaml)
        if run.controller == "computed_torque_true":
            assert scenario.nominal_model == NominalModel()
            assert scenario.kinematic_error == [0.0, 0.0, 0.0]


def test_an_unreachable_scheduler_and_a_bad_worker_count_are_one_line_errors(
        sweep_file, tmp_path, capsys):
    # Nothing listens on port 9 of localhost (discard): refused at once.
    assert main(["sweep", str(sweep_file), "--out", str(tmp_path / "out"),
                 "--scheduler", "tcp://127.0.0.1:9"]) == 2
    err = capsys.readouterr().err
    assert "--scheduler: cannot reach tcp://127.0.0.1:9" in err and "Traceback" not in err
    with pytest.raises(SystemExit) as exit_info:
        main(["sweep", str(sweep_file), "--workers", "0"])
    assert exit_info.value.code == 2
    assert "expected an integer >= 1" in capsys.readouterr().err


def test_a_grid_with_random_samples_pairs_the_draws_and_the_report_bins_and_splits(tmp_path):
    from quad_drake.sweep.report import load_records, write_report

    sweep = tmp_path / "impulses.yaml"
    sweep.write_text(f"""
base:
  scenario_name: paper
  scenario_file: {SCENARIO_FILE}
  scenario_text: "{{duration: 3.7, disturbance: !Impulse {{start_time: 1.5}}}}"
grid:
  disturbance.impulse_Ns: [4.0, 8.0]
random:
  samples: 10
  seed: 3
  paths:
    disturbance.heading_deg: {{uniform: [0.0, 360.0]}}
success: {{require_contact: false, recovery_error_m: 0.05, unrecovered_feet: 0}}
report: {{split_by: push_support_legs}}
""")
    spec = load_sweep(sweep, SCENARIO_FILE)
    assert len(spec.runs) == 20 and spec.grid_paths == ["disturbance.impulse_Ns"]
    headings = {level: [run.point["disturbance.heading_deg"] for run in spec.runs
                        if run.point["disturbance.impulse_Ns"] == level] for level in (4.0, 8.0)}
    assert headings[4.0] == headings[8.0] and len(set(headings[4.0])) == 10
    runs_dir = tmp_path / "out" / "runs"
    runs_dir.mkdir(parents=True)
    for i, run in enumerate(spec.runs):
        # Every run at 4 N·s recovers; at 8 N·s half the headings leave a foot up.
        up = float(run.point["disturbance.impulse_Ns"] == 8.0 and i % 2)
        (runs_dir / f"{run.id}.json").write_text(json.dumps({
            "id": run.id, "point": run.point, "controller": run.controller, "seed": 0,
            "status": "completed", "wall_time": 1.0, "metrics": {
                "contact_lost": True, "max_slip_m": 0.0, "max_tilt_deg": 0.1,
                "recovery_error_m": 0.01, "unrecovered_feet": up,
                "push_support_legs": 4.0}}))
    records = load_records(spec, tmp_path / "out")
    assert sum(r["survived"] for r in records) == 15
    report = write_report(spec, records, tmp_path / "out").read_text()
    assert "## Largest `disturbance.impulse_Ns` survived at ≥ 90 % with " \
           "`push_support_legs` = 4" in report
    assert "| 4 | 10/10 (72–100 %) |" in report
    assert "## Survival per `disturbance.heading_deg` (binned)" in report


def test_a_run_on_disk_is_reported_under_the_controller_name_the_file_gives_now(tmp_path):
    from quad_drake.sweep.report import load_records

    path = tmp_path / "named.yaml"
    path.write_text(SWEEP.replace("controllers: [!FuzzyAdaptive {K_f: 1.0, omega: 0.003}, "
                                  "!PdGravity {}]",
                                  "controllers: {law: !FuzzyAdaptive {K_f: 1.0, omega: 0.003}}"))
    spec = load_sweep(path, SCENARIO_FILE)
    runs_dir = tmp_path / "out" / "runs"
    runs_dir.mkdir(parents=True)
    run = spec.runs[0]
    write_atomically(runs_dir / f"{run.id}.json", json.dumps(
        {"id": run.id, "point": run.point, "controller": "an_old_name", "seed": 0,
         "status": "completed", "metrics": {}, "contact_lost": False, "wall_time": 1.0}))
    (record,) = load_records(spec, tmp_path / "out")
    assert record["controller"] == "law"


def test_points_that_do_not_validate_are_left_out_counted_or_an_error(tmp_path):
    """Random points whose scenario does not validate: an error naming the
    field, or with ``skip_invalid`` left out and counted; every point
    refused is an error still (a misspelled path refuses them all)."""
    text = f"""
base:
  scenario_name: paper
  scenario_file: {SCENARIO_FILE}
random:
  samples: 20
  seed: 1
  paths: {{duration: {{uniform: [-1.0, 1.0]}}}}
"""
    sweep = tmp_path / "durations.yaml"
    sweep.write_text(text)
    with pytest.raises(ScenarioError, match="duration: must be a finite number > 0"):
        load_sweep(sweep, SCENARIO_FILE)
    sweep.write_text(text.replace("seed: 1", "seed: 1\n  skip_invalid: true"))
    spec = load_sweep(sweep, SCENARIO_FILE)
    assert len(spec.runs) + len(spec.refused) == 20
    assert all(run.point["duration"] > 0 for run in spec.runs)
    assert all(point["duration"] <= 0 and "duration" in message
               for point, message in spec.refused)
    sweep.write_text(text.replace("seed: 1", "seed: 1\n  skip_invalid: true")
                     .replace("[-1.0, 1.0]", "[-2.0, -1.0]"))
    with pytest.raises(ScenarioError, match="every point is refused"):
        load_sweep(sweep, SCENARIO_FILE)


def test_a_run_whose_plan_cannot_hold_is_refused_and_counted_apart(tmp_path):
    """A crawl whose plan fails (here its margin) is refused at build: its
    row says so, no rate counts it, the report says how many; and the
    worst value of a metric per swept value is tabled."""
    from quad_drake.sweep.report import load_records, write_report

    sweep = tmp_path / "margins.yaml"
    sweep.write_text(f"""
base:
  scenario_name: crawl
  scenario_file: {SCENARIO_FILE}
  scenario_text: "{{duration: 0.05}}"
grid:
  motion.stability_margin: [0.08, 0.6]
report: {{worst: {{min_stability_margin_m: min}}}}
""")
    spec = load_sweep(sweep, SCENARIO_FILE)
    refused = next(run for run in spec.runs if run.point["motion.stability_margin"] == 0.6)
    runs_dir = tmp_path / "out" / "runs"
    runs_dir.mkdir(parents=True)
    record = runner.run_one(refused.id, refused.scenario_yaml, refused.point,
                            refused.controller, refused.seed, str(runs_dir))
    assert record["status"].startswith("refused: motion: crawl: no trunk path keeps the CoM")
    kept = next(run for run in spec.runs if run.point["motion.stability_margin"] == 0.08)
    write_atomically(runs_dir / f"{kept.id}.json", json.dumps(
        {"id": kept.id, "point": kept.point, "controller": kept.controller, "seed": 0,
         "status": "completed", "wall_time": 1.0,
         "metrics": {"contact_lost": False, "max_slip_m": 0.001, "max_tilt_deg": 0.1,
                     "min_stability_margin_m": 0.0765}}))
    report = write_report(spec, load_records(spec, tmp_path / "out"),
                          tmp_path / "out").read_text()
    assert "0 points whose scenario does not validate" in report
    assert "and 1 runs whose plan cannot hold" in report
    assert "| FuzzyAdaptive | 1/1 (100 %, 95 % CI 21–100 %) |" in report
    assert "### The least `min_stability_margin_m` per `motion.stability_margin`" in report
    assert "| FuzzyAdaptive | 0.0765 | – |" in report
