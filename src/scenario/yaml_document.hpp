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
YAML::Node parse_checked(const std::string& text, const std::string& file, const std::string& base,
                         const std::string& where, const std::string& not_valid, const std::string& what = "a scenario");

}  // namespace apfsim::scenario::detail
