// Running the apfsim executable from the app tests. ctest runs every test
// in its own process, in parallel: each process gets its own scratch
// directory (removed at the end), so no two tests share an output file.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include <sys/wait.h>
#include <unistd.h>

#include "support/scratch_dir.hpp"

namespace apfsim::test {

struct CliResult {
  int code = -1;  // exit code, -1 if killed by a signal
  std::string err, out;
};

// This process's own scratch directory (see support/scratch_dir.hpp).
inline std::filesystem::path tmp_root() { return scratch_root(); }

// An empty directory path under tmp_root() (removed if it exists).
inline std::string fresh_dir(const std::string& name) {
  const std::filesystem::path d = tmp_root() / name;
  std::filesystem::remove_all(d);
  return d.string();
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `apfsim ARGS` (ARGS may hold shell syntax) and captures its output;
// `env`: NAME=VALUE words set for it (empty: none).
inline CliResult run_cli(const std::string& args, const std::string& env = "") {
  const std::string out = (tmp_root() / "stdout.txt").string(), err = (tmp_root() / "stderr.txt").string();
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + std::string(APFSIM_EXE) + " " + args + " >" + out +
                          " 2>" + err;
  const int rc = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.err = slurp(err);
  r.out = slurp(out);
  return r;
}

}  // namespace apfsim::test
