name: fuzz_replan
uav:
  start: [0, 0, 2]
  v_max: [2.0, 2.0, 1.0]
  a_max: [1.0, 1.0, 0.5]
mission:
  waypoints: [[10, 0, 2], [20, 5, 2]]
  replan: after_apf
  replan_distance: 2.5
#set mission.replan=never
