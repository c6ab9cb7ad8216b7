#include "scenario/rotors.hpp"

#include "scenario/scenario.hpp"  // limits
#include "scenario/yaml_document.hpp"
#include "scenario/yaml_section.hpp"

#include <filesystem>
#include <sstream>
#include <vector>

namespace apfsim::scenario {

namespace {

using detail::fmt;
using detail::ReadError;
using detail::Section;
using detail::guarded;

// One number or [x, y, z] key of rotors.yaml.
struct RotorKey {
  const char* key;
  const char* unit;
  double lo, hi;
  bool lo_open;
  bool required;
  const char* meaning;
  double RotorConstants::*number = nullptr;  // or
  Vec3 RotorConstants::*vec3 = nullptr;
};

const std::vector<RotorKey>& rotor_keys() {
  static const std::vector<RotorKey> k = {
      {"thrust_max_N", "N", 0.0, 1e4, true, true, "maximum thrust of one rotor", &RotorConstants::thrust_max_N},
      {"time_constant_s", "s", 0.0, 10.0, true, true, "first-order motor lag (thrust command -> thrust)",
       &RotorConstants::time_constant_s},
      {"drag_torque_coeff_m", "N m / N", 0.0, 1.0, true, true, "yaw reaction torque of a rotor per N of its thrust",
       &RotorConstants::drag_torque_coeff_m},
      {"linear_drag_Nspm", "N s/m", 0.0, 1e3, false, false, "per world axis: F_drag = -c .* v", nullptr,
       &RotorConstants::linear_drag_Nspm},
  };
  return k;
}

void read_text(const std::string& text, const std::string& path, RotorConstants* out) {
  if (text.size() > limits::kMaxFileBytes) {
    throw ReadError(path + ": (file): " + detail::too_large_problem("a rotor constants file"));
  }
  const YAML::Node root =
      detail::parse_checked(text, path, "", path + ": (file)", "not valid YAML", "a rotor constants file");
  if (!root || root.IsNull()) throw ReadError(path + ": (file): empty, expected a mapping of rotor constants");
  Section top(path, "", root, "a mapping of rotor constants");
  RotorConstants rc;
  rc.source = path;
  for (const RotorKey& k : rotor_keys()) {
    if (k.number) rc.*k.number = top.number(k.key, rc.*k.number, k.lo, k.hi, k.lo_open, k.required);
    if (k.vec3) rc.*k.vec3 = top.vec3(k.key, rc.*k.vec3, k.lo, k.hi, k.lo_open, k.required);
  }
  const YAML::Node rotors = top.raw("rotors");
  if (!rotors || !rotors.IsMap() || rotors.size() < 3) {
    top.fail("rotors", "expected a mapping of at least 3 rotor link names to ccw|cw" + detail::got(rotors));
  }
  Section spins = top.section("rotors", true);
  for (const auto& kv : rotors) {
    if (!kv.first.IsScalar()) spins.fail(spins.path(), "keys must be plain strings (rotor link names)");
    const std::string link = kv.first.Scalar();
    rc.spin_dir.emplace_back(link, spins.choice(link, {"ccw", "cw"}) == "ccw" ? 1 : -1);
  }
  spins.finish();
  top.finish();
  *out = std::move(rc);
}

}  // namespace

std::string rotors_path_for(const std::string& urdf_path) {
  return (std::filesystem::path(urdf_path).parent_path() / "rotors.yaml").string();
}

Status load_rotor_constants(const std::string& path, RotorConstants* out) {
  return guarded(path, [&] {
    read_text(detail::read_yaml_file(path, "rotor constants file not found beside the URDF"), path, out);
  });
}

Status load_rotor_constants_from_string(const std::string& text, const std::string& path, RotorConstants* out) {
  return guarded(path, [&] { read_text(text, path, out); });
}

std::string rotor_schema_markdown() {
  static const RotorConstants defaults{};
  std::ostringstream o;
  o << "| key | type | unit | default | range | meaning |\n";
  o << "|---|---|---|---|---|---|\n";
  for (const RotorKey& k : rotor_keys()) {
    std::string def = "(required)";
    if (!k.required && k.vec3) {
      const Vec3& v = defaults.*k.vec3;
      def = "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]";
    }
    o << "| `" << k.key << "` | " << (k.vec3 ? "[x, y, z]" : "number") << " | " << k.unit << " | " << def << " | "
      << (k.lo_open ? "(" : "[") << fmt(k.lo) << ", " << fmt(k.hi) << "] | " << k.meaning << " |\n";
  }
  o << "| `rotors` | mapping: link name -> ccw \\| cw | | (required) | at least 3 | the rotor links of the URDF and "
       "their spin seen from above (ccw: reaction torque about -z) |\n";
  return o.str();
}

}  // namespace apfsim::scenario
