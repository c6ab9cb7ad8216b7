// apfsim: the command line. Verbs: plan, run, compare, scan, render.
// Exit codes: 0 the command completed (whatever happened in the flight),
// 2 bad input (one line on stderr naming the file, key and problem),
// 1 an internal failure (e.g. an output file could not be written).
#include "app/cli.hpp"
#include "app/commands.hpp"

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#ifndef APFSIM_VERSION
#define APFSIM_VERSION "0.0.0"
#endif

namespace {

void print_main_help() {
  std::cout << "apfsim " APFSIM_VERSION
               " - UAV path planning with potential-field obstacle avoidance, simulated in the loop\n\n"
               "usage: apfsim VERB [ARGS] [OPTIONS]\n\n"
               "verbs:\n";
  for (const auto& v : apfsim::app::verbs()) {
    std::string left = "  " + v.name;
    left.resize(12, ' ');
    std::cout << left << v.summary << "\n";
  }
  std::cout << "\n  apfsim VERB --help   lists the verb's options with their defaults\n"
               "  apfsim --version     prints the version\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_main_help();
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "apfsim " APFSIM_VERSION "\n";
    return 0;
  }
  const std::string verb = args[0];
  for (const auto& v : apfsim::app::verbs()) {
    if (v.name != verb) continue;
    apfsim::app::ParsedArgs parsed;
    std::string error;
    if (!apfsim::app::parse_args(v, std::vector<std::string>(args.begin() + 1, args.end()), &parsed, &error)) {
      std::cerr << error << "\n";
      return 2;
    }
    if (parsed.help) {
      std::cout << apfsim::app::verb_help(v);
      return 0;
    }
    return apfsim::app::run_verb(v, parsed);
  }
  std::cerr << "apfsim: unknown verb '" << verb << "' (see apfsim --help)\n";
  return 2;
}
