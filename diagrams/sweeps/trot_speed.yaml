# The top trotting speed: `a1_trot` commanded from 0.25 to 2 m/s, 10 s
# each, the MPC's leg controller and the paper's law tracking the same MPC
# (with the A1's standing gains, its crawl-tuned law, and `a1_trot_paper_law`'s
# gains, chosen by hand at 0.5 m/s). A run succeeds when it completes (no fall) with its
# mean forward speed after 2 s within 10 % of the command, no stance foot
# slipping more than 1 cm and the trunk tilting at most 10°.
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
  paper_law_crawl_tuned: !FuzzyAdaptive
    gamma1: 4.156542056074766
    gamma2: 4.156542056074766
    omega: 0.0003608768971332209
    K_f: 0.25
    K_x: 69.7073294153994
    Lambda: 223.60679774997897
    K_force_integral: 0.0
    omega_J: 0.0
    fuzzy: {q_span: 0.5, qdot_span: 4.47213595499958, qddot_span: 100.0}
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
  motion.velocity: [[0.25, 0.0, 0.0], [0.5, 0.0, 0.0], [0.75, 0.0, 0.0], [1.0, 0.0, 0.0],
                    [1.25, 0.0, 0.0], [1.5, 0.0, 0.0], [1.75, 0.0, 0.0], [2.0, 0.0, 0.0]]
success:
  require_contact: false
  speed_error_fraction: 0.1
  max_slip_m: 0.01
  max_tilt_deg: 10.0
