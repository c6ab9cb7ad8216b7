name: d2_head_on
description: >-
  Beyond the paper (its future work: dynamic obstacles): S1's straight 40 m
  flight with Table I's gains, and a ball (radius 1 m) coming down the path
  toward the vehicle at 0.5 m/s from the goal's end, centred on the path at
  the flight altitude. Flown blind (sensor.enabled false) the vehicle meets
  it head-on.
seed: 1
uav:
  start: [0, 0, 2]
  v_max: [2.0, 2.0, 2.0]
  a_max: [1.0, 1.0, 1.0]
mission:
  waypoints: [[40, 0, 2]]
world:
  obstacles:
    - sphere: {radius: 1.0, xyz: [36, 0, 2], motion: {velocity: [-0.5, 0, 0]}}
apf:
  k_rt: 153.0
  k_rr: 1720.0
  d0: 15.0
  cluster_tolerance: 1.0
  f_threshold: 0.2
