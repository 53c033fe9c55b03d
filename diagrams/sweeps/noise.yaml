# How much encoder noise each controller bears, under the rest of the
# realistic uncertainty (`paper_realistic`, 1 ms step), 4 s, two seeds.
base:
  scenario_name: paper_realistic
  scenario_text: "{duration: 4.0}"
controllers: compared
seeds: 2
grid:
  sensor_noise.q_std: [0.0, 2.5e-4, 5.0e-4, 1.0e-3, 2.0e-3]
