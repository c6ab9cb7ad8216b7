#include "app/batch.hpp"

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

namespace {

constexpr std::uint64_t kMaxSeed = std::uint64_t{1} << 53;  // the loader's limit
constexpr size_t kMaxJobs = 10000000;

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

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::stringstream ss(s);
  while (std::getline(ss, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.push_back("");
  return out;
}

int method_rank(const std::string& m) {
  if (m == "modified") return 0;
  if (m == "conventional") return 1;
  if (m == "khatib") return 2;
  return 3;
}

// ---------------------------------------------------------------- summary.json

// Reads the flat JSON object summary_json writes: string, number, boolean
// and null values. Numbers, booleans and null keep their text ("" for null).
bool parse_flat_json(const std::string& t, std::vector<std::pair<std::string, std::string>>* out) {
  size_t i = 0;
  auto ws = [&] {
    while (i < t.size() && (t[i] == ' ' || t[i] == '\n' || t[i] == '\r' || t[i] == '\t')) ++i;
  };
  auto str = [&](std::string* s) {
    if (i >= t.size() || t[i] != '"') return false;
    ++i;
    s->clear();
    while (i < t.size() && t[i] != '"') {
      if (t[i] == '\\') {
        if (++i >= t.size()) return false;
        const char e = t[i];
        if (e == 'n') *s += '\n';
        else if (e == 'r') *s += '\r';
        else if (e == 't') *s += '\t';
        else if (e == 'u') {
          if (i + 4 >= t.size()) return false;
          const unsigned cp = static_cast<unsigned>(std::strtoul(t.substr(i + 1, 4).c_str(), nullptr, 16));
          *s += static_cast<char>(cp < 0x80 ? cp : '?');
          i += 4;
        } else {
          *s += e;
        }
        ++i;
      } else {
        *s += t[i++];
      }
    }
    if (i >= t.size()) return false;
    ++i;
    return true;
  };
  ws();
  if (i >= t.size() || t[i] != '{') return false;
  ++i;
  ws();
  if (i < t.size() && t[i] == '}') return true;
  while (true) {
    ws();
    std::string k, v;
    if (!str(&k)) return false;
    ws();
    if (i >= t.size() || t[i] != ':') return false;
    ++i;
    ws();
    if (i < t.size() && t[i] == '"') {
      if (!str(&v)) return false;
    } else {
      const size_t b = i;
      while (i < t.size() && t[i] != ',' && t[i] != '}' && t[i] != '\n' && t[i] != ' ') ++i;
      v = t.substr(b, i - b);
      if (v.empty()) return false;
      if (v == "null") v.clear();
    }
    out->emplace_back(k, v);
    ws();
    if (i >= t.size()) return false;
    if (t[i] == ',') {
      ++i;
      continue;
    }
    if (t[i] == '}') return true;
    return false;
  }
}

// The summary.json keys in the order summary_json writes them.
const std::vector<std::string>& summary_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::pair<std::string, std::string>> kv;
    parse_flat_json(summary_json(RunSummary{}), &kv);
    std::vector<std::string> k;
    for (const auto& p : kv) k.push_back(p.first);
    return k;
  }();
  return keys;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string r = "\"";
  for (const char c : s) {
    if (c == '"') r += "\"\"";
    else if (c == '\n' || c == '\r') r += ' ';
    else r += c;
  }
  return r + "\"";
}

std::string pct(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * p);
  return buf;
}

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// "1-5, 9, 12-20"
std::string seed_ranges(std::vector<std::uint64_t> seeds) {
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  std::string out;
  for (size_t i = 0; i < seeds.size();) {
    size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(seeds[i]);
    if (j > i) out += "-" + std::to_string(seeds[j]);
    i = j + 1;
  }
  return out;
}

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[64];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm%02lds", t / 3600, (t / 60) % 60, t % 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

// Statistics of one (scenario, method) cell of the report.
struct CellStats {
  int n = 0, success = 0, collision = 0, timeout = 0, other = 0;
  std::vector<double> time_to_goal, path_ratio, clearance;
};

CellStats cell_stats(const std::vector<const BatchRow*>& rows) {
  CellStats c;
  for (const BatchRow* r : rows) {
    ++c.n;
    if (r->status == "reached_goal") {
      ++c.success;
      if (auto t = r->number("time_to_goal_s")) c.time_to_goal.push_back(*t);
      const auto len = r->number("path_length_m"), plan = r->number("planned_length_m");
      if (len && plan && *plan > 0) c.path_ratio.push_back(*len / *plan);
    } else if (r->status == "collision") {
      ++c.collision;
    } else if (r->status == "timeout") {
      ++c.timeout;
    } else {
      ++c.other;
    }
    if (auto m = r->number("min_clearance_m")) c.clearance.push_back(*m);
  }
  return c;
}

std::string table_header() {
  return "| method | runs | success [95% CI] | collision | timeout | other | time to goal median / p90 (s) | "
         "path ratio (median) | min clearance median / min (m) |\n"
         "|---|---:|---|---:|---:|---:|---:|---:|---:|\n";
}

std::string table_row(const std::string& method, const CellStats& c) {
  const double n = std::max(1, c.n);
  const Interval w = wilson_interval(c.success, c.n);
  std::string r = "| " + method + " | " + std::to_string(c.n) + " | " + pct(c.success / n) + " [" +
                  num(100.0 * w.lo, 1) + ", " + num(100.0 * w.hi, 1) + "] | " + pct(c.collision / n) + " | " +
                  pct(c.timeout / n) + " | " + pct(c.other / n) + " | ";
  r += num(quantile(c.time_to_goal, 0.5), 1) + " / " + num(quantile(c.time_to_goal, 0.9), 1) + " | ";
  r += num(quantile(c.path_ratio, 0.5), 3) + " | ";
  const double mn = c.clearance.empty() ? std::nan("") : *std::min_element(c.clearance.begin(), c.clearance.end());
  r += num(quantile(c.clearance, 0.5), 2) + " / " + num(mn, 2) + " |\n";
  return r;
}

// ---------------------------------------------------------------- progress

class Progress {
 public:
  Progress(size_t total, const std::vector<Method>& methods, bool quiet)
      : total_(total), quiet_(quiet), tty_(isatty(fileno(stderr)) != 0), start_(clock::now()), last_(start_) {
    for (Method m : methods) names_.push_back(method_name(m));
    ok_.assign(names_.size(), 0);
    done_m_.assign(names_.size(), 0);
  }

  // Runs complete before this invocation (read back, not timed).
  void add_done(size_t method_index, bool success, bool previous) {
    std::lock_guard<std::mutex> l(mu_);
    ++done_;
    if (previous) ++previous_;
    ++done_m_[method_index];
    if (success) ++ok_[method_index];
  }
  void add_error() {
    std::lock_guard<std::mutex> l(mu_);
    ++errors_;
  }

  // A message above the progress line.
  void message(const std::string& m) {
    std::lock_guard<std::mutex> l(mu_);
    if (tty_ && shown_ && !quiet_) std::fprintf(stderr, "\r%*s\r", static_cast<int>(width_), "");
    std::fprintf(stderr, "%s\n", m.c_str());
    shown_ = false;
  }

  void tick(bool final_line) {
    if (quiet_) return;
    std::lock_guard<std::mutex> l(mu_);
    const auto now = clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    const size_t step = std::max<size_t>(1, total_ / 20);
    if (!final_line) {
      if (tty_ && since < 0.5) return;
      if (!tty_ && !(done_ != last_done_ && (since >= 5.0 || done_ >= last_done_ + step))) return;
    }
    const std::string line = text(now);
    if (final_line && !tty_ && done_ == last_done_) return;  // the last line already said it
    last_ = now;
    last_done_ = done_;
    if (tty_) {
      std::fprintf(stderr, "\r%s", line.c_str());
      if (line.size() < width_) std::fprintf(stderr, "%*s", static_cast<int>(width_ - line.size()), "");
      width_ = line.size();
      shown_ = true;
      if (final_line) {
        std::fprintf(stderr, "\n");
        shown_ = false;
      }
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }

 private:
  using clock = std::chrono::steady_clock;

  std::string text(clock::time_point now) const {
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const size_t fresh = done_ - previous_;
    const size_t left = total_ - std::min(total_, done_ + errors_);
    std::string s = "batch: " + std::to_string(done_) + "/" + std::to_string(total_) + " runs";
    if (total_ > 0) s += " (" + std::to_string(100 * done_ / total_) + "%)";
    s += ", " + duration_text(elapsed) + " elapsed";
    if (left == 0) s += ", done";
    else if (fresh > 0) s += ", ~" + duration_text(elapsed / static_cast<double>(fresh) * static_cast<double>(left)) + " left";
    else s += ", ? left";
    s += " | success:";
    for (size_t i = 0; i < names_.size(); ++i) {
      s += (i ? ", " : " ") + names_[i] + " " + std::to_string(ok_[i]) + "/" + std::to_string(done_m_[i]);
    }
    if (errors_) s += " | " + std::to_string(errors_) + " errors";
    return s;
  }

  std::mutex mu_;
  size_t total_;
  bool quiet_, tty_;
  clock::time_point start_, last_;
  std::vector<std::string> names_;
  std::vector<size_t> ok_, done_m_;
  size_t done_ = 0, previous_ = 0, errors_ = 0, last_done_ = static_cast<size_t>(-1);
  size_t width_ = 0;
  bool shown_ = false;
};

}  // namespace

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
      *error = "--methods " + text + ": unknown method '" + m + "' (expected modified, conventional or khatib)";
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
      for (const Method m : methods) {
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

std::optional<double> BatchRow::number(const std::string& key) const {
  const auto it = fields.find(key);
  if (it == fields.end() || it->second.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

bool read_run_row(const std::string& batch_dir, const std::string& run_dir, BatchRow* out, std::string* error) {
  const std::string path = batch_dir + "/" + run_dir + "/summary.json";
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": not found";
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  std::vector<std::pair<std::string, std::string>> kv;
  if (!parse_flat_json(ss.str(), &kv)) {
    *error = path + ": not a summary (malformed JSON)";
    return false;
  }
  *out = BatchRow{};
  out->run_dir = run_dir;
  for (auto& p : kv) out->fields[p.first] = p.second;
  out->scenario = out->fields["scenario"];
  out->method = out->fields["method"];
  out->status = out->fields["status"];
  std::uint64_t seed = 0;
  if (out->scenario.empty() || out->method.empty() || out->status.empty() || !parse_u64(out->fields["seed"], &seed)) {
    *error = path + ": not a summary (no scenario, method, seed or status)";
    return false;
  }
  out->seed = seed;
  return true;
}

void sort_rows(std::vector<BatchRow>* rows) {
  std::stable_sort(rows->begin(), rows->end(), [](const BatchRow& a, const BatchRow& b) {
    if (a.scenario != b.scenario) return a.scenario < b.scenario;
    const int ra = method_rank(a.method), rb = method_rank(b.method);
    if (ra != rb) return ra < rb;
    if (a.method != b.method) return a.method < b.method;
    return a.seed < b.seed;
  });
}

std::string results_csv(const std::vector<BatchRow>& rows) {
  static const std::set<std::string> identity = {"scenario", "method", "seed", "status"};
  std::string csv = "scenario,method,seed,status,run_dir";
  for (const auto& k : summary_keys()) {
    if (!identity.count(k)) csv += "," + k;
  }
  csv += "\n";
  for (const auto& r : rows) {
    csv += csv_cell(r.scenario) + "," + csv_cell(r.method) + "," + std::to_string(r.seed) + "," + csv_cell(r.status) +
           "," + csv_cell(r.run_dir);
    for (const auto& k : summary_keys()) {
      if (identity.count(k)) continue;
      const auto it = r.fields.find(k);
      csv += "," + (it == r.fields.end() ? std::string() : csv_cell(it->second));
    }
    csv += "\n";
  }
  return csv;
}

std::string report_markdown(const std::vector<BatchRow>& rows_in) {
  std::vector<BatchRow> rows = rows_in;
  sort_rows(&rows);
  std::vector<std::string> scenarios, methods;
  std::vector<std::uint64_t> seeds;
  for (const auto& r : rows) {
    if (std::find(scenarios.begin(), scenarios.end(), r.scenario) == scenarios.end()) scenarios.push_back(r.scenario);
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
    seeds.push_back(r.seed);
  }
  std::stable_sort(methods.begin(), methods.end(),
                   [](const std::string& a, const std::string& b) { return method_rank(a) < method_rank(b); });
  std::string md = "# Batch report\n\n";
  md += std::to_string(rows.size()) + " runs: " + std::to_string(scenarios.size()) + " scenario" +
        (scenarios.size() == 1 ? "" : "s") + " x " + std::to_string(methods.size()) + " method" +
        (methods.size() == 1 ? "" : "s") + ", seeds " + (seeds.empty() ? std::string("none") : seed_ranges(seeds)) +
        ".\n\n";
  md += "Success is `reached_goal`, with its 95% Wilson score interval in percent. *Other* is `diverged` "
        "(or any status but reached_goal, collision and timeout). Time to goal and the path length ratio "
        "(flown / planned length) are over the successful runs; the minimum clearance is over all runs.\n";
  auto section = [&](const std::string& title, const std::string& scenario) {
    md += "\n## " + title + "\n\n" + table_header();
    for (const auto& m : methods) {
      std::vector<const BatchRow*> cell;
      for (const auto& r : rows) {
        if (r.method == m && (scenario.empty() || r.scenario == scenario)) cell.push_back(&r);
      }
      if (!cell.empty()) md += table_row(m, cell_stats(cell));
    }
  };
  for (const auto& s : scenarios) section(s, s);
  if (scenarios.size() > 1) section("All scenarios", "");
  return md;
}

bool write_batch_reports(const std::string& dir, const std::vector<BatchRow>& rows_in, std::string* error) {
  std::vector<BatchRow> rows = rows_in;
  sort_rows(&rows);
  if (!write_file_atomic(dir + "/results.csv", results_csv(rows), error)) return false;
  if (!write_file_atomic(dir + "/report.md", report_markdown(rows), error)) return false;
  // report.png: success rate per method, grouped by scenario.
  render::BarPlotSpec spec;
  spec.title = "Success rate per method (95% Wilson score interval)";
  spec.y_label = "runs that reached the goal";
  spec.percent = true;
  spec.y_min = 0.0;
  spec.y_max = 1.1;
  std::vector<std::string> scenarios;
  for (const auto& r : rows) {
    if (std::find(scenarios.begin(), scenarios.end(), r.scenario) == scenarios.end()) scenarios.push_back(r.scenario);
    if (std::find(spec.series.begin(), spec.series.end(), r.method) == spec.series.end()) spec.series.push_back(r.method);
  }
  std::stable_sort(spec.series.begin(), spec.series.end(),
                   [](const std::string& a, const std::string& b) { return method_rank(a) < method_rank(b); });
  for (const auto& s : scenarios) {
    render::BarGroup g;
    g.label = s;
    for (const auto& m : spec.series) {
      std::vector<const BatchRow*> cell;
      for (const auto& r : rows) {
        if (r.scenario == s && r.method == m) cell.push_back(&r);
      }
      const CellStats c = cell_stats(cell);
      if (c.n == 0) {
        g.values.push_back(std::nan(""));
        g.lo.push_back(std::nan(""));
        g.hi.push_back(std::nan(""));
        g.annotations.emplace_back();
        continue;
      }
      const Interval w = wilson_interval(c.success, c.n);
      g.values.push_back(static_cast<double>(c.success) / c.n);
      g.lo.push_back(w.lo);
      g.hi.push_back(w.hi);
      g.annotations.push_back(num(100.0 * c.success / c.n, 1) + "% (n=" + std::to_string(c.n) + ")");
    }
    spec.groups.push_back(std::move(g));
  }
  render::PlotOptions po;
  po.width = 1600;
  po.height = 1000;
  const std::string tmp = dir + "/report.png.tmp.png";
  if (Status st = render::write_bar_plot_png(tmp, spec, po); !st.ok()) {
    *error = dir + "/report.png: " + st.message;
    return false;
  }
  std::error_code ec;
  fs::rename(tmp, dir + "/report.png", ec);
  if (ec) {
    *error = dir + "/report.png: rename failed: " + ec.message();
    return false;
  }
  return true;
}

Interval wilson_interval(int successes, int n, double z) {
  if (n <= 0) return Interval{0.0, 1.0};
  const double nn = n, p = successes / nn, z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double center = (p + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  return Interval{std::max(0.0, center - half), std::min(1.0, center + half)};
}

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * std::clamp(p, 0.0, 1.0);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// ---------------------------------------------------------------- batch

int run_batch(const BatchOptions& o) {
  auto bad = [](const std::string& m) {
    std::cerr << m << "\n";
    return 2;
  };
  if (o.out_dir.empty()) return bad("apfsim batch: --out DIR is required");
  if (o.scenarios.empty()) return bad("apfsim batch: no scenario given");
  if (o.seeds.empty()) return bad("apfsim batch: no seeds");
  // Validate every scenario once (with the first seed) and learn its name.
  std::vector<std::string> names;
  std::mutex load_mu;  // loading is serialized: urdfdom's log level and assimp are process-wide
  auto load = [&](const std::string& path, std::uint64_t seed, scenario::Scenario* s) {
    std::vector<scenario::Override> ov = o.overrides;
    ov.push_back(scenario::Override{"seed", std::to_string(seed)});
    std::lock_guard<std::mutex> l(load_mu);
    return scenario::load_scenario(path, ov, s);
  };
  for (const auto& path : o.scenarios) {
    scenario::Scenario s;
    if (Status st = load(path, o.seeds.front(), &s); !st.ok()) return bad(st.message);
    if (std::find(names.begin(), names.end(), s.name) != names.end()) {
      return bad("apfsim batch: " + path + ": name '" + s.name + "' is used by another scenario of the batch");
    }
    names.push_back(s.name);
    if (o.log_rate_hz > 0.0) {
      std::string e;
      if (log_stride_for(o.log_rate_hz, s.sim.control_rate_hz, &e) == 0) {
        char hz[32];
        std::snprintf(hz, sizeof hz, "%g", o.log_rate_hz);
        return bad("apfsim batch: --log-rate " + std::string(hz) + ": " + path + ": " + e);
      }
    }
  }
  const std::vector<BatchJob> all = batch_jobs(o.scenarios, names, o.methods, o.seeds);
  if (all.size() > kMaxJobs) return bad("apfsim batch: more than " + std::to_string(kMaxJobs) + " runs");
  const std::vector<BatchJob> jobs = shard_slice(all, o.shard_k, o.shard_n);
  std::string err;
  if (!make_dirs(o.out_dir + "/runs", &err)) return bad("apfsim batch: --out " + err);

  auto method_index = [&](Method m) {
    return static_cast<size_t>(std::find(o.methods.begin(), o.methods.end(), m) - o.methods.begin());
  };
  Progress progress(jobs.size(), o.methods, o.quiet);
  std::vector<std::optional<BatchRow>> rows(jobs.size());
  std::vector<size_t> todo;
  for (size_t i = 0; i < jobs.size(); ++i) {
    BatchRow r;
    std::string e;
    if (fs::exists(o.out_dir + "/" + jobs[i].run_dir + "/summary.json") && read_run_row(o.out_dir, jobs[i].run_dir, &r, &e)) {
      progress.add_done(method_index(jobs[i].method), r.status == "reached_goal", true);
      rows[i] = std::move(r);
    } else {
      todo.push_back(i);
    }
  }
  const int jobs_n = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  const int workers = static_cast<int>(std::min<size_t>(static_cast<size_t>(jobs_n), std::max<size_t>(1, todo.size())));
  if (!o.quiet) {
    std::string m = "batch: " + std::to_string(jobs.size()) + " runs";
    if (o.shard_n > 1) m += " (shard " + std::to_string(o.shard_k) + "/" + std::to_string(o.shard_n) + " of " +
                            std::to_string(all.size()) + ")";
    m += ", " + std::to_string(jobs.size() - todo.size()) + " already complete, " + std::to_string(jobs_n) +
         " at a time -> " + o.out_dir;
    progress.message(m);
  }

  std::atomic<size_t> next{0};
  std::atomic<int> write_failures{0};
  std::mutex render_mu;  // OSMesa contexts are not safe to create concurrently
  std::mutex done_mu;
  std::condition_variable done_cv;
  int running = workers;
  auto interrupted = [&] { return o.interrupt && o.interrupt->load(); };
  auto worker = [&] {
    while (!interrupted()) {
      const size_t t = next.fetch_add(1);
      if (t >= todo.size()) break;
      const size_t i = todo[t];
      const BatchJob& job = jobs[i];
      const std::string tag = job.scenario_name + " " + method_name(job.method) + " seed " + std::to_string(job.seed);
      scenario::Scenario s;
      if (Status st = load(job.scenario_path, job.seed, &s); !st.ok()) {
        progress.add_error();
        progress.message("batch: " + tag + ": " + st.message);
        continue;
      }
      RunOptions ro;
      ro.method = job.method;
      ro.interrupt = o.interrupt;
      RunResult result;
      if (Status st = run_flight(s, ro, &result); !st.ok()) {
        progress.add_error();
        progress.message("batch: " + tag + ": " + st.message);
        continue;
      }
      if (result.summary.status == RunStatus::kInterrupted) break;  // not a result: rerun it next time
      const std::string dir = o.out_dir + "/" + job.run_dir;
      RenderOptions render;
      render.enabled = o.render;
      render.width = o.image_width;
      render.height = o.image_height;
      std::string e;
      bool ok = make_dirs(dir, &e);
      if (ok) {
        std::unique_lock<std::mutex> l(render_mu, std::defer_lock);
        if (o.render) l.lock();
        std::string stride_error;
        const int stride = o.log_rate_hz > 0.0 ? log_stride_for(o.log_rate_hz, s.sim.control_rate_hz, &stride_error) : 1;
        ok = write_run_outputs(dir, s, result, render, &e, std::max(1, stride));
      }
      BatchRow r;
      if (ok) ok = read_run_row(o.out_dir, job.run_dir, &r, &e);
      if (!ok) {
        ++write_failures;
        progress.add_error();
        progress.message("batch: " + tag + ": " + e);
        continue;
      }
      progress.add_done(method_index(job.method), r.status == "reached_goal", false);
      rows[i] = std::move(r);
      done_cv.notify_all();
    }
    std::lock_guard<std::mutex> l(done_mu);
    --running;
    done_cv.notify_all();
  };
  std::vector<std::thread> pool;
  if (!todo.empty()) {
    for (int w = 0; w < workers; ++w) pool.emplace_back(worker);
  } else {
    running = 0;
  }
  {
    std::unique_lock<std::mutex> l(done_mu);
    while (running > 0) {
      done_cv.wait_for(l, std::chrono::milliseconds(250));
      l.unlock();
      progress.tick(false);
      l.lock();
    }
  }
  for (auto& t : pool) t.join();
  progress.tick(true);

  std::vector<BatchRow> complete;
  for (auto& r : rows) {
    if (r) complete.push_back(std::move(*r));
  }
  if (!write_batch_reports(o.out_dir, complete, &err)) {
    std::cerr << "apfsim batch: " << err << "\n";
    return 1;
  }
  if (!o.quiet) {
    std::fprintf(stderr, "batch: %zu of %zu runs complete -> %s/results.csv, report.md, report.png\n",
                 complete.size(), jobs.size(), o.out_dir.c_str());
  }
  if (interrupted()) {
    std::fprintf(stderr, "batch: interrupted; rerun the same command to finish the remaining %zu runs\n",
                 jobs.size() - complete.size());
    return 130;
  }
  return write_failures > 0 ? 1 : 0;
}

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
    std::fprintf(stderr, "merge: %zu runs from %zu directories -> %s/results.csv, report.md, report.png\n", rows.size(),
                 dirs.size(), out_dir.c_str());
  }
  return 0;
}

}  // namespace apfsim::app
