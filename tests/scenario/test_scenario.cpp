#include "scenario/scenario.hpp"

#include "support/scratch_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

using namespace apfsim;

namespace {

std::string write_tmp(const std::string& name, const std::string& text) {
  return test::write_scratch("scenario", name, text);
}

const char* kMinimal = R"(name: minimal
uav:
  start: [0, 0, 2]
  v_max: [2.0, 2.0, 1.0]
  a_max: [1.0, 1.0, 0.5]
mission:
  waypoints: [[30, 0, 2]]
)";

std::string load_error(const std::string& text, const std::vector<scenario::Override>& ov = {}) {
  scenario::Scenario s;
  const std::string path = write_tmp("bad.yaml", text);
  const Status st = scenario::load_scenario(path, ov, &s);
  EXPECT_FALSE(st.ok()) << "expected an error for:\n" << text;
  EXPECT_EQ(st.message.find('\n'), std::string::npos) << "one line: " << st.message;
  EXPECT_EQ(st.message.rfind(path, 0), 0u) << "names the file: " << st.message;
  return st.message;
}

}  // namespace

TEST(Scenario, MinimalFileGetsEveryDefault) {
  scenario::Scenario s;
  ASSERT_TRUE(scenario::load_scenario(write_tmp("min.yaml", kMinimal), {}, &s).ok());
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_FALSE(s.time_limit_s.has_value());
  EXPECT_EQ(s.uav.limits.v_max_mps, Vec3(2, 2, 1));
  EXPECT_EQ(s.mission.waypoints_W_m.size(), 1u);
  EXPECT_DOUBLE_EQ(s.mission.goal_tolerance_m, 0.5);
  EXPECT_TRUE(s.ground);
  // Table I, scenario 1.
  EXPECT_DOUBLE_EQ(s.apf.forces.k_rt, 153.0);
  EXPECT_DOUBLE_EQ(s.apf.forces.k_rr, 1720.0);
  EXPECT_DOUBLE_EQ(s.apf.forces.d0_m, 15.0);
  EXPECT_DOUBLE_EQ(s.perception.tolerance_m, 1.0);
  EXPECT_DOUBLE_EQ(s.apf.forces.f_threshold, 0.2);
  // VLP-16.
  EXPECT_EQ(s.sensor.channels, 16);
  EXPECT_DOUBLE_EQ(s.sensor.fov_v_deg, 30.0);
  EXPECT_DOUBLE_EQ(s.sensor.azimuth_step_deg, 0.2);
  EXPECT_DOUBLE_EQ(s.sensor.range_max_m, 100.0);
  EXPECT_DOUBLE_EQ(s.sim.physics_rate_hz, 1000.0);
}

TEST(Scenario, ResolvedYamlRoundTrips) {
  const std::string text = std::string(kMinimal) + R"(world:
  obstacles:
    - box: {size: [1, 20, 8], xyz: [15, 0, 4], rpy: [0, 0, 0.1]}
    - cylinder: {radius: 0.5, height: 6, xyz: [5, 3, 3]}
    - sphere: {radius: 1.0, xyz: [8, -4, 2]}
apf: {k_rr: 600, f_threshold: 1.6}
)";
  scenario::Scenario a, b;
  ASSERT_TRUE(scenario::load_scenario(write_tmp("rt.yaml", text), {}, &a).ok());
  const std::string resolved = scenario::to_resolved_yaml(a, 81.0);
  ASSERT_TRUE(scenario::load_scenario(write_tmp("rt.resolved.yaml", resolved), {}, &b).ok()) << resolved;
  EXPECT_EQ(scenario::to_resolved_yaml(b, 81.0), resolved);
  ASSERT_TRUE(b.time_limit_s.has_value());
  EXPECT_DOUBLE_EQ(*b.time_limit_s, 81.0);
  EXPECT_DOUBLE_EQ(b.apf.forces.k_rr, 600.0);
  ASSERT_EQ(b.obstacles.size(), 3u);
  EXPECT_TRUE(b.obstacles[0].shape.X_WS.isApprox(a.obstacles[0].shape.X_WS));
}

TEST(Scenario, OverridesUseScenarioKeys) {
  scenario::Scenario s;
  ASSERT_TRUE(scenario::load_scenario(write_tmp("ov.yaml", kMinimal),
                                      {{"apf.k_rr", "0"}, {"seed", "7"}, {"sensor.noise_std", "0.02"}}, &s)
                  .ok());
  EXPECT_DOUBLE_EQ(s.apf.forces.k_rr, 0.0);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_DOUBLE_EQ(s.sensor.noise_std_m, 0.02);
  EXPECT_NE(load_error(kMinimal, {{"apf.k_rrr", "0"}}).find("apf.k_rrr: unknown key (did you mean 'k_rr'?)"),
            std::string::npos);
  EXPECT_NE(load_error(kMinimal, {{"apf.k_rt", ".nan"}}).find("apf.k_rt: must be a finite number"), std::string::npos);
}

TEST(Scenario, ErrorsNameTheKeyAndTheProblem) {
  EXPECT_NE(load_error("[1, 2]").find("(top level): expected a mapping"), std::string::npos);
  EXPECT_NE(load_error("").find("empty"), std::string::npos);
  EXPECT_NE(load_error("name: [unclosed").find("not valid YAML"), std::string::npos);
  EXPECT_NE(load_error("uav: {start: [0,0,2], v_max: [1,1,1], a_max: [1,1,1]}\nmission: {waypoints: [[1,0,2]]}")
                .find("name: required key missing"),
            std::string::npos);
  std::string t = kMinimal;
  EXPECT_NE(load_error(t + "colour: red\n").find("colour: unknown key"), std::string::npos);
  EXPECT_NE(load_error(t + "seeed: 3\n").find("did you mean 'seed'"), std::string::npos);
  std::string wrong_len = t;
  wrong_len.replace(wrong_len.find("[2.0, 2.0, 1.0]"), 15, "[2.0, 2.0]");
  EXPECT_NE(load_error(wrong_len).find("uav.v_max: expected 3 numbers, got 2"), std::string::npos);
  std::string neg = t;
  neg.replace(neg.find("[1.0, 1.0, 0.5]"), 15, "[1.0, -1.0, 0.5]");
  EXPECT_NE(load_error(neg).find("uav.a_max[1]: must be > 0"), std::string::npos);
  std::string str = t;
  str.replace(str.find("[2.0, 2.0, 1.0]"), 15, "fast");
  EXPECT_NE(load_error(str).find("uav.v_max: expected a list of 3 numbers, got 'fast'"), std::string::npos);
  EXPECT_NE(load_error(t + "world:\n  obstacles:\n    - {box: {size: [1,1,1], xyz: [5,0,2]}, sphere: {radius: 1, xyz: [0,0,0]}}\n")
                .find("world.obstacles[0]: has two shape keys"),
            std::string::npos);
  EXPECT_NE(load_error(t + "world:\n  obstacles:\n    - cylinder: {radius: 0, height: 2, xyz: [5,0,2]}\n")
                .find("world.obstacles[0].cylinder.radius: must be > 0"),
            std::string::npos);
  EXPECT_NE(load_error(t + "world:\n  obstacles:\n    - box: {size: [4,4,4], xyz: [30,0,2]}\n")
                .find("mission.waypoints[0]: point [30, 0, 2] is inside obstacle world.obstacles[0] (box)"),
            std::string::npos);
  EXPECT_NE(load_error(t + "world:\n  obstacles:\n    - mesh: {file: missing.obj, xyz: [9,9,0]}\n")
                .find("world.obstacles[0].mesh.file: mesh file not found"),
            std::string::npos);
  EXPECT_NE(load_error(t + "sim: {physics_rate_hz: 1050}\n").find("sim.physics_rate_hz: must be an integer multiple"),
            std::string::npos);
  EXPECT_NE(load_error(t + "sensor: {fov_h_deg: 400}\n").find("sensor.fov_h_deg: must be <= 360"), std::string::npos);
  EXPECT_NE(load_error(t + "sensor: {channels: 0}\n").find("sensor.channels: must be >= 1"), std::string::npos);
  EXPECT_NE(load_error(t + "time_limit: -5\n").find("time_limit: must be > 0"), std::string::npos);
}

TEST(Scenario, ResolvedYamlOfAMeshWorldLoadsFromAnotherDirectory) {
  // Regression: mesh paths were written relative to the working directory,
  // so a run directory's scenario.resolved.yaml could not find its meshes.
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(APFSIM_SOURCE_DIR);
  scenario::Scenario s;
  const Status st = scenario::load_scenario("scenarios/s4_maze.yaml", {}, &s);
  std::filesystem::current_path(cwd);
  ASSERT_TRUE(st.ok()) << st.message;
  const std::string path =
      test::write_scratch("resolved_elsewhere", "scenario.resolved.yaml", scenario::to_resolved_yaml(s, 100.0));
  scenario::Scenario b;
  const Status st2 = scenario::load_scenario(path, {}, &b);
  ASSERT_TRUE(st2.ok()) << st2.message;
  EXPECT_EQ(b.obstacles.size(), s.obstacles.size());
}

// Regression (CI of fc24e02): two tests of this program, run at once by
// ctest -j2, wrote and loaded the same /tmp/apfsim_scenario_test/bad.yaml, and
// one read the other's text. Each process now writes under its own directory.
TEST(ScratchDir, GivenTwoTestProcessesWhenBothWriteTheSameNameThenNeitherSeesTheOther) {
  const std::string mine = write_tmp("bad.yaml", "written by the parent\n");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // A fresh process: its scratch root must be its own (reset the cached one).
    test::detail::scratch_root_slot().clear();
    const std::string theirs = write_tmp("bad.yaml", "written by the child\n");
    ::_exit(theirs == mine ? 1 : 0);
  }
  int wstatus = 0;
  ASSERT_EQ(::waitpid(child, &wstatus, 0), child);
  ASSERT_TRUE(WIFEXITED(wstatus));
  EXPECT_EQ(WEXITSTATUS(wstatus), 0) << "the child wrote to the parent's path " << mine;
  std::ifstream in(mine);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "written by the parent\n");
  std::error_code ec;
  std::filesystem::remove_all(test::scratch_dir_for("test", static_cast<long>(child)), ec);
}
