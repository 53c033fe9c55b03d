# The crawl's own fields (the paper robot): a seeded random sample of
# forward speed, step length, duty factor, load ramp and the slope's angle
# (uphill ahead, the trunk level), one cycle each, the crawl's tuned
# controller and its 8 cm margin. A point whose fields do not validate is
# left out (counted in the report); a run whose plan cannot hold is refused
# (a scenario error, counted apart). A run survives when it keeps its
# support throughout (no foot of the plan's support up, the CoM inside the
# support of the feet truly down) and no stance slips more than 5 mm.
# The A1's: a1_crawl_fields.yaml.
base:
  scenario_name: crawl
  scenario_text: >-
    {duration: 15.0, motion: !Crawl {cycles: 1},
     terrain: !Slope {angle_deg: 0.0, heading_deg: 0.0}}
random:
  samples: 600
  seed: 1
  skip_invalid: true
  paths:
    motion.forward_speed: {uniform: [0.06, 0.12]}
    motion.step_length: {uniform: [0.25, 0.5]}
    motion.duty_factor: {uniform: [0.78, 0.92]}
    motion.load_ramp: {uniform: [0.08, 0.2]}
    terrain.angle_deg: {uniform: [0.0, 8.0]}
success:
  require_contact: true
  max_slip_m: 0.005
report:
  worst: {min_stability_margin_m: min, max_slip_m: max, lost_support_time_s: max}
