// Merging batch directories (the shards of one batch) into one.
#include "app/batch.hpp"

#include "app/files.hpp"
#include "app/report.hpp"
#include "render/bar_plot.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace apfsim::app {

namespace fs = std::filesystem;

int merge_batches(const std::vector<std::string>& dirs, const std::string& out_dir, bool quiet) {
  std::vector<BatchRow> rows;
  std::set<std::string> seen;  // run_dir
  std::vector<std::pair<std::string, std::string>> links;  // source run dir -> run_dir
  std::error_code ec;
  const fs::path out_abs = fs::weakly_canonical(out_dir, ec);
  for (const auto& d : dirs) {
    if (!fs::is_directory(d + "/runs")) {
      std::cerr << "apfsim merge: " << d << ": not a batch directory (no runs/)\n";
      return 2;
    }
    const bool same = fs::weakly_canonical(d, ec) == out_abs;
    std::vector<std::string> found;
    for (auto it = fs::recursive_directory_iterator(d + "/runs", ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      if (it->path().filename() != "summary.json" || !it->is_regular_file()) continue;
      found.push_back(fs::relative(it->path().parent_path(), d, ec).generic_string());
    }
    std::sort(found.begin(), found.end());
    for (const auto& run_dir : found) {
      BatchRow r;
      std::string e;
      if (!read_run_row(d, run_dir, &r, &e)) {
        std::cerr << "apfsim merge: skipping " << e << "\n";
        continue;
      }
      if (!seen.insert(run_dir).second) {
        std::cerr << "apfsim merge: " << d << "/" << run_dir << ": already merged from an earlier directory; skipped\n";
        continue;
      }
      rows.push_back(std::move(r));
      if (!same) links.emplace_back(d + "/" + run_dir, run_dir);
    }
  }
  std::string err;
  if (!make_dirs(out_dir + "/runs", &err)) {
    std::cerr << "apfsim merge: --out " << err << "\n";
    return 2;
  }
  for (const auto& [src, rel] : links) {
    const std::string dst = out_dir + "/" + rel;
    if (fs::exists(dst + "/summary.json")) continue;
    fs::create_directories(dst, ec);
    ec.clear();
    // Hard links where the file system allows them (the files are only ever
    // replaced by rename, never written in place), else copies.
    fs::copy(src, dst, fs::copy_options::recursive | fs::copy_options::create_hard_links | fs::copy_options::skip_existing, ec);
    if (ec) {
      ec.clear();
      fs::copy(src, dst, fs::copy_options::recursive | fs::copy_options::skip_existing, ec);
    }
    if (ec) {
      std::cerr << "apfsim merge: " << dst << ": cannot copy " << src << ": " << ec.message() << "\n";
      return 1;
    }
  }
  if (!write_batch_reports(out_dir, rows, &err)) {
    std::cerr << "apfsim merge: " << err << "\n";
    return 1;
  }
  if (!quiet) {
    fmt::print(stderr, "merge: {} runs from {} directories -> {}/results.csv, report.md, report.png\n", rows.size(),
               dirs.size(), out_dir);
  }
  return 0;
}

}  // namespace apfsim::app
