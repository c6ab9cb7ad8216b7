// The JSON documents of `apfsim compare` (compare.json) and `apfsim scan`
// (clusters.json), built as values so that tests can read them back.
#pragma once

#include "app/flight.hpp"
#include "app/json_io.hpp"
#include "core/geometry.hpp"

#include <string>
#include <vector>

namespace apfsim::app {

// {"scenario", "modified": <summary>, "conventional": <summary>}
Json compare_to_json(const std::string& scenario, const RunSummary& modified, const RunSummary& conventional);

// {"rays", "hits", "clusters": [{"centroid", "nearest", "points", "min", "max"}]}, positions in m (world frame).
Json clusters_to_json(int rays, int hits, const std::vector<PerceivedObstacle>& obstacles);
// The inverse of clusters_to_json; false with *error (the key and problem) otherwise.
bool clusters_from_json(const Json& j, int* rays, int* hits, std::vector<PerceivedObstacle>* obstacles,
                        std::string* error);

}  // namespace apfsim::app
