#pragma once
// The episode viewer's page, built into the binary from src/render/viewer/ (see
// cmake/EmbedViewer.cmake): everything of the HTML file before and after its data.
#include <string_view>

namespace ffr {

/// The page around its data: the page is before_data, the data's JSON, after_data.
struct ViewerPage {
  std::string_view before_data;  ///< up to the inside of <script id="ffr-data">
  std::string_view after_data;   ///< from its closing tag: the inlined module script
};

/// The page as it was built into this binary (a static string: the views never dangle).
ViewerPage viewer_page();

}  // namespace ffr
