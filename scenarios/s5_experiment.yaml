name: s5_experiment
description: >-
  The outdoor experiment of Batinovic et al. (Section V, Figs. 1 and 9): "the
  UAV successfully avoids the wall on its flight trajectory", a run "similar
  to the first simulation scenario": a wall across a straight 30 m
  trajectory. "The maximum velocity of the UAV is limited to 1.0 m/s with a
  maximum acceleration of 0.5 m/s^2" (both stated). The APF gains are not
  stated for the experiment; the paper implies scenario 1's (Table I: k_rt
  153, k_rr 1720, d0 15 m, c_tolerance 1, F_threshold 0.2), which this file
  assumes. The wall's size (0.5 x 10 x 4 m) is read from the figure's
  description, not given.
seed: 1
uav:
  start: [0, 0, 2]
  start_yaw: 0.0
  v_max: [1.0, 1.0, 1.0]
  a_max: [0.5, 0.5, 0.5]
mission:
  waypoints: [[30, 0, 2]]
  goal_tolerance: 0.5
world:
  ground: true
  obstacles:
    - box: {size: [0.5, 10, 4], xyz: [15, 0, 2], rpy: [0, 0, 0]}
apf:
  k_rt: 153.0
  k_rr: 1720.0
  d0: 15.0
  cluster_tolerance: 1.0
  f_threshold: 0.2
