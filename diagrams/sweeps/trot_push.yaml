# Push recovery while trotting, as the field reports it: `a1_trot` at
# 0.5 m/s pushed by a 0.1 s horizontal pulse at the trunk's rear middle, of
# 2 to 8 N·s (Δv = impulse / 12.45 kg: 0.16 to 0.64 m/s), in a random
# direction at a random phase of one gait cycle (3.0 to 3.36 s), unknown to
# the controller; 6 s; the controllers of trot_speed.yaml. A run succeeds when it completes (no fall), no
# stance foot slips more than 2 cm, the trunk tilts at most 15° (the
# unpushed trot tilts 4.6°) and the planar velocity's RMS error after 2 s
# (the push included) stays under 0.15 m/s.
base:
  scenario_name: a1_trot
  scenario_text: >-
    {duration: 6.0, push_knowledge: unknown,
     disturbance: !Impulse {impulse_Ns: 2.0, pulse_s: 0.1, start_time: 3.0}}
controllers: compared
grid:
  disturbance.impulse_Ns: [2.0, 4.0, 6.0, 8.0]
random:
  samples: 20
  seed: 0
  paths:
    disturbance.heading_deg: {uniform: [0.0, 360.0]}
    disturbance.start_time: {uniform: [3.0, 3.36]}
success:
  require_contact: false
  max_slip_m: 0.02
  velocity_rms_mps: 0.15
  max_tilt_deg: 15.0
