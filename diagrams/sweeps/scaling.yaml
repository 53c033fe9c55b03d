# The 8-run sweep of the scaling measurement (docs/results.md): run it with
# --workers 1 and --workers 2 --no-resume and compare the wall times.
base:
  scenario_name: paper
  scenario_text: "{duration: 3.0}"
controllers: [!FuzzyAdaptive {K_f: 1.0, omega: 0.003}, !TaskSpacePd {kp: 20000.0, kd: 30.0}]
grid:
  disturbance.amplitude: [15.0, 30.0, 45.0, 60.0]
