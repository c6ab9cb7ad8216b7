// Running a batch: the job list against what is complete, the worker threads and the progress line.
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

namespace {

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[64];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm%02lds", t / 3600, (t / 60) % 60, t % 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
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
      progress.add_done(method_index(jobs[i].method), r.summary.status == RunStatus::kReachedGoal, true);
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
      progress.add_done(method_index(job.method), r.summary.status == RunStatus::kReachedGoal, false);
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

}  // namespace apfsim::app
