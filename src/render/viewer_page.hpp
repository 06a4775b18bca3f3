#pragma once
// The episode viewer's page, built into the binary from src/render/viewer/ (see
// cmake/EmbedViewer.cmake): everything of the HTML file before and after its data.
#include <string_view>

namespace ffr {

struct ViewerPage {
  std::string_view before_data;
  std::string_view after_data;
};

ViewerPage viewer_page();

}  // namespace ffr
