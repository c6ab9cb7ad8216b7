name: d1_crossing
description: >-
  Beyond the paper (its future work: "extend our algorithm to avoid dynamic
  obstacles"): S1's straight 40 m flight with Table I's gains, and a pole
  (radius 1 m, 8 m tall) that walks across the path at 0.5 m/s, timed so
  that the planned vehicle meets it: at x = 20 m at t = 11 s, when the
  pole's centre is 0.5 m short of the path. The APF is the paper's static one: each scan
  sees the pole where it is. Flown blind (sensor.enabled false) the vehicle
  hits it.
seed: 1
uav:
  start: [0, 0, 2]
  v_max: [2.0, 2.0, 2.0]
  a_max: [1.0, 1.0, 1.0]
mission:
  waypoints: [[40, 0, 2]]
world:
  obstacles:
    - cylinder: {radius: 1.0, height: 8, xyz: [20, -6, 4], motion: {velocity: [0, 0.5, 0]}}
apf:
  k_rt: 153.0
  k_rr: 1720.0
  d0: 15.0
  cluster_tolerance: 1.0
  f_threshold: 0.2
