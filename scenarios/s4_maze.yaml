name: s4_maze
description: >-
  Scenario 4 of Batinovic et al. (Fig. 7): "a complex space with a maze-like
  environment" with "different types of obstacles". Three 10 m wide corridors
  of 5 m walls form two right-angle turns, and the trajectory is planned
  through them (east, north, east). The first turn's inner corner is an
  L-shaped wall (STL) and a rubble pile (OBJ) lies in the last corridor, both
  loaded through assimp; a block, a pole and a ball stand near the planned
  path. The paper gives no dimensions; these are read from the text. Table I,
  scenario 4: k_rt 800, k_rr 0.5, v_max 1 m/s, d0 10 m, c_tolerance 1,
  F_threshold 1.0. Assumption: a_max 0.5 m/s^2 (the paper gives a_max only for
  the experiment, whose v_max of 1 m/s this scenario shares).
seed: 1
uav:
  start: [0, 0, 2]
  start_yaw: 0.0
  v_max: [1.0, 1.0, 1.0]
  a_max: [0.5, 0.5, 0.5]
mission:
  waypoints: [[20, 0, 2], [20, 25, 2], [42, 25, 2]]
  goal_tolerance: 0.5
world:
  ground: true
  obstacles:
    - box: {size: [27, 0.4, 5], xyz: [11.5, -5, 2.5]}     # corridor 1 (east), south wall
    - box: {size: [11.2, 0.4, 5], xyz: [3.6, 5, 2.5]}     # corridor 1, north wall up to the L
    - mesh: {file: ../assets/meshes/l_wall.stl, xyz: [15.2, 4.8, 0], rpy: [0, 0, 1.5707963267948966], scale: 1.0}  # inner corner of turn 1
    - box: {size: [0.4, 17.2, 5], xyz: [15, 21.4, 2.5]}   # corridor 2 (north), west wall from the L
    - box: {size: [0.4, 25, 5], xyz: [25, 7.5, 2.5]}      # corridor 2, east wall (outer corner of turn 1)
    - box: {size: [30, 0.4, 5], xyz: [30, 30, 2.5]}       # corridor 3 (east), north wall (outer corner of turn 2)
    - box: {size: [20, 0.4, 5], xyz: [35, 20, 2.5]}       # corridor 3, south wall (inner corner of turn 2)
    - box: {size: [2, 2, 3], xyz: [8, 1.5, 1.5], rpy: [0, 0, 0.3]}  # a block beside the path in corridor 1
    - cylinder: {radius: 0.5, height: 6, xyz: [20.5, 12, 3]}        # a pole on the path in corridor 2
    - mesh: {file: ../assets/meshes/rubble.obj, xyz: [32, 22.5, 0], rpy: [0, 0, 0.3], scale: 0.6}  # rubble in corridor 3
    - sphere: {radius: 1.0, xyz: [38, 26.5, 2]}                      # a ball beside the path in corridor 3
apf:
  k_rt: 800.0
  k_rr: 0.5
  d0: 10.0
  cluster_tolerance: 1.0
  f_threshold: 1.0
