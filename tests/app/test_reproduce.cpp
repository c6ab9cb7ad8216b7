// `apfsim reproduce`: the claim checks on synthetic rows (each claim's
// holds-in count and the 90% rule), and the verb end to end over 2 seeds
// with a 3 s time limit (the JSON's shape, not the paper's figures).
#include "app/reproduce.hpp"
#include "app/summary_json.hpp"
#include "cli_util.hpp"

#include <gtest/gtest.h>

using namespace apfsim;
using namespace apfsim::test;

namespace {

// A row as read from a summary.json holding `fields` (as JSON text values)
// besides the identity keys.
app::BatchRow row(const std::string& scenario, const std::string& method, const std::string& status,
                  const std::map<std::string, std::string>& fields) {
  app::Json j{{"scenario", scenario}, {"method", method}, {"seed", 1u}, {"status", status},
              {"reached_goal", status == "reached_goal"}};
  for (const auto& [k, v] : fields) j[k] = app::Json::parse(v);
  app::BatchRow r;
  std::string err;
  EXPECT_TRUE(app::summary_from_json(j, &r.summary, &err)) << err;
  return r;
}

const app::ClaimResult& find(const std::vector<app::ClaimResult>& v, const std::string& id) {
  for (const auto& r : v) {
    if (r.claim->id == id) return r;
  }
  static app::ClaimResult none;
  ADD_FAILURE() << "no claim " << id;
  return none;
}

}  // namespace

TEST(Reproduce, GivenTenRunsWhenNineHoldThenReproducedAndWhenEightHoldThenNot) {
  EXPECT_EQ(app::runs_needed(10), 9);
  EXPECT_EQ(app::runs_needed(2), 2);
  EXPECT_EQ(app::runs_needed(1), 1);
  std::vector<app::BatchRow> rows;
  for (int i = 0; i < 10; ++i) {
    // Stand-off: 9 runs at 4.5 m, one at 3 m.
    rows.push_back(row("s1_wall", "modified", "reached_goal",
                       {{"collided", "false"}, {"returned_to_trajectory", "false"},
                        {"min_clearance_m", i == 0 ? "3" : "4.5"}, {"time_to_goal_s", std::to_string(30 + i)}}));
    // Stall: 8 runs oscillate.
    rows.push_back(row("s1_wall", "conventional", "timeout",
                       {{"oscillation", i < 8 ? "true" : "false"}, {"final_distance_m", "20"}}));
  }
  rows.push_back(row("s2_small_obstacles", "conventional", "reached_goal", {}));  // not a claim's run
  const auto results = app::evaluate_claims(rows);
  ASSERT_EQ(results.size(), app::paper_claims().size());
  const auto& standoff = find(results, "s1_modified_standoff");
  EXPECT_EQ(standoff.runs, 10);
  EXPECT_EQ(standoff.holds_in, 9);
  EXPECT_TRUE(standoff.holds);
  EXPECT_DOUBLE_EQ(*standoff.median, 4.5);
  EXPECT_DOUBLE_EQ(*standoff.min, 3.0);
  const auto& stall = find(results, "s1_conventional_stalls");
  EXPECT_EQ(stall.holds_in, 8);
  EXPECT_FALSE(stall.holds);
  const auto& avoid = find(results, "s1_modified_avoids");
  EXPECT_EQ(avoid.holds_in, 10);
  EXPECT_DOUBLE_EQ(*avoid.median, 34.5);
  const auto& s4 = find(results, "s4_avoids");
  EXPECT_EQ(s4.runs, 0);
  EXPECT_FALSE(s4.holds);  // no runs: not reproduced
}

TEST(Reproduce, GivenTwoSeedsWhenRunThenWritesTheClaimsJsonAndTable) {
  const std::string dir = fresh_dir("reproduce");
  const CliResult r =
      run_cli("reproduce --out " + dir + " --seeds 1,2 --jobs 2 --quiet --command correction --set time_limit=3");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string json = slurp(std::filesystem::path(dir) / "reproduction.json");
  EXPECT_NE(json.find("\"command\": \"correction\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"seeds\": [\n    1,\n    2\n  ]"), std::string::npos) << json;
  for (const auto& c : app::paper_claims()) {
    EXPECT_NE(json.find("\"id\": \"" + c.id + "\""), std::string::npos) << c.id;
  }
  for (const char* key : {"\"statement\"", "\"scenario\"", "\"method\"", "\"runs\": 2", "\"holds_in\"",
                          "\"holds\": false", "\"measured\"", "\"median\"", "\"min\"", "\"max\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  // 3 s is too short to reach any goal: no reach claim can hold.
  EXPECT_EQ(json.find("\"holds\": true"), std::string::npos) << json;
  const std::string md = slurp(std::filesystem::path(dir) / "reproduction.md");
  EXPECT_NE(md.find("| `s1_modified_standoff` |"), std::string::npos) << md;
  EXPECT_NE(r.out.find("claims reproduced"), std::string::npos);
  // 5 scenarios x 2 methods x 2 seeds, as a batch.
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / "runs/s5_experiment/conventional/seed_2/summary.json"));
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / "report.md"));
}

TEST(Reproduce, GivenBadCommandThenOneLineAndExitTwo) {
  const CliResult r = run_cli("reproduce --out " + fresh_dir("reproduce_bad") + " --command speed");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "apfsim reproduce: --command speed: expected velocity, velocity_correction, goal_point or correction\n");
}
