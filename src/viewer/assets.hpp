// The page's static parts, embedded in the binary at build time
// (assets.S .incbin's the template, the stylesheet and the two esbuild
// bundles; CMakeLists.txt makes the bundles from web/ and node_modules/).
#pragma once

#include <string_view>

namespace apfsim::viewer::detail {

enum class Asset { kPageHtml, kCss, kReplayJs, kReportJs };

// Empty when the build has no viewer (APFSIM_VIEWER=OFF).
std::string_view asset(Asset a);

}  // namespace apfsim::viewer::detail
