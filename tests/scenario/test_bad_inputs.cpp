// The malformed-scenario corpus (tests/bad_inputs/, listed with the text each
// error must contain in expected.txt) and the loader's input limits: every
// bad file fails in one line that starts with the file and names the key and
// the problem, within a second; good files that look odd (BOM, aliases) load.
#include "scenario/scenario.hpp"

#include "support/scratch_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#ifndef APFSIM_BAD_INPUTS_DIR
#error "APFSIM_BAD_INPUTS_DIR must point at tests/bad_inputs"
#endif

using namespace apfsim;
namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = fs::path(APFSIM_BAD_INPUTS_DIR);

struct Case {
  std::string file;                   // name inside the corpus directory
  std::vector<std::string> expected;  // substrings, in order; a trailing '$' anchors the last at the end
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

std::vector<Case> read_manifest() {
  std::vector<Case> cases;
  std::ifstream in(kCorpus / "expected.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    Case c;
    std::getline(ss, c.file, '\t');
    std::string part;
    while (std::getline(ss, part, '\t')) c.expected.push_back(part);
    cases.push_back(c);
  }
  return cases;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Load times are not asserted here (tests are not timers): see
// tools/bad_input_times.sh, which times every corpus file.

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Checks the message contract and returns the message.
std::string expect_one_line_error(const Status& st, const std::string& path) {
  EXPECT_FALSE(st.ok()) << path << " loaded but should not";
  EXPECT_EQ(st.message.find('\n'), std::string::npos) << "one line: " << st.message;
  EXPECT_EQ(st.message.find('\r'), std::string::npos) << "one line: " << st.message;
  EXPECT_EQ(st.message.rfind(path + ": ", 0), 0u) << "starts with the file: " << st.message;
  return st.message;
}

void expect_contains_in_order(const std::string& msg, const std::vector<std::string>& expected) {
  size_t from = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    std::string want = expected[i];
    const bool at_end = i + 1 == expected.size() && !want.empty() && want.back() == '$';
    if (at_end) want.pop_back();
    const size_t at = msg.find(want, from);
    ASSERT_NE(at, std::string::npos) << "expected '" << want << "' in: " << msg;
    if (at_end) {
      EXPECT_EQ(at + want.size(), msg.size()) << "expected the message to end with '" << want << "': " << msg;
    }
    from = at + want.size();
  }
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, FailsInOneLineNamingKeyAndProblem) {
  const Case& c = GetParam();
  const std::string path = (kCorpus / c.file).string();
  ASSERT_TRUE(fs::is_regular_file(path)) << path;
  scenario::Scenario s;
  const auto t0 = std::chrono::steady_clock::now();
  const Status st = scenario::load_scenario(path, {}, &s);
  const double dt = seconds_since(t0);
  const std::string msg = expect_one_line_error(st, path);
  expect_contains_in_order(msg, c.expected);
  RecordProperty("load_ms", static_cast<int>(dt * 1000));

  // The in-memory entry point says exactly the same.
  scenario::Scenario s2;
  const Status st2 = scenario::load_scenario_from_string(read_bytes(path), path, {}, &s2);
  EXPECT_FALSE(st2.ok());
  EXPECT_EQ(st2.message, st.message);
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string n = fs::path(info.param.file).stem().string();
  for (char& ch : n) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return "f" + n;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(read_manifest()), case_name);

TEST(BadInputCorpus, ManifestListsEveryFileAndOnlyThose) {
  std::set<std::string> on_disk, listed;
  for (const auto& e : fs::directory_iterator(kCorpus)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") on_disk.insert(e.path().filename().string());
  }
  for (const auto& c : read_manifest()) {
    EXPECT_TRUE(listed.insert(c.file).second) << c.file << " is listed twice";
    EXPECT_FALSE(c.expected.empty()) << c.file << " has no expected text";
    for (const auto& e : c.expected) EXPECT_FALSE(e.empty()) << c.file << " has an empty expected text";
  }
  for (const auto& f : on_disk) EXPECT_TRUE(listed.count(f)) << f << " is not in expected.txt";
  for (const auto& f : listed) EXPECT_TRUE(on_disk.count(f)) << f << " is in expected.txt but not on disk";
  EXPECT_GE(on_disk.size(), 35u);
}

// ---------------------------------------------------------------------------
// Limits and odd-but-valid inputs.

const std::string kMinimal = R"(name: minimal
uav:
  start: [0, 0, 2]
  v_max: [2.0, 2.0, 1.0]
  a_max: [1.0, 1.0, 0.5]
mission:
  waypoints: [[30, 0, 2]]
)";

std::string write_tmp(const std::string& name, const std::string& text) {
  return test::write_scratch("bad_input", name, text);
}

TEST(GoodInput, Utf8ByteOrderMarkLoads) {
  scenario::Scenario s;
  const Status st = scenario::load_scenario(write_tmp("bom.yaml", "\xEF\xBB\xBF" + kMinimal), {}, &s);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(s.name, "minimal");
}

TEST(GoodInput, UnicodeTextLoads) {
  scenario::Scenario s;
  const Status st =
      scenario::load_scenario(write_tmp("utf8.yaml", kMinimal + "description: \"caf\xC3\xA9, 3 \xE2\x80\x93 4 m, \xF0\x9F\x9A\x81\"\n"), {}, &s);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(s.description, "caf\xC3\xA9, 3 \xE2\x80\x93 4 m, \xF0\x9F\x9A\x81");
}

TEST(GoodInput, AnchorsAndAliasesLoad) {
  const std::string text = R"(name: aliases
uav:
  start: [0, 0, 2]
  v_max: &limits [2.0, 2.0, 1.0]
  a_max: *limits
mission:
  waypoints: [[30, 0, 2]]
)";
  scenario::Scenario s;
  const Status st = scenario::load_scenario(write_tmp("alias.yaml", text), {}, &s);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(s.uav.limits.a_max_mps2, Vec3(2, 2, 1));
  // An override of one alias user leaves the other alone.
  const Status st2 = scenario::load_scenario(write_tmp("alias.yaml", text), {{"uav.v_max", "[1, 1, 1]"}}, &s);
  ASSERT_TRUE(st2.ok()) << st2.message;
  EXPECT_EQ(s.uav.limits.v_max_mps, Vec3(1, 1, 1));
  EXPECT_EQ(s.uav.limits.a_max_mps2, Vec3(2, 2, 1));
}

TEST(GoodInput, ShippedScenariosStillLoad) {
  const fs::path dir = kCorpus.parent_path().parent_path() / "scenarios";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no " << dir;
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    scenario::Scenario s;
    const Status st = scenario::load_scenario(e.path().string(), {}, &s);
    EXPECT_TRUE(st.ok()) << st.message;
    // The resolved write-back passes the same checks.
    scenario::Scenario r;
    const Status st2 = scenario::load_scenario_from_string(scenario::to_resolved_yaml(s, 100.0),
                                                           e.path().string(), {}, &r);
    EXPECT_TRUE(st2.ok()) << st2.message;
    ++n;
  }
  EXPECT_GT(n, 0);
}

TEST(LoadFromString, ResolvesRelativePathsAgainstTheVirtualFile) {
  const std::string text = kMinimal + "world:\n  obstacles:\n    - mesh: {file: files/garbage.obj, xyz: [9, 9, 0]}\n";
  scenario::Scenario s;
  const std::string virt = (kCorpus / "virtual.yaml").string();
  const Status st = scenario::load_scenario_from_string(text, virt, {}, &s);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message.rfind(virt + ": world.obstacles[0].mesh.file: not a mesh assimp can read: " +
                                 (kCorpus / "files/garbage.obj").string(), 0),
            0u)
      << st.message;
  ASSERT_TRUE(scenario::load_scenario_from_string(kMinimal, "/nonexistent/dir/x.yaml", {}, &s).ok());
  EXPECT_EQ(s.dir, "/nonexistent/dir");
}

TEST(Limits, ScenarioPathMustBeARegularFile) {
  scenario::Scenario s;
  const std::string dir = kCorpus.string();
  EXPECT_NE(expect_one_line_error(scenario::load_scenario(dir, {}, &s), dir).find("(file): is a directory"),
            std::string::npos);
  EXPECT_NE(expect_one_line_error(scenario::load_scenario("/dev/null", {}, &s), "/dev/null")
                .find("(file): not a regular file, expected a YAML file"),
            std::string::npos);
  EXPECT_NE(expect_one_line_error(scenario::load_scenario("/no/such/file.yaml", {}, &s), "/no/such/file.yaml")
                .find("(file): not found"),
            std::string::npos);
}

TEST(Limits, TooLargeFileIsRejectedQuickly) {
  const std::string path = write_tmp("large.yaml", kMinimal + "# " + std::string(scenario::limits::kMaxFileBytes, 'x') + "\n");
  scenario::Scenario s;
  const std::string msg = expect_one_line_error(scenario::load_scenario(path, {}, &s), path);
  EXPECT_NE(msg.find("(file): larger than 2 MiB, not a scenario"), std::string::npos) << msg;
}

TEST(Limits, HugeLiteralDocumentIsRejectedQuickly) {
  std::string text = kMinimal + "description: [";
  for (size_t i = 0; i < scenario::limits::kMaxNodes; ++i) text += "1,";
  text += "1]\n";
  ASSERT_LT(text.size(), scenario::limits::kMaxFileBytes);
  const std::string path = write_tmp("nodes.yaml", text);
  scenario::Scenario s;
  const std::string msg = expect_one_line_error(scenario::load_scenario(path, {}, &s), path);
  EXPECT_NE(msg.find("description["), std::string::npos) << msg;
  EXPECT_NE(msg.find("the document has more than 250000 nodes; not a scenario"), std::string::npos) << msg;
}

TEST(Limits, ClearanceWorkIsCapped) {
  // 3001 aliased cylinders against 2001 aliased waypoints: 6e6 tests.
  std::string text = "name: flood\nuav: {start: [0, 0, 2], v_max: [1, 1, 1], a_max: [1, 1, 1]}\n";
  text += "mission:\n  waypoints: [&p [50, 50, 5]";
  for (int i = 0; i < 2000; ++i) text += ", *p";
  text += "]\nworld:\n  obstacles: [&o {cylinder: {radius: 0.1, height: 1, xyz: [-50, -50, 1]}}";
  for (int i = 0; i < 3000; ++i) text += ", *o";
  text += "]\n";
  const std::string path = write_tmp("flood.yaml", text);
  scenario::Scenario s;
  const std::string msg = expect_one_line_error(scenario::load_scenario(path, {}, &s), path);
  EXPECT_NE(msg.find("world.obstacles: too much geometry to check the start and waypoints against"), std::string::npos)
      << msg;
}

TEST(Limits, AliasedMeshesAreReadOnce) {
  const std::string mesh = (kCorpus.parent_path().parent_path() / "assets/meshes/rubble.obj").string();
  if (!fs::exists(mesh)) GTEST_SKIP() << "no " << mesh;
  std::string text = kMinimal + "world:\n  obstacles:\n    - &m {mesh: {file: " + mesh + ", xyz: [10, 20, 0]}}\n";
  for (int i = 0; i < 1500; ++i) text += "    - *m\n";
  scenario::Scenario s;
  const Status st = scenario::load_scenario(write_tmp("meshes.yaml", text), {}, &s);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(s.obstacles.size(), 1501u);
}

TEST(Limits, OverrideValuesGetTheSameChecks) {
  const std::string path = write_tmp("ov.yaml", kMinimal);
  scenario::Scenario s;
  std::string msg = expect_one_line_error(scenario::load_scenario(path, {{"apf", "{k_rr: 1, k_rr: 2}"}}, &s), path);
  EXPECT_NE(msg.find("apf.k_rr: duplicate key"), std::string::npos) << msg;
  msg = expect_one_line_error(scenario::load_scenario(path, {{"apf.k_rr", std::string(500, '[')}}, &s), path);
  EXPECT_NE(msg.find("nested more than 64 levels deep"), std::string::npos) << msg;
  msg = expect_one_line_error(scenario::load_scenario(path, {{"apf.k_rr", "[unclosed"}}, &s), path);
  EXPECT_NE(msg.find("--set apf.k_rr: value is not valid YAML"), std::string::npos) << msg;
  msg = expect_one_line_error(scenario::load_scenario(path, {{"description", "\"a\\nb\""}, {"seed", "x\ny"}}, &s), path);
  EXPECT_NE(msg.find("seed: expected a number, got 'x y'"), std::string::npos) << msg;
}

TEST(Limits, UrdfParserPrintsNothing) {
  const std::string path = (kCorpus / "038_urdf_malformed_xml.yaml").string();
  scenario::Scenario s;
  ::testing::internal::CaptureStderr();
  const Status st = scenario::load_scenario(path, {}, &s);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(err, "") << "the loader must leave stderr to the caller";
}

}  // namespace
