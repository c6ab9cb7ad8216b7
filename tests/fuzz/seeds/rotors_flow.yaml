#rotors
{thrust_max_N: 12.5, time_constant_s: 0.02, drag_torque_coeff_m: 0.01, linear_drag_Nspm: [0, 0, 0],
 rotors: {a: cw, b: ccw, c: cw, d: ccw, e: cw, f: ccw}}
