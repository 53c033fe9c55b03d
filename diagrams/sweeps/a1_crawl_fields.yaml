# crawl_fields.yaml on the A1 (a1_crawl, its tuned controller and 1.6 cm
# margin): the same draws' ranges scaled by the similarity rule to its leg
# length (ℓ = 0.2 of the paper robot's: lengths × 0.2, speeds and times
# × √0.2 = 0.447), the slope's angle as there.
base:
  scenario_name: a1_crawl
  scenario_text: >-
    {duration: 9.0, motion: !Crawl {cycles: 1},
     terrain: !Slope {angle_deg: 0.0, heading_deg: 0.0}}
random:
  samples: 600
  seed: 1
  skip_invalid: true
  paths:
    motion.forward_speed: {uniform: [0.0268, 0.0537]}
    motion.step_length: {uniform: [0.05, 0.1]}
    motion.duty_factor: {uniform: [0.78, 0.92]}
    motion.load_ramp: {uniform: [0.0358, 0.0894]}
    terrain.angle_deg: {uniform: [0.0, 8.0]}
success:
  require_contact: true
  max_slip_m: 0.005
report:
  worst: {min_stability_margin_m: min, max_slip_m: max, lost_support_time_s: max}
