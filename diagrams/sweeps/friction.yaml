# How slippery the ground may be while the force optimizer still believes
# μ = 0.6: a 40 N forward push (10 N of shear per foot) on grounds from
# μ = 0.1 (7 N per foot at most) to 0.6. 4 s of `paper`.
base:
  scenario_name: paper
  scenario_text: "{duration: 4.0, disturbance: {amplitude: 40.0}}"
controllers: compared
grid:
  ground_friction: [0.1, 0.15, 0.2, 0.3, 0.45, 0.6]
