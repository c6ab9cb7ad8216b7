#include "app/summary_json.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <variant>

namespace apfsim::app {

namespace {

using Member = std::variant<std::string RunSummary::*, double RunSummary::*, std::optional<double> RunSummary::*,
                            int RunSummary::*, bool RunSummary::*, std::uint64_t RunSummary::*, Method RunSummary::*,
                            RunStatus RunSummary::*>;

struct Field {
  const char* key;
  Member member;
  bool required = false;
};

// summary.json, in file order.
const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
      {"scenario", &RunSummary::scenario, true},
      {"method", &RunSummary::method, true},
      {"seed", &RunSummary::seed, true},
      {"status", &RunSummary::status, true},
      {"reached_goal", &RunSummary::reached_goal},
      {"collided", &RunSummary::collided},
      {"oscillation", &RunSummary::oscillation},
      {"time_to_goal_s", &RunSummary::time_to_goal_s},
      {"planned_duration_s", &RunSummary::planned_duration_s},
      {"sim_time_s", &RunSummary::sim_time_s},
      {"path_length_m", &RunSummary::path_length_m},
      {"planned_length_m", &RunSummary::planned_length_m},
      {"min_clearance_m", &RunSummary::min_clearance_m},
      {"max_deviation_m", &RunSummary::max_deviation_m},
      {"final_distance_m", &RunSummary::final_distance_m},
      {"apf_active_s", &RunSummary::apf_active_s},
      {"apf_activations", &RunSummary::apf_activations},
      {"returned_to_trajectory", &RunSummary::returned_to_trajectory},
      {"wall_time_s", &RunSummary::wall_time_s},
      {"real_time_factor", &RunSummary::real_time_factor},
      {"message", &RunSummary::message},
      {"time_limit_s", &RunSummary::time_limit_s},
      {"collision_obstacle", &RunSummary::collision_obstacle},
      {"scans", &RunSummary::scans},
      {"perception_ms_per_scan", &RunSummary::perception_ms_per_scan},
      {"perception_ms_per_scan_median", &RunSummary::perception_ms_per_scan_median},
      {"approach_reversals", &RunSummary::approach_reversals},
      {"replans", &RunSummary::replans},
  };
  return f;
}

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

bool parse_run_status(const std::string& s, RunStatus* out) {
  for (RunStatus r : {RunStatus::kReachedGoal, RunStatus::kCollision, RunStatus::kTimeout, RunStatus::kDiverged,
                      RunStatus::kInterrupted}) {
    if (s == run_status_name(r)) {
      *out = r;
      return true;
    }
  }
  return false;
}

// Reads one field's value v into s; false if v has the wrong type.
bool read_field(const Field& f, const Json& v, RunSummary* s) {
  return std::visit(
      Overloaded{
          [&](std::string RunSummary::*m) { return v.is_string() && (s->*m = v.get<std::string>(), true); },
          [&](double RunSummary::*m) {
            if (v.is_null()) return s->*m = std::numeric_limits<double>::quiet_NaN(), true;
            return v.is_number() && (s->*m = v.get<double>(), true);
          },
          [&](std::optional<double> RunSummary::*m) {
            if (v.is_null()) return s->*m = std::nullopt, true;
            return v.is_number() && (s->*m = v.get<double>(), true);
          },
          [&](int RunSummary::*m) { return v.is_number_integer() && (s->*m = v.get<int>(), true); },
          [&](bool RunSummary::*m) { return v.is_boolean() && (s->*m = v.get<bool>(), true); },
          [&](std::uint64_t RunSummary::*m) {
            return v.is_number_unsigned() && (s->*m = v.get<std::uint64_t>(), true);
          },
          [&](Method RunSummary::*m) { return v.is_string() && parse_method(v.get<std::string>(), &(s->*m)); },
          [&](RunStatus RunSummary::*m) {
            return v.is_string() && parse_run_status(v.get<std::string>(), &(s->*m));
          },
      },
      f.member);
}

}  // namespace

Json summary_to_json(const RunSummary& s) {
  Json j = Json::object();
  for (const Field& f : fields()) {
    j[f.key] = std::visit(Overloaded{
                              [&](std::string RunSummary::*m) { return Json(s.*m); },
                              [&](double RunSummary::*m) { return json_number(s.*m); },
                              [&](std::optional<double> RunSummary::*m) { return json_number(s.*m); },
                              [&](int RunSummary::*m) { return Json(s.*m); },
                              [&](bool RunSummary::*m) { return Json(s.*m); },
                              [&](std::uint64_t RunSummary::*m) { return Json(s.*m); },
                              [&](Method RunSummary::*m) { return Json(method_name(s.*m)); },
                              [&](RunStatus RunSummary::*m) { return Json(run_status_name(s.*m)); },
                          },
                          f.member);
  }
  return j;
}

std::string summary_json(const RunSummary& s) { return dump_json(summary_to_json(s)); }

bool summary_from_json(const Json& j, RunSummary* out, std::string* error) {
  if (!j.is_object()) {
    *error = "expected a JSON object";
    return false;
  }
  RunSummary s;
  for (const Field& f : fields()) {
    const auto it = j.find(f.key);
    if (it == j.end()) {
      if (f.required) {
        *error = "no scenario, method, seed or status";
        return false;
      }
      continue;
    }
    if (!read_field(f, *it, &s)) {
      *error = std::string(f.key) + ": unexpected value " + it->dump();
      return false;
    }
  }
  if (s.scenario.empty()) {
    *error = "no scenario, method, seed or status";
    return false;
  }
  *out = s;
  return true;
}

const std::vector<std::string>& summary_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const Field& f : fields()) k.emplace_back(f.key);
    return k;
  }();
  return keys;
}

std::optional<double> summary_number(const RunSummary& s, const std::string& key) {
  for (const Field& f : fields()) {
    if (key != f.key) continue;
    const std::optional<double> v = std::visit(
        Overloaded{
            [&](double RunSummary::*m) { return std::optional<double>(s.*m); },
            [&](std::optional<double> RunSummary::*m) { return s.*m; },
            [&](int RunSummary::*m) { return std::optional<double>(s.*m); },
            [&](bool RunSummary::*m) { return std::optional<double>(s.*m ? 1.0 : 0.0); },
            [&](std::uint64_t RunSummary::*m) { return std::optional<double>(static_cast<double>(s.*m)); },
            [&](auto) { return std::optional<double>(); },
        },
        f.member);
    if (v && !std::isfinite(*v)) return std::nullopt;
    return v;
  }
  return std::nullopt;
}

}  // namespace apfsim::app
