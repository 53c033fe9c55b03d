# Standing on a slope under the paper's push: `slope_stand` (the paper
# robot, 15 sin(2πt) N forward) for 5 s on slopes of 12–28° rising toward
# +x (heading 0) and toward +x+y (45), with the paper's four-facet pyramid
# and an eight-facet one, every compared controller. "Stood": completed
# (no fall, the desired wrench never unresistible for 0.5 s), every foot
# down, slip ≤ 1 cm, tilt ≤ 5° (the sweeps' default). The steepest slope each stance can hold, from the
# force problem's feasibility LP: `quad-drake slope-limit --scenario_name
# slope_stand` (docs/results.md states each controller's steepest stood
# slope as a fraction of it).
base:
  scenario_name: slope_stand
  scenario_text: "{duration: 5.0}"
controllers: compared
grid:
  terrain.heading_deg: [0.0, 45.0]
  terrain.angle_deg: [12.0, 16.0, 18.0, 20.0, 22.0, 24.0, 26.0, 28.0]
  force_optimizer.friction_facets: [4, 8]
success:
  max_slip_m: 0.01
  require_contact: true
