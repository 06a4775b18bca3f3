#include "render/text.hpp"

#include "render/cairo_handles.hpp"

namespace ffr {

void set_colour(cairo_t* cr, colours::Rgb colour) {
  cairo_set_source_rgb(cr, colour.r / 255.0, colour.g / 255.0, colour.b / 255.0);
}

void set_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return extents.x_advance;
}

double measure_text(const std::string& text, double size, bool bold) {
  const SurfaceHandle scratch(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1));
  const ContextHandle cr(cairo_create(scratch.get()));
  set_font(cr.get(), size, bold);
  return text_width(cr.get(), text);
}

void draw_text(cairo_t* cr, const std::string& text, double x, double y, Align align) {
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  const double left = align == Align::centre ? x - text_width(cr, text) / 2 : x;
  cairo_move_to(cr, left, y + (font.ascent - font.descent) / 2);
  cairo_show_text(cr, text.c_str());
}

}  // namespace ffr
