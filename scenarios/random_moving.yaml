name: random_moving
description: >-
  Beyond the paper: scenarios/random_forest.yaml's generated forest, six of
  whose trees walk at 0.3-1.0 m/s in random horizontal directions,
  ping-ponging inside the area (world.random.moving). Set a different seed
  per run (apfsim batch --seeds) for a different forest.
seed: 1
uav:
  start: [0, 0, 2]
  start_yaw: 0.0
  v_max: [2.0, 2.0, 2.0]
  a_max: [1.0, 1.0, 1.0]
mission:
  waypoints: [[60, 0, 2]]
  goal_tolerance: 0.5
world:
  ground: true
  random:
    kind: forest
    count: 16
    area: [8, -10, 42, 10]
    radius: [0.3, 0.8]
    height: [6, 12]
    moving: {count: 6, speed: [0.3, 1.0]}
apf:
  k_rt: 153.0
  k_rr: 1720.0
  d0: 15.0
  cluster_tolerance: 1.0
  f_threshold: 0.2
  # Not in Table I: m/s of commanded velocity per unit of F_t while the APF
  # flies (README, "The APF supervisor").
  velocity_gain: 10.0
  # The first wave's mapping (README, "apf.command"): v = gain F_t, saturated.
  command: velocity
