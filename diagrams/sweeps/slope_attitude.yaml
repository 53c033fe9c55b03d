# The trunk level or parallel to the slope: `slope_stand` (the paper robot
# under its push, 5 s) on 12–24° slopes rising toward +x (heading 0) and
# +x+y (45), the trunk designed level or parallel to the slope
# (trunk_attitude), every rotation of the belief by the IMU's roll and pitch
# estimate in both (attitude_source: imu), every compared controller. The
# parallel stance keeps the legs symmetric but moves the CoM downhill of its
# feet along gravity: its static limit with the push's peaks is 16.4° along
# +x and 22.7° at 45° (the level stance's 20.0° and 28.7°: `quad-drake
# slope-limit --scenario_name slope_stand_parallel`); docs/results.md
# states each row against its own limit.
base:
  scenario_name: slope_stand
  scenario_text: "{duration: 5.0, attitude_source: imu}"
controllers: compared
grid:
  trunk_attitude: [level, terrain]
  terrain.heading_deg: [0.0, 45.0]
  terrain.angle_deg: [12.0, 14.0, 16.0, 18.0, 20.0, 22.0, 24.0]
success:
  max_slip_m: 0.01
  require_contact: true
