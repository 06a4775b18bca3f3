#include "core/file_io.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"

namespace ffr {
namespace fs = std::filesystem;

namespace {
std::string system_reason() { return std::strerror(errno); }
}  // namespace

void write_file_atomic(const std::string& path, std::string_view contents) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw Error("cannot create folder '" + target.parent_path().string() + "': " + ec.message());
  }
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write '" + path + "': " + system_reason());
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      fs::remove(temporary, ec);
      throw Error("cannot write '" + path + "': " + system_reason());
    }
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw Error("cannot write '" + path + "': " + ec.message());
  }
}

void write_json_atomic(const std::string& path, const nlohmann::json& j) {
  write_file_atomic(path, j.dump(2) + "\n");
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path + "': " + system_reason());
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Error("cannot read '" + path + "': " + system_reason());
  return buffer.str();
}

nlohmann::json read_json(const std::string& path) {
  const std::string text = read_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Turn nlohmann's byte offset into a line and column a person can find.
    const std::size_t at = std::min(e.byte == 0 ? 0 : e.byte - 1, text.size());
    int line = 1, column = 1;
    for (std::size_t k = 0; k < at; ++k) {
      if (text[k] == '\n') { ++line; column = 1; } else { ++column; }
    }
    throw Error("malformed JSON in '" + path + "' at line " + std::to_string(line) + ", column " +
                std::to_string(column));
  } catch (const nlohmann::json::exception& e) {
    throw Error("malformed JSON in '" + path + "': " + e.what());
  }
}

std::string folder_name(const std::string& dir) {
  const fs::path path(dir);
  return (path.has_filename() ? path : path.parent_path()).filename().string();
}

void ensure_writable_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error("cannot create output folder '" + dir + "': " + ec.message());
  if (!fs::is_directory(dir)) throw Error("output path '" + dir + "' is not a folder");
  if (::access(dir.c_str(), W_OK) != 0) throw Error("output folder '" + dir + "' is not writable: " + system_reason());
}

}  // namespace ffr
