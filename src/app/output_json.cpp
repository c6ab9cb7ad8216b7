#include "app/output_json.hpp"

#include "app/summary_json.hpp"

namespace apfsim::app {

Json compare_to_json(const std::string& scenario, const RunSummary& modified, const RunSummary& conventional) {
  return Json{{"scenario", scenario},
              {"modified", summary_to_json(modified)},
              {"conventional", summary_to_json(conventional)}};
}

Json clusters_to_json(int rays, int hits, const std::vector<PerceivedObstacle>& obstacles) {
  Json clusters = Json::array();
  for (const auto& o : obstacles) {
    clusters.push_back(Json{{"centroid", json_vec3(o.centroid_W_m)},
                            {"nearest", json_vec3(o.nearest_W_m)},
                            {"points", o.points},
                            {"min", json_vec3(o.min_W_m)},
                            {"max", json_vec3(o.max_W_m)}});
  }
  return Json{{"rays", rays}, {"hits", hits}, {"clusters", clusters}};
}

namespace {

bool get_vec3(const Json& o, const char* key, Vec3* out) {
  const auto it = o.find(key);
  if (it == o.end() || !it->is_array() || it->size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    if (!(*it)[i].is_number()) return false;
    (*out)[i] = (*it)[i].get<double>();
  }
  return true;
}

bool get_int(const Json& o, const char* key, int* out) {
  const auto it = o.find(key);
  if (it == o.end() || !it->is_number_integer()) return false;
  *out = it->get<int>();
  return true;
}

}  // namespace

bool clusters_from_json(const Json& j, int* rays, int* hits, std::vector<PerceivedObstacle>* obstacles,
                        std::string* error) {
  if (!j.is_object() || !get_int(j, "rays", rays) || !get_int(j, "hits", hits)) {
    *error = "rays, hits: expected whole numbers";
    return false;
  }
  const auto cl = j.find("clusters");
  if (cl == j.end() || !cl->is_array()) {
    *error = "clusters: expected a list";
    return false;
  }
  obstacles->clear();
  for (size_t i = 0; i < cl->size(); ++i) {
    const Json& c = (*cl)[i];
    PerceivedObstacle o;
    if (!c.is_object() || !get_vec3(c, "centroid", &o.centroid_W_m) || !get_vec3(c, "nearest", &o.nearest_W_m) ||
        !get_vec3(c, "min", &o.min_W_m) || !get_vec3(c, "max", &o.max_W_m) || !get_int(c, "points", &o.points)) {
      *error = "clusters[" + std::to_string(i) + "]: expected centroid, nearest, min, max (3 numbers each) and points";
      return false;
    }
    obstacles->push_back(o);
  }
  return true;
}

}  // namespace apfsim::app
