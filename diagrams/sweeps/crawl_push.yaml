# How large a push each controller walks through: one cycle of `crawl`
# (0.5 m, the four-leg stance again at 10.65 s) under pushes forward and
# sideways. A run survives if the true CoM never leaves the measured
# support polygon, its feet slip less than 1 cm and the trunk tilts < 5°.
base:
  scenario_name: crawl
  scenario_text: "{duration: 11.0, motion: !Crawl {cycles: 1, stability_margin: 0.08}}"
controllers: compared
grid:
  disturbance.amplitude: [15.0, 30.0, 45.0, 60.0]
  disturbance.direction_W: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
