#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "env/configuration.hpp"

namespace ffr {

/// Shape files (SPEC §2): {"name", "radius", "modules": [{"x", "y", "parent"}, ...]}.
nlohmann::json configuration_to_json(const Configuration& config);
/// Parses and validates; `source` (a file name) prefixes every error message.
Configuration configuration_from_json(const nlohmann::json& j, const std::string& source);

/// Loads and validates a shape file; throws Error naming the file and the problem.
Configuration load_configuration(const std::string& path);
/// Writes a shape file atomically.
void save_configuration(const Configuration& config, const std::string& path);

}  // namespace ffr
