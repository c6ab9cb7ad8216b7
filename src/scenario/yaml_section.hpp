// Reading one YAML mapping of a scenario file with the loader's checks:
// types, finite numbers, ranges, required keys, and no keys beyond those
// read ("unknown key (did you mean ...)"). Shared by the scenario loader
// and the world.random parser; internal to apfsim_scenario.
//
// Errors are thrown as ReadError with the one-line message
// "<file>: <key.path>: <problem>"; the public functions of the library
// catch it and return a Status.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace apfsim::scenario::detail {

struct ReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A number in a message: whole numbers exactly, others to 12 digits.
std::string fmt(double v);
// A value from the file as shown in a message: control characters escaped
// (messages are one line), long values cut at a UTF-8 boundary.
std::string shown(const std::string& s, size_t max_bytes = 80);
// ", got a list" / ", got a mapping" / ", got nothing" / ", got 'x'".
std::string got(const YAML::Node& n);

class Section {
 public:
  // `expected` completes "expected ..." when the node is not a mapping.
  Section(const std::string& file, const std::string& path, const YAML::Node& node,
          const std::string& expected = "a mapping");

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  // The key path of child k, as shown in messages.
  std::string key(const std::string& k) const;

  // Present and not null. Marks k as known.
  bool has(const std::string& k);
  // The child node as it is (may be undefined). Marks k as known.
  YAML::Node raw(const std::string& k);
  Section section(const std::string& k, bool required = false);

  std::string str(const std::string& k, const std::string& def, bool required = false);
  // One of options, def when absent.
  std::string choice(const std::string& k, const std::string& def, const std::vector<std::string>& options);
  // One of options, required.
  std::string choice(const std::string& k, const std::vector<std::string>& options);
  bool boolean(const std::string& k, bool def);
  double number(const std::string& k, double def, double lo, double hi, bool lo_open = false, bool required = false);
  std::int64_t integer(const std::string& k, std::int64_t def, std::int64_t lo, std::int64_t hi,
                       bool required = false);
  Vec3 vec3(const std::string& k, const Vec3& def, double lo, double hi, bool lo_open = false,
            bool required = false);
  // A per-axis value: one number for all three axes, or [x, y, z].
  Vec3 axes(const std::string& k, const Vec3& def, double lo, double hi, bool lo_open = false);
  // Exactly n numbers in [lo, hi] (or (lo, hi]); `what` describes the list
  // in messages, e.g. "[xmin, ymin, xmax, ymax]". Required.
  std::vector<double> list(const std::string& k, size_t n, const std::string& what, double lo, double hi,
                           bool lo_open = false);
  // [min, max] with lo < min <= max <= hi; *mn, *mx unchanged when absent.
  void range(const std::string& k, double* mn, double* mx, double lo, double hi);

  double check_number(const std::string& where, const YAML::Node& n, double lo, double hi, bool lo_open) const;
  Vec3 check_vec3(const std::string& where, const YAML::Node& n, double lo, double hi, bool lo_open) const;

  // Every key present must have been read.
  void finish() const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  std::string file_;
  std::string path_;
  YAML::Node node_;
  std::set<std::string> known_;
};

// The message as printed: one line (newlines shown as \n, other control
// characters as spaces), at most about 4000 bytes.
Status one_line_error(const std::string& message);

// Runs `load` and turns whatever it throws into one line naming `path`: a
// ReadError's own message, or "<path>: (file): <what happened>". What every
// loader (scenario files, rotors.yaml) returns.
template <class F>
Status guarded(const std::string& path, F&& load) {
  try {
    load();
  } catch (const ReadError& e) {
    return one_line_error(e.what());
  } catch (const YAML::Exception& e) {
    return one_line_error(path + ": (file): " + e.msg);
  } catch (const std::bad_alloc&) {
    return one_line_error(path + ": (file): out of memory while loading");
  } catch (const std::exception& e) {
    return one_line_error(path + ": (file): " + e.what());
  } catch (...) {
    return one_line_error(path + ": (file): unexpected error while loading");
  }
  return Status::Ok();
}

}  // namespace apfsim::scenario::detail
