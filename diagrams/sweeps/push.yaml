# How large a push, in which direction, each controller survives: up to and
# beyond the force-feasibility limit of the paper's bounds (4 × 30 N of
# shear resists at most 120 N along x or y). 4 s of `paper`.
base:
  scenario_name: paper
  scenario_text: "{duration: 4.0}"
controllers: compared
grid:
  disturbance.amplitude: [15.0, 40.0, 60.0, 80.0, 100.0, 120.0, 150.0]
  disturbance.direction_W: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]]
