#include "python/py_method.hpp"

#include "planning/method/avoidance_method.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <map>
#include <memory>

namespace apfsim::python {

namespace {

thread_local std::string t_method_error;

// The first line of a Python exception, and its whole traceback.
std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }
std::string traceback_of(py::error_already_set& e) {
  try {
    py::list lines = py::module_::import("traceback").attr("format_exception")(e.type(), e.value(), e.trace());
    std::string out;
    for (const auto& l : lines) out += l.cast<std::string>();
    return out;
  } catch (const std::exception&) {
    return e.what();
  }
}

// One registered Python method. Never destroyed: the registry (a static)
// outlives the interpreter, and a py::object must not be released after it.
struct Slot {
  std::string name;
  py::object factory;
};

std::map<std::string, Slot*>& slots() {
  static auto* m = new std::map<std::string, Slot*>;
  return *m;
}

py::array_t<double> vec(const Vec3& v) {
  py::array_t<double> a(3);
  auto r = a.mutable_unchecked<1>();
  for (int i = 0; i < 3; ++i) r(i) = v[i];
  return a;
}

// An n x 3 array of one Vec3 field of each element.
template <typename T, typename F>
py::array_t<double> rows(const std::vector<T>& items, F field) {
  py::array_t<double> a({static_cast<py::ssize_t>(items.size()), static_cast<py::ssize_t>(3)});
  auto r = a.mutable_unchecked<2>();
  for (size_t i = 0; i < items.size(); ++i) {
    const Vec3& v = field(items[i]);
    for (int j = 0; j < 3; ++j) r(static_cast<py::ssize_t>(i), j) = v[j];
  }
  return a;
}

template <typename F>
py::array_t<std::int64_t> ints(const std::vector<PerceivedObstacle>& items, F field) {
  py::array_t<std::int64_t> a(static_cast<py::ssize_t>(items.size()));
  auto r = a.mutable_unchecked<1>();
  for (size_t i = 0; i < items.size(); ++i) r(static_cast<py::ssize_t>(i)) = field(items[i]);
  return a;
}

class PyMethod : public planning::AvoidanceMethod {
 public:
  explicit PyMethod(const Slot* slot) : slot_(slot) {}
  ~PyMethod() override {
    py::gil_scoped_acquire gil;
    obj_ = py::object();
    command_ = py::object();
    diagnostics_ = py::object();
  }

  Status reset(const planning::MethodContext& c) override {
    py::gil_scoped_acquire gil;
    status_ = Status::Ok();
    forces_.reset();
    names_.clear();
    values_.clear();
    try {
      obj_ = slot_->factory();
      py::object scenario = py::module_::import("apfsim").attr("_scenario_from_yaml")(c.scenario_yaml);
      obj_.attr("reset")(scenario);
      command_ = obj_.attr("command");
      if (py::hasattr(obj_, "diagnostic_names")) {
        names_ = obj_.attr("diagnostic_names")().cast<std::vector<std::string>>();
        diagnostics_ = obj_.attr("diagnostics");
      }
    } catch (py::error_already_set& e) {
      t_method_error = traceback_of(e);
      return Status::Error(Status::Code::kInvalidInput, "python method " + slot_->name + ": " + first_line(e.what()));
    } catch (const py::cast_error& e) {
      return Status::Error(Status::Code::kInvalidInput,
                           "python method " + slot_->name + ": diagnostic_names() must return a list of str");
    }
    values_.assign(names_.size(), 0.0);
    return Status::Ok();
  }

  planning::MotionCommand command(const planning::MethodObservation& obs) override {
    forces_.reset();
    if (!status_.ok()) return {};
    py::gil_scoped_acquire gil;
    try {
      py::object r = command_(observation(obs));
      if (!py::isinstance<Command>(r)) {
        return fail("command() returned " + py::str(py::type::of(r)).cast<std::string>() +
                    ", not apfsim.Follow, Velocity, GoalPoint or Offset");
      }
      const Command& c = r.cast<const Command&>();
      forces_ = c.forces;
      if (!names_.empty()) {
        values_ = diagnostics_().cast<std::vector<double>>();
        if (values_.size() != names_.size()) {
          return fail("diagnostics() returned " + std::to_string(values_.size()) + " values for " +
                      std::to_string(names_.size()) + " diagnostic_names()");
        }
      }
      return c.motion;
    } catch (py::error_already_set& e) {
      t_method_error = traceback_of(e);
      return fail(first_line(e.what()));
    } catch (const py::cast_error&) {
      return fail("diagnostics() must return a sequence of numbers");
    }
  }

  const planning::ApfForces* apf_forces() const override { return forces_ ? &*forces_ : nullptr; }
  std::vector<std::string> diagnostic_names() const override { return names_; }
  std::vector<double> diagnostics() const override { return values_; }
  Status status() const override { return status_; }

 private:
  planning::MotionCommand fail(const std::string& message) {
    status_ = Status::Error(Status::Code::kInvalidInput, message);
    values_.assign(names_.size(), 0.0);
    forces_.reset();
    return {};
  }

  static py::object observation(const planning::MethodObservation& o) {
    Observation x;
    x.t_s = o.t_s;
    x.state = o.state;
    x.p_sensor_W_m = o.p_sensor_W_m;
    x.p_virtual_W_m = o.p_virtual_W_m;
    x.plan_time_s = o.plan_time_s;
    x.planned = o.planned;
    x.phi_rad = o.phi_rad;
    if (o.obstacles) x.obstacles = *o.obstacles;
    x.goal_W_m = o.goal_W_m;
    x.waypoints_W_m = o.waypoints_W_m;
    return py::cast(std::move(x));
  }

  const Slot* slot_;
  py::object obj_, command_, diagnostics_;
  Status status_ = Status::Ok();
  std::optional<planning::ApfForces> forces_;
  std::vector<std::string> names_;
  std::vector<double> values_;
};

Vec3 vec3_of(const py::object& o, const char* what) {
  const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!v || v.ndim() != 1 || v.shape(0) != 3) throw py::value_error(std::string(what) + ": expected 3 numbers");
  return Vec3(v.at(0), v.at(1), v.at(2));
}

Command make(planning::MotionCommand::Kind kind, const Vec3& value, const py::object& f_rt, const py::object& f_rr,
             const py::object& f_t) {
  Command c;
  c.motion.kind = kind;
  c.motion.value = value;
  if (!f_rt.is_none() || !f_rr.is_none() || !f_t.is_none()) {
    planning::ApfForces f;
    if (!f_rt.is_none()) f.f_rt = vec3_of(f_rt, "f_rt");
    if (!f_rr.is_none()) f.f_rr = vec3_of(f_rr, "f_rr");
    f.f_t = f_t.is_none() ? Vec3(f.f_rt + f.f_rr) : vec3_of(f_t, "f_t");
    c.forces = f;
  }
  return c;
}

}  // namespace

std::string take_method_error() {
  std::string e;
  e.swap(t_method_error);
  return e;
}

void register_python_method(const std::string& name, py::object factory, const std::string& description) {
  if (!PyCallable_Check(factory.ptr())) throw py::type_error("register_method: factory must be callable");
  auto it = slots().find(name);
  if (it != slots().end()) {  // a Python method re-registered (a notebook cell run again): replace it
    it->second->factory = std::move(factory);
    return;
  }
  auto* slot = new Slot{name, std::move(factory)};
  planning::MethodInfo info;
  info.name = name;
  info.description = description.empty() ? "a Python method (apfsim.register_method)" : description;
  info.factory = [slot] { return std::make_unique<PyMethod>(slot); };
  if (!planning::register_method(std::move(info))) {
    py::gil_scoped_acquire gil;
    slot->factory = py::object();
    delete slot;
    throw py::value_error("register_method: " + name +
                          ": the name is taken by a built-in method or is not [a-z0-9_]+");
  }
  slots()[name] = slot;
}

void bind_method_types(py::module_& m) {
  using K = planning::MotionCommand::Kind;
  py::class_<Observation>(m, "Observation",
                          "What a method's command(observation) sees in one control tick (world frame, SI units).")
      .def_readonly("t_s", &Observation::t_s, "mission time")
      .def_property_readonly("p_W_m", [](const Observation& o) { return vec(o.state.p_W_m); }, "vehicle centre of mass")
      .def_property_readonly("v_W_mps", [](const Observation& o) { return vec(o.state.v_W_mps); })
      .def_property_readonly("q_WB", [](const Observation& o) {
        py::array_t<double> a(4);
        auto r = a.mutable_unchecked<1>();
        r(0) = o.state.q_WB.w(), r(1) = o.state.q_WB.x(), r(2) = o.state.q_WB.y(), r(3) = o.state.q_WB.z();
        return a;
      }, "attitude, body to world, as w, x, y, z")
      .def_property_readonly("w_B_radps", [](const Observation& o) { return vec(o.state.w_B_radps); })
      .def_property_readonly("p_sensor_W_m", [](const Observation& o) { return vec(o.p_sensor_W_m); },
                             "the LiDAR origin the obstacles were seen from")
      .def_property_readonly("p_virtual_W_m", [](const Observation& o) { return vec(o.p_virtual_W_m); },
                             "the MPC's virtual vehicle (a Velocity moves from it)")
      .def_readonly("plan_time_s", &Observation::plan_time_s, "the plan's own clock (re-plans restart it)")
      .def_property_readonly("planned_p_W_m", [](const Observation& o) { return vec(o.planned.p_W_m); })
      .def_property_readonly("planned_v_W_mps", [](const Observation& o) { return vec(o.planned.v_W_mps); })
      .def_property_readonly("planned_a_W_mps2", [](const Observation& o) { return vec(o.planned.a_W_mps2); })
      .def_readonly("phi_rad", &Observation::phi_rad, "the plan's heading (Eq. 7's phi)")
      .def_property_readonly("obstacle_centroid_W_m",
                             [](const Observation& o) { return rows(o.obstacles, [](auto& b) -> const Vec3& { return b.centroid_W_m; }); },
                             "n x 3: each cluster's centroid C_i")
      .def_property_readonly("obstacle_nearest_W_m",
                             [](const Observation& o) { return rows(o.obstacles, [](auto& b) -> const Vec3& { return b.nearest_W_m; }); },
                             "n x 3: each cluster's point nearest to the sensor")
      .def_property_readonly("obstacle_min_W_m",
                             [](const Observation& o) { return rows(o.obstacles, [](auto& b) -> const Vec3& { return b.min_W_m; }); })
      .def_property_readonly("obstacle_max_W_m",
                             [](const Observation& o) { return rows(o.obstacles, [](auto& b) -> const Vec3& { return b.max_W_m; }); })
      .def_property_readonly("obstacle_velocity_W_mps",
                             [](const Observation& o) { return rows(o.obstacles, [](auto& b) -> const Vec3& { return b.velocity_W_mps; }); },
                             "n x 3: the track's estimated velocity (0 untracked)")
      .def_property_readonly("obstacle_points", [](const Observation& o) { return ints(o.obstacles, [](auto& b) { return b.points; }); })
      .def_property_readonly("obstacle_track", [](const Observation& o) { return ints(o.obstacles, [](auto& b) { return b.track; }); },
                             "the track each cluster updated (-1: untracked)")
      .def_property_readonly("goal_W_m", [](const Observation& o) { return vec(o.goal_W_m); })
      .def_property_readonly("waypoints_W_m",
                             [](const Observation& o) { return rows(o.waypoints_W_m, [](const Vec3& v) -> const Vec3& { return v; }); },
                             "m x 3: the waypoints not yet reached, in order (the last is the goal)");

  py::class_<Command>(m, "Command", "A method's answer for one tick; make one with Follow, Velocity, GoalPoint or Offset.")
      .def_property_readonly("kind", [](const Command& c) {
        switch (c.motion.kind) {
          case K::kFollow: return "follow";
          case K::kVelocity: return "velocity";
          case K::kGoalPoint: return "goal_point";
          case K::kOffset: return "offset";
        }
        return "?";
      })
      .def_property_readonly("value", [](const Command& c) { return vec(c.motion.value); })
      .def("__repr__", [](const Command& c) {
        const Vec3& v = c.motion.value;
        return "apfsim.Command(" + py::str(py::cast(c).attr("kind")).cast<std::string>() + ", [" +
               std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) + "])";
      });
  const py::arg_v no_rt("f_rt", py::none()), no_rr("f_rr", py::none()), no_t("f_t", py::none());
  m.def("Follow", [](py::object a, py::object b, py::object c) { return make(K::kFollow, Vec3::Zero(), a, b, c); },
        py::kw_only(), no_rt, no_rr, no_t, "follow the plan in force");
  m.def("Velocity", [](py::object v, py::object a, py::object b, py::object c) {
    return make(K::kVelocity, vec3_of(v, "Velocity"), a, b, c);
  }, py::arg("v"), py::kw_only(), no_rt, no_rr, no_t, "fly velocity v (m/s) from the MPC's virtual vehicle");
  m.def("GoalPoint", [](py::object p, py::object a, py::object b, py::object c) {
    return make(K::kGoalPoint, vec3_of(p, "GoalPoint"), a, b, c);
  }, py::arg("p"), py::kw_only(), no_rt, no_rr, no_t, "fly to point p (m) under the MPC's limits");
  m.def("Offset", [](py::object o, py::object a, py::object b, py::object c) {
    return make(K::kOffset, vec3_of(o, "Offset"), a, b, c);
  }, py::arg("offset"), py::kw_only(), no_rt, no_rr, no_t, "fly the plan displaced by offset (m)");
}

}  // namespace apfsim::python
