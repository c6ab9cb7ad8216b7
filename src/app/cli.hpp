// The apfsim command line on CLI11: one CLI::App, a subcommand per verb.
// A Verb registers its arguments with their help, default and parsing in
// one place, and keeps apfsim's rules: every bad argument is ONE line on
// stderr and exit 2, in the texts apfsim's own parser had: `apfsim VERB:
// unknown option --foo (see apfsim VERB --help)`, `... option --out needs
// a value DIR`, `... option --out given twice`, `... missing argument
// (usage: ...)`, `... unexpected argument 'x' (usage: ...)`.
//
// Values are parsed as CLI11 reads them (trigger_on_parse), in
// command-line order; --help stops reading where it stands. A value is the
// next argument whatever it looks like (--yaw -1.5, --set k=-5). CLI11's
// own syntax that apfsim never had is refused: no prefixes, case or
// underscore folding, /opt, config files or environment; a bare -- or ++
// is an unexpected argument, --NAME= an option without its value.
//
// What a verb's options parse into must live as long as the CommandLine:
// each verb keeps its arguments in a shared_ptr that its on_run holds.
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace apfsim::app {

// A bad argument: the whole one-line message; exit code 2.
class UsageError : public CLI::ParseError {
 public:
  explicit UsageError(std::string message) : CLI::ParseError("UsageError", std::move(message), 2) {}
};

// An option as `apfsim VERB --help` lists it.
struct OptionDoc {
  std::string name;          // without the leading dashes
  std::string value_name;    // e.g. "WxH"
  std::string default_text;  // shown as "(default: ...)"; "" for none
  std::string help;
};

// kParsed: the default text is a value, given to the option's parser when
// the verb is built (so --help shows exactly the default that is used).
// kDescribed: the default (if any) is described in words, e.g. "all
// cores"; the verb's own initial value stands for it.
enum class DefaultIs { kParsed, kDescribed };

enum class Presence { kOptional, kRequired };

// What the verbs share while the command line is parsed.
struct VerbDispatch {
  int exit_code = 0;
  std::function<void()> before_command;
  // The command line, and what CLI11 has not read of it yet (reversed: it
  // reads from the back).
  const std::vector<std::string>* args = nullptr;
  const std::vector<std::string>* unread = nullptr;
  // The argument CLI11 read last, as given.
  const std::string& last_read() const { return (*args)[last_read_index()]; }
  std::size_t last_read_index() const { return args->size() - unread->size() - 1; }
};

class Verb {
 public:
  // Parses one value given on the command line; throws UsageError.
  using Parse = std::function<void(const std::string& text)>;

  // usage: the text after `apfsim VERB` in the usage line.
  Verb(CLI::App* sub, std::string usage, VerbDispatch* dispatch);
  Verb(const Verb&) = delete;
  Verb& operator=(const Verb&) = delete;

  const std::string& name() const { return sub_->get_name(); }
  const CLI::App& app() const { return *sub_; }
  // "apfsim VERB: " + text, and that as a UsageError.
  std::string message(const std::string& text) const;
  UsageError error(const std::string& text) const;

  // The positional arguments: from `min` to `max` of them.
  void arguments(const std::string& name, const std::string& help, int min, int max,
                 std::vector<std::string>* out);
  // Exactly one positional argument.
  void argument(const std::string& name, const std::string& help, std::string* out);

  // --NAME VALUE or --NAME=VALUE, at most once.
  Verb& option(const OptionDoc& doc, DefaultIs def, const Parse& parse, Presence presence = Presence::kOptional);
  // --NAME VALUE, any number of times, each value parsed in turn.
  Verb& repeatable(const OptionDoc& doc, const Parse& parse);
  // --NAME without a value (given twice is fine); *out becomes true.
  Verb& flag(const std::string& name, const std::string& help, bool* out);

  // The verb's command, run after a clean parse; returns the exit code.
  // Registered last: the verb's arguments are complete.
  void on_run(std::function<int()> run);

  // The one-line messages for what CLI11 reports itself: leftovers are the
  // arguments CLI11 could not place (unknown options, extra arguments).
  bool has_unknown_option(const std::vector<std::string>& leftovers) const;
  std::string extras_message(const std::vector<std::string>& leftovers) const;
  std::string missing_value_message(const std::string& last_arg) const;

 private:
  struct Registered {
    std::string name, value_name;
    Presence presence = Presence::kOptional;
    bool repeatable = false;
    int given = 0;
  };
  Registered* add(const OptionDoc& doc, Presence presence, bool repeatable, const Parse& parse);
  void refuse_empty_inline_value(const Registered& r, const std::string& text) const;
  void note_read();  // after reading an option: was it the command line's last argument?
  void check_arguments() const;
  std::string usage_message() const;

  CLI::App* sub_;
  std::string usage_;
  VerbDispatch* dispatch_;
  int min_args_ = 0;
  CLI::Option* args_ = nullptr;        // the positional arguments, once registered
  std::vector<std::string> unexpected_;  // positional arguments beyond them
  bool read_last_arg_ = false;         // an option took the command line's last argument
  std::vector<std::unique_ptr<Registered>> options_;
};

// The whole command line: the verbs, the main help, --version.
class CommandLine {
 public:
  // description: the first line of the main help.
  CommandLine(const std::string& version, const std::string& description);

  Verb& add_verb(const std::string& name, const std::string& usage, const std::string& summary);
  // Called before any verb's command runs.
  void before_command(std::function<void()> f) { dispatch_.before_command = std::move(f); }

  // Parses args (argv without the program name) and runs the verb; returns
  // the process exit code.
  int run(const std::vector<std::string>& args);

 private:
  // The exit code for a parse that ended in an exception (--help and
  // --version included), after printing what it calls for.
  int finish(const CLI::ParseError& e, const std::vector<std::string>& args) const;
  std::string error_message(const CLI::ParseError& e, const Verb& verb, const std::vector<std::string>& args) const;
  std::string main_help() const;
  // The verb args[0] names, if the parse got that far.
  const Verb* parsed_verb(const std::vector<std::string>& args) const;

  CLI::App app_;
  std::vector<std::unique_ptr<Verb>> verbs_;
  VerbDispatch dispatch_;
};

}  // namespace apfsim::app
