// _apfsim: the C++ half of the Python module (apfsim/__init__.py is the
// other, and the API users see). Scenarios, plans, runs, scans, batches and
// methods, with NumPy arrays for the tables. Long calls release the GIL; a
// Python method takes it back around its own calls (py_method.hpp).
#include "python/py_method.hpp"

#include "app/batch.hpp"
#include "app/report.hpp"
#include "app/flight.hpp"
#include "app/replay.hpp"
#include "app/run_dir.hpp"
#include "app/sensing.hpp"
#include "app/summary_json.hpp"
#include "planning/method/avoidance_method.hpp"
#include "scenario/scenario.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdlib>
#include <functional>
#include <memory>

namespace apfsim::python {

namespace {

// apfsim.ScenarioError and apfsim.MethodError, set at import.
py::object& scenario_error() {
  static auto* e = new py::object;
  return *e;
}
py::object& method_error() {
  static auto* e = new py::object;
  return *e;
}

[[noreturn]] void raise(const py::object& type, const std::string& message) {
  PyErr_SetString(type.ptr(), message.c_str());
  throw py::error_already_set();
}

std::vector<scenario::Override> overrides_of(const std::vector<std::pair<std::string, std::string>>& kv) {
  std::vector<scenario::Override> out;
  for (const auto& [k, v] : kv) out.push_back({k, v});
  return out;
}

// ---- YAML -> Python (the resolved scenario as nested dicts and lists)

py::object scalar(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return py::str(s);  // quoted: a string whatever it reads like
  if (s == "true") return py::bool_(true);
  if (s == "false") return py::bool_(false);
  if (s == "null" || s == "~" || s.empty()) return py::none();
  char* end = nullptr;
  errno = 0;
  const long long i = std::strtoll(s.c_str(), &end, 10);
  if (*end == '\0' && errno == 0) return py::int_(i);
  const double d = std::strtod(s.c_str(), &end);
  if (*end == '\0') return py::float_(d);
  if (s == ".inf") return py::float_(HUGE_VAL);
  if (s == "-.inf") return py::float_(-HUGE_VAL);
  if (s == ".nan") return py::float_(std::nan(""));
  return py::str(s);
}

py::object to_python(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      py::dict d;
      for (const auto& kv : n) d[py::str(kv.first.Scalar())] = to_python(kv.second);
      return d;
    }
    case YAML::NodeType::Sequence: {
      py::list l;
      for (const auto& e : n) l.append(to_python(e));
      return l;
    }
    case YAML::NodeType::Scalar: return scalar(n);
    default: return py::none();
  }
}

// ---- tables as columns: name -> 1-D array, in the CSV's column order

using Columns = std::vector<std::pair<std::string, py::array>>;

template <typename Row, typename T>
void column(Columns* out, const std::string& name, const std::vector<Row>& rows, std::function<T(const Row&)> get) {
  py::array_t<T> a(static_cast<py::ssize_t>(rows.size()));
  auto r = a.template mutable_unchecked<1>();
  for (size_t i = 0; i < rows.size(); ++i) r(static_cast<py::ssize_t>(i)) = get(rows[i]);
  out->emplace_back(name, std::move(a));
}

template <typename Row>
void column3(Columns* out, const std::string& prefix, const std::string& suffix, const std::vector<Row>& rows,
             std::function<const Vec3&(const Row&)> get) {
  for (int k = 0; k < 3; ++k) {
    const std::string axis(1, "xyz"[k]);
    column<Row, double>(out, prefix + axis + suffix, rows, [&](const Row& r) { return get(r)[k]; });
  }
}

Columns plan_columns(const std::vector<TrajectoryPoint>& pts) {
  using P = TrajectoryPoint;
  Columns c;
  column<P, double>(&c, "t_s", pts, [](const P& p) { return p.t_s; });
  column3<P>(&c, "", "_m", pts, [](const P& p) -> const Vec3& { return p.p_W_m; });
  column3<P>(&c, "v", "_mps", pts, [](const P& p) -> const Vec3& { return p.v_W_mps; });
  column3<P>(&c, "a", "_mps2", pts, [](const P& p) -> const Vec3& { return p.a_W_mps2; });
  return c;
}

// The log.csv columns (app/flight.hpp log_csv_header), the method's m_<name> last.
Columns log_columns(const std::vector<app::LogRow>& log, const std::vector<std::string>& diagnostic_names) {
  using R = app::LogRow;
  Columns c;
  column<R, double>(&c, "t_s", log, [](const R& r) { return r.t_s; });
  column3<R>(&c, "", "_m", log, [](const R& r) -> const Vec3& { return r.p_W_m; });
  column3<R>(&c, "v", "_mps", log, [](const R& r) -> const Vec3& { return r.v_W_mps; });
  column<R, double>(&c, "roll_rad", log, [](const R& r) { return r.rpy_rad.x(); });
  column<R, double>(&c, "pitch_rad", log, [](const R& r) { return r.rpy_rad.y(); });
  column<R, double>(&c, "yaw_rad", log, [](const R& r) { return r.rpy_rad.z(); });
  column3<R>(&c, "sp_", "_m", log, [](const R& r) -> const Vec3& { return r.sp_p_W_m; });
  column3<R>(&c, "sp_v", "_mps", log, [](const R& r) -> const Vec3& { return r.sp_v_W_mps; });
  column3<R>(&c, "sp_a", "_mps2", log, [](const R& r) -> const Vec3& { return r.sp_a_W_mps2; });
  column3<R>(&c, "plan_", "_m", log, [](const R& r) -> const Vec3& { return r.plan_p_W_m; });
  column3<R>(&c, "f_rt_", "", log, [](const R& r) -> const Vec3& { return r.f_rt; });
  column3<R>(&c, "f_rr_", "", log, [](const R& r) -> const Vec3& { return r.f_rr; });
  column3<R>(&c, "f_t_", "", log, [](const R& r) -> const Vec3& { return r.f_t; });
  column<R, double>(&c, "f_t_norm", log, [](const R& r) { return r.f_t_norm; });
  column<R, bool>(&c, "apf_active", log, [](const R& r) { return r.apf_active; });
  column<R, std::int32_t>(&c, "clusters", log, [](const R& r) { return r.clusters; });
  column<R, double>(&c, "clearance_m", log, [](const R& r) { return r.clearance_m; });
  column<R, double>(&c, "phi_rad", log, [](const R& r) { return r.phi_rad; });
  column<R, std::int32_t>(&c, "mpc_status", log, [](const R& r) { return r.mpc_status; });
  column<R, double>(&c, "sp_yaw_rad", log, [](const R& r) { return r.sp_yaw_rad; });
  column<R, std::int32_t>(&c, "plan", log, [](const R& r) { return r.plan; });
  for (size_t k = 0; k < diagnostic_names.size(); ++k) {
    column<R, double>(&c, "m_" + diagnostic_names[k], log,
                      [k](const R& r) { return k < r.diagnostics.size() ? r.diagnostics[k] : 0.0; });
  }
  return c;
}

py::list as_list(Columns c) {
  py::list l;
  for (auto& [name, a] : c) l.append(py::make_tuple(name, std::move(a)));
  return l;
}

// ---- the calls

scenario::Scenario load(const std::string& path, const std::vector<std::pair<std::string, std::string>>& kv) {
  scenario::Scenario s;
  Status st;
  {
    py::gil_scoped_release nogil;
    st = scenario::load_scenario(path, overrides_of(kv), &s);
  }
  if (!st.ok()) raise(scenario_error(), st.message);
  return s;
}

scenario::Scenario load_string(const std::string& text, const std::string& virtual_path,
                               const std::vector<std::pair<std::string, std::string>>& kv) {
  scenario::Scenario s;
  if (Status st = scenario::load_scenario_from_string(text, virtual_path, overrides_of(kv), &s); !st.ok()) {
    raise(scenario_error(), st.message);
  }
  return s;
}

py::list plan(const scenario::Scenario& s) {
  planning::Trajectory traj;
  Status st;
  {
    py::gil_scoped_release nogil;
    st = app::plan_scenario(s, &traj);
  }
  if (!st.ok()) raise(scenario_error(), s.path + ": mission.waypoints: planning failed: " + st.message);
  return as_list(plan_columns(traj.sample_uniform(s.sim.control_rate_hz)));
}

app::Method method_of(const std::string& name) {
  app::Method m;
  if (!app::parse_method(name, &m)) {
    throw py::value_error("method " + name + ": expected " + app::method_names_or() + " (apfsim.methods())");
  }
  return m;
}

// (summary.json text, log columns); out "" runs in memory.
py::tuple run(const scenario::Scenario& s, const std::string& method, const std::string& out, bool render,
              bool save_clouds, int log_stride) {
  app::RunOptions opts;
  opts.method = method_of(method);
  app::RunResult result;
  std::string err;
  int rc = 0;
  take_method_error();
  {
    py::gil_scoped_release nogil;
    if (out.empty()) {
      const Status st = app::run_flight(s, opts, &result);
      if (!st.ok()) rc = 2, err = st.message;
    } else {
      app::RunDirOptions o;
      o.render.enabled = render;
      o.save_clouds = save_clouds;
      o.log_stride = log_stride;
      rc = app::run_into_dir(s, opts, out, o, &result, &err);
    }
  }
  const std::string traceback = take_method_error();
  if (!traceback.empty()) raise(method_error(), (rc == 2 ? err : result.summary.message) + "\n" + traceback);
  if (rc == 2) raise(scenario_error(), err);
  if (rc != 0) throw std::runtime_error(err);
  return py::make_tuple(app::summary_json(result.summary), as_list(log_columns(result.log, result.diagnostic_names)),
                        result.diagnostic_names);
}

py::tuple scan(const scenario::Scenario& s, const Vec3& at, double yaw_rad) {
  if (!at.allFinite() || !std::isfinite(yaw_rad)) throw py::value_error("scan: at and yaw must be finite");
  app::LevelScan level;
  Status st;
  {
    py::gil_scoped_release nogil;
    st = app::level_scan(s, at, yaw_rad, &level);  // as `apfsim scan`
  }
  if (!st.ok()) raise(scenario_error(), st.message);
  const std::vector<PerceivedObstacle>& obstacles = level.obstacles;
  const auto& pts = level.scan.points_W_m;
  py::array_t<double> points({static_cast<py::ssize_t>(pts.size()), static_cast<py::ssize_t>(3)});
  auto r = points.mutable_unchecked<2>();
  for (size_t i = 0; i < pts.size(); ++i) {
    for (int k = 0; k < 3; ++k) r(static_cast<py::ssize_t>(i), k) = pts[i][k];
  }
  py::list clusters;
  for (const PerceivedObstacle& o : obstacles) {
    py::dict d;
    d["centroid"] = std::vector<double>{o.centroid_W_m.x(), o.centroid_W_m.y(), o.centroid_W_m.z()};
    d["nearest"] = std::vector<double>{o.nearest_W_m.x(), o.nearest_W_m.y(), o.nearest_W_m.z()};
    d["points"] = o.points;
    d["min"] = std::vector<double>{o.min_W_m.x(), o.min_W_m.y(), o.min_W_m.z()};
    d["max"] = std::vector<double>{o.max_W_m.x(), o.max_W_m.y(), o.max_W_m.z()};
    clusters.append(d);
  }
  return py::make_tuple(points, clusters);
}

int batch(const std::vector<std::string>& paths, const std::vector<std::pair<std::string, std::string>>& kv,
          const std::vector<std::string>& methods, const std::vector<std::uint64_t>& seeds, int jobs,
          const std::string& out, bool quiet, bool render, double log_rate_hz) {
  app::BatchOptions o;
  o.scenarios = paths;
  o.overrides = overrides_of(kv);
  o.methods.clear();
  for (const std::string& m : methods) o.methods.push_back(method_of(m));
  o.seeds = seeds;
  o.jobs = jobs;
  o.out_dir = out;
  o.quiet = quiet;
  o.render = render;
  o.log_rate_hz = log_rate_hz;
  py::gil_scoped_release nogil;
  return app::run_batch(o);
}

py::list methods() {
  py::list l;
  for (const planning::MethodInfo& m : planning::registered_methods()) l.append(py::make_tuple(m.name, m.description));
  return l;
}

}  // namespace

}  // namespace apfsim::python

PYBIND11_MODULE(_apfsim, m) {
  using namespace apfsim;
  using namespace apfsim::python;
  namespace py = pybind11;
  m.doc() = "apfsim's C++ core; import apfsim, not this.";
  scenario_error() = py::reinterpret_borrow<py::object>(PyExc_ValueError);
  method_error() = py::reinterpret_borrow<py::object>(PyExc_RuntimeError);
  m.def("_set_errors", [](py::object scenario_err, py::object method_err) {
    scenario_error() = std::move(scenario_err);
    method_error() = std::move(method_err);
  });

  py::class_<scenario::Scenario>(m, "NativeScenario")
      .def_readonly("path", &scenario::Scenario::path)
      .def_readonly("name", &scenario::Scenario::name)
      .def_readonly("seed", &scenario::Scenario::seed)
      .def("to_yaml", [](const scenario::Scenario& s) { return scenario::to_resolved_yaml(s, std::nullopt); });
  m.def("load", &load, py::arg("path"), py::arg("overrides"));
  m.def("load_string", &load_string, py::arg("text"), py::arg("virtual_path"), py::arg("overrides"));
  m.def("yaml_data", [](const std::string& text) {
    try {
      return to_python(YAML::Load(text));
    } catch (const YAML::Exception& e) {
      throw py::value_error(std::string("yaml: ") + e.what());
    }
  });
  m.def("plan", &plan);
  m.def("run", &run, py::arg("scenario"), py::arg("method"), py::arg("out"), py::arg("render"),
        py::arg("save_clouds"), py::arg("log_stride"));
  m.def("scan", &scan, py::arg("scenario"), py::arg("at"), py::arg("yaw_rad"));
  m.def("batch", &batch);
  m.def("methods", &methods);
  // `apfsim view DIR`: (the page written, "", 0) or ("", the message, the exit code).
  m.def("view", [](const std::string& dir) {
    std::string page, err;
    int rc = 0;
    {
      py::gil_scoped_release release;
      rc = app::write_view(dir, &page, &err);
    }
    return py::make_tuple(page, err, rc);
  });
  m.def("register_method", &register_python_method, py::arg("name"), py::arg("factory"), py::arg("description"));
  m.def("log_csv_header", [](const std::vector<std::string>& names) { return app::log_csv_header(names); });
  m.def("log_stride_for", [](double rate_hz, double control_rate_hz) {
    std::string err;
    const int n = app::log_stride_for(rate_hz, control_rate_hz, &err);
    if (n == 0) throw py::value_error("log_rate: " + err);
    return n;
  });
  m.def("summary_keys", [] { return app::summary_keys(); });
  bind_method_types(m);
}
