# Named scenarios for `quad-drake simulate --scenario_name NAME` and
# diagrams/simulate.py. Each entry overrides the defaults of
# quad_drake.scenario.Scenario; every field is documented there.

# Four-leg stance with no push: the robot must simply stand.
stand:
  duration: 2.0
  controller: pd_gravity
  disturbance:
    amplitude: 0.0

# The paper's push, 15 sin(2πt) N forward at the trunk's rear-middle point.
stand_push:
  duration: 2.0
  controller: pd_gravity
  disturbance:
    amplitude: 15.0
    frequency: 1.0
