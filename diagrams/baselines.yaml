# The controllers `quad-drake compare` runs, one set per family, as
# `quad-drake tune` chose them (quad_drake/tuning.py; every run of the search
# in diagrams/tuning_record.json). Written by the tune command: rerun it
# rather than edit by hand.
sets:
- family: stance
  scenario: tune_stance
  time_step: 0.0015
  controllers:
    balance_qp: !BalanceQp
      kp_linear: 800.0
      kd_linear: 40.0
      kp_angular: 800.0
      kd_angular: 5.0
      kp_swing: 5000.0
      kd_swing: 100.0
      min_normal_N: 10.0
      force_weight: 1.0
      moment_weight: 10.0
      alpha: 0.0001
      beta: 0.0001
      rate: 500.0
    computed_torque: !ComputedTorque
      kp: 10000.0
      kd: 84.08964152537145
    fuzzy_adaptive: !FuzzyAdaptive
      gamma1: 70.71067811865476
      gamma2: 70.71067811865476
      omega: 0.008485281374238571
      K_f: 1.4142135623730951
      K_x: 106.06601717798213
      Lambda: 100.0
      K_force_integral: 0.0
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 2.0
        qddot_span: 20.0
        width: 1.0
    fuzzy_adaptive_hybrid: !FuzzyAdaptive
      gamma1: 50.0
      gamma2: 50.0
      omega: 0.006
      K_f: 1.0
      K_x: 75.0
      Lambda: 100.0
      K_force_integral: 20.0
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 2.0
        qddot_span: 20.0
        width: 1.0
    pd_gravity:
      kp: 1500.0
      kd: 50.0
    task_space_pd: !TaskSpacePd
      kp: 95136.56920021768
      kd: 84.08964152537145
- family: realistic
  scenario: tune_realistic
  time_step: 0.001
  controllers:
    balance_qp: !BalanceQp
      kp_linear: 12.5
      kd_linear: 160.0
      kp_angular: 800.0
      kd_angular: 10.0
      kp_swing: 5000.0
      kd_swing: 100.0
      min_normal_N: 10.0
      force_weight: 1.0
      moment_weight: 10.0
      alpha: 0.0001
      beta: 0.0001
      rate: 500.0
    computed_torque: !ComputedTorque
      kp: 2500.0
      kd: 25.0
    fuzzy_adaptive: !FuzzyAdaptive
      gamma1: 100.0
      gamma2: 100.0
      omega: 0.0015
      K_f: 0.25
      K_x: 75.0
      Lambda: 100.0
      K_force_integral: 0.0
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 2.0
        qddot_span: 20.0
        width: 1.0
    fuzzy_adaptive_hybrid: !FuzzyAdaptive
      gamma1: 100.0
      gamma2: 100.0
      omega: 0.0015
      K_f: 1.0
      K_x: 75.0
      Lambda: 100.0
      K_force_integral: 20.0
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 2.0
        qddot_span: 20.0
        width: 1.0
    pd_gravity:
      kp: 2121.320343559643
      kd: 70.71067811865476
    task_space_pd: !TaskSpacePd
      kp: 7071.067811865476
      kd: 200.0
- family: crawl
  scenario: tune_crawl
  time_step: 0.0015
  controllers:
    balance_qp: !BalanceQp
      kp_linear: 800.0
      kd_linear: 160.0
      kp_angular: 800.0
      kd_angular: 40.0
      kp_swing: 5000.0
      kd_swing: 100.0
      min_normal_N: 10.0
      force_weight: 1.0
      moment_weight: 10.0
      alpha: 0.0001
      beta: 0.0001
      rate: 500.0
    computed_torque: !ComputedTorque
      kp: 1250.0
      kd: 35.35533905932738
    fuzzy_adaptive: !FuzzyAdaptive
      gamma1: 100.0
      gamma2: 100.0
      omega: 0.003
      K_f: 0.5
      K_x: 106.06601717798213
      Lambda: 100.0
      K_force_integral: 0.0
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 2.0
        qddot_span: 20.0
        width: 1.0
    fuzzy_adaptive_hybrid: !FuzzyAdaptive
      gamma1: 141.4213562373095
      gamma2: 141.4213562373095
      omega: 0.002121320343559643
      K_f: 1.0
      K_x: 150.0
      Lambda: 100.0
      K_force_integral: 20.0
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 2.0
        qddot_span: 20.0
        width: 1.0
    pd_gravity:
      kp: 2522.6892457611434
      kd: 100.0
    task_space_pd: !TaskSpacePd
      kp: 20000.0
      kd: 118.9207115002721
- family: a1_stance
  scenario: tune_a1_stance
  time_step: 0.001
  controllers:
    balance_qp: !BalanceQp
      kp_linear: 4000.0
      kd_linear: 357.77087639996637
      kp_angular: 4000.0
      kd_angular: 357.77087639996637
      kp_swing: 10391.355140186915
      kd_swing: 92.94310588719921
      min_normal_N: 4.156542056074766
      force_weight: 5.788094883755614
      moment_weight: 1447.0237209389031
      alpha: 0.0005788094883755614
      beta: 0.0005788094883755614
      rate: 500.0
    computed_torque: !ComputedTorque
      kp: 1600000.0
      kd: 447.21359549995793
    fuzzy_adaptive: !FuzzyAdaptive
      gamma1: 4.156542056074766
      gamma2: 4.156542056074766
      omega: 0.005774030354131534
      K_f: 8.0
      K_x: 278.8293176615976
      Lambda: 223.60679774997897
      K_force_integral: 0.0
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.47213595499958
        qddot_span: 100.0
        width: 1.0
    fuzzy_adaptive_hybrid: !FuzzyAdaptive
      gamma1: 16.626168224299064
      gamma2: 16.626168224299064
      omega: 0.005774030354131534
      K_f: 4.0
      K_x: 278.8293176615976
      Lambda: 223.60679774997897
      K_force_integral: 178.88543819998318
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.47213595499958
        qddot_span: 100.0
        width: 1.0
    pd_gravity:
      kp: 705.3885777930102
      kd: 3.7177242354879687
    task_space_pd: !TaskSpacePd
      kp: 395439.15095137205
      kd: 221.05720562301718
- family: a1_crawl
  scenario: tune_a1_crawl
  time_step: 0.001
  controllers:
    balance_qp: !BalanceQp
      kp_linear: 1000.0
      kd_linear: 89.44271909999159
      kp_angular: 500.0
      kd_angular: 44.721359549995796
      kp_swing: 10391.355140186915
      kd_swing: 92.94310588719921
      min_normal_N: 4.156542056074766
      force_weight: 5.788094883755614
      moment_weight: 1447.0237209389031
      alpha: 0.0005788094883755614
      beta: 0.0005788094883755614
      rate: 500.0
    computed_torque: !ComputedTorque
      kp: 50000.0
      kd: 188.03015465431966
    fuzzy_adaptive: !FuzzyAdaptive
      gamma1: 4.156542056074766
      gamma2: 4.156542056074766
      omega: 0.0003608768971332209
      K_f: 0.25
      K_x: 69.7073294153994
      Lambda: 223.60679774997897
      K_force_integral: 0.0
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.47213595499958
        qddot_span: 100.0
        width: 1.0
    fuzzy_adaptive_hybrid: !FuzzyAdaptive
      gamma1: 33.25233644859813
      gamma2: 33.25233644859813
      omega: 0.0003608768971332209
      K_f: 0.5
      K_x: 278.8293176615976
      Lambda: 223.60679774997897
      K_force_integral: 44.721359549995796
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.47213595499958
        qddot_span: 100.0
        width: 1.0
    pd_gravity:
      kp: 62.348130841121495
      kd: 1.8588621177439844
    task_space_pd: !TaskSpacePd
      kp: 17476.106574022873
      kd: 131.44140087475577
- family: go1_stance
  scenario: tune_go1_stance
  time_step: 0.001
  controllers:
    balance_qp: !BalanceQp
      kp_linear: 3755.868544600939
      kd_linear: 346.6811120139516
      kp_angular: 3755.868544600939
      kd_angular: 346.6811120139516
      kp_swing: 9984.712010380037
      kd_swing: 92.16273204964885
      min_normal_N: 4.2534873164218965
      force_weight: 5.5272577306241635
      moment_weight: 1218.2895216169993
      alpha: 0.0005527257730624164
      beta: 0.0005527257730624164
      rate: 500.0
    computed_torque: !ComputedTorque
      kp: 1502347.4178403756
      kd: 433.3513900174394
    fuzzy_adaptive: !FuzzyAdaptive
      gamma1: 4.5299639919893195
      gamma2: 4.5299639919893195
      omega: 0.006009186838601295
      K_f: 8.0
      K_x: 276.48819614894654
      Lambda: 216.6756950087197
      K_force_integral: 0.0
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.3335139001743945
        qddot_span: 93.89671361502349
        width: 1.0
    fuzzy_adaptive_hybrid: !FuzzyAdaptive
      gamma1: 9.059927983978639
      gamma2: 9.059927983978639
      omega: 0.006009186838601295
      K_f: 4.0
      K_x: 276.48819614894654
      Lambda: 216.6756950087197
      K_force_integral: 173.3405560069758
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.3335139001743945
        qddot_span: 93.89671361502349
        width: 1.0
    pd_gravity:
      kp: 543.5956790387183
      kd: 4.181330990360519
    task_space_pd: !TaskSpacePd
      kp: 379964.49804790603
      kd: 184.3254640992977
- family: go1_crawl
  scenario: tune_go1_crawl
  time_step: 0.001
  controllers:
    balance_qp: !BalanceQp
      kp_linear: 938.9671361502348
      kd_linear: 86.6702780034879
      kp_angular: 938.9671361502348
      kd_angular: 346.6811120139516
      kp_swing: 9984.712010380037
      kd_swing: 92.16273204964885
      min_normal_N: 4.2534873164218965
      force_weight: 5.5272577306241635
      moment_weight: 1218.2895216169993
      alpha: 0.0005527257730624164
      beta: 0.0005527257730624164
      rate: 500.0
    computed_torque: !ComputedTorque
      kp: 11737.089201877934
      kd: 216.6756950087197
    fuzzy_adaptive: !FuzzyAdaptive
      gamma1: 2.2649819959946598
      gamma2: 2.2649819959946598
      omega: 0.0007511483548251619
      K_f: 0.5
      K_x: 138.24409807447327
      Lambda: 216.6756950087197
      K_force_integral: 0.0
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.3335139001743945
        qddot_span: 93.89671361502349
        width: 1.0
    fuzzy_adaptive_hybrid: !FuzzyAdaptive
      gamma1: 36.239711935914556
      gamma2: 36.239711935914556
      omega: 0.00037557417741258093
      K_f: 1.0
      K_x: 276.48819614894654
      Lambda: 216.6756950087197
      K_force_integral: 10.833784750435987
      omega_J: 0.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.3335139001743945
        qddot_span: 93.89671361502349
        width: 1.0
    pd_gravity:
      kp: 271.7978395193592
      kd: 4.181330990360519
    task_space_pd: !TaskSpacePd
      kp: 16792.217073738564
      kd: 154.99862200107668
- family: a1_trot
  scenario: tune_a1_trot
  time_step: 0.001
  controllers:
    fuzzy_adaptive_hybrid: !FuzzyAdaptive
      gamma1: 1.0
      gamma2: 1.0
      omega: 0.0
      K_f: 0.5
      K_x: 20.0
      Lambda: 75.0
      K_force_integral: 178.88543819998318
      omega_J: 0.0
      K_x_stance: 1.0
      Lambda_stance: 5.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.47213595499958
        qddot_span: 100.0
        width: 1.0
    task_space_pd: !TaskSpacePd
      kp: 1500.0
      kd: 20.0
      kp_stance: 0.0
      kd_stance: 1.25
  force_optimizer:
    horizon: 10
    dt: 0.026832815729997475
    replan_period: 0.00894427190999916
    state_weights: [10.0, 40.0, 20.0, 1.0, 1.0, 25.0, 0.0, 0.0, 0.6, 4.0, 4.0, 0.4]
    force_weight: 4.0e-05
    mu: 0.6
    friction_facets: 4
    torque_limits: true
    torque_reserve: 0.2
    max_position_error: 0.1
    contact: planned
    touchdown_ramp: 0.02
- family: go1_trot
  scenario: tune_go1_trot
  time_step: 0.001
  controllers:
    fuzzy_adaptive_hybrid: !FuzzyAdaptive
      gamma1: 0.5
      gamma2: 0.5
      omega: 0.0
      K_f: 0.5
      K_x: 40.0
      Lambda: 150.0
      K_force_integral: 89.44271909999159
      omega_J: 0.0
      K_x_stance: 2.0
      Lambda_stance: 10.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.3335139001743945
        qddot_span: 93.89671361502349
        width: 1.0
    task_space_pd: !TaskSpacePd
      kp: 2522.6892457611434
      kd: 40.0
      kp_stance: 0.0
      kd_stance: 4.204482076268572
  force_optimizer:
    horizon: 10
    dt: 0.027691153822114383
    replan_period: 0.009230384607371462
    state_weights: [2.5, 10.0, 20.0, 1.0, 1.0, 25.0, 0.0, 0.0, 0.6, 2.0, 2.0, 0.2]
    force_weight: 4.0e-05
    mu: 0.6
    friction_facets: 4
    torque_limits: true
    torque_reserve: 0.2
    max_position_error: 0.05325
    contact: planned
    touchdown_ramp: 0.02
- family: a1_pace
  scenario: tune_a1_pace
  time_step: 0.001
  controllers:
    fuzzy_adaptive_hybrid: !FuzzyAdaptive
      gamma1: 0.25
      gamma2: 0.25
      omega: 0.0
      K_f: 0.25
      K_x: 10.0
      Lambda: 18.75
      K_force_integral: 357.77087639996637
      omega_J: 0.0
      K_x_stance: 2.0
      Lambda_stance: 10.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.47213595499958
        qddot_span: 100.0
        width: 1.0
    task_space_pd: !TaskSpacePd
      kp: 187.5
      kd: 40.0
      kp_stance: 0.0
      kd_stance: 40.0
  force_optimizer:
    horizon: 10
    dt: 0.026832815729997475
    replan_period: 0.00894427190999916
    state_weights: [1.25, 5.0, 2.5, 8.0, 8.0, 200.0, 0.0, 0.0, 0.075, 1.0, 1.0, 0.1]
    force_weight: 4.0e-05
    mu: 0.6
    friction_facets: 4
    torque_limits: true
    torque_reserve: 0.2
    max_position_error: 0.1
    contact: planned
    touchdown_ramp: 0.02
- family: a1_bound
  scenario: tune_a1_bound
  time_step: 0.001
  controllers:
    fuzzy_adaptive_hybrid: !FuzzyAdaptive
      gamma1: 0.25
      gamma2: 0.25
      omega: 0.0
      K_f: 0.25
      K_x: 80.0
      Lambda: 150.0
      K_force_integral: 357.77087639996637
      omega_J: 0.0
      K_x_stance: 2.0
      Lambda_stance: 10.0
      fuzzy:
        num_memberships: 3
        q_span: 0.5
        qdot_span: 4.47213595499958
        qddot_span: 100.0
        width: 1.0
    task_space_pd: !TaskSpacePd
      kp: 750.0
      kd: 20.0
      kp_stance: 0.0
      kd_stance: 80.0
  force_optimizer:
    horizon: 10
    dt: 0.026832815729997475
    replan_period: 0.00894427190999916
    state_weights: [0.3125, 1.25, 10.0, 8.0, 8.0, 200.0, 0.0, 0.0, 0.3, 4.0, 4.0,
      0.4]
    force_weight: 4.0e-05
    mu: 0.6
    friction_facets: 4
    torque_limits: true
    torque_reserve: 0.2
    max_position_error: 0.4
    contact: planned
    touchdown_ramp: 0.02
