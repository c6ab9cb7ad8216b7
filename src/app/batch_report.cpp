// Batch results: reading a run's summary.json into a row, results.csv, the Markdown report with its statistics, and report.png.
#include "app/batch.hpp"

#include "app/files.hpp"
#include "app/replay.hpp"
#include "app/report.hpp"
#include "app/summary_json.hpp"
#include "render/bar_plot.hpp"
#include "viewer/replay_page.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

namespace apfsim::app {

namespace fs = std::filesystem;

namespace {

// Reports list methods in registry order: the built-ins first, as the first wave did.
int method_rank(const Method& m) {
  const std::vector<planning::MethodInfo> all = planning::registered_methods();
  for (size_t i = 0; i < all.size(); ++i) {
    if (all[i].name == m.name()) return static_cast<int>(i);
  }
  return static_cast<int>(all.size());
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
  return fmt::format("{:.1f}%", 100.0 * p);
}

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  return fmt::format("{:.{}f}", v, decimals);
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

// Statistics of one (scenario, method) cell of the report.
struct CellStats {
  int n = 0, success = 0, collision = 0, timeout = 0, other = 0;
  std::vector<double> time_to_goal, path_ratio, clearance;
};

CellStats cell_stats(const std::vector<const BatchRow*>& rows) {
  CellStats c;
  for (const BatchRow* r : rows) {
    ++c.n;
    const RunStatus st = r->summary.status;
    if (st == RunStatus::kReachedGoal) {
      ++c.success;
      const RunSummary& m = r->summary;
      if (m.time_to_goal_s && std::isfinite(*m.time_to_goal_s)) c.time_to_goal.push_back(*m.time_to_goal_s);
      if (std::isfinite(m.path_length_m) && std::isfinite(m.planned_length_m) && m.planned_length_m > 0) {
        c.path_ratio.push_back(m.path_length_m / m.planned_length_m);
      }
    } else if (st == RunStatus::kCollision) {
      ++c.collision;
    } else if (st == RunStatus::kTimeout) {
      ++c.timeout;
    } else {
      ++c.other;
    }
    const std::optional<double>& clear = r->summary.min_clearance_m;
    if (clear && std::isfinite(*clear)) c.clearance.push_back(*clear);
  }
  return c;
}

// The scenarios (first-seen order) and the methods (modified, conventional,
// khatib order) of the rows.
void scenarios_and_methods(const std::vector<BatchRow>& rows, std::vector<std::string>* scenarios,
                           std::vector<Method>* methods) {
  for (const auto& row : rows) {
    const RunSummary& r = row.summary;
    if (std::find(scenarios->begin(), scenarios->end(), r.scenario) == scenarios->end()) {
      scenarios->push_back(r.scenario);
    }
    if (std::find(methods->begin(), methods->end(), r.method) == methods->end()) methods->push_back(r.method);
  }
  std::stable_sort(methods->begin(), methods->end(), [](Method a, Method b) { return method_rank(a) < method_rank(b); });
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

}  // namespace

std::optional<double> BatchRow::number(const std::string& key) const { return summary_number(summary, key); }

bool read_run_row(const std::string& batch_dir, const std::string& run_dir, BatchRow* out, std::string* error) {
  const std::string path = batch_dir + "/" + run_dir + "/summary.json";
  Json j;
  switch (read_json_file(path, &j)) {
    case JsonRead::kOk: break;
    case JsonRead::kNotFound: *error = path + ": not found"; return false;
    case JsonRead::kNotJson: *error = path + ": not a summary (malformed JSON)"; return false;
  }
  BatchRow r;
  r.run_dir = run_dir;
  std::string why;
  if (!summary_from_json(j, &r.summary, &why)) {
    *error = path + ": not a summary (" + why + ")";
    return false;
  }
  *out = std::move(r);
  return true;
}

void sort_rows(std::vector<BatchRow>* rows) {
  std::stable_sort(rows->begin(), rows->end(), [](const BatchRow& a, const BatchRow& b) {
    const RunSummary &x = a.summary, &y = b.summary;
    if (x.scenario != y.scenario) return x.scenario < y.scenario;
    if (x.method != y.method) return method_rank(x.method) < method_rank(y.method);
    return x.seed < y.seed;
  });
}

namespace {

// A summary.json value as a results.csv cell: strings as they are, null
// empty, numbers and booleans as written in the file.
std::string csv_value(const Json& v) {
  if (v.is_string()) return csv_cell(v.get<std::string>());
  if (v.is_null()) return "";
  return json_scalar_text(v);
}

}  // namespace

std::string results_csv(const std::vector<BatchRow>& rows) {
  static const std::set<std::string> identity = {"scenario", "method", "seed", "status"};
  std::string csv = "scenario,method,seed,status,run_dir";
  for (const auto& k : summary_keys()) {
    if (!identity.count(k)) csv += "," + k;
  }
  csv += "\n";
  for (const auto& r : rows) {
    const Json j = summary_to_json(r.summary);
    csv += csv_value(j["scenario"]) + "," + csv_value(j["method"]) + "," + csv_value(j["seed"]) + "," +
           csv_value(j["status"]) + "," + csv_cell(r.run_dir);
    for (const auto& k : summary_keys()) {
      if (!identity.count(k)) csv += "," + csv_value(j[k]);
    }
    csv += "\n";
  }
  return csv;
}

std::string report_markdown(const std::vector<BatchRow>& rows_in) {
  std::vector<BatchRow> rows = rows_in;
  sort_rows(&rows);
  std::vector<std::string> scenarios;
  std::vector<Method> methods;
  scenarios_and_methods(rows, &scenarios, &methods);
  std::vector<std::uint64_t> seeds;
  for (const auto& row : rows) seeds.push_back(row.summary.seed);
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
        if (r.summary.method == m && (scenario.empty() || r.summary.scenario == scenario)) cell.push_back(&r);
      }
      if (!cell.empty()) md += table_row(method_name(m), cell_stats(cell));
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
  std::vector<Method> methods;
  scenarios_and_methods(rows, &scenarios, &methods);
  for (const Method& m : methods) spec.series.push_back(method_name(m));
  for (const auto& s : scenarios) {
    render::BarGroup g;
    g.label = s;
    for (const Method& m : methods) {
      std::vector<const BatchRow*> cell;
      for (const auto& r : rows) {
        if (r.summary.scenario == s && r.summary.method == m) cell.push_back(&r);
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
  // report.html: the table in the browser, linking to the replays there are.
  if (viewer::viewer_available() && write_batch_page(dir, error) != 0) return false;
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

}  // namespace apfsim::app
