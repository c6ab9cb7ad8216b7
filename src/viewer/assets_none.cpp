// A build without the viewer (cmake -DAPFSIM_VIEWER=OFF): no assets, and
// viewer_available() is false.
#include "viewer/assets.hpp"

namespace apfsim::viewer::detail {

std::string_view asset(Asset) { return {}; }

}  // namespace apfsim::viewer::detail
