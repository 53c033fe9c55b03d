# What stability margin the crawl needs against a sideways push: one cycle
# of `crawl` under 15 and 30 N pushes sideways at 1 Hz, for margins from
# 5 to 20 cm, with `crawl`'s own controller. A run survives if the true CoM
# never leaves the measured support polygon.
base:
  scenario_name: crawl
  scenario_text: "{duration: 11.0, motion: !Crawl {cycles: 1}, disturbance: {direction_W: [0.0, 1.0, 0.0]}}"
controllers: [!FuzzyAdaptive {K_f: 1.0, omega: 0.003, K_force_integral: 20.0, fuzzy: {q_span: 0.6, qdot_span: 2.5}}]
grid:
  disturbance.amplitude: [0.0, 15.0, 30.0]
  motion.stability_margin: [0.05, 0.08, 0.12, 0.16, 0.20]
