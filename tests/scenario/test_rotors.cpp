// rotors.yaml: the same checks as a scenario file (one line naming the file,
// the key and the problem), the shipped file's values, and the order of the
// vehicle's errors (URDF first, then rotors.yaml, then the two together).
#include "scenario/rotors.hpp"
#include "scenario/scenario.hpp"

#include "support/kopterworx_rotors.hpp"
#include "support/scratch_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace apfsim;

namespace {

const char* kGood = R"(thrust_max_N: 50.0
time_constant_s: 0.05
drag_torque_coeff_m: 0.016
linear_drag_Nspm: [0.35, 0.35, 0.6]
rotors: {rotor_0: ccw, rotor_1: cw, rotor_2: ccw, rotor_3: cw}
)";

// A small vehicle whose rotor links are rotor_0..3 (no visual mesh).
const char* kUrdf = R"(<robot name="quad">
  <link name="base"><inertial><mass value="4"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.2"/></inertial>
    <collision><geometry><box size="0.6 0.6 0.2"/></geometry></collision></link>
  <link name="rotor_0"/><joint name="j0" type="fixed"><parent link="base"/><child link="rotor_0"/><origin xyz="0.3 0.3 0.1"/></joint>
  <link name="rotor_1"/><joint name="j1" type="fixed"><parent link="base"/><child link="rotor_1"/><origin xyz="-0.3 0.3 0.1"/></joint>
  <link name="rotor_2"/><joint name="j2" type="fixed"><parent link="base"/><child link="rotor_2"/><origin xyz="-0.3 -0.3 0.1"/></joint>
  <link name="rotor_3"/><joint name="j3" type="fixed"><parent link="base"/><child link="rotor_3"/><origin xyz="0.3 -0.3 0.1"/></joint>
  <link name="lidar"/><joint name="jl" type="fixed"><parent link="base"/><child link="lidar"/><origin xyz="0 0 0.15"/></joint>
</robot>)";

std::string rotors_error(const std::string& text, const std::string& case_name) {
  const std::string path = test::write_scratch("rotors_" + case_name, "rotors.yaml", text);
  RotorConstants rc;
  const Status st = scenario::load_rotor_constants(path, &rc);
  EXPECT_FALSE(st.ok()) << text;
  EXPECT_EQ(st.message.find('\n'), std::string::npos) << st.message;
  EXPECT_EQ(st.message.rfind(path + ": ", 0), 0u) << "names the file: " << st.message;
  return st.message.substr(path.size() + 2);
}

}  // namespace

TEST(Rotors, ShippedKopterworxFileGivesTheTestLiterals) {
  RotorConstants rc;
  const std::string path = std::string(APFSIM_SOURCE_DIR) + "/assets/kopterworx/rotors.yaml";
  ASSERT_TRUE(scenario::load_rotor_constants(path, &rc).ok());
  const RotorConstants lit = test::kopterworx_rotors();
  EXPECT_EQ(rc.source, path);
  EXPECT_DOUBLE_EQ(rc.thrust_max_N, lit.thrust_max_N);
  EXPECT_DOUBLE_EQ(rc.time_constant_s, lit.time_constant_s);
  EXPECT_DOUBLE_EQ(rc.drag_torque_coeff_m, lit.drag_torque_coeff_m);
  EXPECT_EQ(rc.linear_drag_Nspm, lit.linear_drag_Nspm);
  EXPECT_EQ(rc.spin_dir, lit.spin_dir);
}

TEST(Rotors, GivenBadFilesThenOneLineNamingTheKeyAndTheProblem) {
  const std::string g = kGood;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = g;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_EQ(rotors_error(with("thrust_max_N: 50.0", "thrust_max_n: 50.0"), "unknown"),
            "thrust_max_N: required key missing");
  EXPECT_EQ(rotors_error(g + "thrust_max: 3\n", "suggest").rfind("thrust_max: unknown key (did you mean 'thrust_max_N'?)", 0),
            0u);
  EXPECT_NE(rotors_error(g + "thrust_max_N: 40\n", "dup").find("thrust_max_N: duplicate key (first at line 1, again at line 6)"),
            std::string::npos);
  EXPECT_NE(rotors_error(with("50.0", "-5"), "neg").find("thrust_max_N: "), std::string::npos);
  EXPECT_NE(rotors_error(with("50.0", ".nan"), "nan").find("thrust_max_N: must be a finite number"), std::string::npos);
  EXPECT_NE(rotors_error(with("50.0", "fifty"), "text").find("thrust_max_N: expected a number"), std::string::npos);
  EXPECT_NE(rotors_error(with("[0.35, 0.35, 0.6]", "[0.35, 0.6]"), "len").find("linear_drag_Nspm: expected 3 numbers, got 2"),
            std::string::npos);
  EXPECT_NE(rotors_error(with("rotor_1: cw", "rotor_1: left"), "spin").find("rotors.rotor_1: expected one of ccw | cw, got 'left'"),
            std::string::npos);
  EXPECT_NE(rotors_error(with("rotor_1: cw, rotor_2: ccw, rotor_3: cw", "rotor_1: cw"), "few").find("rotors: expected a mapping of at least 3"),
            std::string::npos);
  EXPECT_EQ(rotors_error("[1, 2]", "list").rfind("(top level): expected a mapping of rotor constants", 0), 0u);
  EXPECT_NE(rotors_error("", "empty").find("(file): empty"), std::string::npos);
  EXPECT_NE(rotors_error("a: [", "yaml").find("(file): not valid YAML"), std::string::npos);
}

TEST(Rotors, GivenNoFileThenNotFoundBesideTheUrdf) {
  RotorConstants rc;
  const Status st = scenario::load_rotor_constants("/nonexistent/rotors.yaml", &rc);
  EXPECT_EQ(st.message, "/nonexistent/rotors.yaml: (file): rotor constants file not found beside the URDF");
}

// Regression: rotors.yaml was read with a plain ifstream, without the checks
// scenario files get (a FIFO there would hang the loader, a directory read as
// an empty file). It now goes through the same read_yaml_file.
TEST(Rotors, GivenRotorsYamlIsADirectoryThenSaidSoInOneLine) {
  const std::filesystem::path dir = test::scratch_root() / "rotors_dir" / "rotors.yaml";
  std::filesystem::create_directories(dir);
  RotorConstants rc;
  const Status st = scenario::load_rotor_constants(dir.string(), &rc);
  EXPECT_EQ(st.message, dir.string() + ": (file): is a directory, expected a YAML file");
}

TEST(Rotors, GivenScenarioWhenRotorsYamlIsBadThenTheScenarioErrorNamesBothFiles) {
  const std::string urdf = test::write_scratch("rotors_scenario", "quad.urdf", kUrdf);
  const std::string rotors = test::write_scratch("rotors_scenario", "rotors.yaml", std::string(kGood) + "colour: red\n");
  const std::string scenario_text = "name: q\nuav: {urdf: " + urdf +
                                    ", start: [0, 0, 2], v_max: [1, 1, 1], a_max: [1, 1, 1]}\n"
                                    "mission: {waypoints: [[5, 0, 2]]}\n";
  const std::string path = test::write_scratch("rotors_scenario", "s.yaml", scenario_text);
  scenario::Scenario s;
  Status st = scenario::load_scenario(path, {}, &s);
  EXPECT_EQ(st.message, path + ": uav.urdf: " + rotors + ": colour: unknown key");
  // Fixed: it loads, and the scenario carries the constants.
  test::write_scratch("rotors_scenario", "rotors.yaml", kGood);
  st = scenario::load_scenario(path, {}, &s);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(s.uav.rotors.source, rotors);
  EXPECT_EQ(s.uav.rotors.spin_dir.size(), 4u);
  // A rotor link the URDF does not have: named against the URDF.
  test::write_scratch("rotors_scenario", "rotors.yaml",
                      std::string(kGood).replace(std::string(kGood).find("rotor_3: cw"), 11, "rotor_9: cw"));
  st = scenario::load_scenario(path, {}, &s);
  EXPECT_EQ(st.message, path + ": uav.urdf: " + rotors + ": rotors.rotor_9: no such link in " + urdf);
  // Too weak to hover with margin: 4 kg on 4 x 10 N.
  test::write_scratch("rotors_scenario", "rotors.yaml", std::string(kGood).replace(0, 18, "thrust_max_N: 10.0"));
  st = scenario::load_scenario(path, {}, &s);
  EXPECT_NE(st.message.find(rotors + ": thrust_max_N: the rotors cannot lift the vehicle"), std::string::npos) << st.message;
}

TEST(Rotors, GivenBrokenUrdfAndNoRotorsYamlThenTheUrdfIsReported) {
  const std::string urdf = test::write_scratch("rotors_order", "bad.urdf", "<robot name=\"x\"><link");
  const std::string path = test::write_scratch(
      "rotors_order", "s.yaml",
      "name: q\nuav: {urdf: " + urdf + ", start: [0, 0, 2], v_max: [1, 1, 1], a_max: [1, 1, 1]}\n"
      "mission: {waypoints: [[5, 0, 2]]}\n");
  scenario::Scenario s;
  const Status st = scenario::load_scenario(path, {}, &s);
  EXPECT_NE(st.message.find(urdf + ": URDF could not be parsed"), std::string::npos) << st.message;
}

TEST(Rotors, SchemaTableListsEveryKey) {
  const std::string md = scenario::rotor_schema_markdown();
  for (const char* k : {"`thrust_max_N`", "`time_constant_s`", "`drag_torque_coeff_m`", "`linear_drag_Nspm`", "`rotors`"}) {
    EXPECT_NE(md.find(k), std::string::npos) << k;
  }
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), 7);
}
