// The app's JSON documents on nlohmann-json: number formatting against literal
// texts, and typed round trips (value -> text -> value) of summary.json,
// compare.json, clusters.json and reproduction.json, over seeded sweeps.
#include "app/batch.hpp"
#include "app/output_json.hpp"
#include "app/reproduce.hpp"
#include "app/summary_json.hpp"

#include <array>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace apfsim;
using app::Json;

namespace {

std::string dumped(double v) { return app::json_scalar_text(app::json_number(v)); }

// A value with at most 10 significant digits (what the files hold).
double ten_digits(double v) { return std::strtod(dumped(v).c_str(), nullptr); }

app::RunSummary random_summary(std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> i(-5, 5000);
  auto num = [&] { return ten_digits(u(g) * std::pow(10.0, 4.0 * u(g))); };
  app::RunSummary s;
  s.scenario = "s" + std::to_string(i(g)) + " \"quoted\", with\ttab";
  s.method = std::array<app::Method, 3>{app::Method::kModified, app::Method::kConventional, app::Method::kKhatib}[std::abs(i(g)) % 3];
  s.seed = static_cast<std::uint64_t>(g() >> 11);  // up to 2^53
  s.status = static_cast<app::RunStatus>(std::abs(i(g)) % 5);
  s.message = i(g) % 2 ? "" : "line one\nline two";
  s.reached_goal = i(g) % 2;
  s.collided = i(g) % 2;
  s.oscillation = i(g) % 2;
  if (i(g) % 3) s.time_to_goal_s = num();
  s.planned_duration_s = num();
  s.sim_time_s = num();
  s.path_length_m = num();
  s.planned_length_m = num();
  if (i(g) % 3) s.min_clearance_m = num();
  s.max_deviation_m = num();
  s.final_distance_m = num();
  s.apf_active_s = num();
  s.apf_activations = i(g);
  s.returned_to_trajectory = i(g) % 2;
  s.wall_time_s = num();
  s.real_time_factor = num();
  s.collision_obstacle = i(g);
  s.time_limit_s = num();
  s.scans = i(g);
  s.perception_ms_per_scan = num();
  s.approach_reversals = num();
  s.replans = i(g);
  s.perception_ms_per_scan_median = num();
  return s;
}

}  // namespace

TEST(JsonNumber, GivenDoublesThenTenSignificantDigitsAndWholeNumbersWithoutPoint) {
  EXPECT_EQ(dumped(5.0), "5");
  EXPECT_EQ(dumped(-0.0), "-0");
  EXPECT_EQ(dumped(22.0), "22");
  EXPECT_EQ(dumped(0.1), "0.1");
  EXPECT_EQ(dumped(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(dumped(40.897662441234), "40.89766244");
  EXPECT_EQ(dumped(0.00181043148), "0.00181043148");
  EXPECT_EQ(dumped(1.5e-7), "1.5e-07");
  EXPECT_EQ(dumped(std::nan("")), "null");
  EXPECT_EQ(dumped(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(app::json_number(std::optional<double>()).dump(), "null");
  // nlohmann's own dump would write 64466.622840000004 here (Grisu2 is not
  // always shortest): the reason json_io formats numbers itself.
  EXPECT_EQ(dumped(64466.62284), "64466.62284");
  EXPECT_EQ(app::dump_json(app::json_vec3(Vec3(1, -2.5, 1.0 / 3.0))), "[1, -2.5, 0.3333333333]\n");
}

TEST(JsonText, GivenNestedDocumentThenTwoSpaceIndentAndRealArraysOnOneLine) {
  const Json j{{"a", 1},
               {"s", "x\"y\n"},
               {"e", Json::object()},
               {"l", Json::array()},
               {"v", Json::array({1.5, 2.0, 3.0})},
               {"n", Json::array({1, 2})},
               {"o", Json::array({Json{{"k", true}}, nullptr})}};
  EXPECT_EQ(app::dump_json(j),
            "{\n"
            "  \"a\": 1,\n"
            "  \"s\": \"x\\\"y\\n\",\n"
            "  \"e\": {},\n"
            "  \"l\": [],\n"
            "  \"v\": [1.5, 2, 3],\n"
            "  \"n\": [\n"
            "    1,\n"
            "    2\n"
            "  ],\n"
            "  \"o\": [\n"
            "    {\n"
            "      \"k\": true\n"
            "    },\n"
            "    null\n"
            "  ]\n"
            "}\n");
  // Bytes that are not UTF-8 do not throw: they are replaced.
  EXPECT_EQ(app::json_scalar_text(Json(std::string("a\xff"))), "\"a\xef\xbf\xbd\"");
}

TEST(JsonNumber, GivenAnyFiniteDoubleThenTheFirstWaveWritersDigits) {
  // The first wave wrote numbers with std::ostream precision 10 (%.10g); the
  // files keep those digits (whole numbers without a point, exponents as %g).
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-12.0, 14.0);
  for (int k = 0; k < 20000; ++k) {
    double v = u(g) * std::pow(10.0, e(g));
    if (k % 5 == 0) v = std::round(v);
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    std::string expect = buf;
    ASSERT_EQ(dumped(v), expect) << v;
  }
}

TEST(SummaryJson, GivenRandomSummariesWhenWrittenAndReadThenTheSameSummary) {
  std::mt19937_64 g(7);
  for (int k = 0; k < 300; ++k) {
    const app::RunSummary s = random_summary(g);
    const std::string text = app::summary_json(s);
    ASSERT_EQ(app::summary_json(s), text);
    app::RunSummary back;
    std::string err;
    ASSERT_TRUE(app::summary_from_json(Json::parse(text), &back, &err)) << err << "\n" << text;
    EXPECT_EQ(back.scenario, s.scenario);
    EXPECT_EQ(back.method, s.method);
    EXPECT_EQ(back.seed, s.seed);
    EXPECT_EQ(back.status, s.status);
    EXPECT_EQ(back.message, s.message);
    EXPECT_EQ(back.time_to_goal_s, s.time_to_goal_s);
    EXPECT_EQ(back.min_clearance_m, s.min_clearance_m);
    EXPECT_EQ(back.apf_activations, s.apf_activations);
    EXPECT_EQ(back.collision_obstacle, s.collision_obstacle);
    EXPECT_EQ(back.path_length_m, s.path_length_m);
    EXPECT_EQ(back.approach_reversals, s.approach_reversals);
    EXPECT_EQ(back.replans, s.replans);
    // Every field: the text of the read-back summary is the same text.
    EXPECT_EQ(app::summary_json(back), text);
  }
}

TEST(SummaryJson, GivenKeysThenFileOrderAndOneLinePerKey) {
  const std::vector<std::string>& keys = app::summary_keys();
  ASSERT_EQ(keys.size(), 28u);
  EXPECT_EQ(keys.front(), "scenario");
  EXPECT_EQ(keys[3], "status");
  EXPECT_EQ(keys.back(), "replans");
  const std::string text = app::summary_json(app::RunSummary{});
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 30);  // { , 28 keys , }
  EXPECT_EQ(text.rfind("{\n  \"scenario\": \"\",\n  \"method\": \"modified\",\n  \"seed\": 1,\n", 0), 0u) << text;
}

TEST(SummaryJson, GivenNonFiniteFieldsThenNullAndReadBackAsNaN) {
  app::RunSummary s;
  s.scenario = "x";
  s.final_distance_m = std::nan("");
  s.max_deviation_m = std::numeric_limits<double>::infinity();
  const Json j = app::summary_to_json(s);
  EXPECT_TRUE(j["final_distance_m"].is_null());
  EXPECT_TRUE(j["max_deviation_m"].is_null());
  app::RunSummary back;
  std::string err;
  ASSERT_TRUE(app::summary_from_json(j, &back, &err)) << err;
  EXPECT_TRUE(std::isnan(back.final_distance_m));
  EXPECT_FALSE(app::summary_number(back, "final_distance_m").has_value());
}

TEST(SummaryJson, GivenBrokenObjectsThenFalseNamingTheKey) {
  app::RunSummary s;
  s.scenario = "x";
  const Json good = app::summary_to_json(s);
  std::string err;
  app::RunSummary out;
  for (const char* key : {"scenario", "method", "seed", "status"}) {
    Json j = good;
    j.erase(key);
    EXPECT_FALSE(app::summary_from_json(j, &out, &err)) << key;
    EXPECT_EQ(err, "no scenario, method, seed or status");
  }
  Json j = good;
  j["method"] = "sideways";
  EXPECT_FALSE(app::summary_from_json(j, &out, &err));
  EXPECT_EQ(err, "method: unexpected value \"sideways\"");
  j = good;
  j["min_clearance_m"] = "far";
  EXPECT_FALSE(app::summary_from_json(j, &out, &err));
  EXPECT_EQ(err, "min_clearance_m: unexpected value \"far\"");
  j = good;
  j["seed"] = -3;
  EXPECT_FALSE(app::summary_from_json(j, &out, &err));
  EXPECT_FALSE(app::summary_from_json(Json::array(), &out, &err));
  // A key the reader does not know (e.g. from a later version) is ignored, and
  // a missing diagnostic keeps its default.
  j = good;
  j["from_the_future"] = 1;
  j.erase("approach_reversals");
  EXPECT_TRUE(app::summary_from_json(j, &out, &err)) << err;
}

TEST(SummaryJson, GivenARowThenResultsCsvCellsAreTheSummaryDigits) {
  app::BatchRow r;
  r.run_dir = "runs/a/modified/seed_3";
  r.summary.scenario = "a,b";
  r.summary.seed = 3;
  r.summary.min_clearance_m = 1.0 / 3.0;
  r.summary.path_length_m = 40.0;
  const std::string csv = app::results_csv({r});
  const std::string row = csv.substr(csv.find('\n') + 1);
  EXPECT_EQ(row.rfind("\"a,b\",modified,3,timeout,runs/a/modified/seed_3,false,false,false,,0,0,40,0,0.3333333333,", 0),
            0u)
      << row;
}

TEST(CompareJson, GivenTwoSummariesThenBothReadBack) {
  std::mt19937_64 g(3);
  const app::RunSummary a = random_summary(g), b = random_summary(g);
  const Json j = Json::parse(app::dump_json(app::compare_to_json("s1_wall", a, b)));
  EXPECT_EQ(j["scenario"], "s1_wall");
  app::RunSummary ra, rb;
  std::string err;
  ASSERT_TRUE(app::summary_from_json(j["modified"], &ra, &err)) << err;
  ASSERT_TRUE(app::summary_from_json(j["conventional"], &rb, &err)) << err;
  EXPECT_EQ(app::summary_json(ra), app::summary_json(a));
  EXPECT_EQ(app::summary_json(rb), app::summary_json(b));
}

TEST(ClustersJson, GivenRandomObstaclesWhenWrittenAndReadThenTheSameToTenDigits) {
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int k = 0; k < 50; ++k) {
    std::vector<PerceivedObstacle> obs(static_cast<size_t>(k % 7));
    for (auto& o : obs) {
      o.centroid_W_m = Vec3(u(g), u(g), u(g));
      o.nearest_W_m = Vec3(u(g), u(g), u(g));
      o.min_W_m = o.centroid_W_m - Vec3(1, 1, 1);
      o.max_W_m = o.centroid_W_m + Vec3(1, 2, 3);
      o.points = static_cast<int>(g() % 10000);
    }
    const std::string text = app::dump_json(app::clusters_to_json(28800, 1234 + k, obs));
    int rays = 0, hits = 0;
    std::vector<PerceivedObstacle> back;
    std::string err;
    ASSERT_TRUE(app::clusters_from_json(Json::parse(text), &rays, &hits, &back, &err)) << err;
    EXPECT_EQ(rays, 28800);
    EXPECT_EQ(hits, 1234 + k);
    ASSERT_EQ(back.size(), obs.size());
    for (size_t i = 0; i < obs.size(); ++i) {
      EXPECT_LT((back[i].centroid_W_m - obs[i].centroid_W_m).norm(), 1e-7);
      EXPECT_LT((back[i].nearest_W_m - obs[i].nearest_W_m).norm(), 1e-7);
      EXPECT_LT((back[i].max_W_m - obs[i].max_W_m).norm(), 1e-7);
      EXPECT_EQ(back[i].points, obs[i].points);
    }
    EXPECT_EQ(app::dump_json(app::clusters_to_json(rays, hits, back)), text);
  }
}

TEST(ReproductionJson, GivenClaimResultsThenEveryFieldReadsBack) {
  std::vector<app::ClaimResult> results;
  for (const app::Claim& c : app::paper_claims()) {
    app::ClaimResult r;
    r.claim = &c;
    r.runs = 10;
    r.holds_in = static_cast<int>(results.size());
    r.holds = r.holds_in >= 9;
    r.figure_runs = r.holds_in;
    if (r.figure_runs > 0) {
      r.median = 1.0 / 3.0 + r.holds_in;
      r.min = 0.5;
      r.max = 12.0;
    }
    results.push_back(r);
  }
  const Json j = Json::parse(app::reproduction_json("velocity_correction", {1, 2, 3, 10}, 0.01, results));
  EXPECT_EQ(j["command"], "velocity_correction");
  EXPECT_EQ(j["seeds"], Json::array({1, 2, 3, 10}));
  EXPECT_DOUBLE_EQ(j["noise_std_m"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(j["holds_fraction"].get<double>(), 0.9);
  ASSERT_EQ(j["claims"].size(), results.size());
  for (size_t i = 0; i < results.size(); ++i) {
    const Json& c = j["claims"][i];
    EXPECT_EQ(c["id"], results[i].claim->id);
    EXPECT_EQ(c["method"], app::method_name(results[i].claim->method));
    EXPECT_EQ(c["holds_in"], results[i].holds_in);
    EXPECT_EQ(c["holds"], results[i].holds);
    EXPECT_EQ(c["measured"]["figure"], results[i].claim->figure);
    if (results[i].median) {
      EXPECT_NEAR(c["measured"]["median"].get<double>(), *results[i].median, 1e-9);
      EXPECT_EQ(c["measured"]["max"], 12);
    } else {
      EXPECT_TRUE(c["measured"]["median"].is_null());
    }
  }
}
