// JSON documents of the app (summary.json, compare.json, clusters.json,
// reproduction.json), on nlohmann-json: documents are nlohmann values (keys in
// insertion order), files are parsed by nlohmann, strings are escaped by it.
// Only the text layout is ours, because nlohmann's dump() cannot give it:
// floating-point numbers with 10 significant digits (printf %.10g: enough for
// metrics, stable across runs; nlohmann writes the shortest round-trip form
// its Grisu2 finds, e.g. 64466.622840000004 for 64466.62284), two-space
// indent, and arrays of floating-point numbers (positions) on one line
// (other arrays, e.g. seed lists, one element per line).
#pragma once

#include "core/types.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace apfsim::app {

using Json = nlohmann::ordered_json;

// v, or null if it is not finite.
Json json_number(double v);
Json json_number(const std::optional<double>& v);
// [x, y, z], each as json_number.
Json json_vec3(const Vec3& v);

// The document as text, with one trailing newline.
std::string dump_json(const Json& j);
// A scalar (number, string, boolean, null) as dump_json writes it.
std::string json_scalar_text(const Json& v);

// Parses a whole file.
enum class JsonRead { kOk, kNotFound, kNotJson };
JsonRead read_json_file(const std::string& path, Json* out);

}  // namespace apfsim::app
