// The replay data against values known in closed form: a box's corners, the
// page frame's origin, a scan's centimetres, the log's columns.
#include "viewer/replay_page.hpp"

#include "decode.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace apfsim::viewer {
namespace {

using Json = nlohmann::json;

Shape box_at(const Vec3& c, const Vec3& size) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.box_size_m = size;
  s.X_WS.translation() = c;
  return s;
}

ReplayRun one_row_run(const Vec3& p_W_m) {
  ReplayRun r;
  r.name = "modified";
  r.method = "modified";
  r.summary_json = R"({"status": "reached_goal", "min_clearance_m": 3.32})";
  r.log.rate_hz = 20;
  r.log.t_s = {0.0, 0.05};
  r.log.p_W_m = {p_W_m, p_W_m + Vec3(0.1, 0, 0)};
  r.log.rpy_rad = {Vec3(0.01, -0.02, 1.5), Vec3(0, 0, 1.6)};
  r.log.f_t = {Vec3(0.5, -0.25, 0), Vec3::Zero()};
  r.log.f_t_norm = {std::hypot(0.5, 0.25), 0.0};
  r.log.apf_active = {1, 0};
  r.planned_W_m = {p_W_m, p_W_m + Vec3(40, 0, 0)};
  return r;
}

Json data_of(const ReplayDoc& doc) {
  std::string text;
  const Status st = replay_data(doc, &text);
  EXPECT_TRUE(st.ok()) << st.message;
  return Json::parse(text);
}

TEST(ReplayData, ABoxIsTwelveTrianglesOnItsCornersInThePageFrame) {
  ReplayDoc doc;
  doc.world.obstacles.push_back(box_at(Vec3(10, 0, 3), Vec3(2, 4, 6)));
  doc.waypoints_W_m = {Vec3(0, 0, 2), Vec3(40, 0, 2)};
  doc.runs.push_back(one_row_run(Vec3(0, 0, 2)));
  const Json j = data_of(doc);
  EXPECT_EQ(j["format"], "apfsim-replay/1");
  EXPECT_EQ(j["origin_W_m"], Json::array({0.0, 0.0, 0.0}));
  const Json& ob = j["scene"]["obstacles"][0];
  EXPECT_EQ(ob["kind"], "box");
  EXPECT_FALSE(ob["moving"].get<bool>());
  const auto tri = test::typed<float>(ob["triangles_f32"]);
  ASSERT_EQ(tri.size(), 12u * 9u);
  for (std::size_t i = 0; i < tri.size(); i += 3) {
    EXPECT_TRUE(tri[i] == 9.f || tri[i] == 11.f) << tri[i];
    EXPECT_TRUE(tri[i + 1] == -2.f || tri[i + 1] == 2.f) << tri[i + 1];
    EXPECT_TRUE(tri[i + 2] == 0.f || tri[i + 2] == 6.f) << tri[i + 2];
  }
  EXPECT_EQ(test::typed<float>(ob["edges_f32"]).size(), 12u * 6u);  // the box's 12 edges
}

TEST(ReplayData, FarFromTheOriginPositionsAreRelativeToTheStartsGridPointAndExact) {
  const Vec3 start(90112.3, -90112.0, 2.0);
  ReplayDoc doc;
  doc.waypoints_W_m = {start, start + Vec3(40, 0, 0)};
  doc.runs.push_back(one_row_run(start + Vec3(0.004, 0, 0)));
  const Json j = data_of(doc);
  EXPECT_EQ(j["origin_W_m"], Json::array({90112.0, -90112.0, 0.0}));
  const auto p = test::typed<float>(j["runs"][0]["log"]["p_f32"]);
  ASSERT_EQ(p.size(), 6u);
  // 0.304 m from the grid point: float's step there is 3e-8 m, not 8 mm.
  EXPECT_NEAR(p[0], 0.304, 1e-6);
  EXPECT_NEAR(p[3], 0.404, 1e-6);
  EXPECT_NEAR(p[2], 2.0, 1e-6);
  EXPECT_NEAR(j["scene"]["waypoints"][0][0].get<double>(), 0.3, 1e-9);
}

TEST(ReplayData, TheLogColumnsDecodeToTheirValues) {
  ReplayDoc doc;
  doc.waypoints_W_m = {Vec3(0, 0, 2)};
  doc.f_threshold = 0.2;
  doc.runs.push_back(one_row_run(Vec3(1, 2, 3)));
  const Json j = data_of(doc);
  EXPECT_EQ(j["f_threshold"], 0.2);
  const Json& run = j["runs"][0];
  EXPECT_EQ(run["summary"]["status"], "reached_goal");
  const Json& log = run["log"];
  EXPECT_EQ(log["count"], 2);
  EXPECT_EQ(test::typed<double>(log["t_s_f64"]), (std::vector<double>{0.0, 0.05}));
  EXPECT_EQ(test::typed<std::uint8_t>(log["apf_active_u8"]), (std::vector<std::uint8_t>{1, 0}));
  const auto f = test::typed<float>(log["f_t_f32"]);
  EXPECT_EQ(f[0], 0.5f);
  EXPECT_EQ(f[1], -0.25f);
  const auto rpy = test::typed<float>(log["rpy_f32"]);
  EXPECT_EQ(rpy[2], 1.5f);
  EXPECT_EQ(test::typed<float>(run["planned_f32"]).size(), 6u);
}

TEST(ReplayData, ScanPointsAreWholeCentimetresFromTheSensorAndFarOnesAreLeftOut) {
  ReplayDoc doc;
  doc.waypoints_W_m = {Vec3(0, 0, 2)};
  ReplayRun run = one_row_run(Vec3(0, 0, 2));
  run.clouds.source = "last";
  const Vec3 o(5, 1, 2);
  run.clouds.scans.push_back({0.05, o, {Eigen::Vector3f(6.234f, -4.678f, 2.5f), Eigen::Vector3f(400.f, 0.f, 2.f)}});
  doc.runs.push_back(run);
  const Json j = data_of(doc);
  const Json& scan = j["runs"][0]["clouds"]["scans"][0];
  EXPECT_EQ(scan["o"], Json::array({5.0, 1.0, 2.0}));
  EXPECT_EQ(test::typed<std::int16_t>(scan["points_i16"]), (std::vector<std::int16_t>{123, -568, 50}));
}

TEST(ReplayData, MovingObstacleTracksAreSharedTimesAndLocalPositions) {
  ReplayDoc doc;
  doc.waypoints_W_m = {Vec3(0, 0, 2)};
  Shape s = box_at(Vec3(15, 0, 2), Vec3::Ones());
  s.motion.kind = ObstacleMotion::Kind::kVelocity;
  s.motion.velocity_W_mps = Vec3(0, 1, 0);
  doc.world.obstacles.push_back(s);
  doc.track_t_s = {0.0, 0.1};
  doc.tracks.push_back({0, {Vec3(15, 0, 2), Vec3(15, 0.1, 2)}});
  doc.runs.push_back(one_row_run(Vec3(0, 0, 2)));
  const Json j = data_of(doc);
  EXPECT_TRUE(j["scene"]["obstacles"][0]["moving"].get<bool>());
  const Json& tr = j["scene"]["obstacle_tracks"];
  EXPECT_EQ(test::typed<double>(tr["t_s_f64"]), (std::vector<double>{0.0, 0.1}));
  EXPECT_EQ(tr["tracks"][0]["obstacle"], 0);
  EXPECT_EQ(test::typed<float>(tr["tracks"][0]["positions_f32"]), (std::vector<float>{15.f, 0.f, 2.f, 15.f, 0.1f, 2.f}));
}

TEST(ReplayData, GivenLogColumnsOfDifferentLengthsThenItSaysWhichRun) {
  ReplayDoc doc;
  doc.waypoints_W_m = {Vec3(0, 0, 2)};
  ReplayRun run = one_row_run(Vec3(0, 0, 2));
  run.name = "conventional";
  run.log.f_t_norm.pop_back();
  doc.runs.push_back(run);
  std::string text;
  const Status st = replay_data(doc, &text);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("run conventional: log columns differ in length"), std::string::npos) << st.message;
}

TEST(ReplayData, GivenANonFinitePositionThenItFails) {
  ReplayDoc doc;
  doc.waypoints_W_m = {Vec3(0, 0, 2)};
  ReplayRun run = one_row_run(Vec3(0, 0, 2));
  run.log.p_W_m[1].x() = std::nan("");
  doc.runs.push_back(run);
  std::string text;
  EXPECT_EQ(replay_data(doc, &text).code, Status::Code::kNonFinite);
}

TEST(ReplayPage, ThePageHoldsTheDataOnceAndNoTextEndsItsScriptEarly) {
  if (!viewer_available()) GTEST_SKIP() << "built with APFSIM_VIEWER=OFF";
  ReplayDoc doc;
  doc.title = "a <title> & more";
  doc.waypoints_W_m = {Vec3(0, 0, 2)};
  Shape s = box_at(Vec3(10, 0, 3), Vec3(2, 4, 6));
  s.source = "</script><script>alert(1)</script><!-- <script>";
  doc.world.obstacles.push_back(s);
  doc.runs.push_back(one_row_run(Vec3(0, 0, 2)));
  std::string html;
  const Status st = replay_page(doc, &html);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_NE(html.find("<title>a &lt;title&gt; &amp; more</title>"), std::string::npos);
  const std::string open = "<script type=\"application/json\" id=\"apfsim-data\">";
  const std::size_t a = html.find(open);
  ASSERT_NE(a, std::string::npos);
  EXPECT_EQ(html.find(open, a + 1), std::string::npos);
  const std::size_t b = html.find("</script>", a);
  const std::string data = html.substr(a + open.size(), b - a - open.size());
  std::string expected;
  ASSERT_TRUE(replay_data(doc, &expected).ok());
  EXPECT_EQ(Json::parse(data), Json::parse(expected));
  EXPECT_EQ(data.find('<'), std::string::npos);  // every "<" is \u003c
  EXPECT_EQ(html.find("@DATA@"), std::string::npos);
  EXPECT_EQ(html.find("@SCRIPT@"), std::string::npos);
}

TEST(ReportPage, TheTableRowsAndTheirReplayLinksAreInTheData) {
  BatchTable t;
  t.title = "batch: b";
  t.columns = {"scenario", "method", "seed", "status", "run_dir"};
  t.rows = {{"s1_wall", "modified", "1", "reached_goal", "runs/s1_wall/modified/seed_1"},
            {"s1_wall", "conventional", "1", "timeout", "runs/s1_wall/conventional/seed_1"}};
  t.replays = {std::string("runs/s1_wall/modified/seed_1/replay.html"), std::nullopt};
  const Json j = Json::parse(report_data(t));
  EXPECT_EQ(j["kind"], "batch");
  EXPECT_EQ(j["rows"].size(), 2u);
  EXPECT_EQ(j["rows"][1][3], "timeout");
  EXPECT_EQ(j["replays"][0], "runs/s1_wall/modified/seed_1/replay.html");
  EXPECT_TRUE(j["replays"][1].is_null());
}

}  // namespace
}  // namespace apfsim::viewer

namespace apfsim::viewer {
namespace {

// The page budget's worst case for a 100 s compare: both runs with every
// row the page keeps (20 Hz) and every cloud point it allows (the per-page
// point cap, split between the runs), in S1's world.
TEST(ReplayPage, AHundredSecondCompareAtEveryBudgetCapFitsInFiveMegabytes) {
  if (!viewer_available()) GTEST_SKIP() << "built with APFSIM_VIEWER=OFF";
  ReplayDoc doc;
  doc.kind = "compare";
  doc.waypoints_W_m = {Vec3(0, 0, 2), Vec3(40, 0, 2)};
  doc.world.obstacles.push_back(box_at(Vec3(19.5, 0, 4), Vec3(1, 20, 8)));
  const std::size_t rows = static_cast<std::size_t>(100.0 * kReplayRate_hz) + 1;
  const std::size_t scans = static_cast<std::size_t>(100.0 * kCloudRate_hz);
  const std::size_t per_scan = std::min(kCloudPointsPerScan, kCloudPointsPerPage / 2 / scans);
  for (const char* name : {"modified", "conventional"}) {
    ReplayRun r = one_row_run(Vec3(0, 0, 2));
    r.name = name;
    r.log = ReplayLog{};
    r.log.rate_hz = kReplayRate_hz;
    for (std::size_t i = 0; i < rows; ++i) {
      const double t = static_cast<double>(i) / kReplayRate_hz;
      r.log.t_s.push_back(t);
      r.log.p_W_m.emplace_back(0.4 * t, std::sin(t), 2.0 + 0.01 * t);
      r.log.rpy_rad.emplace_back(0.01 * std::sin(t), 0.02 * std::cos(t), 0.3 * t);
      r.log.f_t.emplace_back(std::sin(3 * t), std::cos(3 * t), 0.0);
      r.log.f_t_norm.push_back(1.0);
      r.log.apf_active.push_back(i % 7 == 0);
    }
    r.clouds.source = "saved";
    for (std::size_t k = 0; k < scans; ++k) {
      ReplayScan s;
      s.t_s = static_cast<double>(k) / kCloudRate_hz;
      s.o_W_m = Vec3(0.2 * s.t_s, 0, 2);
      for (std::size_t i = 0; i < per_scan; ++i) {
        const double a = 0.01 * static_cast<double>(i);
        s.points_W_m.emplace_back(static_cast<float>(19.0 + std::cos(a)), static_cast<float>(10.0 * std::sin(a)),
                                  static_cast<float>(0.5 + 0.001 * static_cast<double>(i)));
      }
      r.clouds.scans.push_back(std::move(s));
    }
    doc.runs.push_back(std::move(r));
  }
  std::string html;
  const Status st = replay_page(doc, &html);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_LT(html.size(), 5'000'000u) << html.size() << " bytes";
}

}  // namespace
}  // namespace apfsim::viewer
