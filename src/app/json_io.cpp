#include "app/json_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace apfsim::app {

Json json_number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json json_number(const std::optional<double>& v) { return v ? json_number(*v) : Json(nullptr); }

Json json_vec3(const Vec3& v) { return Json::array({json_number(v.x()), json_number(v.y()), json_number(v.z())}); }

std::string json_scalar_text(const Json& v) {
  switch (v.type()) {
    case Json::value_t::number_float: {
      const double d = v.get<double>();
      return std::isfinite(d) ? fmt::format("{:.10g}", d) : "null";
    }
    case Json::value_t::number_integer: return fmt::format("{}", v.get<std::int64_t>());
    case Json::value_t::number_unsigned: return fmt::format("{}", v.get<std::uint64_t>());
    case Json::value_t::string:
      // nlohmann's escaping; bytes that are not UTF-8 become U+FFFD.
      return v.dump(-1, ' ', false, Json::error_handler_t::replace);
    default: return v.dump();
  }
}

namespace {

void write(const Json& j, int depth, std::string* out) {
  const std::string pad(2 * static_cast<size_t>(depth + 1), ' ');
  if (j.is_object() || j.is_array()) {
    const bool obj = j.is_object();
    if (j.empty()) {
      *out += obj ? "{}" : "[]";
      return;
    }
    bool reals = !obj;
    for (const auto& e : j) reals = reals && e.is_number_float();
    if (reals) {  // one line: [1, 2.5, 3]
      *out += '[';
      for (size_t i = 0; i < j.size(); ++i) *out += (i ? ", " : "") + json_scalar_text(j[i]);
      *out += ']';
      return;
    }
    *out += obj ? "{\n" : "[\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      *out += first ? "" : ",\n";
      first = false;
      *out += pad;
      if (obj) *out += json_scalar_text(Json(it.key())) + ": ";
      write(it.value(), depth + 1, out);
    }
    *out += "\n" + std::string(2 * static_cast<size_t>(depth), ' ') + (obj ? "}" : "]");
    return;
  }
  *out += json_scalar_text(j);
}

}  // namespace

std::string dump_json(const Json& j) {
  std::string out;
  write(j, 0, &out);
  return out + "\n";
}

JsonRead read_json_file(const std::string& path, Json* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return JsonRead::kNotFound;
  std::stringstream ss;
  ss << in.rdbuf();
  *out = Json::parse(ss.str(), nullptr, /*allow_exceptions=*/false);
  return out->is_discarded() ? JsonRead::kNotJson : JsonRead::kOk;
}

}  // namespace apfsim::app
