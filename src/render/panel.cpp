#include "render/panel.hpp"

#include <algorithm>
#include <cmath>

#include "render/glyphs.hpp"
#include "render/text.hpp"

namespace ffr {
namespace {

constexpr int kConflictKinds = 3;

int pixels(double length) { return std::max(1, static_cast<int>(std::ceil(length))); }

const colours::ModuleStyle& module_style(const Scene& scene, int i) {
  if (i < kMaxModules && ((scene.terminated >> i) & 1U)) return colours::terminated;
  if (i < static_cast<int>(scene.goals.size()) &&
      (scene.positions[i] - scene.goals[i]).norm() <= kAtGoalDistance) {
    return colours::at_goal;
  }
  return colours::moving;
}

void draw_targets(cairo_t* cr, const Scene& scene, const View& view) {
  const double radius = scene.radius * view.scale;
  for (std::size_t i = 0; i < scene.target_parents.size(); ++i) {
    const int parent = scene.target_parents[i];
    if (parent == kNoParent) continue;
    draw_target_link(cr, view.to_pixels(scene.goals[i]), view.to_pixels(scene.goals[parent]), radius);
  }
  for (const Vec2& goal : scene.goals) draw_target_slot(cr, view.to_pixels(goal), radius);
}

void draw_modules(cairo_t* cr, const Scene& scene, const View& view, bool labels) {
  const double radius = scene.radius * view.scale;
  const int n = static_cast<int>(scene.positions.size());
  for (int i = 0; i < n; ++i) draw_module_disk(cr, view.to_pixels(scene.positions[i]), radius, module_style(scene, i));
  for (int i = 0; i < static_cast<int>(scene.conflicts.size()); ++i) {
    int layer = 0;
    for (int kind = 0; kind < kConflictKinds; ++kind) {
      if (!((scene.conflicts[i] >> kind) & 1U)) continue;
      draw_conflict_ring(cr, view.to_pixels(scene.positions[i]), radius, layer++,
                         colours::conflict(static_cast<ConflictKind>(kind)));
    }
  }
  // Latches after all disks: a latch crosses the contact point into the parent's disk.
  for (int i = 0; i < n; ++i) {
    const int parent = scene.parents[i];
    if (parent == kNoParent) continue;
    draw_latch(cr, view.to_pixels(scene.positions[i]), view.to_pixels(scene.positions[parent]), radius);
  }
  if (!labels) return;
  for (int i = 0; i < n; ++i) draw_module_label(cr, view.to_pixels(scene.positions[i]), radius, i);
}

}  // namespace

double caption_font_size(const RenderOptions& options) {
  return std::clamp(0.32 * options.pixels_per_unit, 10.0, 18.0);
}

View fit_view(std::span<const Scene> scenes, const RenderOptions& options) {
  Vec2 low = Vec2::Constant(INFINITY);
  Vec2 high = Vec2::Constant(-INFINITY);
  auto include = [&](const Vec2& centre, double radius) {
    low = low.cwiseMin(centre - Vec2::Constant(radius));
    high = high.cwiseMax(centre + Vec2::Constant(radius));
  };
  for (const Scene& scene : scenes) {
    for (const Vec2& p : scene.positions) include(p, scene.radius);
    if (!options.show_targets) continue;
    for (const Vec2& g : scene.goals) include(g, scene.radius);
  }
  if (!(low.x() <= high.x())) low = high = Vec2::Zero();  // nothing to draw: a blank square
  low -= Vec2::Constant(options.margin);
  high += Vec2::Constant(options.margin);

  View view;
  view.scale = options.pixels_per_unit;
  const Vec2 extent = high - low;
  view.width = pixels(extent.x() * view.scale);
  view.height = pixels(extent.y() * view.scale);
  // Rounding up to whole pixels leaves a sliver; split it evenly so the scene stays centred.
  const Vec2 slack(view.width / view.scale - extent.x(), view.height / view.scale - extent.y());
  view.low = low - slack / 2;
  return view;
}

PanelLayout panel_layout(std::span<const Scene> scenes, const RenderOptions& options) {
  PanelLayout layout;
  layout.view = fit_view(scenes, options);
  layout.width = layout.view.width;
  const bool captions = std::any_of(scenes.begin(), scenes.end(), [](const Scene& s) { return !s.caption.empty(); });
  if (!captions) return layout;
  layout.caption_size = caption_font_size(options);
  layout.caption_height = pixels(2 * layout.caption_size);
  for (const Scene& scene : scenes) {
    const double needed = measure_text(scene.caption, layout.caption_size) + layout.caption_size;
    layout.width = std::max(layout.width, pixels(needed));
  }
  return layout;
}

void draw_panel(cairo_t* cr, const Scene& scene, const PanelLayout& layout, const RenderOptions& options) {
  cairo_save(cr);
  cairo_translate(cr, layout.scene_left(), 0);
  if (options.show_targets) draw_targets(cr, scene, layout.view);
  draw_modules(cr, scene, layout.view, options.labels);
  cairo_restore(cr);
  if (scene.caption.empty() || layout.caption_height == 0) return;
  set_font(cr, layout.caption_size);
  set_colour(cr, colours::text);
  draw_text(cr, scene.caption, layout.width / 2.0, layout.view.height + layout.caption_height / 2.0, Align::centre);
}

}  // namespace ffr
