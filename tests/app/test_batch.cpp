// apfsim batch / merge / generate: rows, sharding, resume, merge, arguments,
// and the pieces (seed lists, shards, Wilson intervals, quantiles).
#include "app/batch.hpp"
#include "render/image.hpp"
#include "cli_util.hpp"
#include "test_util.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace apfsim;

namespace {

using Result = test::CliResult;
using test::slurp;
using test::tmp_root;
Result run(const std::string& args) { return test::run_cli(args); }

// A short mission (15 m) through a small generated forest, sensor on.
const char* kScenario = R"(name: tiny_forest
seed: 1
time_limit: 40
uav:
  start: [0, 0, 2]
  v_max: [2, 2, 2]
  a_max: [1, 1, 1]
mission:
  waypoints: [[15, 0, 2]]
world:
  random: {kind: forest, count: 4, area: [4, -4, 11, 4], radius: [0.3, 0.5], height: [4, 6]}
apf:
  velocity_gain: 10
)";

std::string scenario_file() {
  const fs::path p = tmp_root() / "tiny_forest.yaml";
  std::ofstream(p) << kScenario;
  return p.string();
}

std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  bool quoted = false;
  for (const char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) {
      cells.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  cells.push_back(cur);
  return cells;
}

// results.csv without the columns that measure the machine (wall time).
std::vector<std::string> rows_without_timing(const fs::path& csv) {
  std::istringstream in(slurp(csv));
  std::string line;
  std::getline(in, line);
  const auto header = split_line(line);
  std::set<size_t> drop;
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "wall_time_s" || header[i] == "real_time_factor" || header[i] == "perception_ms_per_scan" ||
        header[i] == "perception_ms_per_scan_median") {
      drop.insert(i);
    }
  }
  EXPECT_EQ(drop.size(), 4u);
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    const auto cells = split_line(line);
    EXPECT_EQ(cells.size(), header.size()) << line;
    std::string r;
    for (size_t i = 0; i < cells.size(); ++i) {
      if (!drop.count(i)) r += cells[i] + ";";
    }
    rows.push_back(r);
  }
  return rows;
}

const std::string kArgs = " --methods modified,khatib --seeds 1-3 --jobs 2";

// The unsharded batch, run once for the tests below.
const fs::path& whole_batch() {
  static const fs::path dir = [] {
    const fs::path d = tmp_root() / "whole";
    fs::remove_all(d);
    const Result r = run("batch " + scenario_file() + kArgs + " --out " + d.string());
    EXPECT_EQ(r.code, 0) << r.err;
    // Not a terminal: plain progress lines, no control characters.
    EXPECT_EQ(r.err.find('\r'), std::string::npos);
    EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
    EXPECT_NE(r.err.find("batch: 6/6 runs (100%)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("success: modified "), std::string::npos) << r.err;
    return d;
  }();
  return dir;
}

}  // namespace

TEST(BatchPieces, SeedListsShardsAndMethods) {
  std::vector<std::uint64_t> s;
  std::string e;
  ASSERT_TRUE(app::parse_seed_list("1-5", &s, &e));
  EXPECT_EQ(s, (std::vector<std::uint64_t>{1, 2, 3, 4, 5}));
  ASSERT_TRUE(app::parse_seed_list("7,1,10-12", &s, &e));
  EXPECT_EQ(s, (std::vector<std::uint64_t>{7, 1, 10, 11, 12}));
  EXPECT_FALSE(app::parse_seed_list("5-1", &s, &e));
  EXPECT_EQ(e, "--seeds 5-1: range end 1 is before its start 5");
  EXPECT_FALSE(app::parse_seed_list("1-3,2", &s, &e));
  EXPECT_FALSE(app::parse_seed_list("a", &s, &e));
  EXPECT_FALSE(app::parse_seed_list("-3", &s, &e));
  EXPECT_FALSE(app::parse_seed_list("", &s, &e));
  int k = 0, n = 0;
  ASSERT_TRUE(app::parse_shard("3/8", &k, &n, &e));
  EXPECT_EQ(k, 3);
  EXPECT_EQ(n, 8);
  EXPECT_FALSE(app::parse_shard("4/3", &k, &n, &e));
  EXPECT_FALSE(app::parse_shard("0/3", &k, &n, &e));  // 1-based
  EXPECT_FALSE(app::parse_shard("1/0", &k, &n, &e));
  EXPECT_FALSE(app::parse_shard("2", &k, &n, &e));
  std::vector<app::Method> m;
  ASSERT_TRUE(app::parse_method_list("khatib,modified", &m, &e));
  EXPECT_EQ(m, (std::vector<app::Method>{app::Method::kKhatib, app::Method::kModified}));
  EXPECT_FALSE(app::parse_method_list("modified,apf", &m, &e));
  EXPECT_FALSE(app::parse_method_list("modified,modified", &m, &e));
}

TEST(BatchPieces, ShardsPartitionTheJobList) {
  for (size_t seeds = 1; seeds <= 7; ++seeds) {
    std::vector<std::uint64_t> sv;
    for (size_t i = 1; i <= seeds; ++i) sv.push_back(i);
    const auto all = app::batch_jobs({"a.yaml", "b.yaml"}, {"a", "b"}, {app::Method::kModified, app::Method::kKhatib}, sv);
    ASSERT_EQ(all.size(), 4 * seeds);
    for (int n = 1; n <= 9; ++n) {
      std::vector<std::string> joined;
      for (int k = 1; k <= n; ++k) {
        const auto part = app::shard_slice(all, k, n);
        EXPECT_LE(part.size(), all.size() / n + 1);
        EXPECT_GE(part.size(), all.size() / n);
        for (const auto& j : part) joined.push_back(j.run_dir);
      }
      std::vector<std::string> expect;
      for (const auto& j : all) expect.push_back(j.run_dir);
      EXPECT_EQ(joined, expect) << "seeds " << seeds << ", N " << n;
    }
  }
  const auto all = app::batch_jobs({"a.yaml"}, {"a"}, {app::Method::kConventional}, {4});
  EXPECT_EQ(all[0].run_dir, "runs/a/conventional/seed_4");
}

TEST(BatchPieces, WilsonIntervalAndQuantiles) {
  // 8 of 10: the textbook Wilson 95% interval is [0.490, 0.943].
  const app::Interval w = app::wilson_interval(8, 10);
  EXPECT_NEAR(w.lo, 0.4902, 1e-4);
  EXPECT_NEAR(w.hi, 0.9433, 1e-4);
  const app::Interval z = app::wilson_interval(0, 20);
  EXPECT_EQ(z.lo, 0.0);
  EXPECT_NEAR(z.hi, 0.1611, 1e-4);
  const app::Interval f = app::wilson_interval(20, 20);
  EXPECT_NEAR(f.lo, 0.8389, 1e-4);
  EXPECT_EQ(f.hi, 1.0);
  EXPECT_DOUBLE_EQ(app::quantile({3, 1, 2, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(app::quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.9), 9.1);
  EXPECT_TRUE(std::isnan(app::quantile({}, 0.5)));
}

TEST(Batch, BadArgumentsAreOneLineAndExitTwo) {
  const std::string sc = scenario_file();
  const fs::path out = tmp_root() / "never";
  fs::remove_all(out);
  for (const std::string a : {"--seeds 5-1", "--shard 4/3", "--shard 0/3", "--methods modified,fancy", "--jobs 0",
                               "--seeds x", "--log-rate 30", "--log-rate 0", "--log-rate ten"}) {
    const Result r = run("batch " + sc + " " + a + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << a;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << a << ": " << r.err;
    EXPECT_EQ(r.err.rfind("apfsim batch: ", 0), 0u) << r.err;
  }
  EXPECT_EQ(run("batch " + sc).code, 2);  // no --out
  // --log-rate is checked against every scenario before any run starts.
  const Result lr = run("batch " + sc + " --log-rate 30 --out " + out.string());
  EXPECT_NE(lr.err.find("--log-rate 30: " + sc + ": must be the control rate (100 Hz) divided by a whole number"),
            std::string::npos)
      << lr.err;
  EXPECT_EQ(run("batch " + (tmp_root() / "missing.yaml").string() + " --out " + out.string()).code, 2);
  EXPECT_EQ(run("merge " + (tmp_root() / "nothing_here").string() + " --out " + out.string()).code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Batch, LogRateThinsEveryRunLogAndNothingElse) {
  const fs::path d = tmp_root() / "log_rate";
  fs::remove_all(d);
  const Result r = run("batch " + scenario_file() + " --methods modified --seeds 1 --quiet --log-rate 10 --out " +
                       d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path thin = d / "runs/tiny_forest/modified/seed_1";
  const fs::path full = whole_batch() / "runs/tiny_forest/modified/seed_1";
  std::istringstream a(slurp(full / "log.csv")), b(slurp(thin / "log.csv"));
  std::vector<std::string> fa, fb;
  for (std::string l; std::getline(a, l);) fa.push_back(l);
  for (std::string l; std::getline(b, l);) fb.push_back(l);
  ASSERT_GT(fa.size(), 100u);
  // Header, then rows 0, 10, 20, ... of the full log, then its last row.
  std::vector<std::string> expect{fa[0]};
  for (size_t i = 1; i < fa.size(); i += 10) expect.push_back(fa[i]);
  if ((fa.size() - 2) % 10 != 0) expect.push_back(fa.back());
  EXPECT_EQ(fb, expect);
  // Same flight: the results rows agree apart from the timing columns.
  auto row_of = [](const std::string& csv) {
    std::istringstream in(csv);
    std::string l;
    std::getline(in, l);
    std::getline(in, l);
    auto c = split_line(l);
    return std::vector<std::string>(c.begin(), c.begin() + 12);
  };
  EXPECT_EQ(row_of(slurp(d / "results.csv")), row_of(slurp(whole_batch() / "results.csv")));
}

TEST(Batch, SmallBatchGivesTheExpectedRows) {
  const fs::path& d = whole_batch();
  std::istringstream csv(slurp(d / "results.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("scenario,method,seed,status,run_dir,reached_goal,collided,oscillation,time_to_goal_s,", 0), 0u)
      << line;
  std::vector<std::string> ids;
  while (std::getline(csv, line)) {
    const auto c = split_line(line);
    ids.push_back(c[0] + "/" + c[1] + "/" + c[2]);
    EXPECT_TRUE(c[3] == "reached_goal" || c[3] == "collision" || c[3] == "timeout") << line;
    EXPECT_EQ(c[4], "runs/tiny_forest/" + c[1] + "/seed_" + c[2]);
  }
  EXPECT_EQ(ids, (std::vector<std::string>{"tiny_forest/modified/1", "tiny_forest/modified/2", "tiny_forest/modified/3",
                                           "tiny_forest/khatib/1", "tiny_forest/khatib/2", "tiny_forest/khatib/3"}));
  for (const char* m : {"modified", "khatib"}) {
    for (int seed = 1; seed <= 3; ++seed) {
      const fs::path run_dir = d / "runs" / "tiny_forest" / m / ("seed_" + std::to_string(seed));
      EXPECT_TRUE(fs::exists(run_dir / "summary.json")) << run_dir;
      EXPECT_TRUE(fs::exists(run_dir / "log.csv"));
      EXPECT_FALSE(fs::exists(run_dir / "xy.png")) << "images only with --render";
      // The seed drives the world: the resolved scenario holds it and no `random`.
      const std::string resolved = slurp(run_dir / "scenario.resolved.yaml");
      EXPECT_NE(resolved.find("seed: " + std::to_string(seed) + "\n"), std::string::npos);
      EXPECT_EQ(resolved.find("random"), std::string::npos);
    }
  }
  // Different seeds, different worlds.
  EXPECT_NE(slurp(d / "runs/tiny_forest/modified/seed_1/scenario.resolved.yaml"),
            slurp(d / "runs/tiny_forest/modified/seed_2/scenario.resolved.yaml"));
  const std::string md = slurp(d / "report.md");
  EXPECT_NE(md.find("6 runs: 1 scenario x 2 methods, seeds 1-3."), std::string::npos) << md;
  EXPECT_NE(md.find("## tiny_forest"), std::string::npos);
  EXPECT_NE(md.find("| modified | 3 | "), std::string::npos) << md;
  EXPECT_NE(md.find("| khatib | 3 | "), std::string::npos) << md;
  render::Image img;
  ASSERT_TRUE(render::read_png((d / "report.png").string(), &img).ok());
  EXPECT_EQ(img.width, 1600);
}

TEST(Batch, ResumeSkipsFinishedRuns) {
  const fs::path src = whole_batch();
  const fs::path d = tmp_root() / "resume";
  fs::remove_all(d);
  fs::copy(src, d, fs::copy_options::recursive);
  const fs::path redo = d / "runs/tiny_forest/khatib/seed_2";
  fs::remove(redo / "summary.json");  // as if killed before its summary was written
  std::map<std::string, fs::file_time_type> before;
  for (const auto& e : fs::recursive_directory_iterator(d / "runs")) {
    if (e.path().filename() == "log.csv") before[e.path().string()] = fs::last_write_time(e.path());
  }
  ASSERT_EQ(before.size(), 6u);
  const Result r = run("batch " + scenario_file() + kArgs + " --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("6 runs, 5 already complete"), std::string::npos) << r.err;
  for (const auto& [path, t] : before) {
    if (path.find("khatib/seed_2") != std::string::npos) {
      EXPECT_NE(fs::last_write_time(path), t) << "redone: " << path;
    } else {
      EXPECT_EQ(fs::last_write_time(path), t) << "not redone: " << path;
    }
  }
  EXPECT_EQ(rows_without_timing(d / "results.csv"), rows_without_timing(src / "results.csv"));
  // Nothing left: no run at all.
  const auto redone_at = fs::last_write_time(redo / "log.csv");
  const Result again = run("batch " + scenario_file() + kArgs + " --out " + d.string());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("6 runs, 6 already complete"), std::string::npos) << again.err;
  EXPECT_EQ(fs::last_write_time(redo / "log.csv"), redone_at);
  EXPECT_EQ(slurp(d / "report.md"), slurp(src / "report.md"));
}

TEST(Batch, ShardsTogetherEqualTheWholeAndMergeGivesTheSameReport) {
  const fs::path& whole = whole_batch();
  std::vector<std::string> joined;
  std::string dirs;
  for (int k = 1; k <= 3; ++k) {
    const fs::path d = tmp_root() / ("shard" + std::to_string(k));
    fs::remove_all(d);
    const Result r = run("batch " + scenario_file() + kArgs + " --quiet --shard " + std::to_string(k) + "/3 --out " +
                         d.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "") << "--quiet";
    const auto rows = rows_without_timing(d / "results.csv");
    EXPECT_EQ(rows.size(), 2u);  // seed-major: shard k holds seed k, both methods
    for (const auto& row : rows) EXPECT_NE(row.find(";" + std::to_string(k) + ";"), std::string::npos) << row;
    joined.insert(joined.end(), rows.begin(), rows.end());
    dirs += " " + d.string();
  }
  auto whole_rows = rows_without_timing(whole / "results.csv");
  std::sort(joined.begin(), joined.end());
  std::sort(whole_rows.begin(), whole_rows.end());
  EXPECT_EQ(joined, whole_rows) << "the runs are deterministic whatever the shard and thread";

  const fs::path merged = tmp_root() / "merged";
  fs::remove_all(merged);
  const Result m = run("merge" + dirs + " --out " + merged.string());
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(slurp(merged / "report.md"), slurp(whole / "report.md"));
  EXPECT_EQ(rows_without_timing(merged / "results.csv"), rows_without_timing(whole / "results.csv"));
  int summaries = 0;
  for (const auto& e : fs::recursive_directory_iterator(merged / "runs")) summaries += e.path().filename() == "summary.json";
  EXPECT_EQ(summaries, 6);
  // Merging into one of the inputs works too (nothing copied onto itself).
  const Result m2 = run("merge " + (tmp_root() / "shard1").string() + dirs + " --out " + (tmp_root() / "shard1").string());
  ASSERT_EQ(m2.code, 0) << m2.err;
  EXPECT_EQ(slurp(tmp_root() / "shard1" / "report.md"), slurp(whole / "report.md"));
}

TEST(Generate, WritesAnOrdinaryScenarioThatReplaysTheWorld) {
  const fs::path a = tmp_root() / "gen_a.yaml", b = tmp_root() / "gen_b.yaml", c = tmp_root() / "gen_c.yaml";
  Result r = run("generate " + scenario_file() + " --seed 3 --out " + a.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("generated tiny_forest (seed 3): 4 obstacles"), std::string::npos) << r.out;
  const std::string text = slurp(a);
  EXPECT_EQ(text.find("random"), std::string::npos);
  EXPECT_NE(text.find("cylinder:"), std::string::npos);
  // Generating from the generated file gives the same bytes; another seed another world.
  ASSERT_EQ(run("generate " + a.string() + " --out " + b.string()).code, 0);
  EXPECT_EQ(slurp(b), text);
  ASSERT_EQ(run("generate " + scenario_file() + " --seed 4 --out " + c.string()).code, 0);
  EXPECT_NE(slurp(c), text);
  // The batch's run of seed 3 flew exactly this world.
  scenario::Scenario g, s;
  ASSERT_TRUE(scenario::load_scenario(a.string(), {}, &g).ok());
  ASSERT_TRUE(scenario::load_scenario(scenario_file(), {{"seed", "3"}}, &s).ok());
  EXPECT_EQ(scenario::to_resolved_yaml(g, 40.0), scenario::to_resolved_yaml(s, 40.0));
  r = run("generate " + scenario_file() + " --seed x --out " + a.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(run("generate " + scenario_file()).code, 2);
}

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
}  // namespace

// The README's Slurm section is exactly the script tools/slurm_test.sh submits.
TEST(SlurmDocs, ReadmeShowsTheScriptTheSlurmTestSubmits) {
  const std::string readme = slurp(apfsim::test::source_path("README.md"));
  const std::string script = slurp(apfsim::test::source_path("tools/slurm_batch.sh"));
  ASSERT_FALSE(script.empty());
  const std::string begin = "<!-- tools/slurm_batch.sh: begin -->\n```sh\n", end = "```\n<!-- tools/slurm_batch.sh: end -->";
  const size_t a = readme.find(begin), b = readme.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(readme.substr(a + begin.size(), b - a - begin.size()), script);
  EXPECT_NE(slurp(apfsim::test::source_path("tools/slurm_test.sh")).find("tools/slurm_batch.sh\")"), std::string::npos);
}
