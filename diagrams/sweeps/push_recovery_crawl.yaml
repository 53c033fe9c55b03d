# push_recovery.yaml during one cycle of `crawl`: the push starts at a random
# time of the cycle (a gait-phase fraction: the cycle is 5 s from 2.5 s), in
# a random direction, unknown; the report splits three- and four-leg support
# at the push's start. Success as in push_recovery.yaml.
base:
  scenario_name: crawl
  scenario_text: >-
    {duration: 9.8, push_knowledge: unknown,
     motion: !Crawl {cycles: 1, stability_margin: 0.08},
     disturbance: !Impulse {impulse_Ns: 4.0, pulse_s: 0.1, start_time: 3.0}}
controllers: compared
grid:
  disturbance.impulse_Ns: [4.0, 8.0, 12.0]
random:
  samples: 30
  seed: 0
  paths:
    disturbance.heading_deg: {uniform: [0.0, 360.0]}
    disturbance.start_time: {uniform: [2.5, 7.5]}
success:
  require_contact: false
  max_slip_m: 0.02
  recovery_error_m: 0.05
  unrecovered_feet: 0
report:
  split_by: push_support_legs
