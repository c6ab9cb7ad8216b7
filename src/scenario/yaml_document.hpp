// Parsing one YAML document with the checks every apfsim input file gets
// (scenario files, --set values, rotors.yaml): UTF-8 text, a single
// document, no duplicate keys, no recursive aliases or alias bombs, at most
// limits::kMaxDepth levels and limits::kMaxNodes nodes. Internal to
// apfsim_scenario.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace apfsim::scenario::detail {

// Parses `text`, throwing ReadError (yaml_section.hpp) with a one-line
// message. `where` prefixes parse errors ("<file>: (file)" or
// "<file>: --set key"), `base` is the key path of the document's root ("" for
// a file), `not_valid` names the problem ("not valid YAML") and `what` the
// document in messages ("a scenario").
// The whole text of a YAML input file, read safely: it must be a regular
// file (not a directory, a device or a FIFO, which would hang or exhaust
// memory), and at most limits::kMaxFileBytes plus one byte is ever read.
// Throws ReadError "<path>: (file): <problem>"; `not_found` is the problem
// when the file does not exist.
std::string read_yaml_file(const std::string& path, const std::string& not_found);
// "larger than 2 MiB, not <what>"
std::string too_large_problem(const std::string& what);

YAML::Node parse_checked(const std::string& text, const std::string& file, const std::string& base,
                         const std::string& where, const std::string& not_valid, const std::string& what = "a scenario");

}  // namespace apfsim::scenario::detail
