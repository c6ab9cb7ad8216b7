// The verbs of the apfsim command line.
#pragma once

#include "app/cli.hpp"

#include <vector>

namespace apfsim::app {

const std::vector<VerbSpec>& verbs();

// Runs a parsed verb; returns the process exit code.
int run_verb(const VerbSpec& spec, const ParsedArgs& args);

}  // namespace apfsim::app
