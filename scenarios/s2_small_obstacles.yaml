name: s2_small_obstacles
description: >-
  Scenario 2 of Batinovic et al. (Fig. 5): "only small flight path
  corrections are required to avoid obstacles in the environment": a straight
  70 m trajectory with three small obstacles standing on or beside it (a 0.3 m
  pole 1.5 m to the left, a 0.8 m block 2 m to the right, a 0.5 m ball 1 m to
  the left at flight height), 17-18 m apart so that the force can drop below
  F_threshold between them and the vehicle can return to the trajectory before
  the goal. The paper gives no dimensions; these are read from the text.
  Table I, scenario 2: k_rt 153, k_rr 1720, v_max 2 m/s, d0 15 m,
  c_tolerance 1, F_threshold 0.2. Assumption: a_max 1 m/s^2 (the paper gives
  a_max only for the experiment).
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
    - cylinder: {radius: 0.3, height: 3.0, xyz: [15, 1.5, 1.5]}
    - box: {size: [0.8, 0.8, 2.5], xyz: [32, -2.0, 1.25], rpy: [0, 0, 0.4]}
    - sphere: {radius: 0.5, xyz: [49, 1.0, 2.0]}
apf:
  k_rt: 153.0
  k_rr: 1720.0
  d0: 15.0
  cluster_tolerance: 1.0
  f_threshold: 0.2
