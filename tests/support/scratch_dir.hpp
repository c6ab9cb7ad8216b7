#pragma once
// A scratch directory that belongs to this test process alone.
//
// ctest -j runs each discovered test in its own process, so two tests of one
// executable run at the same time. A fixed directory under /tmp shared by
// them is a race: one test rewrites "bad.yaml" while the other loads it (CI
// failure of fc24e02, Scenario.OverridesUseScenarioKeys read the other test's
// file). The directory name carries the process id, and the directory is
// removed when the test program ends.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include <unistd.h>

namespace apfsim::test {

// <tmp>/apfsim_<tag>_<pid>, created on first use.
inline std::filesystem::path scratch_dir_for(const std::string& tag, long pid) {
  return std::filesystem::temp_directory_path() / ("apfsim_" + tag + "_" + std::to_string(pid));
}

namespace detail {
inline std::filesystem::path& scratch_root_slot() {
  static std::filesystem::path p;
  return p;
}
struct RemoveScratchRoot : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    if (!scratch_root_slot().empty()) std::filesystem::remove_all(scratch_root_slot(), ec);
  }
};
inline const auto* const kRemoveScratchRoot = ::testing::AddGlobalTestEnvironment(new RemoveScratchRoot);
}  // namespace detail

inline std::filesystem::path scratch_root() {
  auto& p = detail::scratch_root_slot();
  if (p.empty()) {
    p = scratch_dir_for("test", static_cast<long>(::getpid()));
    std::filesystem::create_directories(p);
  }
  return p;
}

// Writes text (bytes as given) to scratch_root()/sub/name; returns the path.
inline std::string write_scratch(const std::string& sub, const std::string& name, const std::string& text) {
  const auto dir = scratch_root() / sub;
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

}  // namespace apfsim::test
