#pragma once
// Owning handles for cairo objects, so that every early exit by exception releases them.
#include <cairo/cairo.h>

#include <memory>

namespace ffr {

struct SurfaceRelease {
  void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};
struct ContextRelease {
  void operator()(cairo_t* context) const { cairo_destroy(context); }
};
using SurfaceHandle = std::unique_ptr<cairo_surface_t, SurfaceRelease>;
using ContextHandle = std::unique_ptr<cairo_t, ContextRelease>;

}  // namespace ffr
