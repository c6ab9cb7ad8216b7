#include "app/cli.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>

namespace apfsim::app {

namespace {

// `usage: ...` first for a verb (after the one-line description for the
// main help), then CLI11's lists of arguments, options and verbs.
class HelpFormatter : public CLI::Formatter {
 public:
  HelpFormatter(std::string usage, bool description_first, std::size_t column)
      : usage_(std::move(usage)), description_first_(description_first) {
    label("Positionals", "arguments");
    column_width(column);
  }

  std::string make_usage(const CLI::App*, std::string) const override {
    return "usage: " + usage_.substr(0, usage_.find_last_not_of(' ') + 1) + "\n";
  }

  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    std::string out = description_first_ ? make_description(app) + "\n" + make_usage(app, name)
                                         : make_usage(app, name) + "\n" + make_description(app);
    out += make_positionals(app) + make_groups(app, mode) + make_subcommands(app, mode);
    while (out.size() > 1 && out.compare(out.size() - 2, 2, "\n\n") == 0) out.pop_back();
    const std::string footer = make_footer(app);
    return footer.empty() ? out : out + "\n" + footer;
  }

 private:
  std::string usage_;
  bool description_first_;
};

// An option without a value: CLI11 reads it as a flag and calls `on`
// each time it is given (--NAME=VALUE too: `on` refuses that).
CLI::Option* add_no_value(CLI::App* app, const std::string& names, const std::string& help,
                          std::function<void()> on) {
  CLI::Option* o = app->add_option(
      names,
      [on = std::move(on)](const CLI::results_t&) {
        on();
        return true;
      },
      help);
  o->expected(0);
  o->trigger_on_parse();
  return o;
}

std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

}  // namespace

// ---------------------------------------------------------------- Verb

namespace {

// Room for every positional argument a command line can hold.
constexpr int kMaxArguments = 1 << 20;

}  // namespace

Verb::Verb(CLI::App* sub, std::string usage, VerbDispatch* dispatch)
    : sub_(sub), usage_(std::move(usage)), dispatch_(dispatch) {
  sub_->formatter(std::make_shared<HelpFormatter>("apfsim " + name() + " " + usage_, false, 30));
  sub_->footer("");
  sub_->group("verbs");
  add_no_value(sub_, "-h,--help", "show this help", [this] {
    const std::string& arg = dispatch_->last_read();
    if (arg == "-h" || arg == "--help") throw CLI::CallForHelp();
    if (arg.rfind("--", 0) == 0) throw error(fmt::format("unknown option --help (see apfsim {} --help)", name()));
    throw error(fmt::format("unexpected argument '{}' {}", arg, usage_message()));  // -hX: one argument
  });
}

std::string Verb::message(const std::string& text) const { return fmt::format("apfsim {}: {}", name(), text); }

UsageError Verb::error(const std::string& text) const { return UsageError(message(text)); }

std::string Verb::usage_message() const { return fmt::format("(usage: apfsim {} {})", name(), usage_); }

void Verb::arguments(const std::string& name, const std::string& help, int min, int max,
                     std::vector<std::string>* out) {
  min_args_ = min;
  args_ = sub_->add_option(
      name,
      [out](const CLI::results_t& r) {
        *out = r;
        return true;
      },
      help);
  // Room for `max`, each taken as given (no [a,b] lists: not
  // allow_extra_args). Fewer than `min` is checked before the command runs.
  args_->expected(max)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)->option_text("...");
}

void Verb::argument(const std::string& name, const std::string& help, std::string* out) {
  min_args_ = 1;
  args_ = sub_->add_option(
      name,
      [out](const CLI::results_t& r) {
        *out = r.front();
        return true;
      },
      help);
  args_->expected(1);
}

Verb::Registered* Verb::add(const OptionDoc& doc, Presence presence, bool repeatable, const Parse& parse) {
  options_.push_back(std::make_unique<Registered>());
  Registered* r = options_.back().get();
  r->name = doc.name;
  r->value_name = doc.value_name;
  r->presence = presence;
  r->repeatable = repeatable;
  std::string help = doc.help;
  if (!doc.default_text.empty()) help += " (default: " + doc.default_text + ")";
  if (repeatable) help += " [repeatable]";
  CLI::Option* o = sub_->add_option_function<std::string>(
      "--" + doc.name,
      [this, r, parse](const std::string& text) {
        refuse_empty_inline_value(*r, text);
        note_read();
        if (++r->given > 1 && !r->repeatable) throw error(fmt::format("option --{} given twice", r->name));
        parse(text);
      },
      help);
  o->option_text(doc.value_name);
  o->trigger_on_parse();  // parsed as read, each occurrence on its own
  return r;
}

void Verb::refuse_empty_inline_value(const Registered& r, const std::string& text) const {
  const std::size_t at = dispatch_->last_read_index();
  const std::vector<std::string>& args = *dispatch_->args;
  const std::string empty_inline = "--" + r.name + "=";
  // `--NAME= VALUE`: CLI11 reads an empty inline value as none and takes
  // the next argument as the value; an empty value is no value.
  if (args[at] != empty_inline + text && at > 0 && args[at - 1] == empty_inline) {
    throw error(fmt::format("option --{} needs a value {}", r.name, r.value_name));
  }
}

void Verb::note_read() { read_last_arg_ = dispatch_->unread->empty(); }

Verb& Verb::option(const OptionDoc& doc, DefaultIs def, const Parse& parse, Presence presence) {
  add(doc, presence, false, parse);
  if (def == DefaultIs::kParsed) parse(doc.default_text);
  return *this;
}

Verb& Verb::repeatable(const OptionDoc& doc, const Parse& parse) {
  add(doc, Presence::kOptional, true, parse);
  return *this;
}

Verb& Verb::flag(const std::string& name, const std::string& help, bool* out) {
  add_no_value(sub_, "--" + name, help, [this, name, out] {
    if (dispatch_->last_read() != "--" + name) throw error(fmt::format("option --{} takes no value", name));
    note_read();
    *out = true;
  });
  return *this;
}

void Verb::on_run(std::function<int()> run) {
  // Every positional argument beyond the verb's own lands here. With room
  // left, CLI11 keeps a bare -- with the verb (check_arguments reports it)
  // instead of ending the verb's arguments there.
  sub_->add_option("UNEXPECTED",
                   [this](const CLI::results_t& r) {
                     unexpected_ = r;
                     return true;
                   })
      ->expected(kMaxArguments)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->group("");  // not in the help
  sub_->callback([this, run = std::move(run)] {
    check_arguments();
    if (dispatch_->before_command) dispatch_->before_command();
    dispatch_->exit_code = run();
  });
}

void Verb::check_arguments() const {
  const int given = args_ == nullptr ? 0 : static_cast<int>(args_->count());
  if (given < min_args_) throw error("missing argument " + usage_message());
  // Left over now can only be a bare -- (CLI11's end of options, which it
  // does not count as left over); then the arguments beyond the verb's.
  std::vector<std::string> left = sub_->remaining();
  left.insert(left.end(), unexpected_.begin(), unexpected_.end());
  if (!left.empty()) throw error(fmt::format("unexpected argument '{}' {}", left.front(), usage_message()));
  // A bare ++ is CLI11's end of a subcommand's arguments (2.1.2 cannot turn
  // that off); ending the command line, nothing reports it but this.
  if (dispatch_->args->back() == "++" && !read_last_arg_) {
    throw error(fmt::format("unexpected argument '++' {}", usage_message()));
  }
  for (const auto& r : options_) {
    if (r->presence == Presence::kRequired && r->given == 0) {
      throw error(fmt::format("--{} {} is required", r->name, r->value_name));
    }
  }
}

namespace {

bool is_long_option(const std::string& arg) { return arg.size() > 2 && arg.compare(0, 2, "--") == 0; }

}  // namespace

bool Verb::has_unknown_option(const std::vector<std::string>& leftovers) const {
  return std::any_of(leftovers.begin(), leftovers.end(), is_long_option);
}

std::string Verb::extras_message(const std::vector<std::string>& leftovers) const {
  // Unknown options first, wherever they stand (the old parser read them
  // before counting arguments).
  for (const std::string& a : leftovers) {
    if (is_long_option(a)) {
      return message(fmt::format("unknown option {} (see apfsim {} --help)", a.substr(0, a.find('=')), name()));
    }
  }
  const std::string first = leftovers.empty() ? std::string() : leftovers.front();
  return message(fmt::format("unexpected argument '{}' {}", first, usage_message()));
}

std::string Verb::missing_value_message(const std::string& last_arg) const {
  // A value goes missing only at the end of the command line: the option
  // is the last argument (`--NAME`, or `--NAME=` with nothing after).
  const std::string option = last_arg.substr(0, last_arg.find('='));
  for (const auto& r : options_) {
    if (option == "--" + r->name) return message(fmt::format("option {} needs a value {}", option, r->value_name));
  }
  return message(fmt::format("option {} needs a value", option));
}

// ---------------------------------------------------------------- CommandLine

CommandLine::CommandLine(const std::string& version, const std::string& description) : app_(description, "apfsim") {
  // Nothing beyond apfsim's own rules: no extra arguments, no case or
  // underscore folding, no /opt, no config file or environment, nothing
  // handed from a verb to the main command. (Verbs inherit these.)
  app_.allow_extras(false);
  app_.ignore_case(false);
  app_.ignore_underscore(false);
  app_.allow_windows_style_options(false);
  app_.fallthrough(false);
  app_.set_help_flag();  // replaced by ours, which stops reading where it stands
  app_.require_subcommand(1);
  app_.formatter(std::make_shared<HelpFormatter>("apfsim VERB [ARGS] [OPTIONS]", true, 14));
  app_.option_defaults()->group("options");
  app_.footer("  apfsim VERB --help   lists the verb's options with their defaults");
  add_no_value(&app_, "-h,--help", "show this help", [] { throw CLI::CallForHelp(); });
  add_no_value(&app_, "--version", "print the version",
               [version] { throw CLI::CallForVersion("apfsim " + version, 0); });
  // `apfsim help ...`: the main help (not listed).
  CLI::App* help = app_.add_subcommand("help", "");
  help->group("");
  help->prefix_command();
  help->callback([this] {
    std::cout << main_help();
    dispatch_.exit_code = 0;
  });
}

std::string CommandLine::main_help() const {
  // Not app_.help(): that is the help of the verb parsed (`help` itself).
  return app_.get_formatter()->make_help(&app_, "", CLI::AppFormatMode::Normal);
}

Verb& CommandLine::add_verb(const std::string& name, const std::string& usage, const std::string& summary) {
  verbs_.push_back(std::make_unique<Verb>(app_.add_subcommand(name, summary), usage, &dispatch_));
  return *verbs_.back();
}

int CommandLine::run(const std::vector<std::string>& args) {
  if (args.empty()) {
    std::cout << main_help();
    return 2;
  }
  std::vector<std::string> unread(args.rbegin(), args.rend());  // CLI11 reads from the back
  dispatch_.args = &args;
  dispatch_.unread = &unread;
  int code = 0;
  try {
    app_.parse(unread);
    code = dispatch_.exit_code;
  } catch (const CLI::ParseError& e) {
    code = finish(e, args);
  }
  dispatch_.args = dispatch_.unread = nullptr;
  return code;
}

const Verb* CommandLine::parsed_verb(const std::vector<std::string>& args) const {
  const std::vector<CLI::App*> subs = app_.get_subcommands();
  if (subs.empty() || subs.front()->get_name() != args.front()) return nullptr;
  for (const auto& v : verbs_) {
    if (&v->app() == subs.front()) return v.get();
  }
  return nullptr;
}

int CommandLine::finish(const CLI::ParseError& e, const std::vector<std::string>& args) const {
  const Verb* verb = parsed_verb(args);
  // The first argument is the verb or a main option (--help, --version);
  // anything else is an unknown verb, whatever came after it.
  const bool main_option = verb == nullptr && app_.get_option_no_throw(args.front()) != nullptr;
  if (verb != nullptr || main_option) {
    if (dynamic_cast<const CLI::CallForHelp*>(&e) != nullptr) {
      // An unknown option read before --help is the error it always was.
      if (verb != nullptr && verb->has_unknown_option(verb->app().remaining())) {
        std::cerr << verb->extras_message(verb->app().remaining()) << "\n";
        return 2;
      }
      std::cout << (verb != nullptr ? verb->app().help() : main_help());
      return 0;
    }
    if (dynamic_cast<const CLI::CallForVersion*>(&e) != nullptr) {
      std::cout << e.what() << "\n";
      return 0;
    }
  }
  if (verb == nullptr) {
    std::cerr << fmt::format("apfsim: unknown verb '{}' (see apfsim --help)", args.front()) << "\n";
    return 2;
  }
  std::cerr << error_message(e, *verb, args) << "\n";
  return 2;
}

std::string CommandLine::error_message(const CLI::ParseError& e, const Verb& verb,
                                       const std::vector<std::string>& args) const {
  if (dynamic_cast<const UsageError*>(&e) != nullptr) return e.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
    std::vector<std::string> left = verb.app().remaining();
    // What the verb handed back at a bare ++ (CLI11's end of a verb's
    // arguments): the arguments after it. The ++ is the unexpected one.
    const std::vector<std::string> after = app_.remaining();
    if (left.empty() && !after.empty() && args.size() > after.size()) {
      left.push_back(args[args.size() - after.size() - 1]);
    }
    return verb.extras_message(left);
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr) return verb.missing_value_message(args.back());
  return verb.error(one_line(e.what())).what();
}

}  // namespace apfsim::app
