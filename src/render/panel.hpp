#pragma once
// One panel: the modules at one instant, drawn over their target slots, with an
// optional caption underneath. A configuration picture, each film-strip panel and each
// GIF frame is one panel.
#include <cairo/cairo.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "env/configuration.hpp"
#include "env/graph.hpp"
#include "render/render.hpp"

namespace ffr {

/// What a panel shows. The spans point into the configuration or record being drawn.
struct Scene {
  double radius = 0.5;
  std::span<const Vec2> positions;
  std::span<const int> parents;
  ModuleMask terminated = 0;
  std::span<const Vec2> goals;  ///< empty when there is no task
  std::span<const int> target_parents;
  /// Per module, bit k set when it has caused a conflict of ConflictKind k; empty: none.
  std::vector<std::uint8_t> conflicts;
  std::string caption;  ///< drawn under the scene
};

/// Modules closer than this to their goal are drawn as being at their target (tau, SPEC §6).
inline constexpr double kAtGoalDistance = 0.25;

/// World (y up) to pixels (y down) for the scene area of a panel.
struct View {
  Vec2 low = Vec2::Zero();  ///< world point at the lower left corner of the scene area
  double scale = 1;         ///< pixels per world unit
  int width = 1;
  int height = 1;
  Vec2 to_pixels(const Vec2& p) const {
    return {(p.x() - low.x()) * scale, height - (p.y() - low.y()) * scale};
  }
};

/// Size of a panel; shared by all panels of one picture so that they have one scale.
struct PanelLayout {
  View view;
  int width = 1;            ///< at least view.width; wider when a caption needs it
  int caption_height = 0;   ///< 0: no caption band
  double caption_size = 0;  ///< font size of the caption
  int height() const { return view.height + caption_height; }
  /// The scene area is centred across the panel.
  double scene_left() const { return (width - view.width) / 2.0; }
};

/// Font size of captions, titles and legends for these options.
double caption_font_size(const RenderOptions& options);

/// The smallest view that holds every module disk (and, when shown, every target slot) of
/// all `scenes` with options.margin around it, at options.pixels_per_unit.
View fit_view(std::span<const Scene> scenes, const RenderOptions& options);

/// fit_view plus a caption band when any scene has a caption.
PanelLayout panel_layout(std::span<const Scene> scenes, const RenderOptions& options);

/// Draws `scene` with its top left corner at the current origin.
void draw_panel(cairo_t* cr, const Scene& scene, const PanelLayout& layout, const RenderOptions& options);

}  // namespace ffr
