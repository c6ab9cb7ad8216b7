// libFuzzer target for the scenario loader (tools/fuzz.sh builds and runs it).
//
// Every input is loaded as if it were scenarios/fuzz_input.yaml (so the
// relative mesh paths of the shipped scenarios resolve); lines of the form
// "#set key=value" (YAML comments, so the seeds stay valid) also become
// --set overrides, in order. Beyond "no crash,
// leak, hang or UB", the target checks the loader's contract and traps when
// it is broken:
//  - a failure is one line that starts with "<file>: ";
//  - a success writes a resolved YAML that loads again and resolves to the
//    same text.
// An input whose first line is "#rotors" is a rotors.yaml instead (the
// rotor constants beside a URDF): a failure is one line naming the file, a
// success holds finite constants inside their ranges and at least 3 rotors.
#include "scenario/rotors.hpp"
#include "scenario/scenario.hpp"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#ifndef APFSIM_SOURCE_DIR
#error "APFSIM_SOURCE_DIR must be defined by the build"
#endif

namespace {

[[noreturn]] void broken(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scenario: %s\n%s\n", what, detail.c_str());
  __builtin_trap();
}

void check_rotors(const std::string& text) {
  using namespace apfsim;
  static const std::string kPath = std::string(APFSIM_SOURCE_DIR) + "/assets/kopterworx/fuzz_rotors.yaml";
  RotorConstants rc;
  const Status st = scenario::load_rotor_constants_from_string(text, kPath, &rc);
  if (!st.ok()) {
    if (st.message.find('\n') != std::string::npos || st.message.find('\r') != std::string::npos) {
      broken("rotors: error message is more than one line", st.message);
    }
    if (st.message.rfind(kPath + ": ", 0) != 0) broken("rotors: error message does not start with the file", st.message);
    return;
  }
  const bool in_range = rc.thrust_max_N > 0 && rc.thrust_max_N <= 1e4 && rc.time_constant_s > 0 &&
                        rc.time_constant_s <= 10 && rc.drag_torque_coeff_m > 0 && rc.drag_torque_coeff_m <= 1 &&
                        rc.linear_drag_Nspm.allFinite() && (rc.linear_drag_Nspm.array() >= 0).all() &&
                        (rc.linear_drag_Nspm.array() <= 1e3).all() && rc.spin_dir.size() >= 3;
  if (!in_range) broken("rotors: accepted constants outside their ranges", text);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace apfsim;
  static const std::string kPath = std::string(APFSIM_SOURCE_DIR) + "/scenarios/fuzz_input.yaml";
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (text.rfind("#rotors", 0) == 0) {
    check_rotors(text);
    return 0;
  }
  std::vector<scenario::Override> overrides;
  for (size_t at = text.find("#set "); at != std::string::npos && overrides.size() < 8; at = text.find("#set ", at + 1)) {
    if (at != 0 && text[at - 1] != '\n') continue;
    const size_t end = text.find('\n', at);
    scenario::Override ov;
    std::string error;
    if (scenario::parse_override(text.substr(at + 5, end == std::string::npos ? std::string::npos : end - at - 5), &ov,
                                 &error)) {
      overrides.push_back(ov);
    }
  }
  scenario::Scenario s;
  const Status st = scenario::load_scenario_from_string(text, kPath, overrides, &s);
  if (!st.ok()) {
    if (st.message.find('\n') != std::string::npos || st.message.find('\r') != std::string::npos) {
      broken("error message is more than one line", st.message);
    }
    if (st.message.rfind(kPath + ": ", 0) != 0) broken("error message does not start with the file", st.message);
    return 0;
  }
  const std::string resolved = scenario::to_resolved_yaml(s, 100.0);
  scenario::Scenario again;
  const Status st2 = scenario::load_scenario_from_string(resolved, kPath, {}, &again);
  if (!st2.ok()) broken("resolved scenario does not load", st2.message + "\n--- resolved:\n" + resolved);
  if (scenario::to_resolved_yaml(again, 100.0) != resolved) broken("resolved scenario is not a fixed point", resolved);
  return 0;
}
