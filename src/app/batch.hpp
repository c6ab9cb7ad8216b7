// Batches: the cross product of scenarios, methods and seeds, run in
// parallel threads (run_flight is reentrant: every run builds its own Bullet
// world, Embree caster and MPC), each into DIR/runs/<scenario>/<method>/seed_<S>/,
// with results.csv, report.md (success rates with 95% Wilson intervals) and
// report.png. A run directory is complete iff its summary.json exists
// (written last, atomically), so an interrupted batch resumes where it
// stopped; --shard K/N runs one contiguous slice of the job list, and
// merge joins the slices. See README.md, "Batches".
#pragma once

#include "app/flight.hpp"
#include "scenario/scenario.hpp"

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apfsim::app {

// "1-200", "7", "1,3,10-20" (ascending ranges, no repeats, 0 .. 2^53).
bool parse_seed_list(const std::string& text, std::vector<std::uint64_t>* out, std::string* error);
// "K/N" with 1 <= K <= N (1-based, like `sbatch --array=1-N`).
bool parse_shard(const std::string& text, int* k, int* n, std::string* error);
// "modified,conventional,khatib" (any non-empty subset, no repeats).
bool parse_method_list(const std::string& text, std::vector<Method>* out, std::string* error);

struct BatchJob {
  std::string scenario_path;   // as given
  std::string scenario_name;   // its `name`
  Method method = Method::kModified;
  std::uint64_t seed = 1;
  std::string run_dir;         // relative to the batch directory: runs/<name>/<method>/seed_<S>
};

// The job list in its canonical order: seed-major, then scenario (as given),
// then method (as given). Shard K of N is the contiguous block
// [floor((K-1) T / N), floor(K T / N)) of the T jobs.
std::vector<BatchJob> batch_jobs(const std::vector<std::string>& scenario_paths,
                                 const std::vector<std::string>& scenario_names, const std::vector<Method>& methods,
                                 const std::vector<std::uint64_t>& seeds);
std::vector<BatchJob> shard_slice(const std::vector<BatchJob>& all, int k, int n);

// One finished run of a batch: where it is and its summary.json.
struct BatchRow {
  std::string run_dir;  // relative to the batch directory
  RunSummary summary;
  // A numeric summary field by key (see summary_number).
  std::optional<double> number(const std::string& key) const;
};

// Reads a run directory's summary.json into a row. False if it is missing
// or malformed (the run is then not complete).
bool read_run_row(const std::string& batch_dir, const std::string& run_dir, BatchRow* out, std::string* error);

// The rows sorted by scenario name, method (modified, conventional, khatib)
// and seed: the order of results.csv and of the report.
void sort_rows(std::vector<BatchRow>* rows);
std::string results_csv(const std::vector<BatchRow>& rows);
std::string report_markdown(const std::vector<BatchRow>& rows);
// results.csv, report.md and report.png into dir.
bool write_batch_reports(const std::string& dir, const std::vector<BatchRow>& rows, std::string* error);

struct Interval {
  double lo = 0.0, hi = 1.0;
};
// The Wilson score interval of a binomial proportion (z = 1.96: 95%).
Interval wilson_interval(int successes, int n, double z = 1.959963984540054);
// Linear interpolation between order statistics (type 7); NaN when empty.
double quantile(std::vector<double> values, double p);

struct BatchOptions {
  std::vector<std::string> scenarios;
  std::vector<scenario::Override> overrides;  // --set, applied to every scenario (the seed comes after)
  std::vector<Method> methods{Method::kModified, Method::kConventional, Method::kKhatib};
  std::vector<std::uint64_t> seeds;
  int jobs = 0;                // 0: std::thread::hardware_concurrency()
  int shard_k = 1, shard_n = 1;
  bool render = false;         // images per run (serialized: one OSMesa context at a time)
  int image_width = 1600, image_height = 1200;
  double log_rate_hz = 0.0;    // log.csv rows per second; 0: every control tick (checked per scenario)
  bool quiet = false;          // no progress line
  std::string out_dir;
  const std::atomic<bool>* interrupt = nullptr;  // SIGINT/SIGTERM: finish nothing new, keep what is complete
};

// Runs the batch; returns the exit code (0 done, 1 an output could not be
// written, 2 bad input, 130 interrupted). Messages go to stderr.
int run_batch(const BatchOptions& options);

// Joins batch directories (their runs/) into out: hard links (or copies)
// the run directories and writes the reports over the union. Returns the
// exit code.
int merge_batches(const std::vector<std::string>& dirs, const std::string& out_dir, bool quiet);

}  // namespace apfsim::app
