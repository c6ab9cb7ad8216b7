// Reading a run directory back (run_dir_read.hpp).
#include "app/run_dir_read.hpp"

#include "app/flight.hpp"
#include "app/json_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace apfsim::app {

namespace {

// log.csv's header: column name -> index; false (with *error) when a
// needed column is missing.
bool header_columns(const std::string& path, const std::string& line, std::map<std::string, int>* col,
                    std::size_t* fields, std::string* error) {
  std::stringstream ss(line);
  std::string name;
  int i = 0;
  while (std::getline(ss, name, ',')) (*col)[name] = i++;
  *fields = static_cast<std::size_t>(i);
  const char* needed[] = {"t_s", "x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad",
                          "f_t_x", "f_t_y", "f_t_z", "f_t_norm", "apf_active"};
  for (const char* n : needed) {
    if (!col->count(n)) {
      *error = path + ": header has no column '" + n + "'";
      return false;
    }
  }
  return true;
}

// The needed columns' indices, in RunSeries order.
struct Columns {
  std::size_t t, x, y, z, roll, pitch, yaw, fx, fy, fz, fn, active;
};

void push_row(const std::vector<double>& v, const Columns& c, RunSeries* out) {
  out->t_s.push_back(v[c.t]);
  out->p_W_m.emplace_back(v[c.x], v[c.y], v[c.z]);
  out->rpy_rad.emplace_back(v[c.roll], v[c.pitch], v[c.yaw]);
  out->f_t.emplace_back(v[c.fx], v[c.fy], v[c.fz]);
  out->f_t_norm.push_back(v[c.fn]);
  out->active.push_back(v[c.active] != 0 ? 1 : 0);
}

}  // namespace

bool read_series(const std::string& path, RunSeries* out, std::string* error, std::size_t stride) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": not found or unreadable";
    return false;
  }
  std::string line;
  if (!std::getline(in, line)) {
    *error = path + ": empty log";
    return false;
  }
  std::map<std::string, int> col;
  std::size_t fields = 0;
  if (!header_columns(path, line, &col, &fields, error)) return false;
  auto ix = [&](const char* n) { return static_cast<std::size_t>(col[n]); };
  const Columns c{ix("t_s"),   ix("x_m"),   ix("y_m"),   ix("z_m"),   ix("roll_rad"), ix("pitch_rad"),
                  ix("yaw_rad"), ix("f_t_x"), ix("f_t_y"), ix("f_t_z"), ix("f_t_norm"), ix("apf_active")};
  stride = std::max<std::size_t>(1, stride);
  std::vector<double> v, skipped;  // skipped: the last row read and not kept
  std::size_t row = 0;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    v.clear();
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    if (v.size() < fields) {
      *error = path + ": line " + std::to_string(lineno) + " has " + std::to_string(v.size()) + " columns, expected " +
               std::to_string(fields);
      return false;
    }
    if (row++ % stride != 0) {
      skipped.swap(v);
      continue;
    }
    skipped.clear();
    push_row(v, c, out);
  }
  if (!skipped.empty()) push_row(skipped, c, out);
  return true;
}

double log_row_spacing_s(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  double t[2] = {0.0, 0.0};
  int rows = 0;
  std::getline(in, line);  // the header; t_s is the first column
  while (rows < 2 && std::getline(in, line)) {
    if (!line.empty()) t[rows++] = std::strtod(line.c_str(), nullptr);
  }
  const double dt = t[1] - t[0];
  return rows == 2 && std::isfinite(dt) && dt > 0.0 ? dt : 0.0;
}

RunLabel run_label_of(const Json& summary) {
  RunLabel r;
  if (!summary.is_object()) return r;
  auto field = [&](const char* key, std::string* out) {
    const auto it = summary.find(key);
    if (it != summary.end() && it->is_string()) *out = it->get<std::string>();
  };
  field("method", &r.method);
  field("status", &r.status);
  return r;
}

RunLabel read_run_label(const std::string& summary_path) {
  Json j;
  if (read_json_file(summary_path, &j) != JsonRead::kOk) return RunLabel{};
  return run_label_of(j);
}

std::vector<Vec3> planned_points(const scenario::Scenario& s) {
  planning::Trajectory traj;
  std::vector<Vec3> pts;
  if (!plan_scenario(s, &traj).ok()) return pts;
  for (const auto& p : traj.sample_uniform(10.0)) pts.push_back(p.p_W_m);
  return pts;
}

bool open_optional_csv(const std::string& path, const std::string& header, std::ifstream* in, bool* present,
                       std::string* error) {
  in->open(path);
  *present = static_cast<bool>(*in);
  if (!*present) return true;
  std::string line;
  std::getline(*in, line);
  if (line != header) {
    *error = path + ": the header is not " + header;
    return false;
  }
  return true;
}

bool read_plans(const std::string& path, std::vector<std::vector<Vec3>>* out, std::string* error) {
  out->clear();
  std::ifstream in;
  bool present = false;
  if (!open_optional_csv(path, "plan,t_start_s,t_s,x_m,y_m,z_m", &in, &present, error)) return false;
  if (!present) return true;
  std::string line;
  int lineno = 1, last_plan = -1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    int plan = 0;
    double t0 = 0, t = 0, x = 0, y = 0, z = 0;
    if (std::sscanf(line.c_str(), "%d,%lf,%lf,%lf,%lf,%lf", &plan, &t0, &t, &x, &y, &z) != 6) {
      *error = path + ":" + std::to_string(lineno) + ": expected 6 numbers";
      return false;
    }
    if (plan != last_plan) out->emplace_back();
    last_plan = plan;
    out->back().push_back(Vec3(x, y, z));
  }
  return true;
}

}  // namespace apfsim::app
