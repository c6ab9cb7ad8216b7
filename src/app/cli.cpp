#include "app/cli.hpp"

#include <sstream>

namespace apfsim::app {

std::string ParsedArgs::get(const VerbSpec& spec, const std::string& name) const {
  auto it = values.find(name);
  if (it != values.end() && !it->second.empty()) return it->second.back();
  for (const auto& o : spec.options) {
    if (o.name == name) return o.default_value;
  }
  return "";
}

const std::vector<std::string>& ParsedArgs::all(const std::string& name) const {
  static const std::vector<std::string> empty;
  auto it = values.find(name);
  return it == values.end() ? empty : it->second;
}

bool parse_args(const VerbSpec& spec, const std::vector<std::string>& args, ParsedArgs* out, std::string* error) {
  *out = ParsedArgs{};
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      out->help = true;
      return true;
    }
    if (a.rfind("--", 0) == 0 && a.size() > 2) {
      std::string name = a.substr(2);
      std::string value;
      bool inline_value = false;
      if (auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        inline_value = true;
      }
      const OptionSpec* opt = nullptr;
      for (const auto& o : spec.options) {
        if (o.name == name) opt = &o;
      }
      if (!opt) {
        *error = "apfsim " + spec.name + ": unknown option --" + name + " (see apfsim " + spec.name + " --help)";
        return false;
      }
      if (opt->value_name.empty()) {
        if (inline_value) {
          *error = "apfsim " + spec.name + ": option --" + name + " takes no value";
          return false;
        }
        out->values[name].push_back("true");
        continue;
      }
      if (!inline_value) {
        if (i + 1 >= args.size()) {
          *error = "apfsim " + spec.name + ": option --" + name + " needs a value " + opt->value_name;
          return false;
        }
        value = args[++i];
      }
      if (!opt->repeatable && out->values.count(name)) {
        *error = "apfsim " + spec.name + ": option --" + name + " given twice";
        return false;
      }
      out->values[name].push_back(value);
      continue;
    }
    out->positional.push_back(a);
  }
  const int n = static_cast<int>(out->positional.size());
  if (n < spec.min_positional) {
    *error = "apfsim " + spec.name + ": missing argument (usage: apfsim " + spec.name + " " + spec.usage + ")";
    return false;
  }
  if (n > spec.max_positional) {
    *error = "apfsim " + spec.name + ": unexpected argument '" + out->positional[spec.max_positional] +
             "' (usage: apfsim " + spec.name + " " + spec.usage + ")";
    return false;
  }
  return true;
}

std::string verb_help(const VerbSpec& spec) {
  std::ostringstream os;
  os << "usage: apfsim " << spec.name << " " << spec.usage << "\n\n" << spec.summary << "\n";
  if (!spec.options.empty()) {
    os << "\noptions:\n";
    for (const auto& o : spec.options) {
      std::string left = "  --" + o.name + (o.value_name.empty() ? "" : " " + o.value_name);
      if (left.size() < 28) left += std::string(28 - left.size(), ' ');
      else left += "  ";
      os << left << o.help;
      if (!o.default_value.empty()) os << " (default: " << o.default_value << ")";
      if (o.repeatable) os << " [repeatable]";
      os << "\n";
    }
  }
  os << "  --help                    show this help\n";
  return os.str();
}

}  // namespace apfsim::app
