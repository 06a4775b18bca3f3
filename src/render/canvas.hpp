#pragma once
#include <cairo/cairo.h>

#include <string>

#include "render/cairo_handles.hpp"

namespace ffr {

/// A drawing surface that becomes the file `path` (PNG or SVG, by its extension) when
/// saved. Nothing is written before save(), and save() writes atomically.
class Canvas {
 public:
  /// Throws Error naming the path when its extension is neither .png nor .svg.
  Canvas(const std::string& path, int width, int height);
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* context() const { return context_.get(); }
  void save();

 private:
  std::string path_;
  bool svg_ = false;
  std::string svg_bytes_;  // filled by cairo while the SVG surface is finished
  SurfaceHandle surface_;
  ContextHandle context_;
};

}  // namespace ffr
