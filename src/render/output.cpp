#include "render/output.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "core/error.hpp"
#include "core/file_io.hpp"

namespace ffr {
namespace fs = std::filesystem;

void throw_render_error(const std::string& path, const std::string& reason) {
  throw Error("cannot render to '" + path + "': " + reason);
}

std::string require_extension(const std::string& path, std::initializer_list<std::string_view> allowed) {
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (std::find(allowed.begin(), allowed.end(), extension) != allowed.end()) return extension;
  std::string choices;
  for (const std::string_view choice : allowed) {
    if (!choices.empty()) choices += choice == *(allowed.end() - 1) ? " or " : ", ";
    choices += choice;
  }
  throw_render_error(path, "use " + choices);
}

void check_cairo(cairo_status_t status, const std::string& path) {
  if (status != CAIRO_STATUS_SUCCESS) throw_render_error(path, cairo_status_to_string(status));
}

void write_output(const std::string& path, std::string_view bytes) {
  // Made here rather than left to write_file_atomic so that the message names the
  // picture, not only the folder that could not be made.
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) throw_render_error(path, "cannot create folder '" + parent.string() + "': " + ec.message());
  write_file_atomic(path, bytes);
}

}  // namespace ffr
