# An unknown payload while trotting `a1_trot` at 0.5 m/s: a point mass at
# the trunk's origin from 0 to 100 % of the A1's 12.45 kg in steps of 10 %,
# 10 s, the controllers of trot_speed.yaml. No controller knows the payload
# (the MPC plans with the belief's mass). The anchor (Sombolestan and
# Nguyen, T-RO 2024): a real A1 trotted and bounded with 50 %. Success as
# trot_speed.yaml's, and the commanded torques over the limits at ≤ 0.1 %
# of samples.
base:
  scenario_name: a1_trot
controllers: compared
grid:
  payload.mass: [0.0, 1.2453, 2.4906, 3.7359, 4.9812, 6.2265, 7.4718, 8.7171,
                 9.9624, 11.2077, 12.453]
success:
  require_contact: false
  speed_error_fraction: 0.1
  max_slip_m: 0.01
  max_tilt_deg: 10.0
  torque_over_limit_fraction: 0.001
