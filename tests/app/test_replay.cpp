// replay.html and report.html as the run, compare and view verbs write them
// (the page's behaviour in a browser is tests/browser's).
#include "app/run_dir_read.hpp"
#include "viewer/replay_page.hpp"

#include "cli_util.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

namespace apfsim::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kHeader = "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,f_t_x,f_t_y,f_t_z,f_t_norm,apf_active\n";

// Row k of a 100 Hz log: t = k / 100, x = k, the rest zero.
std::string fmt_row(int k) {
  return std::to_string(k / 100) + "." + (k % 100 < 10 ? "0" : "") + std::to_string(k % 100) + "," + std::to_string(k) +
         ",0,2,0,0,0,0,0,0,0,0\n";
}

TEST(ReadSeries, AtStrideFiveItKeepsEveryFifthRowOfAHundredHertzLogAndTheLast) {
  std::string csv = kHeader;
  for (int k = 0; k <= 103; ++k) csv += fmt_row(k);
  const std::string path = write_scratch("series", "log.csv", csv);
  app::RunSeries s;
  std::string err;
  ASSERT_TRUE(app::read_series(path, &s, &err, 5)) << err;
  ASSERT_EQ(s.size(), 22u);  // 0.00, 0.05, ..., 1.00 and the last row, 1.03
  for (std::size_t i = 0; i + 1 < s.size(); ++i) EXPECT_NEAR(s.t_s[i], 0.05 * static_cast<double>(i), 1e-12);
  EXPECT_DOUBLE_EQ(s.t_s.back(), 1.03);
  EXPECT_DOUBLE_EQ(s.p_W_m.back().x(), 103.0);
  app::RunSeries all;
  ASSERT_TRUE(app::read_series(path, &all, &err));
  EXPECT_EQ(all.size(), 104u);
}

// `apfsim run` of tests/app/scenarios/free_3d.yaml into dir, with options.
CliResult run_free_3d(const std::string& dir, const std::string& options) {
  return run_cli("run " + std::string(APFSIM_SOURCE_DIR) + "/tests/app/scenarios/free_3d.yaml --out " + dir + options);
}

Json page_data(const std::string& page) {
  const std::string html = slurp(page);
  const std::string open = "<script type=\"application/json\" id=\"apfsim-data\">";
  const std::size_t a = html.find(open);
  if (a == std::string::npos) return nullptr;
  const std::size_t b = html.find("</script>", a);
  return Json::parse(html.substr(a + open.size(), b - a - open.size()));
}

std::size_t data_lines(const std::string& csv_path) {
  std::size_t n = 0;
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) n += !line.empty();
  return n;
}

TEST(View, GivenADirectoryWithNoRunThenExit2AndOneLineNamingIt) {
  const std::string d = fresh_dir("not_a_run");
  fs::create_directories(d);
  const CliResult r = run_cli("view " + d);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "apfsim view: " + d +
                       ": not a run, compare or batch directory (no log.csv, modified/ and conventional/, or results.csv)\n");
}

TEST(View, ARunWritesItsReplayAndViewWritesTheSamePageAgain) {
  if (!viewer::viewer_available()) GTEST_SKIP() << "built with APFSIM_VIEWER=OFF";
  const std::string d = fresh_dir("free_run");
  const CliResult r = run_free_3d(d, " --image-size 320x240");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(d + "/replay.html"));
  ASSERT_TRUE(fs::exists(d + "/last_scan.pcd"));
  const std::string first = slurp(d + "/replay.html");
  const CliResult v = run_cli("view " + d);
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_EQ(v.out.rfind("wrote " + d + "/replay.html (", 0), 0u) << v.out;
  EXPECT_EQ(slurp(d + "/replay.html"), first);
  const Json j = page_data(d + "/replay.html");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["kind"], "run");
  const Json& log = j["runs"][0]["log"];
  // 100 Hz rows at 20 Hz: every fifth, and the last when it is not one.
  const std::size_t rows = data_lines(d + "/log.csv");
  EXPECT_EQ(log["count"].get<std::size_t>(), (rows - 1) / 5 + 1 + ((rows - 1) % 5 != 0));
  EXPECT_EQ(j["runs"][0]["summary"]["status"], "reached_goal");
  EXPECT_EQ(j["runs"][0]["clouds"]["source"], "last");
  EXPECT_EQ(j["runs"][0]["clouds"]["scans"].size(), 1u);
}

TEST(View, SavedCloudsAreTheScansAtTwoHertzSubsampled) {
  if (!viewer::viewer_available()) GTEST_SKIP() << "built with APFSIM_VIEWER=OFF";
  const std::string d = fresh_dir("free_clouds");
  const CliResult r = run_free_3d(d, " --no-render --save-clouds");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(d + "/replay.html"));
  ASSERT_EQ(run_cli("view " + d).code, 0);
  const Json j = page_data(d + "/replay.html");
  ASSERT_TRUE(j.is_object());
  const Json& clouds = j["runs"][0]["clouds"];
  EXPECT_EQ(clouds["source"], "saved");
  std::size_t saved = 0;
  for (const auto& e : fs::directory_iterator(d + "/clouds")) saved += e.path().extension() == ".pcd";
  ASSERT_GT(saved, 10u);
  // 10 Hz scans at 2 Hz: scan 0, 5, 10, ..., at 0.0, 0.5, 1.0 s.
  ASSERT_EQ(clouds["scans"].size(), (saved + 4) / 5);
  for (std::size_t i = 0; i < clouds["scans"].size(); ++i) {
    EXPECT_NEAR(clouds["scans"][i]["t_s"].get<double>(), 0.5 * static_cast<double>(i), 1e-12);
  }
}

TEST(View, ARunIntoADirectoryFlownBeforeLeavesNoneOfTheEarlierRunsScansOrPages) {
  const std::string d = fresh_dir("reused");
  ASSERT_EQ(run_free_3d(d, " --save-clouds --image-size 320x240").code, 0);
  ASSERT_TRUE(fs::exists(d + "/clouds/scan_00000.pcd"));
  std::ofstream(d + "/notes.txt") << "mine";
  ASSERT_EQ(run_free_3d(d, " --no-render").code, 0);
  EXPECT_FALSE(fs::exists(d + "/clouds/scan_00000.pcd"));
  for (const char* f : {"replay.html", "last_scan.pcd", "scene.png", "xy.png", "forces.png"}) {
    EXPECT_FALSE(fs::exists(d + "/" + f)) << f;
  }
  EXPECT_TRUE(fs::exists(d + "/summary.json"));
  EXPECT_EQ(slurp(d + "/notes.txt"), "mine");  // not an apfsim output: left alone
}

TEST(View, GivenALogWithOnlyItsHeaderThenExit2NamingIt) {
  const std::string d = fresh_dir("header_only");
  const CliResult r = run_free_3d(d, " --no-render");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string log = slurp(d + "/log.csv");
  std::ofstream(d + "/log.csv") << log.substr(0, log.find('\n') + 1);
  const CliResult v = run_cli("view " + d);
  EXPECT_EQ(v.code, 2);
  EXPECT_EQ(v.err, d + "/log.csv: no rows (with finite values) to replay\n");
}

TEST(View, GivenAnObstaclesCsvNamingNoObstacleThenExit2NamingTheLine) {
  const std::string d = fresh_dir("bad_tracks");
  ASSERT_EQ(run_free_3d(d, " --no-render").code, 0);
  std::ofstream(d + "/obstacles.csv") << "t_s,obstacle,x_m,y_m,z_m\n0.00,7,1,2,3\n";
  const CliResult v = run_cli("view " + d);
  EXPECT_EQ(v.code, 2);
  EXPECT_EQ(v.err, d + "/obstacles.csv:2: obstacle 7 is not one of world.obstacles (0)\n");
}

TEST(View, ALogAtFiftyHertzIsKeptAtItsOwnRateDividedByAWholeNumber) {
  if (!viewer::viewer_available()) GTEST_SKIP() << "built with APFSIM_VIEWER=OFF";
  const std::string d = fresh_dir("log50");
  ASSERT_EQ(run_free_3d(d, " --no-render --log-rate 50").code, 0);
  ASSERT_EQ(run_cli("view " + d + "/").code, 0);  // a trailing slash is the same directory
  const Json j = page_data(d + "/replay.html");
  ASSERT_TRUE(j.is_object());
  // 50 Hz / 2 = 25 Hz, the lowest whole division at 20 Hz or more: every other row, and the last.
  EXPECT_DOUBLE_EQ(j["runs"][0]["log"]["rate_hz"].get<double>(), 25.0);
  const std::size_t rows = data_lines(d + "/log.csv");
  EXPECT_EQ(j["runs"][0]["log"]["count"].get<std::size_t>(), (rows - 1) / 2 + 1 + ((rows - 1) % 2 != 0));
  EXPECT_EQ(j["runs"][0]["name"], "log50");
}

TEST(View, ACompareWithMovingObstaclesTracksThemOverTheLongerFlight) {
  if (!viewer::viewer_available()) GTEST_SKIP() << "built with APFSIM_VIEWER=OFF";
  const std::string d = fresh_dir("moving_compare");
  ASSERT_EQ(run_cli("compare " + std::string(APFSIM_SOURCE_DIR) + "/scenarios/random_moving.yaml --out " + d +
                    " --no-render").code,
            0);
  ASSERT_EQ(run_cli("view " + d).code, 0);
  const Json j = page_data(d + "/replay.html");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["kind"], "compare");
  ASSERT_EQ(j["runs"].size(), 2u);
  const Json& tracks = j["scene"]["obstacle_tracks"];
  ASSERT_TRUE(tracks.is_object());
  std::size_t moving = 0;
  for (const auto& o : j["scene"]["obstacles"]) moving += o["moving"].get<bool>();
  EXPECT_EQ(tracks["tracks"].size(), moving);
  // obstacles.csv is at 10 Hz: its last row is within 0.1 s of the longer log's end.
  double t_end = 0.0;
  for (const char* m : {"modified", "conventional"}) {
    app::RunSeries s;
    std::string err;
    ASSERT_TRUE(app::read_series(d + "/" + m + "/log.csv", &s, &err)) << err;
    t_end = std::max(t_end, s.t_s.back());
  }
  const std::string t_bytes = tracks["t_s_f64"];
  EXPECT_NEAR(static_cast<double>(t_bytes.size()) / 4.0 * 3.0 / 8.0, std::floor(t_end * 10.0) + 1.0, 1.5);
}

TEST(View, NoRenderWritesNoReplayNorLastScan) {
  const std::string d = fresh_dir("free_norender");
  const CliResult r = run_free_3d(d, " --no-render");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(d + "/replay.html"));
  EXPECT_FALSE(fs::exists(d + "/last_scan.pcd"));
}

TEST(View, ABatchDirectoryGetsItsTableWithQuotedCellsAndLinksOnlyToReplaysThatExist) {
  if (!viewer::viewer_available()) GTEST_SKIP() << "built with APFSIM_VIEWER=OFF";
  const std::string d = fresh_dir("fake_batch");
  fs::create_directories(d + "/runs/a/modified/seed_1");
  std::ofstream(d + "/runs/a/modified/seed_1/replay.html") << "<!doctype html>";
  std::ofstream(d + "/results.csv") << "scenario,method,seed,status,run_dir,message\n"
                                       "a,modified,1,reached_goal,runs/a/modified/seed_1,\n"
                                       "a,conventional,1,diverged,runs/a/conventional/seed_1,\"x, \"\"y\"\"\"\n";
  std::ofstream(d + "/report.md") << "# Batch report\n";
  const CliResult v = run_cli("view " + d);
  ASSERT_EQ(v.code, 0) << v.err;
  const Json j = page_data(d + "/report.html");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["kind"], "batch");
  ASSERT_EQ(j["rows"].size(), 2u);
  EXPECT_EQ(j["rows"][1][5], "x, \"y\"");
  EXPECT_EQ(j["replays"][0], "runs/a/modified/seed_1/replay.html");
  EXPECT_TRUE(j["replays"][1].is_null());
  EXPECT_EQ(j["report_md"], "# Batch report\n");
}

TEST(View, GivenAResultsRowWithTooFewCellsThenExit2NamingTheLine) {
  const std::string d = fresh_dir("bad_batch");
  fs::create_directories(d);
  std::ofstream(d + "/results.csv") << "scenario,method,seed\na,modified\n";
  const CliResult v = run_cli("view " + d);
  EXPECT_EQ(v.code, 2);
  EXPECT_EQ(v.err, "apfsim view: " + d + "/results.csv:2: 2 cells, the header has 3\n");
}

}  // namespace
}  // namespace apfsim::test
