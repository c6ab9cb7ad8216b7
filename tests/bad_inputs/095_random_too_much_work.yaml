name: bad_input
uav:
  start: [0, 0, 2]
  v_max: [2.0, 2.0, 1.0]
  a_max: [1.0, 1.0, 0.5]
mission:
  waypoints: [[900, 0, 2]]
# Dense enough that no attempt is free, with attempts enough to run into
# the work bound (3e8 elementary tests) instead of taking minutes.
world:
  random: {kind: forest, count: 3000, area: [5, -20, 60, 20], radius: [0.3, 0.5], max_attempts: 10000}
