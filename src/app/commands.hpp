// The apfsim command line: its verbs (plan, run, compare, scan, render, view,
// generate, batch, reproduce, schema, merge), parsed with CLI11.
#pragma once

#include <string>
#include <vector>

namespace apfsim::app {

// Parses args (argv without the program name) and runs the verb; returns
// the process exit code (0 done, 2 bad input with one line on stderr, 1 an
// internal failure; `apfsim` alone prints the main help and returns 2).
int run_apfsim(const std::vector<std::string>& args, const std::string& version);

}  // namespace apfsim::app
