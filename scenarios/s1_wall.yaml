name: s1_wall
description: >-
  Scenario 1 of Batinovic et al. (Figs. 3 and 4): the planned trajectory runs
  straight into a large rectangular obstacle perpendicular to it. The
  conventional APF gets stuck in the local minimum in front of the wall and
  oscillates along x; the modified APF (translational + rotational repulsion)
  flies around the wall at a few metres and reaches the goal. Table I,
  scenario 1: k_rt 153, k_rr 1720, v_max 2 m/s, d0 15 m, c_tolerance 1,
  F_threshold 0.2. Assumption: a_max 1 m/s^2 (the paper gives a_max only for
  the experiment).
seed: 1
uav:
  start: [0, 0, 2]
  start_yaw: 0.0
  v_max: [2.0, 2.0, 2.0]
  a_max: [1.0, 1.0, 1.0]
mission:
  waypoints: [[40, 0, 2]]
  goal_tolerance: 0.5
world:
  ground: true
  obstacles:
    - box: {size: [1, 20, 8], xyz: [20, 0, 4], rpy: [0, 0, 0]}
apf:
  k_rt: 153.0
  k_rr: 1720.0
  d0: 15.0
  cluster_tolerance: 1.0
  f_threshold: 0.2
