name: s4_maze
description: >-
  Scenario 4 of Batinovic et al. (Fig. 7): a maze-like world with different
  kinds of obstacles (walls, an L-shaped wall and a rubble pile loaded as
  meshes through assimp, cylinders, a sphere). The planned trajectory turns
  through the maze; obstacles near it cause large deviations, but the vehicle
  reaches the goal. Table I, scenario 4: k_rt 800, k_rr 0.5, v_max 1 m/s,
  d0 10 m, c_tolerance 1, F_threshold 1.0.
seed: 1
uav:
  start: [0, 0, 2]
  start_yaw: 0.0
  v_max: [1.0, 1.0, 1.0]
  a_max: [0.5, 0.5, 0.5]
mission:
  waypoints: [[20, 0, 2], [28, 14, 2], [45, 16, 2]]
  goal_tolerance: 0.5
world:
  ground: true
  obstacles:
    - box: {size: [26, 0.4, 5], xyz: [11, -8, 2.5]}                 # south wall of the first corridor
    - box: {size: [16, 0.4, 5], xyz: [6, 8, 2.5]}                   # north wall of the first corridor
    - mesh: {file: ../assets/meshes/rubble.obj, xyz: [11, 5.5, 0], rpy: [0, 0, 0.3], scale: 0.6}
    - mesh: {file: ../assets/meshes/l_wall.stl, xyz: [33, -4, 0], rpy: [0, 0, 1.5708], scale: 1.0}
    - cylinder: {radius: 0.6, height: 6, xyz: [29, 6.5, 3]}
    - sphere: {radius: 1.2, xyz: [37, 11.5, 2]}
    - box: {size: [0.4, 14, 5], xyz: [54, 16, 2.5]}                 # east wall behind the goal
    - box: {size: [24, 0.4, 5], xyz: [40, 25, 2.5]}                 # north wall of the last corridor
    - box: {size: [3, 3, 3], xyz: [16, -4.5, 1.5], rpy: [0, 0, 0.5]}  # a block inside the first corridor
apf:
  k_rt: 800.0
  k_rr: 0.5
  d0: 10.0
  cluster_tolerance: 1.0
  f_threshold: 1.0
  # Not in Table I: m/s of commanded velocity per unit of F_t while the APF
  # flies (README, "The APF supervisor"). 1 is the literal mapping.
  velocity_gain: 10.0
