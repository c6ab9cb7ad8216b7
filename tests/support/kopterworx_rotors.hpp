#pragma once
// The rotor constants of assets/kopterworx/rotors.yaml as literals, for the sim
// tests (the sim layer does not read YAML: the scenario loader does).
// Rotors.ShippedKopterworxFileGivesTheTestLiterals (tests/scenario) checks
// that the file still says this.
#include "core/types.hpp"

namespace apfsim::test {

inline RotorConstants kopterworx_rotors() {
  RotorConstants rc;
  rc.source = "assets/kopterworx/rotors.yaml";
  rc.thrust_max_N = 50.0;
  rc.time_constant_s = 0.05;
  rc.drag_torque_coeff_m = 0.016;
  rc.linear_drag_Nspm = Vec3(0.35, 0.35, 0.6);
  rc.spin_dir = {{"rotor_0", 1}, {"rotor_1", -1}, {"rotor_2", 1}, {"rotor_3", -1}};
  return rc;
}

}  // namespace apfsim::test
