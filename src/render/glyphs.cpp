#include "render/glyphs.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "render/text.hpp"

namespace ffr {
namespace {

constexpr double kFullTurn = 2 * std::numbers::pi;
constexpr double kRingWidth = 0.26;       // of the radius
// Latch ends stop this far from the centres; further at the parent, where a hub's
// arrowheads would otherwise crowd its label.
constexpr double kChildClearance = 0.42;
constexpr double kParentClearance = 0.6;
constexpr double kSmallestLabel = 5.0;    // pixels; smaller text is unreadable noise

void circle(cairo_t* cr, const Pixel& centre, double radius) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, centre.x(), centre.y(), radius, 0, kFullTurn);
}

}  // namespace

void paint_background(cairo_t* cr) {
  set_colour(cr, colours::background);
  cairo_paint(cr);
}

void draw_panel_frame(cairo_t* cr, int width, int height) {
  cairo_rectangle(cr, 0.5, 0.5, width - 1, height - 1);
  set_colour(cr, colours::panel_frame);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
}

void draw_module_disk(cairo_t* cr, const Pixel& centre, double radius, const colours::ModuleStyle& style) {
  const double outline = 0.08 * radius;
  circle(cr, centre, radius - outline / 2);
  set_colour(cr, style.fill);
  cairo_fill_preserve(cr);
  set_colour(cr, style.outline);
  cairo_set_line_width(cr, outline);
  cairo_stroke(cr);
}

void draw_conflict_ring(cairo_t* cr, const Pixel& centre, double radius, int layer, colours::Rgb colour) {
  const double width = kRingWidth * radius;
  circle(cr, centre, radius - width * (layer + 0.5));
  set_colour(cr, colour);
  cairo_set_line_width(cr, width);
  cairo_stroke(cr);
}

void draw_target_slot(cairo_t* cr, const Pixel& centre, double radius) {
  const double dash = 0.3 * radius;
  cairo_save(cr);
  cairo_set_dash(cr, &dash, 1, 0);
  circle(cr, centre, radius * 0.96);
  set_colour(cr, colours::target_slot);
  cairo_set_line_width(cr, 0.08 * radius);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void draw_target_link(cairo_t* cr, const Pixel& a, const Pixel& b, double radius) {
  cairo_move_to(cr, a.x(), a.y());
  cairo_line_to(cr, b.x(), b.y());
  set_colour(cr, colours::target_link);
  cairo_set_line_width(cr, 0.1 * radius);
  cairo_stroke(cr);
}

void draw_latch(cairo_t* cr, const Pixel& child, const Pixel& parent, double radius) {
  const Pixel span = parent - child;
  const double length = span.norm();
  if (length <= (kChildClearance + kParentClearance) * radius) return;  // overlapping: no direction to show
  const Pixel along = span / length;
  const Pixel across(-along.y(), along.x());
  const Pixel start = child + kChildClearance * radius * along;
  const Pixel tip = parent - kParentClearance * radius * along;
  const Pixel head_base = tip - 0.42 * radius * along;
  set_colour(cr, colours::latch);
  cairo_move_to(cr, start.x(), start.y());
  cairo_line_to(cr, head_base.x(), head_base.y());
  cairo_set_line_width(cr, 0.12 * radius);
  cairo_stroke(cr);
  const Pixel left = head_base + 0.24 * radius * across;
  const Pixel right = head_base - 0.24 * radius * across;
  cairo_move_to(cr, tip.x(), tip.y());
  cairo_line_to(cr, left.x(), left.y());
  cairo_line_to(cr, right.x(), right.y());
  cairo_close_path(cr);
  cairo_fill(cr);
}

void draw_module_label(cairo_t* cr, const Pixel& centre, double radius, int index) {
  const std::string text = std::to_string(index);
  set_font(cr, 0.8 * radius, true);
  const double room = 1.3 * radius;
  const double width = text_width(cr, text);
  const double size = width > room ? 0.8 * radius * room / width : 0.8 * radius;
  if (size < kSmallestLabel) return;
  set_font(cr, size, true);
  set_colour(cr, colours::label);
  draw_text(cr, text, centre.x(), centre.y(), Align::centre);
}

}  // namespace ffr
