#pragma once
// Where the parts of a film strip go: title, a grid of panels (at most four a row) and
// the legend, in pixels.
#include <span>

#include "render/panel.hpp"

namespace ffr {

struct StripLayout {
  PanelLayout panel;
  int columns = 1;
  int rows = 1;
  int padding = 0;
  int title_height = 0;
  int content_width = 0;  ///< the panel grid or the legend, whichever is wider
  int legend_height = 0;
  double font_size = 0;

  int width() const { return content_width + 2 * padding; }
  int height() const { return title_height + grid_height() + 2 * padding + legend_height + padding; }
  int grid_width() const { return columns * panel.width + (columns - 1) * padding; }
  int grid_height() const { return rows * panel.height() + (rows - 1) * padding; }
  double grid_left() const { return padding + (content_width - grid_width()) / 2.0; }
  double legend_top() const { return title_height + grid_height() + padding; }
  /// Top left corner of panel k, row by row.
  Vec2 panel_origin(int k) const {
    return {grid_left() + (k % columns) * (panel.width + padding),
            title_height + (k / columns) * (panel.height() + padding)};
  }
};

StripLayout strip_layout(std::span<const Scene> panels, const RenderOptions& options);

}  // namespace ffr
