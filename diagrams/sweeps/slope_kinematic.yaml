# What limits the stance on a slope at a 45° heading: `slope_stand` (the
# paper robot under its push, 5 s) on 20–28° slopes rising toward +x+y,
# the belief's link lengths exact, 5 % and 10 % (the scenario's) too long,
# every compared controller but the oracles. At this heading the believed
# pyramid's corner reaches the true cone (|f_o| = |f_t| = μ/√2 f_n is
# |f_tangent| = μ f_n): the forces have no friction to spare, and a force
# error from the wrong lengths slips a foot. The static limit with the
# push's peaks is 28.7° (`quad-drake slope-limit --scenario_name
# slope_stand`); docs/results.md states each row against it.
base:
  scenario_name: slope_stand
  scenario_text: "{duration: 5.0, terrain: !Slope {angle_deg: 20.0, heading_deg: 45.0}}"
controllers: compared
grid:
  kinematic_error: [[0.0, 0.0, 0.0], [0.05, 0.05, 0.05], [0.1, 0.1, 0.1]]
  terrain.angle_deg: [20.0, 22.0, 24.0, 26.0, 28.0]
success:
  max_slip_m: 0.01
  require_contact: true
