// What a run leaves behind: scenario.resolved.yaml, log.csv, summary.json
// and the images (scene.png, xy.png, forces.png; compare.png for compare).
// Images are drawn once, after the run, from the logged data only, so
// `apfsim render RUN_DIR` redraws exactly the same pictures.
#pragma once

#include "app/flight.hpp"
#include "scenario/scenario.hpp"

#include <optional>
#include <string>

namespace apfsim::app {

struct RenderOptions {
  bool enabled = true;
  int width = 1600;
  int height = 1200;
  std::optional<Vec3> camera_eye_W_m, camera_target_W_m;  // scene.png camera; auto when unset
};

// log.csv keeps every log_stride-th control tick (and always the last
// one). For a rate in Hz (`--log-rate`): the stride, or 0 with *error set
// when rate_hz is not a whole fraction control_rate_hz / n.
int log_stride_for(double rate_hz, double control_rate_hz, std::string* error);

// Writes every output of a run into dir (each file atomically): log.csv from
// r.log at log_stride unless the run streamed it (r.log_streamed: a
// LogCsvFile, log_file.hpp, has written it), the images from r.series.
bool write_run_outputs(const std::string& dir, const scenario::Scenario& s, const RunResult& r,
                       const RenderOptions& render, std::string* error, int log_stride = 1);

// compare.png: the modified and conventional paths of dir/{modified,conventional}.
bool write_compare_image(const std::string& dir, const scenario::Scenario& s, const RenderOptions& render,
                         std::string* error);

// Redraws a run directory's images; returns an exit code (2: bad run dir).
int rerender_run(const std::string& dir, const RenderOptions& render, std::string* error);

}  // namespace apfsim::app
