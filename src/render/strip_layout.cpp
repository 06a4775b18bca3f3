#include "render/strip_layout.hpp"

#include <algorithm>
#include <cmath>

#include "render/legend.hpp"

namespace ffr {
namespace {

constexpr int kColumns = 4;

int whole(double pixels) { return static_cast<int>(std::ceil(pixels)); }

}  // namespace

StripLayout strip_layout(std::span<const Scene> panels, const RenderOptions& options) {
  StripLayout layout;
  layout.panel = panel_layout(panels, options);
  const int count = std::max(1, static_cast<int>(panels.size()));
  layout.columns = std::min(count, kColumns);
  layout.rows = (count + layout.columns - 1) / layout.columns;
  layout.font_size = caption_font_size(options);
  layout.padding = whole(layout.font_size);
  layout.title_height = whole(3 * layout.font_size);
  layout.content_width = std::max(layout.grid_width(), whole(legend_min_width(layout.font_size)));
  layout.legend_height = whole(legend_height(layout.content_width, layout.font_size));
  return layout;
}

}  // namespace ffr
