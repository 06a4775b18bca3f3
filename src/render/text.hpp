#pragma once
// Text and colour helpers on top of cairo's simple text API.
#include <cairo/cairo.h>

#include <string>

#include "render/colours.hpp"

namespace ffr {

void set_colour(cairo_t* cr, colours::Rgb colour);
void set_font(cairo_t* cr, double size, bool bold = false);

/// Advance width of `text` in the current font.
double text_width(cairo_t* cr, const std::string& text);
/// Advance width of `text` at the given size, measured without a picture to draw on
/// (layouts are computed before the canvas exists).
double measure_text(const std::string& text, double size, bool bold = false);

enum class Align { left, centre };
/// Draws `text` so that its line box is vertically centred on `y`; `x` is its left edge
/// or its centre.
void draw_text(cairo_t* cr, const std::string& text, double x, double y, Align align);

}  // namespace ffr
