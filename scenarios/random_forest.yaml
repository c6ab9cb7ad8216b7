name: random_forest
description: >-
  A generated forest for batch runs: 16 vertical cylinders (0.3-0.8 m in
  radius, 6-12 m tall) scattered over a 34 x 20 m area (x 8-42 m) across a
  straight 60 m mission at 2 m altitude. The goal lies 18 m past the area,
  beyond the APF's influence distance d0 = 15 m, so a run is judged on the
  avoidance and not on settling beside a trunk. The world comes from
  world.random and the seed (apfsim batch --seeds overrides it), so every seed
  is a different forest; each keeps 3 m clear around start and goal and has a
  free path for the vehicle (radius + 0.5 m). Paper Table I gains of
  scenario 1 (k_rt 153, k_rr 1720, v_max 2 m/s, d0 15 m, c_tolerance 1,
  F_threshold 0.2), and the first wave's mapping of F_t to motion
  (apf.command velocity with velocity_gain 10), kept so that batches stay
  comparable with earlier ones.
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
