// The names of methods, run statuses and fault injections at the file and
// command-line boundary (app/flight.hpp).
#include "app/flight.hpp"

#include <cmath>
#include <cstdlib>

namespace apfsim::app {

const Method Method::kModified{"modified"};
const Method Method::kConventional{"conventional"};
const Method Method::kKhatib{"khatib"};

bool parse_method(const std::string& s, Method* out) {
  if (planning::find_method(s) == nullptr) return false;
  *out = Method(s);
  return true;
}

bool parse_fault(const std::string& text, FaultInjection* out, std::string* err) {
  const size_t at = text.find('@');
  const std::string kind = text.substr(0, at);
  FaultInjection f;
  if (kind == "state") f.kind = FaultInjection::Kind::kVehicleState;
  else if (kind == "reference") f.kind = FaultInjection::Kind::kReference;
  else if (kind == "attitude") f.kind = FaultInjection::Kind::kAttitude;
  else {
    *err = "'" + text + "': the kind must be state, reference or attitude (KIND@SECONDS)";
    return false;
  }
  if (at == std::string::npos) {
    *err = "'" + text + "': missing @SECONDS (KIND@SECONDS, e.g. state@2.5)";
    return false;
  }
  const std::string num = text.substr(at + 1);
  char* end = nullptr;
  const double t = num.empty() ? std::nan("") : std::strtod(num.c_str(), &end);
  if (num.empty() || end != num.c_str() + num.size() || !std::isfinite(t) || t < 0.0) {
    *err = "'" + text + "': the time must be a finite number of seconds >= 0";
    return false;
  }
  f.at_s = t;
  *out = f;
  return true;
}

const char* run_status_name(RunStatus s) {
  switch (s) {
    case RunStatus::kReachedGoal: return "reached_goal";
    case RunStatus::kCollision: return "collision";
    case RunStatus::kTimeout: return "timeout";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kInterrupted: return "interrupted";
  }
  return "?";
}

std::string method_name(const Method& m) { return m.name(); }

std::string method_names_or() {
  const std::vector<planning::MethodInfo> all = planning::registered_methods();
  std::string out;
  for (size_t i = 0; i < all.size(); ++i) {
    if (i > 0) out += i + 1 == all.size() ? " or " : ", ";
    out += all[i].name;
  }
  return out;
}

std::string method_names_bar() {
  std::string out;
  for (const planning::MethodInfo& m : planning::registered_methods()) out += (out.empty() ? "" : " | ") + m.name;
  return out;
}

}  // namespace apfsim::app
