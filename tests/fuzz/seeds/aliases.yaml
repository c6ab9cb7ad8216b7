# Fuzz seed: anchors and aliases in every position the loader reads.
name: &n fuzz_aliases
description: *n
seed: &one 1
uav:
  start: &p [0, 0, 2]
  start_yaw: 0
  v_max: &v [2.0, 2.0, 1.0]
  a_max: *v
mission:
  waypoints: [&g [30, 0, 2], *g]
  goal_tolerance: 0.5
world:
  ground: &t true
  obstacles: [&o {sphere: {radius: 1, xyz: [15, 5, 2]}}, *o]
sensor: {enabled: *t, channels: 16}
perception: {min_points: *one, max_points: 100}
