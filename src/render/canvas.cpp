#include "render/canvas.hpp"

#include <cairo/cairo-svg.h>

#include "render/output.hpp"

namespace ffr {
namespace {

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

Canvas::Canvas(const std::string& path, int width, int height)
    : path_(path), svg_(require_extension(path, {".png", ".svg"}) == ".svg") {
  surface_.reset(svg_ ? cairo_svg_surface_create_for_stream(append_bytes, &svg_bytes_, width, height)
                      : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height));
  check_cairo(cairo_surface_status(surface_.get()), path_);
  context_.reset(cairo_create(surface_.get()));
  check_cairo(cairo_status(context_.get()), path_);
}

void Canvas::save() {
  check_cairo(cairo_status(context_.get()), path_);
  if (svg_) {
    cairo_surface_finish(surface_.get());
    check_cairo(cairo_surface_status(surface_.get()), path_);
    write_output(path_, svg_bytes_);
    return;
  }
  std::string png;
  check_cairo(cairo_surface_write_to_png_stream(surface_.get(), append_bytes, &png), path_);
  write_output(path_, png);
}

}  // namespace ffr
