// summary.json: a run's RunSummary as a JSON object, and back. One field
// table gives the keys, their order and their types to both directions.
#pragma once

#include "app/flight.hpp"
#include "app/json_io.hpp"

#include <optional>
#include <string>
#include <vector>

namespace apfsim::app {

Json summary_to_json(const RunSummary& s);
// The summary.json text (summary_to_json, dumped).
std::string summary_json(const RunSummary& s);

// Reads an object written by summary_to_json. scenario, method, seed and
// status are required; any other key may be absent (it keeps its default) or
// null (NaN, or an empty optional). False with *error = the problem, e.g.
// "no scenario, method, seed or status" or "min_clearance_m: expected a number".
bool summary_from_json(const Json& j, RunSummary* out, std::string* error);

// The summary.json keys in file order.
const std::vector<std::string>& summary_keys();

// A numeric field by key (a double, optional, int or bool field as 0/1);
// nullopt for an unknown key, a string field or an empty optional / NaN.
std::optional<double> summary_number(const RunSummary& s, const std::string& key);

}  // namespace apfsim::app
