#include "app/reproduce.hpp"

#include "app/files.hpp"
#include "app/json_io.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace apfsim::app {

namespace {

double num(const BatchRow& r, const std::string& key, double otherwise) {
  const std::optional<double> v = r.number(key);
  return v ? *v : otherwise;
}
bool reached(const BatchRow& r) { return r.summary.status == RunStatus::kReachedGoal; }

std::string fixed(double v, int digits = 2) {
  return fmt::format("{:.{}f}", v, digits);
}

}  // namespace

int runs_needed(int runs) { return static_cast<int>(std::ceil(kClaimHoldsFraction * runs - 1e-9)); }

const std::vector<std::string>& reproduction_scenarios() {
  static const std::vector<std::string> v{"s1_wall.yaml", "s2_small_obstacles.yaml", "s3_cylinders.yaml",
                                          "s4_maze.yaml", "s5_experiment.yaml"};
  return v;
}

const std::vector<Claim>& paper_claims() {
  static const std::vector<Claim> claims = {
      {"s1_conventional_stalls",
       "S1: the conventional APF gets stuck in the local minimum and oscillates in x (Figs. 3-4)", "s1_wall",
       Method::kConventional, "not reached, `oscillation` true", "final_distance_m",
       [](const BatchRow& r) { return !reached(r) && r.summary.oscillation; }},
      {"s1_modified_avoids", "S1: the modified APF flies round the wall and reaches the goal, without returning to the trajectory",
       "s1_wall", Method::kModified, "reached, no collision, `returned_to_trajectory` false", "time_to_goal_s",
       [](const BatchRow& r) { return reached(r) && !r.summary.collided && !r.summary.returned_to_trajectory; }},
      {"s1_modified_standoff", "S1: \"flies around the obstacle with a distance of nearly 5 m\"", "s1_wall",
       Method::kModified, "min clearance in [4, 6] m", "min_clearance_m",
       [](const BatchRow& r) {
         const double c = num(r, "min_clearance_m", -1.0);
         return c >= 4.0 && c <= 6.0;
       }},
      {"s2_small_corrections", "S2: small corrections, back on the trajectory before the goal (Fig. 5)",
       "s2_small_obstacles", Method::kModified, "reached, `returned_to_trajectory` true, max deviation <= 3 m",
       "max_deviation_m",
       [](const BatchRow& r) {
         return reached(r) && r.summary.returned_to_trajectory && num(r, "max_deviation_m", 1e9) <= 3.0;
       }},
      {"s3_avoids", "S3: large deviations among the cylinders, no return to the trajectory, the goal reached (Fig. 6)",
       "s3_cylinders", Method::kModified,
       "reached, no collision, `returned_to_trajectory` false, max deviation >= 2 m", "max_deviation_m",
       [](const BatchRow& r) {
         return reached(r) && !r.summary.collided && !r.summary.returned_to_trajectory &&
                num(r, "max_deviation_m", 0.0) >= 2.0;
       }},
      {"s4_avoids", "S4: large deviations in the maze, the goal reached (Fig. 7)", "s4_maze", Method::kModified,
       "reached, no collision", "time_to_goal_s",
       [](const BatchRow& r) { return reached(r) && !r.summary.collided; }},
      {"s5_experiment_avoids", "S5 (Sec. V): the real-world run avoids the wall on its trajectory", "s5_experiment",
       Method::kModified, "reached, no collision", "min_clearance_m",
       [](const BatchRow& r) { return reached(r) && !r.summary.collided; }},
  };
  return claims;
}

std::vector<ClaimResult> evaluate_claims(const std::vector<BatchRow>& rows) {
  std::vector<ClaimResult> out;
  for (const Claim& c : paper_claims()) {
    ClaimResult r;
    r.claim = &c;
    std::vector<double> figures;
    for (const BatchRow& row : rows) {
      if (row.summary.scenario != c.scenario || row.summary.method != c.method) continue;
      ++r.runs;
      if (c.holds(row)) ++r.holds_in;
      if (const std::optional<double> v = row.number(c.figure)) figures.push_back(*v);
    }
    r.holds = r.runs > 0 && r.holds_in >= runs_needed(r.runs);
    r.figure_runs = static_cast<int>(figures.size());
    if (!figures.empty()) {
      r.median = quantile(figures, 0.5);
      r.min = *std::min_element(figures.begin(), figures.end());
      r.max = *std::max_element(figures.begin(), figures.end());
    }
    out.push_back(r);
  }
  return out;
}

namespace {

std::string seed_text(const std::vector<std::uint64_t>& seeds) {
  if (seeds.empty()) return "none";
  bool contiguous = true;
  for (size_t i = 1; i < seeds.size(); ++i) contiguous = contiguous && seeds[i] == seeds[i - 1] + 1;
  if (contiguous && seeds.size() > 2) return std::to_string(seeds.front()) + "-" + std::to_string(seeds.back());
  std::string s;
  for (size_t i = 0; i < seeds.size(); ++i) s += (i ? "," : "") + std::to_string(seeds[i]);
  return s;
}

}  // namespace

std::string reproduction_markdown(const std::string& command, const std::vector<std::uint64_t>& seeds,
                                  double noise_std_m, const std::vector<ClaimResult>& results) {
  std::ostringstream o;
  int reproduced = 0;
  for (const auto& r : results) reproduced += r.holds ? 1 : 0;
  o << "# Reproduction of Batinovic et al.: `apf.command: " << command << "`\n\n";
  o << "Seeds " << seed_text(seeds) << ", sensor noise " << noise_std_m
    << " m. A claim is reproduced when it holds in at least 90% of its runs (" << runs_needed(static_cast<int>(seeds.size()))
    << " of " << seeds.size() << "). **" << reproduced << " of " << results.size() << " claims reproduced.**\n\n";
  o << "| id | claim | run | check | holds in | reproduced | measured: median [min, max] |\n";
  o << "|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    const Claim& c = *r.claim;
    o << "| `" << c.id << "` | " << c.statement << " | " << c.scenario << ", " << method_name(c.method) << " | "
      << c.check << " | " << r.holds_in << "/" << r.runs << " | " << (r.holds ? "yes" : "**no**") << " | ";
    if (r.median) {
      o << "`" << c.figure << "` " << fixed(*r.median) << " [" << fixed(*r.min) << ", " << fixed(*r.max) << "]";
      if (r.figure_runs < r.runs) o << " (" << r.figure_runs << " runs; null in the others)";
    } else {
      o << "`" << c.figure << "` null in every run";
    }
    o << " |\n";
  }
  o << "\nEvery run is in `runs/<scenario>/<method>/seed_<S>/`; `report.md` has the success rates of both methods in every scenario.\n";
  return o.str();
}

std::string reproduction_json(const std::string& command, const std::vector<std::uint64_t>& seeds,
                              double noise_std_m, const std::vector<ClaimResult>& results) {
  Json claims = Json::array();
  for (const auto& r : results) {
    const Claim& c = *r.claim;
    claims.push_back(Json{{"id", c.id},
                          {"statement", c.statement},
                          {"scenario", c.scenario},
                          {"method", method_name(c.method)},
                          {"check", c.check},
                          {"runs", r.runs},
                          {"holds_in", r.holds_in},
                          {"holds", r.holds},
                          {"measured", Json{{"figure", c.figure},
                                            {"runs", r.figure_runs},
                                            {"median", json_number(r.median)},
                                            {"min", json_number(r.min)},
                                            {"max", json_number(r.max)}}}});
  }
  return dump_json(Json{{"command", command},
                        {"seeds", seeds},
                        {"noise_std_m", json_number(noise_std_m)},
                        {"holds_fraction", json_number(kClaimHoldsFraction)},
                        {"claims", claims}});
}

std::string default_scenario_dir() { return std::string(APFSIM_SCENARIO_DIR); }

int run_reproduce(const ReproduceOptions& o) {
  namespace fs = std::filesystem;
  BatchOptions b;
  for (const std::string& f : reproduction_scenarios()) b.scenarios.push_back((fs::path(o.scenario_dir) / f).string());
  // Load once here: a missing or bad scenario is bad input before anything runs,
  // and the names and the resolved command come from the files.
  std::vector<std::string> names;
  std::string command = o.command;
  std::vector<scenario::Override> overrides;
  if (!o.command.empty()) overrides.push_back({"apf.command", o.command});
  overrides.push_back({"sensor.noise_std", fixed(o.noise_std_m, 6)});
  overrides.insert(overrides.end(), o.overrides.begin(), o.overrides.end());
  for (const std::string& path : b.scenarios) {
    scenario::Scenario s;
    if (Status st = scenario::load_scenario(path, overrides, &s); !st.ok()) {
      std::cerr << st.message << "\n";
      return 2;
    }
    names.push_back(s.name);
    if (command.empty()) command = planning::apf_command_name(s.apf.supervisor.command);
  }
  b.overrides = overrides;
  b.methods = {Method::kModified, Method::kConventional};
  b.seeds = o.seeds;
  b.jobs = o.jobs;
  b.out_dir = o.out_dir;
  b.quiet = o.quiet;
  b.interrupt = o.interrupt;
  const int code = run_batch(b);
  if (code != 0) return code;

  std::vector<BatchRow> rows;
  for (const BatchJob& job : batch_jobs(b.scenarios, names, b.methods, b.seeds)) {
    BatchRow row;
    std::string err;
    if (read_run_row(o.out_dir, job.run_dir, &row, &err)) rows.push_back(row);
  }
  const std::vector<ClaimResult> results = evaluate_claims(rows);
  const std::string md = reproduction_markdown(command, o.seeds, o.noise_std_m, results);
  std::string err;
  if (!write_file_atomic(o.out_dir + "/reproduction.md", md, &err) ||
      !write_file_atomic(o.out_dir + "/reproduction.json", reproduction_json(command, o.seeds, o.noise_std_m, results),
                         &err)) {
    std::cerr << "apfsim reproduce: " << err << "\n";
    return 1;
  }
  std::cout << md;
  return 0;
}

}  // namespace apfsim::app
