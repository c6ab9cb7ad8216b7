// Typed arrays for the page's data (web/FORMAT.md): little-endian bytes,
// base64 (RFC 4648, with padding), decoded in the browser into a
// Float64Array, Float32Array, Int16Array or Uint8Array.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace apfsim::viewer {

std::string base64(std::string_view bytes);

// base64 of the values' bytes. The page (and every machine apfsim runs on)
// is little-endian.
template <class T>
std::string base64_of(const std::vector<T>& values) {
  static_assert(std::is_arithmetic_v<T>);
  return base64(std::string_view(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T)));
}

// Text for an HTML <script type="application/json"> element: every "<"
// becomes "\u003c" (the same JSON string; "<" only occurs inside strings).
// "</" alone is not enough: "<!--" then "<script" in a string would put the
// HTML parser where the element's own "</script>" no longer ends it.
std::string json_for_script(std::string json);

// &, <, >, " as entities, for the page title.
std::string html_escape(std::string_view text);

}  // namespace apfsim::viewer
