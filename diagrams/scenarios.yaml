# Named scenarios for `quad-drake simulate --scenario_name NAME` and
# diagrams/simulate.py. Each entry overrides the defaults of
# quad_drake.scenario.Scenario; every field is documented there.

# Four-leg stance with no push: the robot must simply stand.
stand:
  duration: 2.0
  controller: pd_gravity
  kinematic_error: 0.0
  disturbance:
    amplitude: 0.0

# The paper's push, 15 sin(2πt) N forward at the trunk's rear-middle point.
stand_push:
  duration: 2.0
  controller: pd_gravity
  kinematic_error: 0.0
  disturbance:
    amplitude: 15.0
    frequency: 1.0

# The paper's simulation (Sec. V): four-leg stance, 10 s, the 15 sin(2πt) N
# push, the fuzzy adaptive controller starting with Θ = 0 and link lengths
# 10 % too long; the feet hold the stance. Gains are the paper's except two
# that destabilize the robot here (measured, README "What the paper's method
# reaches"):
# K_f = 10 on the force projection error makes the feet slip (the trunk
# falls at 9.8 s), and Ω = 10 makes θ̂ diverge (falls at 0.30 s even with
# K_f = 0). For speed (README, "Faster than real time"): the plant, and with
# it the sensors and the controller, steps every 1.5 ms (667 Hz; 1.75 ms is
# as calm, 2 ms falls); the continuous states take one
# explicit Euler step per plant step (one evaluation of the controller's
# derivatives instead of RK3's three); the network's problem (W, G, stance)
# is sampled every 4th step (6 ms), and the network (Λ_rnn = 500,
# h Λ_rnn = 0.75) stays within 0.02 % of the QP.
paper:
  duration: 10.0
  controller: fuzzy_adaptive
  kinematic_error: 0.1
  disturbance:
    amplitude: 15.0
    frequency: 1.0
  fuzzy_adaptive:
    K_f: 1.0
    omega: 0.003
  plant_config:
    time_step: 1.5e-3
  force_optimizer:
    sample_period: 6.0e-3
  simulator_config:
    integration_scheme: explicit_euler
    max_step_size: 1.5e-3
  # Every 4th plant step (6 ms), as the network's problem.
  log_rate: 166.66666666666666

# The same with the trunk swaying ±5 cm at 0.5 Hz, so the joints move.
paper_sway:
  duration: 10.0
  controller: fuzzy_adaptive
  kinematic_error: 0.1
  disturbance:
    amplitude: 15.0
    frequency: 1.0
  desired_feet:
    sway_amplitude: 0.05
    sway_frequency: 0.5
  fuzzy_adaptive:
    K_f: 1.0
    omega: 0.003
  plant_config:
    time_step: 1.5e-3
  force_optimizer:
    sample_period: 6.0e-3
  simulator_config:
    integration_scheme: explicit_euler
    max_step_size: 1.5e-3
  # Every 4th plant step (6 ms), as the network's problem.
  log_rate: 166.66666666666666

# The paper's printed gains (Γ = 100, Ω = 10, K_f = 10, K_x = 150,
# Λ = 100) unchanged: the robot falls at 0.25 s (kept to show it).
paper_literal_gains:
  duration: 2.0
  controller: fuzzy_adaptive
  kinematic_error: 0.1
  disturbance:
    amplitude: 15.0
    frequency: 1.0
  plant_config:
    time_step: 1.5e-3
  force_optimizer:
    sample_period: 6.0e-3
  simulator_config:
    integration_scheme: explicit_euler
    max_step_size: 1.5e-3
  # Every 4th plant step (6 ms), as the network's problem.
  log_rate: 166.66666666666666

# Not in the paper: `paper` plus integral force feedback (η̇ = k_I (F_d − F),
# u ⊃ −Ĵᵀ η), which removes the feet's internal squeeze that the paper's law
# leaves (README "What the paper's method reaches").
paper_hybrid:
  duration: 10.0
  controller: fuzzy_adaptive
  kinematic_error: 0.1
  disturbance:
    amplitude: 15.0
    frequency: 1.0
  fuzzy_adaptive:
    K_f: 1.0
    omega: 0.003
    K_force_integral: 20.0
  plant_config:
    time_step: 1.5e-3
  force_optimizer:
    sample_period: 6.0e-3
  simulator_config:
    integration_scheme: explicit_euler
    max_step_size: 1.5e-3
  # Every 4th plant step (6 ms), as the network's problem.
  log_rate: 166.66666666666666

# `paper_sway` plus the same integral force feedback.
paper_sway_hybrid:
  duration: 10.0
  controller: fuzzy_adaptive
  kinematic_error: 0.1
  disturbance:
    amplitude: 15.0
    frequency: 1.0
  desired_feet:
    sway_amplitude: 0.05
    sway_frequency: 0.5
  fuzzy_adaptive:
    K_f: 1.0
    omega: 0.003
    K_force_integral: 20.0
  plant_config:
    time_step: 1.5e-3
  force_optimizer:
    sample_period: 6.0e-3
  simulator_config:
    integration_scheme: explicit_euler
    max_step_size: 1.5e-3
  # Every 4th plant step (6 ms), as the network's problem.
  log_rate: 166.66666666666666
