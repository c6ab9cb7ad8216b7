// Running a batch: the job list against what is complete, the worker threads and the progress line.
#include "app/batch.hpp"
#include "app/batch_internal.hpp"
#include "app/batch_queue.hpp"

#include "app/files.hpp"
#include "app/log_file.hpp"
#include "app/report.hpp"
#include "app/replay.hpp"
#include "render/bar_plot.hpp"
#include "viewer/replay_page.hpp"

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
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace apfsim::app {

namespace fs = std::filesystem;
using batch_detail::kMaxJobs;

namespace {

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m{:02}s", t / 3600, (t / 60) % 60, t % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

// ---------------------------------------------------------------- progress

class Progress {
 public:
  Progress(size_t total, const std::vector<Method>& methods, bool quiet)
      : total_(total), quiet_(quiet), tty_(isatty(fileno(stderr)) != 0), start_(clock::now()), last_(start_) {
    for (const Method& m : methods) names_.push_back(method_name(m));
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
    if (tty_ && shown_ && !quiet_) fmt::print(stderr, "\r{:{}}\r", "", width_);
    fmt::print(stderr, "{}\n", m);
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
      fmt::print(stderr, "\r{}", line);
      if (line.size() < width_) fmt::print(stderr, "{:{}}", "", width_ - line.size());
      width_ = line.size();
      shown_ = true;
      if (final_line) {
        fmt::print(stderr, "\n");
        shown_ = false;
      }
    } else {
      fmt::print(stderr, "{}\n", line);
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

// ---------------------------------------------------------------- batch

namespace {

int bad(const std::string& m) {
  std::cerr << m << "\n";
  return 2;
}

// One invocation of `apfsim batch`: the scenarios validated, the job list
// against what is already complete, the worker threads, the reports.
class BatchRun {
 public:
  explicit BatchRun(const BatchOptions& o) : o_(o) {}

  // 0, or the exit code of a bad request (its message printed).
  int prepare();
  void run_pending();
  int report();

 private:
  Status load(const std::string& path, std::uint64_t seed, scenario::Scenario* s) {
    std::vector<scenario::Override> ov = o_.overrides;
    ov.push_back(scenario::Override{"seed", std::to_string(seed)});
    std::lock_guard<std::mutex> l(load_mu_);
    return scenario::load_scenario(path, ov, s);
  }
  size_t method_index(const Method& m) const {
    return static_cast<size_t>(std::find(o_.methods.begin(), o_.methods.end(), m) - o_.methods.begin());
  }
  bool interrupted() const { return o_.interrupt && o_.interrupt->load(); }
  // Every scenario loads (with the first seed) and has a name of its own.
  int validate_scenarios(std::vector<std::string>* names);
  // Runs whose summary.json is already there are read back, not rerun.
  void read_complete_runs();
  void announce();
  // Flies job i and writes its run directory; false to stop this worker.
  bool run_job(size_t i);
  void worker();
  // The group (scenario and method) of each pending run, numbered in order of first appearance.
  std::vector<size_t> todo_groups() const;

  const BatchOptions& o_;
  std::mutex load_mu_;    // loading is serialized: urdfdom's log level and assimp are process-wide
  std::mutex render_mu_;  // OSMesa contexts are not safe to create concurrently
  std::vector<BatchJob> all_, jobs_;
  std::vector<std::optional<BatchRow>> rows_;
  std::vector<size_t> todo_;
  std::optional<Progress> progress_;
  int jobs_n_ = 1;
  std::optional<BatchQueue> queue_;  // over todo_
  std::atomic<int> write_failures_{0};
  std::mutex done_mu_;
  std::condition_variable done_cv_;
  int running_ = 0;
};

int BatchRun::validate_scenarios(std::vector<std::string>* names) {
  for (const auto& path : o_.scenarios) {
    scenario::Scenario s;
    if (Status st = load(path, o_.seeds.front(), &s); !st.ok()) return bad(st.message);
    if (std::find(names->begin(), names->end(), s.name) != names->end()) {
      return bad("apfsim batch: " + path + ": name '" + s.name + "' is used by another scenario of the batch");
    }
    names->push_back(s.name);
    if (o_.log_rate_hz > 0.0) {
      std::string e;
      if (log_stride_for(o_.log_rate_hz, s.sim.control_rate_hz, &e) == 0) {
        return bad(fmt::format("apfsim batch: --log-rate {:g}: {}: {}", o_.log_rate_hz, path, e));
      }
    }
  }
  return 0;
}

void BatchRun::read_complete_runs() {
  rows_.assign(jobs_.size(), std::nullopt);
  for (size_t i = 0; i < jobs_.size(); ++i) {
    BatchRow r;
    std::string e;
    if (fs::exists(o_.out_dir + "/" + jobs_[i].run_dir + "/summary.json") &&
        read_run_row(o_.out_dir, jobs_[i].run_dir, &r, &e)) {
      progress_->add_done(method_index(jobs_[i].method), r.summary.status == RunStatus::kReachedGoal, true);
      rows_[i] = std::move(r);
    } else {
      todo_.push_back(i);
    }
  }
}

void BatchRun::announce() {
  if (o_.quiet) return;
  std::string m = "batch: " + std::to_string(jobs_.size()) + " runs";
  if (o_.shard_n > 1) {
    m += " (shard " + std::to_string(o_.shard_k) + "/" + std::to_string(o_.shard_n) + " of " +
         std::to_string(all_.size()) + ")";
  }
  m += ", " + std::to_string(jobs_.size() - todo_.size()) + " already complete, " + std::to_string(jobs_n_) +
       " at a time -> " + o_.out_dir;
  progress_->message(m);
}

int BatchRun::prepare() {
  if (o_.out_dir.empty()) return bad("apfsim batch: --out DIR is required");
  if (o_.scenarios.empty()) return bad("apfsim batch: no scenario given");
  if (o_.seeds.empty()) return bad("apfsim batch: no seeds");
  std::vector<std::string> names;
  if (int rc = validate_scenarios(&names); rc != 0) return rc;
  all_ = batch_jobs(o_.scenarios, names, o_.methods, o_.seeds);
  if (all_.size() > kMaxJobs) return bad("apfsim batch: more than " + std::to_string(kMaxJobs) + " runs");
  jobs_ = shard_slice(all_, o_.shard_k, o_.shard_n);
  std::string err;
  if (!make_dirs(o_.out_dir + "/runs", &err)) return bad("apfsim batch: --out " + err);
  progress_.emplace(jobs_.size(), o_.methods, o_.quiet);
  read_complete_runs();
  jobs_n_ = o_.jobs > 0 ? o_.jobs : std::max(1u, std::thread::hardware_concurrency());
  announce();
  return 0;
}

bool BatchRun::run_job(size_t i) {
  const BatchJob& job = jobs_[i];
  const std::string tag = job.scenario_name + " " + method_name(job.method) + " seed " + std::to_string(job.seed);
  auto failed = [&](const std::string& message) {
    progress_->add_error();
    progress_->message("batch: " + tag + ": " + message);
    return true;  // the next job still runs
  };
  scenario::Scenario s;
  if (Status st = load(job.scenario_path, job.seed, &s); !st.ok()) return failed(st.message);
  const std::string dir = o_.out_dir + "/" + job.run_dir;
  std::string e;
  DirLock lock;  // shards sharing one --out have disjoint run directories; two batches into one do not
  if (!make_dirs(dir, &e) || !lock.acquire(dir, &e)) {
    ++write_failures_;
    return failed(e);
  }
  std::string stride_error;
  const int stride = o_.log_rate_hz > 0.0 ? log_stride_for(o_.log_rate_hz, s.sim.control_rate_hz, &stride_error) : 1;
  LogCsvFile log(dir + "/log.csv", std::max(1, stride));
  RunOptions ro;
  ro.method = job.method;
  ro.interrupt = o_.interrupt;
  ro.log_sink = &log;
  ro.keep_log = false;
  RunResult result;
  if (Status st = run_flight(s, ro, &result); !st.ok()) return failed(st.message);
  if (result.summary.status == RunStatus::kInterrupted) return false;  // not a result: rerun it next time
  RenderOptions render;
  render.enabled = o_.render;
  render.width = o_.image_width;
  render.height = o_.image_height;
  bool ok = log.finish(&e);
  if (ok) {
    std::unique_lock<std::mutex> l(render_mu_, std::defer_lock);
    if (o_.render) l.lock();
    ok = write_run_outputs(dir, s, result, render, &e, std::max(1, stride));
  }
  if (ok && o_.render && viewer::viewer_available()) ok = write_replay(dir, &e) == 0;
  BatchRow r;
  if (ok) ok = read_run_row(o_.out_dir, job.run_dir, &r, &e);
  if (!ok) {
    ++write_failures_;
    return failed(e);
  }
  progress_->add_done(method_index(job.method), r.summary.status == RunStatus::kReachedGoal, false);
  rows_[i] = std::move(r);
  done_cv_.notify_all();
  return true;
}

std::vector<size_t> BatchRun::todo_groups() const {
  std::map<std::pair<std::string, std::string>, size_t> ids;
  std::vector<size_t> group_of;
  for (const size_t i : todo_) {
    const auto key = std::make_pair(jobs_[i].scenario_path, method_name(jobs_[i].method));
    group_of.push_back(ids.emplace(key, ids.size()).first->second);
  }
  return group_of;
}

void BatchRun::worker() {
  while (!interrupted()) {
    const std::optional<size_t> t = queue_->next();
    if (!t) break;
    const auto t0 = std::chrono::steady_clock::now();
    const bool go_on = run_job(todo_[*t]);
    queue_->finished(*t, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (!go_on) break;
  }
  std::lock_guard<std::mutex> l(done_mu_);
  --running_;
  done_cv_.notify_all();
}

void BatchRun::run_pending() {
  const int workers =
      static_cast<int>(std::min<size_t>(static_cast<size_t>(jobs_n_), std::max<size_t>(1, todo_.size())));
  queue_.emplace(todo_groups());
  std::vector<std::thread> pool;
  running_ = todo_.empty() ? 0 : workers;
  if (!todo_.empty()) {
    for (int w = 0; w < workers; ++w) pool.emplace_back([this] { worker(); });
  }
  {
    std::unique_lock<std::mutex> l(done_mu_);
    while (running_ > 0) {
      done_cv_.wait_for(l, std::chrono::milliseconds(250));
      l.unlock();
      progress_->tick(false);
      l.lock();
    }
  }
  for (auto& t : pool) t.join();
  progress_->tick(true);
}

int BatchRun::report() {
  std::vector<BatchRow> complete;
  for (auto& r : rows_) {
    if (r) complete.push_back(std::move(*r));
  }
  std::string err;
  if (!write_batch_reports(o_.out_dir, complete, &err)) {
    std::cerr << "apfsim batch: " << err << "\n";
    return 1;
  }
  if (!o_.quiet) {
    fmt::print(stderr, "batch: {} of {} runs complete -> {}/results.csv, report.md, report.png\n", complete.size(),
               jobs_.size(), o_.out_dir);
  }
  if (interrupted()) {
    fmt::print(stderr, "batch: interrupted; rerun the same command to finish the remaining {} runs\n",
               jobs_.size() - complete.size());
    return 130;
  }
  return write_failures_ > 0 ? 1 : 0;
}

}  // namespace

int run_batch(const BatchOptions& o) {
  BatchRun batch(o);
  if (int rc = batch.prepare(); rc != 0) return rc;
  batch.run_pending();
  return batch.report();
}

}  // namespace apfsim::app
