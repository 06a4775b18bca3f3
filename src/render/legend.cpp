#include "render/legend.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "render/glyphs.hpp"
#include "render/text.hpp"

namespace ffr {
namespace {

// A heading starts a new row and names the group of marks that follows it.
enum class Mark { heading, disk, ring, slot, latch };

struct Entry {
  Mark mark;
  colours::ModuleStyle style;  // disks
  colours::Rgb ring;           // rings
  const char* text;
};

const std::array<Entry, 10>& entries() {
  static const std::array<Entry, 10> list{{
      {Mark::heading, {}, {}, "Modules:"},
      {Mark::disk, colours::moving, {}, "moving"},
      {Mark::disk, colours::at_goal, {}, "at its target"},
      {Mark::disk, colours::terminated, {}, "terminated"},
      {Mark::slot, {}, {}, "target slot"},
      {Mark::latch, {}, {}, "latch (child \u2192 parent)"},
      {Mark::heading, {}, {}, "Ring = conflict caused:"},
      {Mark::ring, colours::moving, colours::collision, "collision"},
      {Mark::ring, colours::moving, colours::disintegration, "disintegration"},
      {Mark::ring, colours::moving, colours::closure, "loop closure"},
  }};
  return list;
}

// The legend's geometry in units of the font size.
double swatch_radius(double size) { return 0.75 * size; }
double line_height(double size) { return 2.2 * size; }
double swatch_width(Mark mark, double size) {
  switch (mark) {
    case Mark::heading: return 0;
    case Mark::latch: return 4 * swatch_radius(size);  // two touching disks
    default: return 2 * swatch_radius(size);
  }
}
double entry_width(const Entry& entry, double size) {
  const bool heading = entry.mark == Mark::heading;
  const double gap = heading ? 0 : 0.5 * size;
  return swatch_width(entry.mark, size) + gap + measure_text(entry.text, size, heading) + 1.5 * size;
}

/// Top left corner of each entry when the entries flow into rows of at most `width`.
std::vector<Pixel> flow(double width, double size) {
  std::vector<Pixel> corners;
  Pixel at(0, 0);
  for (const Entry& entry : entries()) {
    const double w = entry_width(entry, size);
    const bool new_row = entry.mark == Mark::heading && !corners.empty();
    if (at.x() > 0 && (new_row || at.x() + w > width)) at = Pixel(0, at.y() + line_height(size));
    corners.push_back(at);
    at.x() += w;
  }
  return corners;
}

void draw_entry(cairo_t* cr, const Entry& entry, const Pixel& corner, double size) {
  const double r = swatch_radius(size);
  const Pixel centre = corner + Pixel(r, line_height(size) / 2);
  switch (entry.mark) {
    case Mark::heading: break;
    case Mark::disk: draw_module_disk(cr, centre, r, entry.style); break;
    case Mark::ring:
      draw_module_disk(cr, centre, r, entry.style);
      draw_conflict_ring(cr, centre, r, 0, entry.ring);
      break;
    case Mark::slot: draw_target_slot(cr, centre, r); break;
    case Mark::latch: {
      // Two touching disks and the latch between them, as in the panels.
      const Pixel parent = centre + Pixel(2 * r, 0);
      draw_module_disk(cr, centre, r, colours::moving);
      draw_module_disk(cr, parent, r, colours::moving);
      draw_latch(cr, centre, parent, r);
      break;
    }
  }
  const bool heading = entry.mark == Mark::heading;
  const double swatch = swatch_width(entry.mark, size);
  set_font(cr, size, heading);
  set_colour(cr, colours::text);
  draw_text(cr, entry.text, corner.x() + swatch + (heading ? 0 : 0.5 * size), centre.y(), Align::left);
}

}  // namespace

double legend_height(double width, double size) { return flow(width, size).back().y() + line_height(size); }

double legend_min_width(double size) {
  double widest = 0;
  for (const Entry& entry : entries()) widest = std::max(widest, entry_width(entry, size));
  return widest;
}

void draw_legend(cairo_t* cr, double x, double y, double width, double size) {
  const std::vector<Pixel> corners = flow(width, size);
  for (std::size_t k = 0; k < corners.size(); ++k) draw_entry(cr, entries()[k], corners[k] + Pixel(x, y), size);
}

}  // namespace ffr
