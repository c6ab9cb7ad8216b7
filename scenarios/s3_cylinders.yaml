name: s3_cylinders
description: >-
  Scenario 3 of Batinovic et al. (Fig. 6): a field of cylinders through which
  the trajectory is planned, several of them on the planned path. Deviations
  are so large that the vehicle does not return to the planned trajectory,
  but it reaches the goal without a collision. Table I, scenario 3: k_rt 95,
  k_rr 600, v_max 1.5 m/s, d0 15 m, c_tolerance 1, F_threshold 1.6.
  Assumption: a_max 1 m/s^2 (the paper gives a_max only for the experiment).
seed: 1
uav:
  start: [0, 0, 2]
  start_yaw: 0.0
  v_max: [1.5, 1.5, 1.5]
  a_max: [1.0, 1.0, 1.0]
mission:
  waypoints: [[15, 3, 2], [30, -3, 2.5], [45, 0, 2]]
  goal_tolerance: 0.5
world:
  ground: true
  obstacles:
    - cylinder: {radius: 0.5, height: 8, xyz: [8, 1.5, 4]}
    - cylinder: {radius: 0.5, height: 8, xyz: [12, -4, 4]}
    - cylinder: {radius: 0.5, height: 8, xyz: [16, 7, 4]}
    - cylinder: {radius: 0.5, height: 8, xyz: [22, 0.5, 4]}
    - cylinder: {radius: 0.5, height: 8, xyz: [27, -7, 4]}
    - cylinder: {radius: 0.5, height: 8, xyz: [31, 3, 4]}
    - cylinder: {radius: 0.5, height: 8, xyz: [37, -2.5, 4]}
    - cylinder: {radius: 0.5, height: 8, xyz: [40, 5, 4]}
apf:
  k_rt: 95.0
  k_rr: 600.0
  d0: 15.0
  cluster_tolerance: 1.0
  f_threshold: 1.6
