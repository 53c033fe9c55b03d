# An unknown payload on the A1: a point mass welded at the trunk's centre,
# from 0 to 120 % of the robot's 12.45 kg in steps of 10 %, standing 12 s
# and crawling `a1_crawl`'s 3 cycles, every compared controller (the
# paper-tuned sets carried to the A1 by the defaults' rule). No controller
# knows the payload. Success: completed, every foot down (a walk: the
# support kept), the trunk within 5 cm of its planned height, the commanded
# torques over the limits at ≤ 0.1 % of samples, slip ≤ 1 cm; a walk also
# ≥ 90 % of the commanded distance (report). The anchor (Sombolestan and
# Nguyen, adaptive force-based control): a real A1 stood with 92 % and
# walked, a dynamic gait, with 50 %.
base:
  scenario_name: a1_crawl
controllers: compared
grid:
  motion: [!Stance {}, !Crawl {}]
  payload.mass: [0.0, 1.2453, 2.4906, 3.7359, 4.9812, 6.2265, 7.4718, 8.7171,
                 9.9624, 11.2077, 12.453, 13.6983, 14.9436]
success:
  max_height_error_m: 0.05
  max_slip_m: 0.01
  torque_over_limit_fraction: 0.001
