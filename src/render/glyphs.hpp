#pragma once
// The marks a picture is made of, in pixel coordinates, so that panels and the legend
// draw them identically. Every size is a fraction of the module radius in pixels.
#include <cairo/cairo.h>

#include <Eigen/Core>

#include "render/colours.hpp"

namespace ffr {

using Pixel = Eigen::Vector2d;

void paint_background(cairo_t* cr);
/// A thin border around a film-strip panel, `width` x `height` from the current origin.
void draw_panel_frame(cairo_t* cr, int width, int height);

void draw_module_disk(cairo_t* cr, const Pixel& centre, double radius, const colours::ModuleStyle& style);
/// A thick ring just inside the disk's rim; `layer` 0, 1, ... nests further rings inwards
/// when one module caused conflicts of several kinds. Inside, so it never covers a neighbour.
void draw_conflict_ring(cairo_t* cr, const Pixel& centre, double radius, int layer, colours::Rgb colour);
/// The dashed outline of a target slot.
void draw_target_slot(cairo_t* cr, const Pixel& centre, double radius);
void draw_target_link(cairo_t* cr, const Pixel& a, const Pixel& b, double radius);
/// A latch from a child's centre to its parent's, with an arrowhead at the parent. Both
/// ends stop short of the centres so the index labels stay readable.
void draw_latch(cairo_t* cr, const Pixel& child, const Pixel& parent, double radius);
/// A module index centred in its disk, sized to fit.
void draw_module_label(cairo_t* cr, const Pixel& centre, double radius, int index);

}  // namespace ffr
