name: bad_input
mission:
  waypoints: [[30, 0, 2]]
