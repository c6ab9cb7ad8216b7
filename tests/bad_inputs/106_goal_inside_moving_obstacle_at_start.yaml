name: bad_input
uav:
  start: [0, 0, 2]
  v_max: [2.0, 2.0, 1.0]
  a_max: [1.0, 1.0, 0.5]
mission:
  waypoints: [[30, 0, 2]]
world:
  obstacles:
    - sphere: {radius: 3, xyz: [30, 0, 2], motion: {velocity: [0, 5, 0], start_time: 1}}
