// A small command-line parser: one verb, positional arguments and --options,
// each documented with its default so `--help` lists everything.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace apfsim::app {

struct OptionSpec {
  std::string name;        // without the leading dashes
  std::string value_name;  // "" for a flag
  std::string default_value;
  std::string help;
  bool repeatable = false;
};

struct VerbSpec {
  std::string name;
  std::string usage;       // e.g. "SCENARIO [--out DIR]"
  std::string summary;
  int min_positional = 0;
  int max_positional = 0;
  std::vector<OptionSpec> options;
};

struct ParsedArgs {
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> values;  // option -> values given
  bool help = false;

  bool has(const std::string& name) const { return values.count(name) > 0; }
  // Last value given, or the spec default.
  std::string get(const VerbSpec& spec, const std::string& name) const;
  const std::vector<std::string>& all(const std::string& name) const;
};

// False with `error` set (one line) on a bad argument list.
bool parse_args(const VerbSpec& spec, const std::vector<std::string>& args, ParsedArgs* out, std::string* error);

std::string verb_help(const VerbSpec& spec);

}  // namespace apfsim::app
