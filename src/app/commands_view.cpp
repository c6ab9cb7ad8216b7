// The view verb: a run, compare or batch directory's page in the browser.
#include "app/commands_internal.hpp"

#include "app/replay.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>

namespace apfsim::app {

namespace {

int cmd_view(const std::string& dir) {
  std::string page, err;
  if (const int rc = write_view(dir, &page, &err); rc != 0) {
    std::cerr << err << "\n";
    return rc;
  }
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(page, ec);
  fmt::print("wrote {} ({:.2f} MB)\n", page, ec ? 0.0 : static_cast<double>(bytes) / 1e6);
  return 0;
}

}  // namespace

void add_view_verb(CommandLine& cli) {
  auto dir = std::make_shared<std::string>();
  Verb& v = cli.add_verb("view", "DIR",
                         "write DIR/replay.html (a run or compare directory) or DIR/report.html (a batch directory): "
                         "one self-contained page for the browser");
  v.argument("DIR", "a run, compare or batch output directory", dir.get());
  v.on_run([dir] { return cmd_view(*dir); });
}

}  // namespace apfsim::app
