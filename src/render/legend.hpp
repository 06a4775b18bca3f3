#pragma once
// The key under a film strip: what module colours, rings and marks mean.
#include <cairo/cairo.h>

namespace ffr {

/// Height of the legend when it is laid out in rows no wider than `width`.
double legend_height(double width, double size);
/// Width of the widest single entry: the narrowest a legend can be.
double legend_min_width(double size);
/// Draws the legend with its top left corner at (x, y), wrapping at `width`.
void draw_legend(cairo_t* cr, double x, double y, double width, double size);

}  // namespace ffr
