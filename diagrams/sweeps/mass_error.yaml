# How wrong the believed trunk mass may be (true 16 kg): −30 % to +30 %.
# 4 s of `paper`.
base:
  scenario_name: paper
  scenario_text: "{duration: 4.0}"
controllers: compared
grid:
  nominal_model.trunk_mass: [11.2, 13.6, 16.0, 18.4, 20.8]
