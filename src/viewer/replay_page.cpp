// The run, compare and batch pages (replay_page.hpp): the data as JSON
// (web/FORMAT.md) in the embedded template with the embedded bundle.
#include "viewer/replay_page.hpp"

#include "render/scene.hpp"
#include "render/tessellate.hpp"
#include "viewer/assets.hpp"
#include "viewer/encode.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfsim::viewer {

using Json = nlohmann::ordered_json;

namespace {

// Every position on the page is relative to the grid point of the start
// (core/geometry.hpp), so float32 holds it to well under a millimetre over
// the loader's whole ±1e5 m.
struct Frame {
  Vec3 origin_W_m = Vec3::Zero();
  Eigen::Vector3f local(const Vec3& p_W_m) const { return (p_W_m - origin_W_m).cast<float>(); }
};

Json xyz(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }
Json rgb(const render::Rgba& c) { return Json::array({c.r, c.g, c.b}); }

std::string points_f32(const Frame& f, const std::vector<Vec3>& pts) {
  std::vector<float> v;
  v.reserve(pts.size() * 3);
  for (const Vec3& p : pts) {
    const Eigen::Vector3f q = f.local(p);
    v.insert(v.end(), {q.x(), q.y(), q.z()});
  }
  return base64_of(v);
}

bool all_finite(const std::vector<Vec3>& pts) {
  return std::all_of(pts.begin(), pts.end(), [](const Vec3& p) { return p.allFinite(); });
}

std::string soup_f32(const std::vector<Eigen::Vector3f>& pts) {
  std::vector<float> v;
  v.reserve(pts.size() * 3);
  for (const auto& p : pts) v.insert(v.end(), {p.x(), p.y(), p.z()});
  return base64_of(v);
}

const char* kind_name(Shape::Kind k) {
  switch (k) {
    case Shape::Kind::kBox: return "box";
    case Shape::Kind::kCylinder: return "cylinder";
    case Shape::Kind::kSphere: return "sphere";
    case Shape::Kind::kMesh: return "mesh";
  }
  return "?";
}

// The obstacles at their start poses, tessellated in the page's frame.
Status obstacles_json(const Frame& f, const WorldGeometry& world, Json* out) {
  *out = Json::array();
  const render::TessellationOptions topt;
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    Shape local = world.obstacles[i];
    local.X_WS.translation() -= f.origin_W_m;
    render::TriangleSoup soup;
    std::vector<Vec3> edges;
    if (Status st = render::tessellate_shape(local, topt, &soup, &edges); !st.ok()) {
      return Status::Error(st.code, "replay page: obstacle " + std::to_string(i) + ": " + st.message);
    }
    std::vector<Eigen::Vector3f> edge_pts;
    edge_pts.reserve(edges.size());
    for (const Vec3& e : edges) edge_pts.push_back(e.cast<float>());
    const Shape& sh = world.obstacles[i];
    out->push_back({{"index", i},
                    {"kind", kind_name(sh.kind)},
                    {"source", sh.source},
                    {"color", rgb(render::default_obstacle_color(sh.kind))},
                    {"moving", sh.motion.moving()},
                    {"triangles_f32", soup_f32(soup.positions)},
                    {"edges_f32", soup_f32(edge_pts)}});
  }
  return Status::Ok();
}

// The ground grid: a square of whole major cells around everything drawn.
Json grid_json(const Frame& f, const ReplayDoc& doc) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  auto grow = [&](const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const Shape& sh : doc.world.obstacles) {
    Vec3 a, b;
    if (render::shape_world_aabb(sh, &a, &b)) {
      grow(a);
      grow(b);
    }
  }
  for (const Vec3& p : doc.waypoints_W_m) grow(p);
  for (const ReplayRun& r : doc.runs) {
    for (const Vec3& p : r.log.p_W_m) grow(p);
  }
  if (!lo.allFinite() || !hi.allFinite()) lo = hi = f.origin_W_m;
  const double margin_m = 10.0;
  const double half_m = 0.5 * std::max(hi.x() - lo.x(), hi.y() - lo.y()) + margin_m;
  double minor_m = 1.0, major_m = 5.0;
  render::ground_grid_spacing(2.0 * half_m, &minor_m, &major_m);
  const Vec3 centre = 0.5 * (lo + hi) - f.origin_W_m;
  auto snap = [&](double v) { return std::round(v / major_m) * major_m; };
  return {{"centre", Json::array({snap(centre.x()), snap(centre.y())})},
          {"half_extent_m", std::ceil(half_m / major_m) * major_m + major_m},
          {"minor_m", minor_m},
          {"major_m", major_m}};
}

Json tracks_json(const Frame& f, const ReplayDoc& doc) {
  if (doc.tracks.empty()) return nullptr;
  Json tracks = Json::array();
  for (const ObstacleTrack& t : doc.tracks) {
    tracks.push_back({{"obstacle", t.obstacle}, {"positions_f32", points_f32(f, t.p_W_m)}});
  }
  return {{"t_s_f64", base64_of(doc.track_t_s)}, {"tracks", tracks}};
}

Status log_json(const Frame& f, const ReplayRun& run, Json* out) {
  const ReplayLog& l = run.log;
  const std::size_t n = l.t_s.size();
  if (l.p_W_m.size() != n || l.rpy_rad.size() != n || l.f_t.size() != n || l.f_t_norm.size() != n ||
      l.apf_active.size() != n) {
    return Status::Error(Status::Code::kInvalidInput, "replay page: run " + run.name + ": log columns differ in length");
  }
  if (!all_finite(l.p_W_m)) {
    return Status::Error(Status::Code::kNonFinite, "replay page: run " + run.name + ": a logged position is not finite");
  }
  std::vector<float> rpy, ft, ftn;
  for (std::size_t i = 0; i < n; ++i) {
    rpy.insert(rpy.end(), {float(l.rpy_rad[i].x()), float(l.rpy_rad[i].y()), float(l.rpy_rad[i].z())});
    ft.insert(ft.end(), {float(l.f_t[i].x()), float(l.f_t[i].y()), float(l.f_t[i].z())});
    ftn.push_back(float(l.f_t_norm[i]));
  }
  *out = {{"rate_hz", l.rate_hz},          {"count", n},
          {"t_s_f64", base64_of(l.t_s)},   {"p_f32", points_f32(f, l.p_W_m)},
          {"rpy_f32", base64_of(rpy)},     {"f_t_f32", base64_of(ft)},
          {"f_t_norm_f32", base64_of(ftn)}, {"apf_active_u8", base64_of(l.apf_active)}};
  return Status::Ok();
}

// Points in centimetres from the sensor (Int16): those beyond ±327.67 m of
// it on an axis are left out.
Json clouds_json(const Frame& f, const ReplayClouds& c) {
  Json scans = Json::array();
  for (const ReplayScan& s : c.scans) {
    const Vec3 o_local = s.o_W_m - f.origin_W_m;
    std::vector<std::int16_t> cm;
    cm.reserve(s.points_W_m.size() * 3);
    for (const auto& p : s.points_W_m) {
      const Vec3 d = (p.cast<double>() - s.o_W_m) * 100.0;
      if (!d.allFinite() || d.cwiseAbs().maxCoeff() > 32767.0) continue;
      for (int k = 0; k < 3; ++k) cm.push_back(static_cast<std::int16_t>(std::lround(d[k])));
    }
    scans.push_back({{"t_s", s.t_s}, {"o", xyz(o_local)}, {"points_i16", base64_of(cm)}});
  }
  return {{"source", c.source}, {"note", c.note}, {"scans", scans}};
}

Status run_json(const Frame& f, const ReplayRun& run, Json* out) {
  Json log;
  if (Status st = log_json(f, run, &log); !st.ok()) return st;
  Json replans = Json::array();
  for (const auto& p : run.replans_W_m) replans.push_back(points_f32(f, p));
  Json summary = run.summary_json.empty() ? Json::object() : Json::parse(run.summary_json, nullptr, false);
  if (summary.is_discarded()) summary = Json::object();
  *out = {{"name", run.name},       {"method", run.method},
          {"color", rgb(run.color)}, {"summary", summary},
          {"planned_f32", points_f32(f, run.planned_W_m)}, {"replans", replans},
          {"log", log},             {"clouds", clouds_json(f, run.clouds)}};
  return Status::Ok();
}

Status doc_json(const ReplayDoc& doc, Json* out) {
  Frame f;
  if (!doc.waypoints_W_m.empty()) f.origin_W_m = grid_origin_W_m(doc.waypoints_W_m.front());
  Json obstacles;
  if (Status st = obstacles_json(f, doc.world, &obstacles); !st.ok()) return st;
  Json waypoints = Json::array();
  for (const Vec3& w : doc.waypoints_W_m) waypoints.push_back(xyz(w - f.origin_W_m));
  const TriangleMesh mesh = doc.vehicle_mesh.empty() ? render::default_vehicle_mesh() : doc.vehicle_mesh;
  render::TriangleSoup vehicle;
  if (Status st = render::append_mesh(mesh, Eigen::Isometry3d::Identity(), &vehicle); !st.ok()) {
    return Status::Error(st.code, "replay page: vehicle mesh: " + st.message);
  }
  Eigen::Vector3f vlo = Eigen::Vector3f::Zero(), vhi = Eigen::Vector3f::Zero();
  for (const auto& p : vehicle.positions) {
    vlo = vlo.cwiseMin(p);
    vhi = vhi.cwiseMax(p);
  }
  Json runs = Json::array();
  for (const ReplayRun& r : doc.runs) {
    Json rj;
    if (Status st = run_json(f, r, &rj); !st.ok()) return st;
    runs.push_back(std::move(rj));
  }
  *out = {{"format", "apfsim-replay/1"},
          {"kind", doc.kind},
          {"title", doc.title},
          {"origin_W_m", xyz(f.origin_W_m)},
          {"f_threshold", doc.f_threshold},
          {"scene",
           {{"ground", doc.world.ground},
            {"grid", grid_json(f, doc)},
            {"waypoints", waypoints},
            {"obstacles", obstacles},
            {"obstacle_tracks", tracks_json(f, doc)}}},
          {"vehicle", {{"triangles_f32", soup_f32(vehicle.positions)}, {"extent_m", (vhi - vlo).maxCoeff()}}},
          {"runs", runs}};
  return Status::Ok();
}

// The template with its four placeholders filled; each must be there once.
Status fill_page(const std::string& title, const std::string& data_json, detail::Asset script, std::string* html) {
  if (!viewer_available()) {
    return Status::Error(Status::Code::kInternal,
                         "this apfsim was built without the replay viewer (cmake -DAPFSIM_VIEWER=OFF)");
  }
  const std::string_view page = detail::asset(detail::Asset::kPageHtml);
  struct Part {
    std::string_view key;
    std::string value;
    std::size_t at = 0;
  };
  std::vector<Part> parts = {{"@TITLE@", html_escape(title)},
                             {"@CSS@", std::string(detail::asset(detail::Asset::kCss))},
                             {"@DATA@", json_for_script(data_json)},
                             {"@SCRIPT@", std::string(detail::asset(script))}};
  std::size_t size = page.size();
  for (Part& p : parts) {
    p.at = page.find(p.key);
    if (p.at == std::string_view::npos || page.find(p.key, p.at + 1) != std::string_view::npos) {
      return Status::Error(Status::Code::kInternal, "replay page: the template needs " + std::string(p.key) + " once");
    }
    size += p.value.size();
  }
  std::sort(parts.begin(), parts.end(), [](const Part& a, const Part& b) { return a.at < b.at; });
  html->clear();
  html->reserve(size);
  std::size_t from = 0;
  for (const Part& p : parts) {
    html->append(page.substr(from, p.at - from));
    html->append(p.value);
    from = p.at + p.key.size();
  }
  html->append(page.substr(from));
  return Status::Ok();
}

// JSON text; strings that are not UTF-8 (a path, a message) get U+FFFD.
std::string dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

}  // namespace

bool viewer_available() { return !detail::asset(detail::Asset::kPageHtml).empty(); }

Status replay_data(const ReplayDoc& doc, std::string* json) {
  Json data;
  if (Status st = doc_json(doc, &data); !st.ok()) return st;
  *json = dump(data);
  return Status::Ok();
}

std::string report_data(const BatchTable& table) {
  Json replays = Json::array();
  for (const auto& r : table.replays) replays.push_back(r ? Json(*r) : Json(nullptr));
  const Json data = {{"format", "apfsim-replay/1"}, {"kind", "batch"},     {"title", table.title},
                     {"columns", table.columns},    {"rows", table.rows},   {"replays", replays},
                     {"report_md", table.report_md}};
  return dump(data);
}

Status replay_page(const ReplayDoc& doc, std::string* html) {
  std::string json;
  if (Status st = replay_data(doc, &json); !st.ok()) return st;
  return fill_page(doc.title, json, detail::Asset::kReplayJs, html);
}

Status report_page(const BatchTable& table, std::string* html) {
  return fill_page(table.title, report_data(table), detail::Asset::kReportJs, html);
}

}  // namespace apfsim::viewer
