"""The benchmark command runs and reports what it promises (short runs)."""

import json

import numpy as np

from conftest import SCENARIO_FILE
from quad_drake.bench.force import INTEGRATORS, bench_force, format_force_report
from quad_drake.bench.speed import bench_speed, format_speed_report


def test_bench_force_quick_writes_every_table(tmp_path, capsys):
    report = bench_force(SCENARIO_FILE, tmp_path, quick=True)
    saved = json.loads((tmp_path / "bench_force.json").read_text())
    assert saved["solver_costs"]["ratio_derivative_to_reference"] > 0
    assert {"preconditioned", "printed_eq22"} <= set(saved["convergence"])
    assert [row["integrator"] for row in saved["integrators"]] == [
        label for label, *_ in INTEGRATORS]
    for row in saved["integrators"]:
        for run in (row["stand_push"], row["stand"]):
            assert run["status"] == "completed"
            assert run["wall_per_simulated_s"] > 0
    # Every integrator tracks the QP: the bench compares like with like.
    assert all(row["stand_push"]["force_error_rel"] < 0.005 for row in saved["integrators"])
    table = format_force_report(report)
    assert "ratio derivative / reference" in table


def test_bench_speed_quick_compares_with_the_plant_alone_and_the_floor(tmp_path):
    report = bench_speed(SCENARIO_FILE, tmp_path, quick=True)
    saved = json.loads((tmp_path / "bench_speed.json").read_text())
    assert saved["runs"]["paper"]["status"] == "completed"
    # The zero-work robot falls, but the timing run goes on to the end.
    assert saved["runs"]["zero_work"]["simulated_time"] == saved["duration"]
    # With its kernels compiled the adaptive law costs about what a
    # zero-torque or joint-PD controller does (0.9-1.1 in 0.5 s runs on an
    # idle machine; 0.37 once beside the suite's other worker), so only
    # that the ratios are measured is asserted here: timings belong to the
    # benchmark, not to a test.
    assert saved["runs"]["joint_pd"]["status"] == "completed"
    for key in ("wall_ratio_paper_to_zero_work", "wall_ratio_paper_to_joint_pd"):
        assert np.isfinite(saved[key]) and saved[key] > 0
    # The plant alone stands and costs less than the whole diagram.
    # ... twice at each step, the ratio the larger of the two.
    for runs in saved["plant_alone"].values():
        assert len(runs) == 2
        for run in runs:
            assert abs(run["trunk_height_m"] - 1.0) < 0.05 and run["us_per_step"] > 0
            assert run["contacts_at_end"] == 4
    for key in ("wall_ratio_paper_to_plant", "wall_ratio_paper_to_plant_1ms"):
        assert len(saved[f"{key}_each"]) == 2 and min(saved[f"{key}_each"]) > 1.0
        assert saved[key] == max(saved[f"{key}_each"])
    assert saved["runs"]["paper_again"]["status"] == "completed"
    # The design's floor (its fewest Python systems, no work) stands as the
    # plant alone does, costs more than the plant and less than `paper`.
    # A busy machine only ever adds time, so each is compared by the faster
    # of its two runs (one run of the plant alone once took 229 µs, its floor
    # 190 µs, on a machine where the two otherwise measure 120 and 195 µs).
    for step, runs in saved["design_floor"].items():
        assert len(runs) == 2
        for run in runs:
            assert abs(run["trunk_height_m"] - 1.0) < 0.05
            assert run["contacts_at_end"] == 4
        assert (min(run["us_per_step"] for run in saved["plant_alone"][step])
                < min(run["us_per_step"] for run in runs))
    for suffix in ("", "_1ms"):
        assert (min(saved[f"wall_ratio_floor_to_plant{suffix}_each"])
                < min(saved[f"wall_ratio_paper_to_plant{suffix}_each"]))
    # The cache makes the kernel's first call cheaper than compiling it.
    jit = saved["jit"]
    assert 0 < jit["first_call_with_cache_s"] < jit["first_call_without_cache_s"]
    assert "zero-work" in format_speed_report(report)
    # The A1's crawl and trot timed beside it.
    for name in ("a1_crawl", "a1_trot"):
        walk = saved["walks"][name]
        assert walk["status"] == "completed" and walk["us_per_step"] > 0
        assert f"| {name} |" in format_speed_report(report)
    rules = {row["nu"]: row for row in saved["fuzzy_rules"]}
    assert [rules[nu]["rules_decomposed"] for nu in (3, 5, 7)] == [18, 50, 98]
    assert [rules[nu]["rules_full"] for nu in (3, 5, 7)] == [27, 125, 343]
    assert saved["peak_memory_MiB"] > 50
    # Each scenario's budget accounts for the wall time and names every
    # package system that runs in it, found without a list.
    assert set(saved["budgets"]) == {"paper", "paper_realistic", "a1_crawl", "a1_trot"}
    for name, costs in saved["budgets"].items():
        systems = {row["system"]: row for row in costs["systems"]}
        assert {"Measurements", "TrueKinematics", "ContactLoad", "RunMonitor"} <= set(systems)
        assert 0 < costs["python_us_per_step"] < costs["wall_us_per_step"]
        assert 0 < costs["plant_us_per_step"] < costs["wall_us_per_step"]
        framework = costs["framework"]
        assert 0 < framework["python_systems"] < framework["leaf_systems"]
        # One discrete-update dispatch per plant step at least (the plant's).
        assert framework["discrete_updates_per_step"] >= 1.0
    paper = {row["system"]: row for row in saved["budgets"]["paper"]["systems"]}
    assert "DoCalcTimeDerivatives" in paper["FuzzyAdaptiveController"]["callbacks"]
    assert "ConvexMpcController" in {row["system"] for row in saved["budgets"]["a1_trot"]["systems"]}
    assert "wall time per plant step" in format_speed_report(report)


def test_bench_memory_quick_compares_a_short_and_a_long_run(tmp_path):
    from quad_drake.bench.memory import bench_memory, format_memory_report

    report = bench_memory(SCENARIO_FILE, tmp_path, quick=True)
    assert [run["exit_code"] for run in report["runs"]] == [0, 0]
    assert all(run["peak_rss_MiB"] > 50 for run in report["runs"])
    # Six times the duration: about six times the samples.
    assert 3.0 < report["log_bytes_ratio"] < 9.0
    assert "Peak memory growth" in format_memory_report(report)


def test_bench_mpc_quick_solves_every_qp_alike_with_both_solvers(tmp_path):
    from quad_drake.bench.mpc import bench_mpc, format_mpc_report

    report = bench_mpc(SCENARIO_FILE, tmp_path, quick=True)
    saved = json.loads((tmp_path / "bench_mpc.json").read_text())
    assert saved["scenarios"].keys() == report["scenarios"].keys() == {"a1_trot", "a1_bound"}
    for row in report["scenarios"].values():
        # 1 s at the A1's 9 ms replan: about 110 QPs, some with feet in swing.
        assert row["qps"] > 100
        assert row["daqp"]["failed"] == 0 and row["osqp"]["failed"] == 0
        assert row["daqp"]["variables_median"] < row["osqp"]["variables"] == 120
        # Both solve the same QP: forces within OSQP's tolerance at the
        # A1's 30–120 N (1e-5 relative, polished), objectives alike.
        assert row["osqp"]["force_difference_max_N"] < 0.5
        assert row["osqp"]["objective_gap_max"] < 1e-4
    assert "OSQP" in format_mpc_report(report)
