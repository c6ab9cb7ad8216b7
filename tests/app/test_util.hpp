#pragma once

#include "app/flight.hpp"
#include "scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <string>

namespace apfsim::test {

inline std::string source_path(const std::string& rel) { return std::string(APFSIM_SOURCE_DIR) + "/" + rel; }

inline scenario::Scenario load(const std::string& rel, const std::vector<scenario::Override>& ov = {}) {
  scenario::Scenario s;
  const Status st = scenario::load_scenario(source_path(rel), ov, &s);
  EXPECT_TRUE(st.ok()) << st.message;
  return s;
}

inline app::RunResult fly(const scenario::Scenario& s, app::Method m) {
  app::RunOptions o;
  o.method = m;
  app::RunResult r;
  const Status st = app::run_flight(s, o, &r);
  EXPECT_TRUE(st.ok()) << st.message;
  return r;
}

}  // namespace apfsim::test
