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

// Text for an HTML <script type="application/json"> element: "</" becomes
// "<\/" (the same JSON string), so no "</script>" can end the element early.
std::string json_for_script(std::string json);

// &, <, >, " as entities, for the page title.
std::string html_escape(std::string_view text);

}  // namespace apfsim::viewer
