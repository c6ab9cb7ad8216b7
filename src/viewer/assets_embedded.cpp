// The symbols assets.S defines around each embedded file.
#include "viewer/assets.hpp"

extern "C" {
extern const char apfsim_viewer_page_html[], apfsim_viewer_page_html_end[];
extern const char apfsim_viewer_css[], apfsim_viewer_css_end[];
extern const char apfsim_viewer_replay_js[], apfsim_viewer_replay_js_end[];
extern const char apfsim_viewer_report_js[], apfsim_viewer_report_js_end[];
}

namespace apfsim::viewer::detail {

namespace {
std::string_view span(const char* begin, const char* end) {
  return std::string_view(begin, static_cast<std::size_t>(end - begin));
}
}  // namespace

std::string_view asset(Asset a) {
  switch (a) {
    case Asset::kPageHtml: return span(apfsim_viewer_page_html, apfsim_viewer_page_html_end);
    case Asset::kCss: return span(apfsim_viewer_css, apfsim_viewer_css_end);
    case Asset::kReplayJs: return span(apfsim_viewer_replay_js, apfsim_viewer_replay_js_end);
    case Asset::kReportJs: return span(apfsim_viewer_report_js, apfsim_viewer_report_js_end);
  }
  return {};
}

}  // namespace apfsim::viewer::detail
