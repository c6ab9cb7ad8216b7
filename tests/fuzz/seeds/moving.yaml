name: moving
uav: {start: [0, 0, 2], v_max: [2, 2, 2], a_max: [1, 1, 1]}
mission: {waypoints: [[40, 0, 2]]}
world:
  obstacles:
    - cylinder: {radius: 1, height: 8, xyz: [20, -6, 4], motion: {velocity: [0, 0.5, 0], start_time: 1}}
    - box: {size: [1, 1, 2], xyz: [10, 4, 1], motion: {path: [[10, 9, 1], [14, 9, 1]], speed: 1.5, mode: pingpong}}
  random: {kind: forest, count: 4, area: [25, -8, 35, 8], moving: {count: 2, speed: [0.5, 1]}}
apf: {lookahead_s: 1}
perception: {track_gate: 2}
