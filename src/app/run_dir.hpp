// One flight into a run directory, as `apfsim run` makes it: the lock on
// the directory, clouds/ (with save_clouds), the flight, then every output
// (report.hpp). The command line and the Python module (apfsim.run with
// out=) both call it, so their run directories are the same.
#pragma once

#include "app/flight.hpp"
#include "app/report.hpp"
#include "scenario/scenario.hpp"

#include <string>

namespace apfsim::app {

struct RunDirOptions {
  bool save_clouds = false;  // every scan as DIR/clouds/scan_NNNNN.pcd
  RenderOptions render;     // enabled: the images, last_scan.pcd and replay.html
  int log_stride = 1;        // log.csv keeps every n-th control tick (report.hpp)
};

// Flies s into dir. Returns the exit code: 0 done, 1 an output could not be
// written or the directory is in use, 2 bad input (the scenario cannot be
// flown, the directory cannot be made); *error is then one line.
// log.csv is streamed during the flight (log_file.hpp); options.keep_log
// decides whether result->log also holds the rows. options.on_cloud is set
// here when save_clouds is.
int run_into_dir(const scenario::Scenario& s, RunOptions options, const std::string& dir, const RunDirOptions& o,
                 RunResult* result, std::string* error);

}  // namespace apfsim::app
