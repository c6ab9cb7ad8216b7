// `apfsim reproduce`: the paper's claims (Sections IV-V) checked over seeds.
// Runs S1-S5 with the modified and the conventional APF as one batch (sensor
// noise on), then checks each claim in every run of its scenario and method.
// A claim is reproduced when it holds in at least 90% of the runs (9 of 10
// seeds); one that holds only in a noiseless run is not. Writes
// DIR/reproduction.md and DIR/reproduction.json beside the batch's own
// results.csv and report.md. See README.md, "Reproduction study".
#pragma once

#include "app/batch.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace apfsim::app {

struct Claim {
  std::string id;         // e.g. s1_conventional_stalls
  std::string statement;  // the paper's claim
  std::string scenario;   // scenario name (its `name` key)
  Method method = Method::kModified;
  std::string check;      // the check, in words
  std::string figure;     // the summary.json field reported as `measured`
  std::function<bool(const BatchRow&)> holds;
};

// The claims, in the order of the tables.
const std::vector<Claim>& paper_claims();
// The scenario files the claims need, relative to the scenario folder.
const std::vector<std::string>& reproduction_scenarios();

struct ClaimResult {
  const Claim* claim = nullptr;
  int runs = 0;
  int holds_in = 0;
  bool holds = false;  // holds_in >= ceil(0.9 runs), runs > 0
  std::optional<double> median, min, max;  // of claim->figure over the runs where it is not null
  int figure_runs = 0;
};

// Checks every claim over the rows of a batch (rows of other scenarios or
// methods are ignored).
std::vector<ClaimResult> evaluate_claims(const std::vector<BatchRow>& rows);
// The fraction of runs a claim must hold in.
constexpr double kClaimHoldsFraction = 0.9;
int runs_needed(int runs);

std::string reproduction_markdown(const std::string& command, const std::vector<std::uint64_t>& seeds,
                                  double noise_std_m, const std::vector<ClaimResult>& results);
std::string reproduction_json(const std::string& command, const std::vector<std::uint64_t>& seeds,
                              double noise_std_m, const std::vector<ClaimResult>& results);

struct ReproduceOptions {
  std::string out_dir;
  std::string scenario_dir;        // where s1_wall.yaml ... s5_experiment.yaml are
  std::vector<std::uint64_t> seeds;
  std::string command;             // apf.command for every run; "" keeps the scenarios' own
  double noise_std_m = 0.01;       // sensor.noise_std for every run
  std::vector<scenario::Override> overrides;  // --set, after the two above
  int jobs = 0;
  bool quiet = false;
  const std::atomic<bool>* interrupt = nullptr;
};

// Returns the exit code (0, 1 output not written, 2 bad input, 130 interrupted).
int run_reproduce(const ReproduceOptions& options);

// The source tree's scenarios/ folder (the default of --scenarios).
std::string default_scenario_dir();

}  // namespace apfsim::app
