# Fuzz seed: a valid scenario with --set overrides in "#set key=value" lines.
name: fuzz_overrides
uav:
  start: [0, 0, 2]
  v_max: &v [2.0, 2.0, 1.0]
  a_max: *v
mission:
  waypoints: [[20, 0, 2], [30, 10, 2]]
world:
  obstacles:
    - &wall {box: {size: [1, 6, 4], xyz: [10, 0, 2]}}
    - cylinder: {radius: 0.5, height: 4, xyz: [25, 4, 2]}
    - mesh: {file: ../assets/meshes/l_wall.stl, xyz: [40, -10, 0], scale: 0.5}
sim: {physics_rate_hz: 500, control_rate_hz: 50}
sensor: {rate_hz: 10, channels: 8}
mpc: {dt_first: 0.02}
#set apf.k_rr=0
#set uav.v_max=[1, 1, 1]
#set sensor.noise_std=0.01
#set world.ground=false
