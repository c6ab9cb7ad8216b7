name: free_3d
description: Obstacle-free flight through several 3D waypoints (integration test of the closed loop).
uav:
  start: [0, 0, 2]
  v_max: [2.0, 2.0, 1.0]
  a_max: [1.0, 1.0, 0.5]
mission:
  waypoints: [[10, 5, 4], [20, -5, 3], [30, 0, 6], [35, 10, 2]]
