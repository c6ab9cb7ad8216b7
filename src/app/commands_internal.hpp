// The verbs' pieces shared by commands*.cpp: one registration function per
// verb (its arguments, their help and parsing, and its command), the
// options several verbs take, and the helpers their commands use.
#pragma once

#include "app/cli.hpp"
#include "app/report.hpp"
#include "scenario/scenario.hpp"

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apfsim::app {

// Set by SIGINT/SIGTERM (handlers installed before any verb's command):
// a flight or batch then ends cleanly.
const std::atomic<bool>* interrupt_flag();

void add_plan_verb(CommandLine& cli);
void add_run_verb(CommandLine& cli);
void add_compare_verb(CommandLine& cli);
void add_scan_verb(CommandLine& cli);
void add_render_verb(CommandLine& cli);
void add_generate_verb(CommandLine& cli);
void add_batch_verb(CommandLine& cli);
void add_reproduce_verb(CommandLine& cli);
void add_schema_verb(CommandLine& cli);
void add_methods_verb(CommandLine& cli);
void add_merge_verb(CommandLine& cli);
void add_view_verb(CommandLine& cli);

// ---- options several verbs take

// --set KEY=VALUE, repeatable.
void add_set_option(Verb& v, std::vector<scenario::Override>* out);
// --image-size WxH into r->width, r->height.
void add_image_size_option(Verb& v, RenderOptions* r);
// --camera EX,EY,EZ,TX,TY,TZ (or auto) into r's camera.
void add_camera_option(Verb& v, RenderOptions* r);
// --jobs J: threads, a whole number from 1 to 4096.
void add_jobs_option(Verb& v, int* jobs);
// --seeds LIST (e.g. 1-10, 1,5,10-20), default 1-10.
void add_seeds_option(Verb& v, const std::string& help, std::vector<std::uint64_t>* seeds);

// --log-rate HZ. Its number is parsed one way for every verb (the whole
// text as strtod reads it); run and compare then need the control rate
// over a whole number (checked once the scenario is loaded: log_stride),
// batch a positive finite rate (it checks each scenario itself).
struct LogRate {
  std::string text;  // as given
  double hz = 0.0;
};
enum class LogRateUse { kStride, kPositiveRate };
void add_log_rate_option(Verb& v, LogRateUse use, std::optional<LogRate>* out);
// The log.csv stride for s (1 without --log-rate); false after printing
// the one-line error.
bool log_stride(const Verb& v, const std::optional<LogRate>& rate, const scenario::Scenario& s, int* stride);

// ---- helpers

// The whole of `text` as a number (strtod: inf and nan are numbers).
bool parse_number(const std::string& text, double* out);
// The same, finite.
bool parse_finite(const std::string& text, double* out);

// Prints msg (one line); returns 2.
int bad_input(const std::string& msg);
// Loads the scenario with the overrides; prints the error.
bool load(const std::string& path, const std::vector<scenario::Override>& overrides, scenario::Scenario* s);

}  // namespace apfsim::app
