name: s2_small_obstacles
description: >-
  Scenario 2 of Batinovic et al. (Fig. 5): small obstacles beside the
  planned trajectory that need only small path corrections. The repulsive
  force drops below F_threshold soon after each obstacle, and the vehicle
  returns to the originally planned trajectory before the goal. Table I,
  scenario 2: k_rt 153, k_rr 1720, v_max 2 m/s, d0 15 m, c_tolerance 1,
  F_threshold 0.2.
seed: 1
uav:
  start: [0, 0, 2]
  start_yaw: 0.0
  v_max: [2.0, 2.0, 2.0]
  a_max: [1.0, 1.0, 1.0]
mission:
  waypoints: [[70, 0, 2]]
  goal_tolerance: 0.5
world:
  ground: true
  obstacles:
    - cylinder: {radius: 0.3, height: 3.0, xyz: [15, -10.5, 1.5]}
    - box: {size: [0.8, 0.8, 2.5], xyz: [27, 10.5, 1.25], rpy: [0, 0, 0.4]}
    - sphere: {radius: 0.5, xyz: [38, -10.0, 1.5]}
apf:
  k_rt: 153.0
  k_rr: 1720.0
  d0: 15.0
  cluster_tolerance: 1.0
  f_threshold: 0.2
  # Not in Table I: m/s of commanded velocity per unit of F_t while the APF
  # flies (README, "The APF supervisor"). 1 is the literal mapping.
  velocity_gain: 10.0
