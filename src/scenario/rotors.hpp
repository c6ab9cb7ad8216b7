// rotors.yaml, the rotor constants file beside a vehicle's URDF: read with
// the same checks as scenario files (scenario/yaml_document.hpp,
// yaml_section.hpp) from one key table, which `apfsim schema` also prints.
#pragma once

#include "core/types.hpp"

#include <string>

namespace apfsim::scenario {

// <dir of urdf_path>/rotors.yaml
std::string rotors_path_for(const std::string& urdf_path);

// Reads and validates a rotor constants file. On error the one-line message
// is "<path>: <key>: <problem>".
Status load_rotor_constants(const std::string& path, RotorConstants* out);
// Same, from text already read (`path` names it in messages; the fuzz target).
Status load_rotor_constants_from_string(const std::string& text, const std::string& path, RotorConstants* out);

// The rotors.yaml keys as a Markdown table (key, type, unit, default, range, meaning).
std::string rotor_schema_markdown();

}  // namespace apfsim::scenario
