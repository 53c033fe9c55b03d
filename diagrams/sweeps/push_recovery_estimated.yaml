# push_recovery.yaml with the push estimated from measured signals
# (push_observer) instead of unknown.
base:
  scenario_name: paper
  scenario_text: >-
    {duration: 3.7, push_knowledge: estimated,
     disturbance: !Impulse {impulse_Ns: 6.0, pulse_s: 0.1, start_time: 1.5}}
controllers: compared
grid:
  disturbance.impulse_Ns: [6.0, 12.0, 18.0, 24.0]
random:
  samples: 30
  seed: 0
  paths:
    disturbance.heading_deg: {uniform: [0.0, 360.0]}
success:
  require_contact: false
  max_slip_m: 0.02
  recovery_error_m: 0.05
  unrecovered_feet: 0
