#rotors
# Rotor constants of the Kopterworx quadcopter that URDF cannot express.
# T-motor P60 KV170 with 18" propellers on 12S: about 5 kg of static thrust each.
thrust_max_N: 50.0          # N, maximum thrust of one rotor
time_constant_s: 0.05       # s, first-order motor lag (thrust command -> thrust)
drag_torque_coeff_m: 0.016  # N m per N of thrust: yaw reaction torque of a rotor
linear_drag_Nspm: [0.35, 0.35, 0.6]   # N s/m per world axis: F_drag = -c .* v
# Spin direction per rotor link: ccw (counter-clockwise seen from above, its
# reaction torque on the body is about -z) or cw.
rotors:
  rotor_0: ccw
  rotor_1: cw
  rotor_2: ccw
  rotor_3: cw
