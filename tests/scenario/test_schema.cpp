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
    if (k.kind != KeySpec::Kind::kNumber && k.kind != KeySpec::Kind::kInteger) continue;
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
