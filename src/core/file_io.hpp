#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

namespace ffr {

/// Writes `contents` to `path` through a temporary file in the same folder and a rename,
/// so that readers never see a half-written file. Creates missing parent folders.
/// Throws Error naming the path when it cannot be written.
void write_file_atomic(const std::string& path, std::string_view contents);
void write_json_atomic(const std::string& path, const nlohmann::json& j);

/// Reads a whole file; throws Error naming the path when it cannot be read.
std::string read_file(const std::string& path);
/// Reads and parses a JSON file; throws Error with the file, line and column on bad JSON.
nlohmann::json read_json(const std::string& path);

/// The last name of a folder's path, a trailing separator or not: "runs/demo/" gives "demo".
std::string folder_name(const std::string& dir);

/// Creates `dir` (and parents) and checks that a file can be written in it.
void ensure_writable_dir(const std::string& dir);

}  // namespace ffr
