# Push recovery as the field reports it: impulses (N·s) of a 0.1 s pulse at
# the trunk's rear middle, in a random horizontal direction (30 headings,
# the same at every level), while standing (`paper`'s stance and belief),
# the push unknown to every controller (a known push fed forward is not
# recovery). The paper's bounds (4 × 30 N of shear) resist at most 12 N·s
# over 0.1 s along x or y statically, the ground's friction (μ = 0.6 of
# 294 N) 17.6 N·s; the robot weighs 30 kg (Δv = impulse / 30 kg). A run
# succeeds when it does not fall, every foot of the support is down again
# and the true trunk back within 5 cm of where the push found it relative
# to its path 2 s after the push ends, no foot slipped more than 2 cm and
# the trunk never tilted beyond 5°. The same with the push
# estimated: push_recovery_estimated.yaml; during the crawl:
# push_recovery_crawl.yaml.
base:
  scenario_name: paper
  scenario_text: >-
    {duration: 3.7, push_knowledge: unknown,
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
