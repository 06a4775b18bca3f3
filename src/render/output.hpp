#pragma once
// Where pictures go: checking the requested file type, turning cairo failures into
// errors that name the file, and writing the encoded bytes atomically.
#include <cairo/cairo.h>

#include <initializer_list>
#include <string>
#include <string_view>

namespace ffr {

/// "cannot render to '<path>': <reason>".
[[noreturn]] void throw_render_error(const std::string& path, const std::string& reason);

/// The extension of `path` in lower case (".png"); throws unless it is one of `allowed`.
std::string require_extension(const std::string& path, std::initializer_list<std::string_view> allowed);

/// Throws unless `status` is CAIRO_STATUS_SUCCESS.
void check_cairo(cairo_status_t status, const std::string& path);

/// Creates missing parent folders, then writes `bytes` through a temporary file and a
/// rename so that nobody ever reads a half-written picture.
void write_output(const std::string& path, std::string_view bytes);

}  // namespace ffr
