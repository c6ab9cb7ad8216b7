// The batch verbs: batch, reproduce and merge.
#include "app/commands_internal.hpp"

#include "app/batch.hpp"
#include "app/reproduce.hpp"
#include "planning/apf/supervisor.hpp"

#include <memory>

namespace apfsim::app {

namespace {

// As many scenario files or batch directories as the command line holds.
constexpr int kMaxListArguments = 100000;

struct BatchArgs {
  BatchOptions o;
  RenderOptions images;  // --image-size
  std::optional<LogRate> log_rate;
};

int cmd_batch(const BatchArgs& a) {
  BatchOptions o = a.o;
  o.image_width = a.images.width;
  o.image_height = a.images.height;
  if (a.log_rate) o.log_rate_hz = a.log_rate->hz;
  o.interrupt = interrupt_flag();
  return run_batch(o);
}

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool quiet = false;
};

}  // namespace

void add_batch_verb(CommandLine& cli) {
  auto a = std::make_shared<BatchArgs>();
  Verb& v = cli.add_verb(
      "batch", "SCENARIO... --out DIR [--methods M,...] [--seeds A-B] [--jobs J] [--shard K/N] [--render] [--quiet]",
      "run scenarios x methods x seeds in parallel into DIR/runs/, write DIR/results.csv, report.md, report.png");
  BatchOptions& o = a->o;
  v.arguments("SCENARIO", "scenario files (YAML)", 1, kMaxListArguments, &o.scenarios);
  v.option(
      {"out", "DIR", "", "batch directory (required); rerunning skips runs already complete"}, DefaultIs::kDescribed,
      [a](const std::string& text) { a->o.out_dir = text; }, Presence::kRequired);
  v.option({"methods", "M,...", "modified,conventional,khatib", "comma-separated methods"}, DefaultIs::kParsed,
           [&v, a](const std::string& text) {
             std::string err;
             if (!parse_method_list(text, &a->o.methods, &err)) throw v.error(err);
           });
  add_seeds_option(v, "seeds, e.g. 1-200 or 1,5,10-20; each overrides the scenario's seed", &o.seeds);
  add_jobs_option(v, &o.jobs);
  v.option({"shard", "K/N", "1/1", "run only the K-th of N contiguous slices of the job list (K from 1 to N)"},
           DefaultIs::kParsed, [&v, a](const std::string& text) {
             std::string err;
             if (!parse_shard(text, &a->o.shard_k, &a->o.shard_n, &err)) throw v.error(err);
           });
  add_set_option(v, &o.overrides);
  v.flag("render", "also write each run's PNG images (off by default)", &o.render);
  add_image_size_option(v, &a->images);
  add_log_rate_option(v, LogRateUse::kPositiveRate, &a->log_rate);
  v.flag("quiet", "no progress line on stderr", &o.quiet);
  v.on_run([a] { return cmd_batch(*a); });
}

void add_reproduce_verb(CommandLine& cli) {
  auto o = std::make_shared<ReproduceOptions>();
  o->scenario_dir = default_scenario_dir();
  Verb& v = cli.add_verb("reproduce", "--out DIR [--seeds LIST] [--command C] [--jobs J]",
                         "check the paper's claims: S1-S5 x modified, conventional x seeds (sensor noise on); write "
                         "DIR/reproduction.md and DIR/reproduction.json");
  v.option(
      {"out", "DIR", "", "output directory (required): the batch's runs/ and reports, plus the reproduction files"},
      DefaultIs::kDescribed, [o](const std::string& text) { o->out_dir = text; }, Presence::kRequired);
  add_seeds_option(v, "seeds, e.g. 1-10; a claim is reproduced when it holds in at least 90% of them", &o->seeds);
  v.option({"command", "C", "the scenarios' apf.command", "velocity | velocity_correction | goal_point | correction"},
           DefaultIs::kDescribed, [&v, o](const std::string& text) {
             planning::ApfCommand c;
             if (!planning::parse_apf_command(text, &c)) {
               throw v.error("--command " + text + ": expected velocity, velocity_correction, goal_point or correction");
             }
             o->command = text;
           });
  add_jobs_option(v, &o->jobs);
  v.option({"noise", "M", "0.01", "sensor.noise_std for every run, m"}, DefaultIs::kParsed,
           [&v, o](const std::string& text) {
             if (!parse_finite(text, &o->noise_std_m) || o->noise_std_m < 0) {
               throw v.error("--noise " + text + ": expected a number of metres >= 0");
             }
           });
  v.option({"scenarios", "DIR", "the source tree's scenarios/", "folder holding s1_wall.yaml ... s5_experiment.yaml"},
           DefaultIs::kDescribed, [o](const std::string& text) { o->scenario_dir = text; });
  add_set_option(v, &o->overrides);
  v.flag("quiet", "no progress line on stderr", &o->quiet);
  v.on_run([o] {
    ReproduceOptions r = *o;
    r.interrupt = interrupt_flag();
    return run_reproduce(r);
  });
}

void add_merge_verb(CommandLine& cli) {
  auto a = std::make_shared<MergeArgs>();
  Verb& v = cli.add_verb("merge", "DIR... --out DIR",
                         "join batch directories (e.g. shards) into one: runs/, results.csv, report.md, report.png");
  v.arguments("DIR", "batch directories", 1, kMaxListArguments, &a->dirs);
  v.option(
      {"out", "DIR", "", "merged batch directory (required; may be one of the inputs)"}, DefaultIs::kDescribed,
      [a](const std::string& text) { a->out = text; }, Presence::kRequired);
  v.flag("quiet", "no summary line on stderr", &a->quiet);
  v.on_run([a] { return merge_batches(a->dirs, a->out, a->quiet); });
}

}  // namespace apfsim::app
