# The controllers `quad-drake compare` runs, one set per plant step. The
# baselines' gains are those `quad-drake tune` chose at that step on the
# `tuning` scenario (docs/design.md, "Baselines and their tuning"; every run
# of the search in docs/results.md); the adaptive controller runs with the
# `paper` gains, as printed and with the integral force feedback; the
# oracle is computed torque with the true model and the tuned gains.
# joint PD: no gains keep its feet from sliding more than 5 mm under the
# tuning scenario's per-leg length errors; these slide least.
sets:
  - time_step: 1.0e-3
    controllers:
      fuzzy_adaptive: &paper_law !FuzzyAdaptive {K_f: 1.0, omega: 0.003}
      fuzzy_adaptive_hybrid: &hybrid_law !FuzzyAdaptive
        {K_f: 1.0, omega: 0.003, K_force_integral: 20.0}
      pd_gravity: !PdGravity {kp: 10000.0, kd: 300.0}
      task_space_pd: !TaskSpacePd {kp: 20000.0, kd: 30.0}
      computed_torque_perturbed: !ComputedTorque {kp: 6000.0, kd: 100.0, mass_scale: 1.2}
      computed_torque_true: !ComputedTorque
        {kp: 6000.0, kd: 100.0, mass_scale: 1.0, kinematic_error: [0.0, 0.0, 0.0]}
  - time_step: 1.5e-3
    controllers:
      fuzzy_adaptive: *paper_law
      fuzzy_adaptive_hybrid: *hybrid_law
      pd_gravity: !PdGravity {kp: 300.0, kd: 100.0}
      task_space_pd: !TaskSpacePd {kp: 20000.0, kd: 30.0}
      computed_torque_perturbed: !ComputedTorque {kp: 6000.0, kd: 50.0, mass_scale: 1.2}
      computed_torque_true: !ComputedTorque
        {kp: 6000.0, kd: 50.0, mass_scale: 1.0, kinematic_error: [0.0, 0.0, 0.0]}
