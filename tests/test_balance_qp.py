"""The QP balance controller through its ports, and standing and walking."""

import numpy as np
import pytest

from conftest import named_scenario
from quad_drake.robot.similarity import scaled
from quad_drake.control.nominal_model import NominalModel
from quad_drake.conventions import stance_feet_H, stance_joint_positions
from quad_drake.forces.balance_qp import BalanceQp, BalanceQpController, rotation_log
from quad_drake.forces.network import ForceOptimizerConfig

NOMINAL = NominalModel().resolve()
MASS = NOMINAL.total_mass()


def controller_at_stance(gains=BalanceQp(), load=np.ones(4), p_error=np.zeros(3),
                         force_problem=None):
    force_problem = force_problem or ForceOptimizerConfig().problem_fields()
    system = BalanceQpController(NOMINAL, NOMINAL.theta(), gains, force_problem, 1e-3)
    context = system.CreateDefaultContext()
    x_foot = stance_feet_H(0.4, NOMINAL.foot_radius).ravel()
    values = {"q": stance_joint_positions(), "x_foot": x_foot, "xdot_foot": np.zeros(12),
              "x_des": np.concatenate([x_foot, np.zeros(24)]), "load": load,
              "p_WB_des": [0.0, 0.0, 1.0], "v_WB_des": np.zeros(3), "a_WB_des": np.zeros(3),
              "p_WB_est": np.array([0.0, 0.0, 1.0]) - p_error, "v_WB_est": np.zeros(3),
              "rpy_WB_est": np.zeros(3), "omega_B_est": np.zeros(3), "w_ext_C": np.zeros(6),
              "w_legs_des": np.zeros(6)}
    for name, value in values.items():
        system.GetInputPort(name).FixValue(context, value)
    return system, context


def solve(system, context):
    update = system.EvalUniquePeriodicDiscreteUpdate(context)
    context.SetDiscreteState(update.value())
    return system.GetOutputPort("F_des").Eval(context).reshape(4, 3)


def test_at_its_plan_it_carries_the_believed_weight_on_every_foot():
    system, context = controller_at_stance()
    F = solve(system, context)
    np.testing.assert_allclose(F.sum(axis=0), [0.0, 0.0, MASS * NOMINAL.gravity], rtol=1e-4,
                               atol=1e-3)
    np.testing.assert_allclose(F[:, 2], MASS * NOMINAL.gravity / 4, rtol=1e-3)
    assert system.GetOutputPort("qp_failures").Eval(context)[0] == 0
    assert system.solve_times().shape == (1,)


def test_a_position_error_asks_for_its_stiffness_and_a_foot_out_of_the_load_gets_nothing():
    gains = scaled(BalanceQp(kp_linear=100.0))
    system, context = controller_at_stance(gains, p_error=np.array([0.01, 0.0, 0.0]))
    W, _ = system.desired_wrench(context)
    assert W[0] == pytest.approx(MASS * 100.0 * 0.01)
    F = solve(system, context)
    # Four feet supply the weight and the 29.96 N of the error.
    np.testing.assert_allclose(F.sum(axis=0)[[0, 2]], [MASS, MASS * NOMINAL.gravity],
                               rtol=1e-3)
    load = np.array([1.0, 1.0, 0.0, 0.5])
    system, context = controller_at_stance(gains, load)
    F = solve(system, context)
    np.testing.assert_array_equal(F[2], 0.0)
    # The least normal force, scaled by the load weight.
    assert np.all(F[[0, 1, 3], 2] >= np.array([1.0, 1.0, 0.5]) * gains.min_normal_N - 1e-6)


def test_a_failed_solve_keeps_the_last_forces_and_counts():
    # At most 5 N per foot cannot meet the least normal force of 10 N.
    problem = ForceOptimizerConfig(paper_bounds=False).problem_fields()
    problem["f_max"] = np.tile([5.0, 5.0, 5.0], 4)
    system, context = controller_at_stance(force_problem=problem)
    F = solve(system, context)
    np.testing.assert_array_equal(F, 0.0)
    assert system.GetOutputPort("qp_failures").Eval(context)[0] == 1


def test_the_orientation_error_is_the_rotation_vector():
    from pydrake.math import RotationMatrix
    R = RotationMatrix.MakeXRotation(0.1) @ RotationMatrix.MakeYRotation(-0.2)
    angle_axis = R.ToAngleAxis()
    np.testing.assert_allclose(rotation_log(R.matrix()),
                               angle_axis.angle() * angle_axis.axis(), atol=1e-12)
    np.testing.assert_allclose(rotation_log(np.eye(3)), 0.0, atol=1e-15)


def tuned(family):
    """The balance QP as `quad-drake tune` chose it for a family."""
    from quad_drake.comparison import DEFAULT_BASELINES_FILE
    from quad_drake.tuning import load_baselines

    return load_baselines(DEFAULT_BASELINES_FILE).for_family(family).controllers["balance_qp"]


def tuned_metrics(name, family):
    """The metrics of scenario ``name`` under the balance QP tuned for ``family``."""
    from quad_drake.analysis.metrics import run_metrics
    from quad_drake.simulation import simulate

    scenario = named_scenario(name)
    scenario.controller = tuned(family)
    result = simulate(scenario)
    assert result.status == "completed"
    return scenario, run_metrics(result.logs, 1.0)


def test_tuned_it_stands_the_paper_push_level_without_slipping():
    _, metrics = tuned_metrics("paper", "stance")
    assert metrics["max_tilt_deg"] <= 1.0
    assert metrics["max_slip_m"] <= 0.005


def test_tuned_it_walks_the_crawl_keeping_its_support():
    scenario, metrics = tuned_metrics("crawl", "crawl")
    crawl = scenario.motion.for_robot(scenario.description())
    planned = crawl.cycles * crawl.step_length
    assert metrics["distance_m"] >= 0.9 * planned
    assert metrics["min_stability_margin_m"] > 0
    assert metrics["max_slip_m"] <= 0.01
    assert metrics["max_tilt_deg"] <= 3.0


def test_its_summary_reports_every_solve_and_no_failure(tmp_path):
    from quad_drake.simulation import run_scenario

    scenario = named_scenario("paper", "{duration: 0.3, controller: !BalanceQp {}}")
    summary = run_scenario(scenario, tmp_path, recording=False, progress=False,
                           figures=False)
    diagnostics = summary["controller"]
    # Every 1.5 ms plant step (500 Hz rounded to whole steps) and at initialization.
    assert diagnostics["qp_solves"] == round(0.3 / 1.5e-3) + 1
    assert diagnostics["qp_failures"] == 0
    assert 0 < diagnostics["qp_solve_time_median_s"] <= diagnostics["qp_solve_time_max_s"]
    assert run_scenario(named_scenario("paper", "{duration: 0.03}"), tmp_path / "b",
                        recording=False, progress=False, figures=False)["controller"] == {}
