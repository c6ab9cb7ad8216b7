// log.csv streamed during the flight (app/log_file.hpp) and the bounded
// series the images are drawn from (app/run_series.hpp): a long run keeps
// neither every row nor every image sample in memory, and its files are the
// ones the in-memory path writes.
#include "app/flight.hpp"
#include "app/log_file.hpp"
#include "app/run_dir.hpp"
#include "app/run_series.hpp"
#include "cli_util.hpp"
#include "test_util.hpp"

#include <csignal>
#include <thread>

using namespace apfsim;
namespace fs = std::filesystem;

namespace {

app::LogRow row(int k) {
  app::LogRow r;
  r.t_s = 0.01 * k;
  r.p_W_m = Vec3(k, 2.0 * k, 3.0);
  r.f_t_norm = k;
  r.apf_active = k % 3 == 0;
  return r;
}

}  // namespace

TEST(BoundedSeries, KeepsEveryRowUpToItsCapacityThenHalvesAndAlwaysTheLast) {
  app::BoundedSeries full(16);
  for (int k = 0; k < 16; ++k) full.add(row(k));
  const app::RunSeries all = std::move(full).finish();
  ASSERT_EQ(all.size(), 16u);
  for (int k = 0; k < 16; ++k) EXPECT_EQ(all.t_s[k], 0.01 * k);

  // Capacity 4, rows 0..9: 0 1 2 3 | halve -> 0 2, step 2: 4 6 | halve -> 0 4, step 4: 8; and the last, 9.
  app::BoundedSeries b(4);
  for (int k = 0; k < 10; ++k) b.add(row(k));
  EXPECT_EQ(b.step(), 4u);
  const app::RunSeries s = std::move(b).finish();
  ASSERT_EQ(s.size(), 4u);
  const int expect[] = {0, 4, 8, 9};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.t_s[i], 0.01 * expect[i]);
    EXPECT_EQ(s.p_W_m[i], Vec3(expect[i], 2.0 * expect[i], 3.0));
    EXPECT_EQ(s.f_t_norm[i], expect[i]);
    EXPECT_EQ(s.active[i], expect[i] % 3 == 0 ? 1 : 0);
  }
}

TEST(BoundedSeries, SweepNeverHoldsMoreThanItsCapacityAndKeepsEveryStepthRow) {
  for (int cap : {2, 3, 8, 50}) {
    for (int n : {0, 1, 2, 7, 49, 50, 51, 100, 1000, 4097}) {
      app::BoundedSeries b(static_cast<size_t>(cap));
      for (int k = 0; k < n; ++k) b.add(row(k));
      const size_t step = b.step();
      const app::RunSeries s = std::move(b).finish();
      const size_t even_cap = static_cast<size_t>(cap + cap % 2);
      EXPECT_LE(s.size(), even_cap + 1) << cap << " " << n;
      if (n == 0) {
        EXPECT_EQ(s.size(), 0u);
        continue;
      }
      EXPECT_EQ(s.t_s.back(), 0.01 * (n - 1)) << cap << " " << n;  // the last row, always
      for (size_t i = 0; i + 1 < s.size(); ++i) EXPECT_EQ(s.t_s[i], 0.01 * static_cast<double>(i * step));
    }
  }
}

TEST(LogCsvFile, WritesEveryStrideRowAndTheLastThenRenames) {
  const std::string dir = test::fresh_dir("log_stride");
  fs::create_directories(dir);
  for (int n : {10, 11}) {
    const std::string path = dir + "/log" + std::to_string(n) + ".csv";
    app::LogCsvFile f(path, 3);
    f.begin({"a"});
    std::string expect = app::log_csv_header({"a"});
    for (int k = 0; k < n; ++k) {
      app::LogRow r = row(k);
      r.diagnostics = {0.5 * k};
      f.add(r);
      if (k % 3 == 0 || k == n - 1) expect += app::log_csv_row(r);
      EXPECT_FALSE(fs::exists(path));  // only the .tmp while it is written
    }
    std::string err;
    ASSERT_TRUE(f.finish(&err)) << err;
    EXPECT_EQ(test::slurp(path), expect);
    EXPECT_FALSE(fs::exists(path + ".tmp"));
  }
}

TEST(LogCsvFile, AnUnfinishedFileIsRemovedAndAnUnwritableOneFailsWithItsPath) {
  const std::string dir = test::fresh_dir("log_unfinished");
  fs::create_directories(dir);
  {
    app::LogCsvFile f(dir + "/log.csv", 1);
    f.begin({});
    f.add(row(0));
    EXPECT_TRUE(fs::exists(dir + "/log.csv.tmp"));
  }
  EXPECT_FALSE(fs::exists(dir + "/log.csv.tmp"));
  EXPECT_FALSE(fs::exists(dir + "/log.csv"));
  app::LogCsvFile bad(dir + "/no/such/dir/log.csv", 1);
  bad.begin({});
  bad.add(row(0));
  std::string err;
  EXPECT_FALSE(bad.finish(&err));
  EXPECT_EQ(err.rfind(dir + "/no/such/dir/log.csv.tmp: cannot create: ", 0), 0u) << err;
}

TEST(LogStream, TheStreamedLogIsTheKeptLogAtTheStrideAndTheSeriesIsEveryRow) {
  const auto s = test::load("tests/app/scenarios/free_3d.yaml");
  const std::string dir = test::fresh_dir("log_streamed");
  app::RunOptions o;
  o.keep_log = true;  // both: the file streamed, the rows kept
  app::RunDirOptions d;
  d.render.enabled = false;
  d.log_stride = 7;
  app::RunResult r;
  std::string err;
  ASSERT_EQ(app::run_into_dir(s, o, dir, d, &r, &err), 0) << err;
  ASSERT_TRUE(r.log_streamed);
  ASSERT_GT(r.log.size(), 1000u);
  std::string expect = app::log_csv_header(r.diagnostic_names);
  for (size_t i = 0; i < r.log.size(); i += 7) expect += app::log_csv_row(r.log[i]);
  if ((r.log.size() - 1) % 7 != 0) expect += app::log_csv_row(r.log.back());
  EXPECT_EQ(test::slurp(dir + "/log.csv"), expect);
  ASSERT_EQ(r.series.size(), r.log.size());  // short runs: the images see every tick
  for (size_t i = 0; i < r.log.size(); ++i) {
    ASSERT_EQ(r.series.t_s[i], r.log[i].t_s);
    ASSERT_EQ(r.series.p_W_m[i], r.log[i].p_W_m);
  }

  app::RunOptions lean;  // the CLI's: no rows kept
  lean.keep_log = false;
  app::RunResult r2;
  ASSERT_EQ(app::run_into_dir(s, lean, test::fresh_dir("log_lean"), d, &r2, &err), 0) << err;
  EXPECT_TRUE(r2.log.empty());
  EXPECT_EQ(test::slurp(test::tmp_root() / "log_lean" / "log.csv"), expect);
}

TEST(LogStream, GivenARunKilledMidFlightThenThereIsNoPartialLogCsv) {
  const std::string dir = test::fresh_dir("log_killed");
  const std::string exe = APFSIM_EXE;
  const std::string scen = test::source_path("tests/app/scenarios/free_3d.yaml");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    // A long mission: free_3d with its time limit far away, its goal unreachable in time.
    execl(exe.c_str(), exe.c_str(), "run", scen.c_str(), "--out", dir.c_str(), "--no-render", "--set",
          "mission.waypoints=[[90000, 0, 2]]", "--set", "sensor.enabled=false", static_cast<char*>(nullptr));
    _exit(127);
  }
  const std::string tmp = dir + "/log.csv.tmp";
  bool seen = false;
  for (int i = 0; i < 600 && !seen; ++i) {  // up to 60 s for the flight to start writing
    seen = fs::exists(tmp) && fs::file_size(tmp) > (1u << 20);
    if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(seen) << "the flight never wrote 1 MB of " << tmp;
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(dir + "/log.csv"));
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
}
