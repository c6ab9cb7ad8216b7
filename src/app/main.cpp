// apfsim: the command line. Verbs: plan, run, compare, scan, render,
// generate, batch, reproduce, schema, merge (see `apfsim --help`).
// Exit codes: 0 the command completed (whatever happened in the flight),
// 2 bad input (one line on stderr naming the file, key and problem),
// 1 an internal failure (e.g. an output file could not be written).
#include "app/commands.hpp"

#include <string>
#include <vector>

#ifndef APFSIM_VERSION
#define APFSIM_VERSION "0.0.0"
#endif

int main(int argc, char** argv) {
  return apfsim::app::run_apfsim(std::vector<std::string>(argv + 1, argv + argc), APFSIM_VERSION);
}
