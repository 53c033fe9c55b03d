# The top trotting speed: `a1_trot` commanded from 0.25 to 2 m/s, 10 s
# each, the family a1_trot's tuned controllers on its tuned MPC (the leg
# controller, the paper's hybrid law) and the law with its printed gains
# (`controllers: compared`). A run succeeds when it completes (no fall) with its
# mean forward speed after 2 s within 10 % of the command, no stance foot
# slipping more than 1 cm and the trunk tilting at most 10°.
base:
  scenario_name: a1_trot
controllers: compared
grid:
  motion.velocity: [[0.25, 0.0, 0.0], [0.5, 0.0, 0.0], [0.75, 0.0, 0.0], [1.0, 0.0, 0.0],
                    [1.25, 0.0, 0.0], [1.5, 0.0, 0.0], [1.75, 0.0, 0.0], [2.0, 0.0, 0.0]]
success:
  require_contact: false
  speed_error_fraction: 0.1
  max_slip_m: 0.01
  max_tilt_deg: 10.0
