// replay.html and report.html (`apfsim view`; run, compare and batch write
// them too): a run directory read back (run_dir_read.hpp) into the page's
// data (viewer/replay_page.hpp), decimated as viewer:: says.
#pragma once

#include <string>

namespace apfsim::app {

// What kind of directory `apfsim view` was given.
enum class ViewDir { kRun, kCompare, kBatch, kNone };
ViewDir view_dir_kind(const std::string& dir);

// DIR/replay.html for a run directory (one run) or a compare directory
// (DIR/modified and DIR/conventional in one scene). Returns an exit code:
// 0, 2 (not such a directory, or what it holds cannot be read: *error is
// one line naming the file) or 1 (the page cannot be made or written).
int write_replay(const std::string& dir, std::string* error);

// DIR/report.html for a batch directory: results.csv as a table, each row
// linking to its run's replay.html where that exists. Exit codes as above.
int write_batch_page(const std::string& dir, std::string* error);

// `apfsim view DIR`: the page for whatever kind of directory DIR is; *page
// is its path. Exit codes as above (2 for a directory of no such kind).
int write_view(const std::string& dir, std::string* page, std::string* error);

}  // namespace apfsim::app
