#include "app/commands.hpp"

#include "app/commands_internal.hpp"
#include "app/batch.hpp"
#include "core/simd.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace apfsim::app {

namespace {

std::atomic<bool> g_interrupt{false};

extern "C" void on_signal(int) { g_interrupt.store(true); }

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

constexpr int kMaxThreads = 4096;

}  // namespace

const std::atomic<bool>* interrupt_flag() { return &g_interrupt; }

int run_apfsim(const std::vector<std::string>& args, const std::string& version) {
  CommandLine cli(version, "apfsim " + version +
                               " - UAV path planning with potential-field obstacle avoidance, simulated in the loop");
  add_plan_verb(cli);
  add_run_verb(cli);
  add_compare_verb(cli);
  add_scan_verb(cli);
  add_render_verb(cli);
  add_view_verb(cli);
  add_generate_verb(cli);
  add_batch_verb(cli);
  add_reproduce_verb(cli);
  add_schema_verb(cli);
  add_methods_verb(cli);
  add_merge_verb(cli);
  cli.before_command(install_signal_handlers);
  // The vector level's override (core/simd.hpp), checked before any work.
  if (const char* simd = std::getenv("APFSIM_SIMD"); simd != nullptr) {
    SimdLevel level = SimdLevel::kBaseline;
    if (!simd_from_name(simd, &level)) {
      std::fprintf(stderr, "apfsim: APFSIM_SIMD: '%s' is not a vector level (baseline, avx2 or avx512)\n", simd);
      return 2;
    }
  }
  return cli.run(args);
}

// ---------------------------------------------------------------- shared options

void add_set_option(Verb& v, std::vector<scenario::Override>* out) {
  v.repeatable({"set", "KEY=VALUE", "", "override a scenario key, e.g. apf.k_rr=0"}, [out](const std::string& text) {
    scenario::Override o;
    std::string err;
    if (!scenario::parse_override(text, &o, &err)) throw UsageError("apfsim: " + err);
    out->push_back(o);
  });
}

void add_image_size_option(Verb& v, RenderOptions* r) {
  v.option({"image-size", "WxH", "1600x1200", "size of the PNG images"}, DefaultIs::kParsed,
           [r](const std::string& text) {
             int w = 0, h = 0;
             char x = 0, extra = 0;
             if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 64 ||
                 h < 64 || w > 8192 || h > 8192) {
               throw UsageError(
                   fmt::format("apfsim: --image-size {}: expected WxH with 64 <= W, H <= 8192 (e.g. 1600x1200)", text));
             }
             r->width = w;
             r->height = h;
           });
}

namespace {

void parse_camera(const std::string& text, RenderOptions* r) {
  if (text == "auto") return;
  double v[6];
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &extra) !=
      6) {
    throw UsageError(fmt::format("apfsim: --camera {}: expected EX,EY,EZ,TX,TY,TZ (six numbers, m)", text));
  }
  for (double d : v) {
    if (!std::isfinite(d)) throw UsageError(fmt::format("apfsim: --camera {}: numbers must be finite", text));
  }
  const Vec3 eye(v[0], v[1], v[2]), target(v[3], v[4], v[5]);
  if ((eye - target).norm() < 1e-6) {
    throw UsageError(fmt::format("apfsim: --camera {}: eye and target coincide", text));
  }
  r->camera_eye_W_m = eye;
  r->camera_target_W_m = target;
}

}  // namespace

void add_camera_option(Verb& v, RenderOptions* r) {
  v.option({"camera", "EX,EY,EZ,TX,TY,TZ", "auto", "scene.png camera eye and target, m"}, DefaultIs::kParsed,
           [r](const std::string& text) { parse_camera(text, r); });
}

void add_jobs_option(Verb& v, int* jobs) {
  v.option({"jobs", "J", "all cores", "runs in parallel (threads)"}, DefaultIs::kDescribed,
           [&v, jobs](const std::string& text) {
             int j = 0;
             const char* end = text.data() + text.size();
             const auto [stop, ec] = std::from_chars(text.data(), end, j);
             if (text.empty() || ec != std::errc() || stop != end || j < 1 || j > kMaxThreads) {
               throw v.error(fmt::format("--jobs {}: expected a whole number from 1 to {}", text, kMaxThreads));
             }
             *jobs = j;
           });
}

void add_seeds_option(Verb& v, const std::string& help, std::vector<std::uint64_t>* seeds) {
  v.option({"seeds", "LIST", "1-10", help}, DefaultIs::kParsed, [&v, seeds](const std::string& text) {
    std::string err;
    if (!parse_seed_list(text, seeds, &err)) throw v.error(err);
  });
}

void add_log_rate_option(Verb& v, LogRateUse use, std::optional<LogRate>* out) {
  const OptionDoc doc{"log-rate", "HZ", "the control rate",
                      "log.csv rows per second: the control rate divided by a whole number (e.g. 10)"};
  v.option(doc, DefaultIs::kDescribed, [&v, use, out](const std::string& text) {
    double hz = 0.0;
    const bool number = parse_number(text, &hz);
    if (use == LogRateUse::kPositiveRate && !(number && std::isfinite(hz) && hz > 0)) {
      throw v.error("--log-rate " + text + ": expected a positive number of Hz");
    }
    if (!number) throw v.error("--log-rate " + text + ": expected a number of Hz");
    *out = LogRate{text, hz};
  });
}

bool log_stride(const Verb& v, const std::optional<LogRate>& rate, const scenario::Scenario& s, int* stride) {
  *stride = 1;
  if (!rate) return true;
  std::string err;
  *stride = log_stride_for(rate->hz, s.sim.control_rate_hz, &err);
  if (*stride == 0 || !err.empty()) {
    std::cerr << v.message("--log-rate " + rate->text + ": " + err) << "\n";
    return false;
  }
  return true;
}

// ---------------------------------------------------------------- helpers

bool parse_number(const std::string& text, double* out) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) return false;
  *out = v;
  return true;
}

bool parse_finite(const std::string& text, double* out) {
  double v = 0.0;
  if (!parse_number(text, &v) || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

int bad_input(const std::string& msg) {
  std::cerr << msg << "\n";
  return 2;
}

bool load(const std::string& path, const std::vector<scenario::Override>& overrides, scenario::Scenario* s) {
  if (Status st = scenario::load_scenario(path, overrides, s); !st.ok()) {
    std::cerr << st.message << "\n";
    return false;
  }
  return true;
}

}  // namespace apfsim::app
