// The scenario schema (scenario/schema.hpp) against what the loader and the
// resolved write-back really do: every key of the table is in a resolved
// file and every key of a resolved file is in the table; each plain key's
// default is what a minimal file loads to; and a key's range is enforced.
#include "scenario/schema.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <set>

using namespace apfsim;
using scenario::KeySpec;

namespace {

const char* kMinimal = R"(name: minimal
uav:
  start: [0, 0, 2]
  v_max: [2.0, 2.0, 1.0]
  a_max: [1.0, 1.0, 0.5]
mission:
  waypoints: [[30, 0, 2]]
world:
  obstacles: [{sphere: {radius: 1, xyz: [15, 5, 2]}}]
)";

scenario::Scenario load(const std::vector<scenario::Override>& ov = {}, Status* st_out = nullptr) {
  scenario::Scenario s;
  const Status st = scenario::load_scenario_from_string(kMinimal, "minimal.yaml", ov, &s);
  if (st_out) *st_out = st;
  else EXPECT_TRUE(st.ok()) << st.message;
  return s;
}

}  // namespace

TEST(Schema, GivenResolvedYamlThenItsKeysAreExactlyTheTable) {
  const scenario::Scenario s = load();
  const YAML::Node root = YAML::Load(scenario::to_resolved_yaml(s, 120.0));
  std::set<std::string> in_file, in_table;
  for (const auto& top : root) {
    const std::string k = top.first.as<std::string>();
    if (top.second.IsMap()) {
      for (const auto& sub : top.second) in_file.insert(k + "." + sub.first.as<std::string>());
    } else {
      in_file.insert(k);
    }
  }
  for (const KeySpec& k : scenario::scenario_keys()) {
    if (k.path() != "world.random") in_table.insert(k.path());  // generated into obstacles, never written back
  }
  EXPECT_EQ(in_file, in_table);
}

TEST(Schema, GivenMinimalFileThenEveryPlainKeyLoadsToItsDefault) {
  const scenario::Scenario loaded = load();
  const scenario::Scenario defaults{};
  for (const KeySpec& k : scenario::scenario_keys()) {
    if (k.kind == KeySpec::Kind::kCustom || k.required) continue;
    EXPECT_TRUE(k.get(loaded) == k.get(defaults)) << k.path();
  }
}

TEST(Schema, GivenEachNumberKeyWhenSetBeyondItsRangeThenOneLineNamingTheKey) {
  for (const KeySpec& k : scenario::scenario_keys()) {
    if (k.kind != KeySpec::Kind::kNumber && k.kind != KeySpec::Kind::kInteger && k.kind != KeySpec::Kind::kAxes) {
      continue;
    }
    // Just beyond the top of the range (an integer one past it).
    const std::string beyond = k.kind == KeySpec::Kind::kInteger
                                   ? std::to_string(static_cast<long long>(k.hi) + 1)
                                   : std::to_string(k.hi * 1.5 + 1.0);
    Status st;
    load({{k.path(), beyond}}, &st);
    ASSERT_FALSE(st.ok()) << k.path() << " = " << beyond;
    EXPECT_NE(st.message.find("minimal.yaml: " + k.path() + ": "), std::string::npos) << st.message;
    EXPECT_EQ(st.message.find('\n'), std::string::npos);
  }
}

TEST(Schema, GivenChoiceKeyWhenSetToAnUnknownValueThenTheMessageListsTheChoices) {
  for (const KeySpec& k : scenario::scenario_keys()) {
    if (k.kind != KeySpec::Kind::kChoice) continue;
    Status st;
    load({{k.path(), "no_such_choice"}}, &st);
    ASSERT_FALSE(st.ok()) << k.path();
    EXPECT_NE(st.message.find(k.choices.front()), std::string::npos) << st.message;
  }
}

TEST(Schema, MarkdownHasOneRowPerKey) {
  const std::string md = scenario::schema_markdown();
  size_t rows = 0;
  for (size_t p = md.find("\n| `"); p != std::string::npos; p = md.find("\n| `", p + 1)) ++rows;
  EXPECT_EQ(rows, scenario::scenario_keys().size());
}

// Per-axis keys (kAxes): one number is every axis, a list is per axis, and the
// resolved file writes one number back when the three are equal.
TEST(Schema, GivenPerAxisKeyAsNumberOrListThenBothLoadAndResolveBack) {
  const scenario::Scenario one = load({{"mpc.q_velocity", "0.3"}});
  EXPECT_EQ(one.mpc.q_velocity, Vec3::Constant(0.3));
  const scenario::Scenario three = load({{"mpc.q_position", "[1, 2, 3]"}});
  EXPECT_EQ(three.mpc.q_position, Vec3(1, 2, 3));
  const YAML::Node r1 = YAML::Load(scenario::to_resolved_yaml(one, 120.0));
  EXPECT_TRUE(r1["mpc"]["q_velocity"].IsScalar());
  EXPECT_EQ(r1["mpc"]["q_velocity"].as<double>(), 0.3);
  const YAML::Node r3 = YAML::Load(scenario::to_resolved_yaml(three, 120.0));
  ASSERT_TRUE(r3["mpc"]["q_position"].IsSequence());
  EXPECT_EQ(r3["mpc"]["q_position"][2].as<double>(), 3.0);
  Status st;
  load({{"mpc.q_position", "[1, 2]"}}, &st);
  EXPECT_EQ(st.message, "minimal.yaml: mpc.q_position: expected 3 numbers, got 2");
  load({{"mpc.q_jerk", "{a: 1}"}}, &st);
  EXPECT_EQ(st.message, "minimal.yaml: mpc.q_jerk: expected a number or a list of 3 numbers, got a mapping");
  load({{"mpc.q_position", "[1, 0, 1]"}}, &st);
  EXPECT_NE(st.message.find("mpc.q_position[1]"), std::string::npos) << st.message;
}

// mpc.r_snap was the scenario's name for what control::MpcConfig calls
// p_snap (the paper's P); the old name is still read, and written back as
// p_snap.
TEST(Schema, GivenTheOlderNameRSnapThenItSetsPSnapAndIsWrittenBackAsPSnap) {
  const scenario::Scenario s = load({{"mpc.r_snap", "0.002"}});
  EXPECT_EQ(s.mpc.p_snap, Vec3::Constant(0.002));
  const YAML::Node r = YAML::Load(scenario::to_resolved_yaml(s, 120.0));
  EXPECT_FALSE(r["mpc"]["r_snap"]);
  EXPECT_EQ(r["mpc"]["p_snap"].as<double>(), 0.002);
  Status st;
  load({{"mpc.r_snap", "0.002"}, {"mpc.p_snap", "0.002"}}, &st);
  EXPECT_EQ(st.message, "minimal.yaml: mpc.r_snap: give p_snap or its older name, not both");
}

// The scenario holds control::MpcConfig itself, so its defaults are the MPC's.
TEST(Schema, GivenNoMpcSectionThenTheFlightsMpcConfigIsTheControlDefault) {
  const scenario::Scenario s = load();
  const control::MpcConfig d;
  EXPECT_EQ(s.mpc.q_position, d.q_position);
  EXPECT_EQ(s.mpc.q_velocity, d.q_velocity);
  EXPECT_EQ(s.mpc.p_snap, d.p_snap);
  EXPECT_EQ(s.mpc.horizon, d.horizon);
  EXPECT_EQ(s.mpc.j_max_mps3, d.j_max_mps3);
}
