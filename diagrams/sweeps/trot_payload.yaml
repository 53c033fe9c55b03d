# An unknown payload while trotting `a1_trot` at 0.5 m/s: a point mass at
# the trunk's origin from 0 to 100 % of the A1's 12.45 kg in steps of 10 %,
# 10 s, the controllers of trot_speed.yaml but the crawl-tuned law. No controller knows the payload
# (the MPC plans with the belief's mass). The anchor (Sombolestan and
# Nguyen, T-RO 2024): a real A1 trotted and bounded with 50 %. Success as
# trot_speed.yaml's, and the commanded torques over the limits at ≤ 0.1 %
# of samples.
base:
  scenario_name: a1_trot
controllers:
  mpc_leg_controller: !TaskSpacePd {kp: 3000.0, kd: 40.0, kp_stance: 0.0, kd_stance: 5.0}
  paper_law_stance_tuned: !FuzzyAdaptive
    gamma1: 16.626168224299064
    gamma2: 16.626168224299064
    omega: 0.005774030354131534
    K_f: 4.0
    K_x: 278.8293176615976
    Lambda: 223.60679774997897
    K_force_integral: 178.88543819998318
    omega_J: 0.0
    fuzzy: {qdot_span: 4.47213595499958, qddot_span: 100.0}
  paper_law_trot: !FuzzyAdaptive
    gamma1: 1.0
    gamma2: 1.0
    omega: 0.0
    K_f: 1.0
    K_x: 40.0
    Lambda: 75.0
    K_force_integral: 178.88543819998318
    omega_J: 0.0
    K_x_stance: 1.0
    Lambda_stance: 5.0
    fuzzy: {qdot_span: 4.47213595499958, qddot_span: 100.0}
grid:
  payload.mass: [0.0, 1.2453, 2.4906, 3.7359, 4.9812, 6.2265, 7.4718, 8.7171,
                 9.9624, 11.2077, 12.453]
success:
  require_contact: false
  speed_error_fraction: 0.1
  max_slip_m: 0.01
  max_tilt_deg: 10.0
  torque_over_limit_fraction: 0.001
