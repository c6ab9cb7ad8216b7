// Batch job lists: the seed, shard and method parsers, the canonical job order and the shard slices.
#include "app/batch.hpp"
#include "app/batch_internal.hpp"

#include "app/files.hpp"
#include "app/report.hpp"
#include "render/bar_plot.hpp"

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
using batch_detail::kMaxJobs;
using batch_detail::kMaxSeed;
using batch_detail::parse_u64;

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::stringstream ss(s);
  while (std::getline(ss, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.push_back("");
  return out;
}


}  // namespace

namespace batch_detail {

bool parse_u64(const std::string& s, std::uint64_t* v) {
  if (s.empty() || s.size() > 19) return false;
  std::uint64_t r = 0;
  for (const char c : s) {
    if (c < '0' || c > '9') return false;
    r = r * 10 + static_cast<std::uint64_t>(c - '0');
  }
  *v = r;
  return true;
}

}  // namespace batch_detail

// ---------------------------------------------------------------- parsing

bool parse_seed_list(const std::string& text, std::vector<std::uint64_t>* out, std::string* error) {
  out->clear();
  const std::string where = "--seeds " + text + ": ";
  if (text.empty()) {
    *error = where + "expected seeds like 1-200, 7 or 1,3,10-20";
    return false;
  }
  std::set<std::uint64_t> seen;
  for (const std::string& part : split(text, ',')) {
    std::uint64_t a = 0, b = 0;
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      if (!parse_u64(part, &a)) {
        *error = where + "'" + part + "' is not a seed (expected a whole number >= 0, or a range A-B)";
        return false;
      }
      b = a;
    } else if (!parse_u64(part.substr(0, dash), &a) || !parse_u64(part.substr(dash + 1), &b)) {
      *error = where + "'" + part + "' is not a range A-B of whole numbers >= 0";
      return false;
    }
    if (b < a) {
      *error = where + "range end " + std::to_string(b) + " is before its start " + std::to_string(a);
      return false;
    }
    if (b > kMaxSeed) {
      *error = where + "seeds must be <= " + std::to_string(kMaxSeed);
      return false;
    }
    if (b - a >= kMaxJobs || out->size() + (b - a + 1) > kMaxJobs) {
      *error = where + "more than " + std::to_string(kMaxJobs) + " seeds";
      return false;
    }
    for (std::uint64_t s = a; s <= b; ++s) {
      if (!seen.insert(s).second) {
        *error = where + "seed " + std::to_string(s) + " is given twice";
        return false;
      }
      out->push_back(s);
    }
  }
  return true;
}

bool parse_shard(const std::string& text, int* k, int* n, std::string* error) {
  const auto slash = text.find('/');
  std::uint64_t a = 0, b = 0;
  if (slash == std::string::npos || !parse_u64(text.substr(0, slash), &a) || !parse_u64(text.substr(slash + 1), &b)) {
    *error = "--shard " + text + ": expected K/N (e.g. 2/8, K from 1 to N)";
    return false;
  }
  if (b < 1 || b > 1000000) {
    *error = "--shard " + text + ": N must be from 1 to 1000000";
    return false;
  }
  if (a < 1 || a > b) {
    *error = "--shard " + text + ": K must be from 1 to N = " + std::to_string(b) + " (shards are 1-based)";
    return false;
  }
  *k = static_cast<int>(a);
  *n = static_cast<int>(b);
  return true;
}

bool parse_method_list(const std::string& text, std::vector<Method>* out, std::string* error) {
  out->clear();
  std::set<std::string> seen;
  for (const std::string& m : split(text, ',')) {
    Method x;
    if (!parse_method(m, &x)) {
      *error = "--methods " + text + ": unknown method '" + m + "' (expected " + method_names_or() + ")";
      return false;
    }
    if (!seen.insert(m).second) {
      *error = "--methods " + text + ": method '" + m + "' is given twice";
      return false;
    }
    out->push_back(x);
  }
  if (out->empty()) {
    *error = "--methods " + text + ": expected one or more of modified, conventional, khatib";
    return false;
  }
  return true;
}

// ---------------------------------------------------------------- jobs

std::vector<BatchJob> batch_jobs(const std::vector<std::string>& scenario_paths,
                                 const std::vector<std::string>& scenario_names, const std::vector<Method>& methods,
                                 const std::vector<std::uint64_t>& seeds) {
  std::vector<BatchJob> jobs;
  for (const std::uint64_t seed : seeds) {
    for (size_t i = 0; i < scenario_paths.size(); ++i) {
      for (const Method& m : methods) {
        BatchJob j;
        j.scenario_path = scenario_paths[i];
        j.scenario_name = scenario_names[i];
        j.method = m;
        j.seed = seed;
        j.run_dir = "runs/" + j.scenario_name + "/" + method_name(m) + "/seed_" + std::to_string(seed);
        jobs.push_back(std::move(j));
      }
    }
  }
  return jobs;
}

std::vector<BatchJob> shard_slice(const std::vector<BatchJob>& all, int k, int n) {
  const size_t t = all.size();
  const size_t a = t * static_cast<size_t>(k - 1) / static_cast<size_t>(n);
  const size_t b = t * static_cast<size_t>(k) / static_cast<size_t>(n);
  return std::vector<BatchJob>(all.begin() + static_cast<std::ptrdiff_t>(a), all.begin() + static_cast<std::ptrdiff_t>(b));
}

// ---------------------------------------------------------------- rows

}  // namespace apfsim::app
