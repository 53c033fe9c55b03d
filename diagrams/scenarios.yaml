# Named scenarios for `quad-drake simulate --scenario_name NAME` and
# diagrams/simulate.py. Each entry overrides the defaults of
# quad_drake.scenario.Scenario, where every field is documented; entries
# share their common part through YAML merge keys (`<<: *paper`). Why the
# numbers are what they are is in docs/results.md.

# Four-leg stance with no push: the robot must simply stand.
stand: &stand
  duration: 2.0
  controller: !PdGravity {}
  kinematic_error: [0.0, 0.0, 0.0]
  disturbance:
    amplitude: 0.0

# The paper's push, 15 sin(2πt) N forward at the trunk's rear-middle point.
stand_push:
  <<: *stand
  disturbance:
    amplitude: 15.0
    frequency: 1.0

# The paper's simulation (Sec. V): four-leg stance, 10 s, the 15 sin(2πt) N
# push, the fuzzy adaptive controller starting with Θ = 0 and link lengths
# 10 % too long; the feet hold the stance. Gains are the paper's but K_f
# and Ω, whose printed values make the robot fall (paper_literal_gains).
# The plant, sensors and controller step every 1.5 ms with one explicit
# Euler step of the continuous states; the network's problem and the log
# are sampled every 4th step (6 ms). The feet are sensed as the paper
# assumes (foot_sensing: exact, a sensor independent of the kinematic
# model) and a joint-torque sensor reads Jᵀ F (torque_sensing: contact).
paper: &paper
  duration: 10.0
  controller: &paper_law !FuzzyAdaptive
    K_f: 1.0
    omega: 0.003
  kinematic_error: [0.1, 0.1, 0.1]
  disturbance:
    amplitude: 15.0
    frequency: 1.0
  plant_config:
    time_step: 1.5e-3
  force_optimizer:
    sample_period: 6.0e-3
  simulator_config:
    integration_scheme: explicit_euler
    max_step_size: 1.5e-3
  log_rate: 166.66666666666666

# `paper` with the trunk swaying ±5 cm at 0.5 Hz, so that the joints move.
paper_sway: &paper_sway
  <<: *paper
  motion: !Sway
    amplitude: 0.05
    frequency: 0.5

# The paper's printed gains (Γ = 100, Ω = 10, K_f = 10, K_x = 150,
# Λ = 100) unchanged, for 2 s: the robot falls.
paper_literal_gains:
  <<: *paper
  duration: 2.0
  controller: !FuzzyAdaptive {K_f: 10.0, omega: 10.0}

# Not in the paper: `paper` plus integral force feedback (η̇ = k_I (F_d − F),
# u ⊃ −Ĵᵀ η), which removes the feet's internal squeeze that the paper's
# law leaves.
paper_hybrid:
  <<: *paper
  controller: &hybrid_law !FuzzyAdaptive
    <<: *paper_law
    K_force_integral: 20.0

# `paper_hybrid` on a 15° slope rising toward +x (quad_drake.terrain): the
# stance solved on the slope with the trunk level, the force problem in
# each foot's contact frame about the slope's normal.
slope_stand: &slope_stand
  <<: *paper
  controller: *hybrid_law
  terrain: !Slope
    angle_deg: 15.0
    heading_deg: 0.0
  infeasible_after: 0.5

# `slope_stand` with the trunk parallel to the slope: the stance is the flat
# one in the slope's frame, and every rotation of gravity, the push and the
# feet's forces into the trunk frame takes the IMU's roll and pitch estimate.
slope_stand_parallel:
  <<: *slope_stand
  trunk_attitude: terrain
  attitude_source: imu

# `slope_stand` believed flat: the contact frames and the friction pyramid
# about the world's z while the ground's normal leans 15°. The desired wrench
# unresistible for 0.5 s stops a run (`infeasible`, naming why).
slope_stand_believed_flat:
  <<: *slope_stand
  believed_terrain: !Flat {}

# `paper_sway` plus the same integral force feedback.
paper_sway_hybrid:
  <<: *paper_sway
  controller: *hybrid_law

# `paper` with the uncertainty the paper's title claims, none of it known to
# the controller: link lengths wrong by −9 … +12 %, differently on every leg
# and link; a belief with the trunk 20 % too heavy, the legs 15 % too light
# and the trunk CoM 3 cm off; the push estimated from measured signals
# (push_observer) instead of measured; seeded noise on every sensor (an
# accelerometer of 0.05 m/s², a MEMS IMU's at 1 kHz; no gyro bias); the
# feet computed from the encoders through the believed lengths, as a robot
# without external sensing computes them (foot_sensing: encoders). At
# the 1.5 ms step of `paper` the encoders' noise alone makes the hybrid law's
# feet chatter and slip; these step every 1 ms (problem every 5 ms).
paper_realistic: &paper_realistic
  <<: *paper
  foot_sensing: encoders
  plant_config:
    time_step: 1.0e-3
  simulator_config:
    integration_scheme: explicit_euler
    max_step_size: 1.0e-3
  force_optimizer:
    sample_period: 5.0e-3
  log_rate: 200.0
  kinematic_error: [0.08, 0.10, -0.05, -0.06, 0.12, 0.07,
                    0.10, -0.04, 0.09, -0.09, 0.06, 0.11]
  nominal_model:
    trunk_mass: 19.2
    link_masses: [0.3825, 1.479, 1.105]
    trunk_com_B: [0.03, 0.0, 0.0]
  push_knowledge: estimated
  sensor_noise:
    q_std: 5.0e-4
    v_std: 0.02
    force_std: 1.0
    gyro_std: 0.005
    accel_std: 0.05

# `paper_realistic` with the integral force feedback of `paper_hybrid`.
paper_realistic_hybrid:
  <<: *paper_realistic
  controller: *hybrid_law

# The A1-class robot (models/a1/) standing 10 s under a 5 sin(2πt) N forward
# push at its trunk's rear-middle point, with link lengths 10 % too long and
# the hybrid law as `quad-drake tune` chose it for the A1 standing (family
# a1_stance, diagrams/baselines.yaml). Plant and controller step every
# 1 ms, as `paper_realistic`.
a1_stand_push: &a1_stand_push
  <<: *paper
  robot: {model: a1}
  controller: &a1_stance_law !FuzzyAdaptive
    gamma1: 16.626168224299064
    gamma2: 16.626168224299064
    omega: 0.005774030354131534
    K_f: 4.0
    K_x: 278.8293176615976
    Lambda: 223.60679774997897
    K_force_integral: 178.88543819998318
    omega_J: 0.0
    fuzzy: {qdot_span: 4.47213595499958, qddot_span: 100.0}
  disturbance:
    amplitude: 5.0
    frequency: 1.0
  plant_config:
    time_step: 1.0e-3
  simulator_config:
    integration_scheme: explicit_euler
    max_step_size: 1.0e-3
  force_optimizer:
    sample_period: 5.0e-3
  log_rate: 200.0

# `a1_stand_push` under realistic uncertainty. The truth is menagerie's A1
# (models/a1/); the belief is Unitree's older public file (unitree_ros:
# trunk 6.0 kg, hips at (±0.1805, ±0.047) m, lateral offset 0.0838 m), with
# `paper_realistic`'s per-leg, per-link length errors on top, its sensor
# noise, the push estimated, the feet from the encoders and no joint-torque
# sensor (the A1 has none). The law without its force integral: the tuned
# k_I winds up against forces the wrong belief cannot get and the robot
# falls at 2.9 s (docs/results.md).
a1_realistic: &a1_realistic
  <<: *a1_stand_push
  controller: !FuzzyAdaptive
    <<: *a1_stance_law
    K_force_integral: 0.0
  foot_sensing: encoders
  torque_sensing: none
  kinematic_error: [0.08, 0.10, -0.05, -0.06, 0.12, 0.07,
                    0.10, -0.04, 0.09, -0.09, 0.06, 0.11]
  nominal_model:
    trunk_mass: 6.0
    hip_positions: [0.1805, 0.047, 0.0]
    link_lengths: [0.0838, 0.2, 0.2]
  push_knowledge: estimated
  sensor_noise:
    q_std: 5.0e-4
    v_std: 0.02
    force_std: 1.0
    gyro_std: 0.005
    accel_std: 0.05

# `crawl` on the A1: every crawl field scaled to it by dynamic similarity
# (0.045 m/s, 0.1 m per cycle of 2.24 s, 2 cm swings, load ramps of 67 ms,
# `crawl`'s 8 cm margin as 1.6 cm), `a1_stand_push`'s link errors, the
# hybrid law as `quad-drake tune` chose it for the A1 crawling (family
# a1_crawl), no push, and as `crawl` without the paper's per-foot bounds
# (the actuators' torque limits bound the forces instead); 3 cycles (the
# four-leg stance again at 8.8 s; 12 s leave a larger robot's longer
# cycles room to end).
a1_crawl: &a1_crawl
  <<: *a1_stand_push
  duration: 12.0
  controller: !FuzzyAdaptive
    gamma1: 33.25233644859813
    gamma2: 33.25233644859813
    omega: 0.0003608768971332209
    K_f: 0.5
    K_x: 278.8293176615976
    Lambda: 223.60679774997897
    K_force_integral: 44.721359549995796
    omega_J: 0.0
    fuzzy: {qdot_span: 4.47213595499958, qddot_span: 100.0}
  disturbance:
    amplitude: 0.0
  motion: !Crawl {}
  force_optimizer:
    sample_period: 5.0e-3
    paper_bounds: false

# `a1_stand_push` on `slope_stand`'s 15° slope.
a1_slope_stand: &a1_slope_stand
  <<: *a1_stand_push
  # The A1's law with its link lengths θ̂ kept within ±15 % of θ̂(0): left
  # unbounded, (41) drifts under the slope's steady tangential load and the
  # stance goes unstable at 11 s (docs/results.md).
  controller: !FuzzyAdaptive
    <<: *a1_stance_law
    theta_bound: 0.15
  terrain: !Slope
    angle_deg: 15.0
    heading_deg: 0.0
  infeasible_after: 0.5

# `a1_slope_stand` with the trunk parallel to the slope (`slope_stand_parallel`).
a1_slope_stand_parallel:
  <<: *a1_slope_stand
  trunk_attitude: terrain
  attitude_source: imu

# `a1_crawl` up a 10° slope, and up three steps of 4 cm (13 % of its
# standing height) and 0.25 m run, the first riser 0.26 m ahead of the
# trunk's start (its front feet at 0.2 m), for 10 cycles: every foot ends
# on the top tread.
a1_crawl_slope:
  <<: *a1_crawl
  terrain: !Slope
    angle_deg: 10.0
    heading_deg: 0.0
  infeasible_after: 0.5

a1_crawl_steps:
  <<: *a1_crawl
  duration: 28.0
  terrain: !Steps
    rise: 0.04
    run: 0.25
    count: 3
    start_x: 0.26
  motion: !Crawl
    cycles: 10
  infeasible_after: 0.5

# `a1_crawl` carrying an unknown 6 kg payload (48 % of the A1's 12.45 kg)
# at the trunk's centre: the belief does not know it.
a1_payload:
  <<: *a1_crawl
  payload:
    mass: 6.0
    p_BP: [0.0, 0.0, 0.0]

# `a1_stand_push` on the Go1-class robot (models/go1/), with the hybrid
# law as `quad-drake tune` chose it for the Go1 standing (family
# go1_stance).
go1_stand_push:
  <<: *a1_stand_push
  robot: {model: go1}
  controller: !FuzzyAdaptive
    gamma1: 9.059927983978639
    gamma2: 9.059927983978639
    omega: 0.006009186838601295
    K_f: 4.0
    K_x: 276.48819614894654
    Lambda: 216.6756950087197
    K_force_integral: 173.3405560069758
    omega_J: 0.0
    fuzzy: &go1_fuzzy {qdot_span: 4.3335139001743945, qddot_span: 93.89671361502349}

# `a1_crawl` on the Go1-class robot, every crawl field scaled to it, with
# the hybrid law as `quad-drake tune` chose it for the Go1 crawling (family
# go1_crawl).
go1_crawl:
  <<: *a1_crawl
  robot: {model: go1}
  controller: !FuzzyAdaptive
    gamma1: 36.239711935914556
    gamma2: 36.239711935914556
    omega: 0.00037557417741258093
    K_f: 1.0
    K_x: 276.48819614894654
    Lambda: 216.6756950087197
    K_force_integral: 10.833784750435987
    omega_J: 0.0
    fuzzy: *go1_fuzzy

# The statically stable crawl the paper is framed for (Sec. III): legs
# swing one at a time (RL, FL, RR, FR) at 0.1 m/s, 0.5 m per cycle, three
# cycles (15 s of walking, the four-leg stance again at 20.65 s), three-
# and four-leg support phases, with `paper_hybrid`'s law and link lengths;
# no push. The paper's 100 N bound per foot cannot carry
# this 30 kg robot on three feet (docs/design.md), so the crawl drops the
# paper's bounds. A stability margin of 8 cm, not the default 5: at 5 cm
# the third foot of a three-leg support carries 8 % of the weight and
# briefly lifts as the trunk rocks (docs/results.md).
crawl: &crawl
  <<: *paper
  duration: 21.0
  # The fuzzy centres widened to the ranges the gait visits: joints up to
  # 0.51 rad from the stance, rates up to 2.2 rad/s (docs/results.md).
  controller: &crawl_hybrid_law !FuzzyAdaptive
    <<: *paper_law
    K_force_integral: 20.0
    fuzzy: &crawl_fuzzy
      q_span: 0.6
      qdot_span: 2.5
  disturbance:
    amplitude: 0.0
  motion: &crawl_gait !Crawl
    stability_margin: 0.08
  force_optimizer:
    sample_period: 6.0e-3
    paper_bounds: false

# `crawl` up a 10° slope rising toward +x: footholds on the slope, the
# trunk level, its height following the footholds, the force problem in
# the slope's contact frame. A 10 cm stability margin: at 8 cm the light
# third foot of a three-leg phase (10 % of the weight) leaves the ground
# for a few samples as the trunk rocks, up or down the slope
# (docs/results.md).
crawl_slope: &crawl_slope
  <<: *crawl
  terrain: !Slope
    angle_deg: 10.0
    heading_deg: 0.0
  infeasible_after: 0.5
  motion: !Crawl
    stability_margin: 0.10

# `crawl_slope` walking down it (the slope rising toward −x).
crawl_slope_down:
  <<: *crawl_slope
  terrain: !Slope
    angle_deg: 10.0
    heading_deg: 180.0

# `crawl_slope` with the trunk parallel to the slope (`slope_stand_parallel`):
# planned in the slope's frame, the CoM kept inside the support triangles
# along gravity, at a 12 cm margin (at 10 cm the light third foot leaves the
# ground for 0.04 s: docs/results.md).
crawl_slope_parallel: &crawl_slope_parallel
  <<: *crawl_slope
  trunk_attitude: terrain
  attitude_source: imu
  motion: !Crawl
    stability_margin: 0.12

# `crawl_slope_parallel` walking down the slope.
crawl_slope_down_parallel:
  <<: *crawl_slope_parallel
  terrain: !Slope
    angle_deg: 10.0
    heading_deg: 180.0

# `crawl` up three steps of 0.1 m rise and 0.6 m run, the first riser
# 0.9 m ahead of the trunk's start (its front feet at 0.78 m), for six
# cycles (3 m): every foot ends on the top tread. `crawl_slope`'s 10 cm
# margin (at 8 cm: 0.37 s of support lost instead of 0.16).
crawl_steps:
  <<: *crawl
  duration: 39.0
  terrain: !Steps
    rise: 0.1
    run: 0.6
    count: 3
    start_x: 0.9
  infeasible_after: 0.5
  motion: !Crawl
    stability_margin: 0.10
    cycles: 6

# `crawl` with the paper's printed law (no integral force feedback).
crawl_paper_law:
  <<: *crawl
  controller: !FuzzyAdaptive
    <<: *paper_law
    fuzzy: *crawl_fuzzy

# `crawl` with the paper's push, 15 sin(2πt) N forward at the rear middle.
crawl_push:
  <<: *crawl
  disturbance:
    amplitude: 15.0
    frequency: 1.0

# `crawl` under the uncertainty of `paper_realistic` (per-leg length errors,
# a wrong belief of the masses and the trunk CoM, the push estimated,
# sensor noise, the feet from the encoders; 1 ms step). The belief's CoM is 3 cm off and the trunk
# rocks more: the margin that keeps the support is 16 cm (at 8 and 12 cm a
# support foot lifts; docs/results.md).
crawl_realistic:
  <<: [*paper_realistic, *crawl]
  force_optimizer:
    sample_period: 5.0e-3
    paper_bounds: false
  motion: !Crawl
    stability_margin: 0.16

# The tuning scenarios of `quad-drake tune`, one per family (never an
# evaluation scenario; quad_drake/tuning.py). Each runs long enough to
# score three periods of its slowest input after the metrics' 2 s.
# stance: a diagonal push at another frequency, other per-leg length
# errors, and a sway that moves the joints.
tune_stance:
  <<: *paper
  duration: 6.5
  kinematic_error: [-0.05, 0.12, 0.04, 0.10, -0.06, 0.08,
                    0.03, 0.09, -0.10, -0.08, 0.05, 0.12]
  disturbance:
    amplitude: 20.0
    frequency: 0.7
    direction_W: [1.0, 1.0, 0.0]
  motion: !Sway
    amplitude: 0.03
    frequency: 0.8

# realistic: `paper_realistic`'s kinds of uncertainty with other values: a
# belief with the trunk 15 % light, the legs 10 % heavy and the trunk CoM
# 2 cm back, other length errors, another seed, the other diagonal push,
# the feet sensed through the encoders.
tune_realistic:
  <<: *paper_realistic
  duration: 6.5
  random_seed: 7
  foot_sensing: encoders
  kinematic_error: [-0.05, 0.12, 0.04, 0.10, -0.06, 0.08,
                    0.03, 0.09, -0.10, -0.08, 0.05, 0.12]
  nominal_model:
    trunk_mass: 13.6
    link_masses: [0.495, 1.914, 1.43]
    trunk_com_B: [-0.02, 0.01, 0.0]
  disturbance:
    amplitude: 20.0
    frequency: 0.7
    direction_W: [1.0, -1.0, 0.0]

# crawl: a shorter, faster-cycling walk (0.4 m steps, a 4 s cycle, three
# cycles) with the stance family's length errors.
tune_crawl:
  <<: *crawl
  duration: 17.0
  kinematic_error: [-0.05, 0.12, 0.04, 0.10, -0.06, 0.08,
                    0.03, 0.09, -0.10, -0.08, 0.05, 0.12]
  motion: !Crawl
    stability_margin: 0.08
    step_length: 0.4

# The A1's and the Go1's own families: `tune_stance` and `tune_crawl`
# carried to each robot — the push 20 N × μ at 0.7 Hz / √ℓ, the sway
# 3 cm × ℓ at 0.8 Hz / √ℓ, the crawl 0.4 m × ℓ per cycle, the same length
# errors. The A1's (ℓ = 0.2, μ = 0.416), from `a1_stand_push` and
# `a1_crawl`:
tune_a1_stance: &tune_a1_stance
  <<: *a1_stand_push
  duration: 6.5
  kinematic_error: [-0.05, 0.12, 0.04, 0.10, -0.06, 0.08,
                    0.03, 0.09, -0.10, -0.08, 0.05, 0.12]
  disturbance:
    amplitude: 8.3
    frequency: 1.57
    direction_W: [1.0, 1.0, 0.0]
  motion: !Sway
    amplitude: 0.006
    frequency: 1.79

tune_a1_crawl: &tune_a1_crawl
  <<: *a1_crawl
  duration: 10.0
  kinematic_error: [-0.05, 0.12, 0.04, 0.10, -0.06, 0.08,
                    0.03, 0.09, -0.10, -0.08, 0.05, 0.12]
  motion: !Crawl
    step_length: 0.08

# The Go1's (ℓ = 0.213, μ = 0.425): the A1's on the Go1, with the push
# 8.5 N at 1.52 Hz, the sway 6.4 mm at 1.73 Hz, the crawl 0.085 m per cycle.
tune_go1_stance:
  <<: *tune_a1_stance
  robot: {model: go1}
  disturbance:
    amplitude: 8.5
    frequency: 1.52
    direction_W: [1.0, 1.0, 0.0]
  motion: !Sway
    amplitude: 0.0064
    frequency: 1.73

tune_go1_crawl:
  <<: *tune_a1_crawl
  robot: {model: go1}
  motion: !Crawl
    step_length: 0.085

# Dynamic gaits on the convex MPC (quad_drake.forces.convex_mpc): the A1
# trotting at 0.5 m/s for 10 s (period 0.36 s, duty 0.5, 6 cm swings,
# Raibert footholds from the trunk estimate: quad_drake.motion.gait),
# Cheetah-Software's leg controller: task-space PD on the swing feet
# (1500 N/m, 20 N·s/m; the standing gains, 41565 N/m, press an early
# touchdown into the ground past the A1's 33.5 N·m), the MPC's forces alone
# on the stance feet with 1.25 N·s/m of damping. The MPC's weights and the
# leg controller's gains are `quad-drake tune`'s for the family a1_trot
# (diagrams/baselines.yaml: the MPC's searched first with the leg
# controller, then frozen for every tracker; tuned accelerating from 0.25
# to 1.25 m/s). The trunk estimator lets the stance feet
# roll (``foot_rolling``): a trotting A1's 2 cm feet roll enough that
# without it the estimate is 7 % slow and the trunk runs 9 % fast. The
# belief keeps `a1_stand_push`'s 10 % link errors; no push.
a1_trot: &a1_trot
  <<: *a1_stand_push
  trunk_estimator:
    foot_rolling: true
  controller: &trot_leg_controller !TaskSpacePd
    kp: 1500.0
    kd: 20.0
    kp_stance: 0.0
    kd_stance: 1.25
  disturbance:
    amplitude: 0.0
  motion: &a1_trot_gait !Gait
    pattern: trot
    velocity: [0.5, 0.0, 0.0]
  force_optimizer: &a1_mpc !ConvexMpc
    state_weights: [10.0, 40.0, 20.0, 1.0, 1.0, 25.0, 0.0, 0.0, 0.6, 4.0, 4.0, 0.4]

# `a1_trot` at 1.0 m/s.
a1_trot_fast:
  <<: *a1_trot
  motion: !Gait
    <<: *a1_trot_gait
    velocity: [1.0, 0.0, 0.0]

# `a1_trot` with the paper's law tracking the MPC's forces in place of the
# leg controller: the hybrid law (`a1_stand_push`'s force integral and
# fuzzy spans), its stance feet force-controlled (K_x_stance, Lambda_stance:
# a weak task-space loop where the MPC sets the force), its swing feet at
# stiffer, the fuzzy adaptation slow and the link lengths' adaptation (41)
# off (Ω = 0): with it on the A1 fell at 1.2 s; with the standing gains,
# before the gait started (docs/results.md). The start (twelve runs by
# hand) and then `quad-drake tune`'s search for the family a1_trot, on its
# frozen MPC.
a1_trot_paper_law:
  <<: *a1_trot
  controller: !FuzzyAdaptive
    <<: *a1_stance_law
    gamma1: 1.0
    gamma2: 1.0
    omega: 0.0
    K_f: 0.5
    K_x: 20.0
    Lambda: 75.0
    K_x_stance: 1.0
    Lambda_stance: 5.0

# `a1_trot` on the Go1-class robot (the gait's fields scaled to it), with
# its own family's tuned MPC and leg controller (go1_trot).
go1_trot:
  <<: *a1_trot
  robot: {model: go1}
  controller: !TaskSpacePd
    kp: 2522.6892457611434
    kd: 40.0
    kp_stance: 0.0
    kd_stance: 4.204482076268572
  force_optimizer: !ConvexMpc
    state_weights: [2.5, 10.0, 20.0, 1.0, 1.0, 25.0, 0.0, 0.0, 0.6, 2.0, 2.0, 0.2]
    max_position_error: 0.05325

# `a1_trot` turning: 0.5 m/s and 0.5 rad/s (a circle of 1 m radius).
a1_trot_turn:
  <<: *a1_trot
  motion: !Gait
    <<: *a1_trot_gait
    velocity: [0.5, 0.0, 0.5]

# `a1_trot`'s gait as a pace (the legs of a side together) at 0.5 m/s, at
# a period of 0.22 s: a side's feet hold the trunk's roll only briefly (at
# the trot's 0.36 s the roll grew to 25° and the A1 fell at 0.99 s; at
# 0.24 s it paced with 10° of roll; docs/results.md). The MPC and the leg
# controller of its own family (a1_pace).
a1_pace:
  <<: *a1_trot
  motion: !Gait
    <<: *a1_trot_gait
    pattern: pace
    period: 0.22
  controller: !TaskSpacePd
    kp: 187.5
    kd: 40.0
    kp_stance: 0.0
    kd_stance: 40.0
  force_optimizer: !ConvexMpc
    state_weights: [1.25, 5.0, 2.5, 8.0, 8.0, 200.0, 0.0, 0.0, 0.075, 1.0, 1.0, 0.1]

# `a1_trot`'s gait as a bound (the front pair, then the rear pair; duty
# 0.4, two short flights per cycle) at 0.5 m/s, at a period of 0.2 s (at
# 0.36 s the A1 fell at 1.1 s; docs/results.md). The MPC and the leg
# controller of its own family (a1_bound): pitch held loosely, the
# velocity × 4, a lag up to 0.4 m kept (with the trot's MPC it ran 22 %
# slow).
a1_bound:
  <<: *a1_trot
  motion: !Gait
    <<: *a1_trot_gait
    pattern: bound
    period: 0.2
  controller: !TaskSpacePd
    kp: 750.0
    kd: 20.0
    kp_stance: 0.0
    kd_stance: 80.0
  force_optimizer: !ConvexMpc
    state_weights: [0.3125, 1.25, 10.0, 8.0, 8.0, 200.0, 0.0, 0.0, 0.3, 4.0, 4.0, 0.4]
    max_position_error: 0.4

# `a1_trot` carrying an unknown 6 kg (48 % of the A1's 12.5 kg) at the
# trunk's origin: truth only, the MPC plans with the belief's mass.
a1_trot_payload:
  <<: *a1_trot
  payload:
    mass: 6.0
    p_BP: [0.0, 0.0, 0.0]

# `a1_trot` pushed sideways while trotting: 5 N·s over 0.1 s at 4 s,
# unknown to the MPC (push_knowledge: unknown).
a1_trot_push:
  <<: *a1_trot
  disturbance: !Impulse
    impulse_Ns: 5.0
    pulse_s: 0.1
    start_time: 4.0
    heading_deg: 90.0
  push_knowledge: unknown

# `a1_trot` up a 10° slope rising toward +x: footholds on the believed
# slope, the trunk parallel to it (the MPC's roll and pitch reference the
# designed attitude's; every rotation into the trunk frame by the IMU's
# estimate), its planned height following the ground, the MPC's forces in
# the slope's contact frames. With the trunk level it trots at 0.29 m/s,
# pitching 9.6° (docs/results.md).
a1_trot_slope:
  <<: *a1_trot
  terrain: !Slope
    angle_deg: 10.0
    heading_deg: 0.0
  trunk_attitude: terrain
  attitude_source: imu

# `a1_trot` under `a1_realistic`'s belief: Unitree's older file, per-leg
# link errors, sensor noise, the feet from the encoders, no joint-torque
# sensor, the push estimated (none is applied).
a1_trot_realistic:
  <<: *a1_realistic
  duration: 10.0
  controller: *trot_leg_controller
  motion: *a1_trot_gait
  force_optimizer: *a1_mpc
  trunk_estimator:
    foot_rolling: true
  disturbance:
    amplitude: 0.0

# The dynamic gaits' tuning scenarios (`quad-drake tune`'s families a1_trot,
# go1_trot, a1_pace, a1_bound; quad_drake/tuning.py): each gait at other
# speeds than its evaluation scenarios', straight (the lateral drift is
# measured in the start's heading frame), 6.5 s (4.5 s scored after the
# metrics' 2 s: twelve trot periods). The trots accelerating through the
# speeds they are used at, 0.25 to 1.25 m/s (a single speed, 0.75 m/s,
# chose weights that tilted the A1 6.1° at 1.0 m/s); the pace and the
# bound at 0.4 m/s.
tune_a1_trot: &tune_a1_trot
  <<: *a1_trot
  duration: 6.5
  motion: !Gait
    <<: *a1_trot_gait
    velocity_schedule: [[0.0, 0.25, 0.0, 0.0], [6.5, 1.25, 0.0, 0.0]]

tune_go1_trot:
  <<: *tune_a1_trot
  robot: {model: go1}

tune_a1_pace:
  <<: *tune_a1_trot
  motion: !Gait
    <<: *a1_trot_gait
    pattern: pace
    period: 0.22
    velocity: [0.4, 0.0, 0.0]

tune_a1_bound:
  <<: *tune_a1_trot
  motion: !Gait
    <<: *a1_trot_gait
    pattern: bound
    period: 0.2
    velocity: [0.4, 0.0, 0.0]

# The quadrupeds of example-robot-data as their makers published them
# (`pip install quad_drake[robots]`; robot.model erd_<name>, read from the
# installed package's own files: docs/design.md, "Robots as published"),
# each with the defaults' rule's law (`_replace`d: no A1 gain carried) and
# no per-foot bounds (a robot but the shipped ones: its torque rows). The
# stance under `a1_stand_push`'s push scaled to the weight (0.4 N/kg, 1 Hz).
erd_go1_stand_push: &erd_stand_push
  <<: *a1_stand_push
  robot: {model: erd_go1}
  controller: !FuzzyAdaptive {K_force_integral: 20.0}
  disturbance: {amplitude: 5.2, frequency: 1.0}

erd_go2_stand_push:
  <<: *erd_stand_push
  robot: {model: erd_go2}
  disturbance: {amplitude: 6.4, frequency: 1.0}

erd_b1_stand_push:
  <<: *erd_stand_push
  robot: {model: erd_b1}
  disturbance: {amplitude: 22.3, frequency: 1.0}

erd_laikago_stand_push:
  <<: *erd_stand_push
  robot: {model: erd_laikago}
  disturbance: {amplitude: 10.2, frequency: 1.0}

erd_solo12_stand_push:
  <<: *erd_stand_push
  robot: {model: erd_solo12}
  disturbance: {amplitude: 1.0, frequency: 1.0}

erd_anymal_b_stand_push:
  <<: *erd_stand_push
  robot: {model: erd_anymal_b}
  disturbance: {amplitude: 12.2, frequency: 1.0}

erd_anymal_c_stand_push:
  <<: *erd_stand_push
  robot: {model: erd_anymal_c}
  disturbance: {amplitude: 20.9, frequency: 1.0}

erd_hyq_stand_push:
  <<: *erd_stand_push
  robot: {model: erd_hyq}
  disturbance: {amplitude: 34.7, frequency: 1.0}

# The A1's published file has no rotors (its lightest leg inertia 4.1e-3
# kg·m², the shipped A1's 1.4e-2): at a 1 ms step its ab/ad mode under the
# rule's gains diverges within 0.05 s; at 0.5 ms it stands
# (docs/results.md).
erd_a1_stand_push: &erd_a1_stand_push
  <<: *erd_stand_push
  robot: {model: erd_a1}
  disturbance: {amplitude: 5.5, frequency: 1.0}
  plant_config:
    time_step: 5.0e-4
  simulator_config:
    integration_scheme: explicit_euler
    max_step_size: 5.0e-4

# Their crawls: `a1_crawl` with the rule's law and the rule's crawl.
erd_go1_crawl: &erd_crawl
  <<: *a1_crawl
  robot: {model: erd_go1}
  controller: !FuzzyAdaptive {K_force_integral: 20.0}
  motion: !Crawl {}
  force_optimizer:
    sample_period: 5.0e-3

erd_go2_crawl:
  <<: *erd_crawl
  robot: {model: erd_go2}

erd_b1_crawl:
  <<: *erd_crawl
  robot: {model: erd_b1}

erd_laikago_crawl:
  <<: *erd_crawl
  robot: {model: erd_laikago}

erd_solo12_crawl:
  <<: *erd_crawl
  robot: {model: erd_solo12}

erd_anymal_b_crawl:
  <<: *erd_crawl
  robot: {model: erd_anymal_b}

erd_anymal_c_crawl:
  <<: *erd_crawl
  robot: {model: erd_anymal_c}

erd_hyq_crawl:
  <<: *erd_crawl
  robot: {model: erd_hyq}

erd_a1_crawl:
  <<: *erd_crawl
  robot: {model: erd_a1}
  plant_config:
    time_step: 5.0e-4
  simulator_config:
    integration_scheme: explicit_euler
    max_step_size: 5.0e-4
