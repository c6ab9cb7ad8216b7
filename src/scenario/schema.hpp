// The scenario schema: every key of a scenario file declared once, with its
// type, unit, range and meaning; its default is the value the Scenario
// struct holds when default-constructed (scenario.hpp), so defaults are
// written in one place. The loader reads and validates the plain keys from
// this table, to_resolved_yaml writes them from it, and `apfsim schema`
// prints it as the Markdown reference that README.md carries.
//
// Keys whose value is a structure (uav.urdf with its path resolution,
// mission.waypoints, world.obstacles, world.random, name) are listed here
// for the reference (kind kCustom) and read and written by their own code.
#pragma once

#include "scenario/scenario.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace apfsim::scenario {

// A kAxes value that is one number for all three axes.
inline bool axes_equal(const Vec3& v) { return v.x() == v.y() && v.y() == v.z(); }

struct KeySpec {
  // kAxes: a per-axis member (Vec3) written as one number for all three axes
  // or as [x, y, z]; written back as one number when the three are equal.
  enum class Kind { kNumber, kInteger, kBool, kString, kChoice, kVec3, kAxes, kOptionalNumber, kCustom };
  using Value = std::variant<double, std::int64_t, bool, std::string, Vec3, std::optional<double>>;

  std::string section;  // "apf"; "" at the top level
  std::string key;      // "k_rt"
  std::string alias;    // an older name still read (never written); "" for none
  Kind kind = Kind::kNumber;
  std::string unit;     // "m", "m/s", "" for none
  double lo = 0.0, hi = 0.0;  // numbers, integers and each element of a vec3
  bool lo_open = false;       // (lo, hi] instead of [lo, hi]
  bool required = false;
  std::vector<std::string> choices;  // kChoice
  std::string meaning;               // one line
  std::string type_doc;              // kCustom: the type as documented
  std::string default_doc;           // overrides the printed default ("" = from the struct)

  std::function<Value(const Scenario&)> get;       // not for kCustom
  std::function<void(Scenario&, const Value&)> set;  // not for kCustom
  // The value written to scenario.resolved.yaml when it is not get() (e.g.
  // an optional key whose default follows another key).
  std::function<Value(const Scenario&)> resolved;

  std::string path() const { return section.empty() ? key : section + "." + key; }
};

// Every key, in file order (the order of scenario.resolved.yaml).
const std::vector<KeySpec>& scenario_keys();

// The keys of one section (by pointer, in order).
std::vector<const KeySpec*> section_keys(const std::string& section);

// The reference as a Markdown table: key, type, unit, default, range, meaning.
std::string schema_markdown();

// What `apfsim schema` prints (and README.md carries): the scenario table,
// then the rotors.yaml table (scenario/rotors.hpp) under its own heading.
std::string schema_reference_markdown();

}  // namespace apfsim::scenario
